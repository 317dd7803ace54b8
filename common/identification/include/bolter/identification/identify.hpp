#pragma once
// Identification of one joint's linear model (eq. 1, Kv / (s (s^2/wh^2 + 2 zeta s/wh + 1)))
// from a sampled record of valve commands u_k and rod positions y_k (see README.md):
//   1. starting values: the best of a least-squares ARX fit of the difference equation (one pole
//      fixed at z = 1) and a coarse grid over (wh, zeta);
//   2. output-error refinement (Levenberg-Marquardt) of (Kv, wh, zeta) and the initial state,
//      simulating bolter::plant::DiscreteLinearPlant (the project's exact ZOH model) driven by
//      the recorded u. With u taken as recorded, closed-loop data (u from a controller) does not
//      bias the estimate as long as the measurement noise is white.
//   3. 95 % confidence intervals from sigma^2 (J^T J)^-1, fit quality, and an excitation check.
#include <string>
#include <vector>

#include "bolter/plant/linear_plant.hpp"

namespace bolter::identification {

// Sample convention: u[k] is held over [k Ts, (k+1) Ts); y[k] is the position at k Ts, so
// y[k+1] = DiscreteLinearPlant::step(u[k]) for a noise-free linear joint.
struct Record {
  double sample_time_s = 0.0;
  std::vector<double> u;
  std::vector<double> y;
};

struct Options {
  double confidence_z = 1.959964;  // two-sided 95 % normal quantile
  int max_iterations = 100;
  // Below this mode sensitivity (see Estimate) the record is reported as not exciting the mode.
  double min_mode_sensitivity = 0.01;
};

struct Interval {
  double value = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  double relative_std_error = 0.0;  // standard error / value
};

struct Estimate {
  bool ok = false;       // false: no usable estimate (message says why)
  bool excited = false;  // false: wh and zeta are not determined by this record
  std::string message;   // human-readable verdict
  plant::LinearPlant plant;
  Interval velocity_gain, omega_h, zeta_h;
  double vaf = 0.0;           // variance accounted for, 1 - var(y - y_hat) / var(y)
  double nrms = 0.0;          // rms(y - y_hat) / std(y)
  double residual_rms = 0.0;  // rms(y - y_hat), m
  // Smallest singular value of the output's sensitivity to (ln wh, ln zeta), initial state
  // projected out, per sample and relative to std(y): how much (as a fraction of the signal's
  // spread) the output changes for a unit relative change of the worst-determined combination
  // of the mode's parameters. Independent of the noise and of the record's length.
  double mode_sensitivity = 0.0;
  int iterations = 0;
  std::size_t samples = 0;
};

// Throws std::invalid_argument for a malformed record (sizes, Ts, non-finite values, < 50
// samples). A record without input or without motion gives ok = false.
Estimate identify_linear(const Record& record, const Options& options = {});

// One line per parameter plus the verdict.
std::string format_estimate(const Estimate& e);

}  // namespace bolter::identification
