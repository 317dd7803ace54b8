#pragma once
// Everything a discrete controller needs besides its state: the continuous law (gains.hpp), the
// sample time, output limits, anti-windup and how the fractional and derivative terms are
// discretised. validate() names the first problem it finds.
#include <cstddef>
#include <limits>
#include <string>

#include "bolter/controller/gains.hpp"
#include "bolter/fractional/fractional_operator.hpp"

namespace bolter::controller {

enum class AntiWindup {
  kNone,
  kClamping,         // conditional integration: no increment that pushes further into a limit
  kBackCalculation,  // I += (Ts / Tt) (u_saturated - u_unsaturated) of the previous sample
};

// Discretisation of the integer derivative Kd s / (1 + Tf s) (pd, pid).
enum class DerivativeDiscretization {
  kBackwardEuler,  // s -> (1 - z^-1)/Ts; stable for every Tf >= 0 (Tf = 0: plain difference)
  kTustin,         // s -> (2/Ts)(1 - z^-1)/(1 + z^-1); needs Tf > 0 (pole at z = -1 otherwise)
};

// How the fractional operators s^mu (derivative) and s^(1 - lambda) (the fractional part of the
// integral, which is realised as (1/s) s^(1-lambda)) are approximated.
// The one declaration: parameter files (common/config) fill this struct, and what a file omits
// keeps these defaults. Refined Oustaloup because it stays within 0.35 deg and 0.25 dB over the
// whole band for N >= 5, where the classic fit is ~14 deg off at the band edges
// (common/fractional/README.md), for one extra biquad; [0.1, 1000] rad/s spans four decades, the
// band those bounds hold for, around the loops' crossovers (10-20 rad/s, deploy/params) below
// pi/Ts at 1 kHz; 1000 GL samples are 1 s of memory at 1 kHz.
struct FractionalApproximation {
  fractional::Method method = fractional::Method::kRefinedOustaloup;
  double omega_low = 0.1;             // Oustaloup band, rad/s
  double omega_high = 1000.0;         // rad/s, below pi/Ts
  int order = 5;                      // Oustaloup N (2N+1 zero/pole pairs)
  double prewarp_rad_s = 0.0;         // Tustin prewarp frequency, 0 = none
  double integer_pole_factor = 10.0;  // orders >= 1: s band-limited at this factor * omega_high
  std::size_t gl_memory = 1000;       // Gruenwald-Letnikov memory, samples
};

struct ControllerParams {
  ControllerGains gains;
  double sample_time_s = 1e-3;  // default 1 kHz
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time_s = 0.0;  // Tt of back-calculation, > 0 when that mode is used
  DerivativeDiscretization derivative = DerivativeDiscretization::kBackwardEuler;
  FractionalApproximation approximation;
  // Laws without an integrator absorb an activation / parameter-change bump in a bias that decays
  // with this time constant (0: the bias lasts one sample).
  double bumpless_decay_s = 0.05;
  // Dead-band compensation for a valve with spool overlap (discrete_controller.hpp): the jump
  // c_k = deadband_jump sat(e_k / deadband_window_m) added to the command, outside I and b.
  // deadband_jump is in output units (the overlap as a fraction of spool travel for a normalised
  // command); 0 switches it off.
  double deadband_jump = 0.0;
  double deadband_window_m = 1e-4;
};

// Empty string when valid, else a message naming the offending field (e.g. "gains.mu must be in
// (0, 2) for fopd, got 2.5").
std::string validate(const ControllerParams& params);

inline bool is_fractional(ControllerType type) {
  return type == ControllerType::kFoPd || type == ControllerType::kFoPid;
}
inline bool has_integral(const ControllerGains& gains) {
  return gains.type == ControllerType::kPid || gains.type == ControllerType::kFoPid;
}
const char* type_name(ControllerType type);

}  // namespace bolter::controller
