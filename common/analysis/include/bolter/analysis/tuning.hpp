#pragma once
// Section 3's flat-phase tuning of C(s) = Kp (1 + Kd s^mu) for the plant of eq. 1, an integer
// PD tuned to the same (w_cg, phase margin) for comparison, and both with an integral term
// (fopid, pid) whose corner is one more constraint. Derivation: README.md next to this
// library. Invalid arguments (NaN, w_cg <= 0, phase margin outside (0, 180)) throw
// std::invalid_argument; a valid but infeasible spec returns feasible = false with a reason.
#include <string>
#include <vector>

#include "bolter/analysis/loop.hpp"

namespace bolter::analysis {

struct FopdCandidate {
  double kp = 0.0;
  double kd = 0.0;
  double mu = 0.0;
  bool closed_loop_stable = false;
};

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

struct TuningResult {
  bool feasible = false;
  std::string reason;              // why not, when !feasible
  ControllerGains gains;           // the selected controller (type kFoPd or kPd)
  double required_lead_deg = 0.0;  // phase the controller must add at w_cg
  // Achieved, re-evaluated from the exact L(jw) of the selected controller:
  double gain_crossover_rad_s = 0.0;
  double phase_margin_deg = 0.0;
  double phase_slope_rad_per_rad_s = 0.0;  // d arg L / dw at w_cg (0 for a flat phase)
  bool closed_loop_stable = false;
  std::vector<FopdCandidate> candidates;  // every solution of the three constraints (fopd)
  std::string selection_rule;
  // Where feasible specs lie (filled when infeasible): phase margins feasible at this w_cg, and
  // crossovers feasible at this phase margin (scanned over 1e-3 wh .. 1e2 wh).
  std::vector<Interval> feasible_phase_margins_deg;
  std::vector<Interval> feasible_crossovers_rad_s;
};

struct FopdTuningOptions {
  double mu_min = 1e-3;
  double mu_max = 2.0;               // mu searched in (mu_min, mu_max) within (0, 2)
  std::size_t scan_points = 2000;    // bracketing scan of the flatness equation in mu
  bool scan_feasible_region = true;  // fill the feasible_* intervals when infeasible
};

// Solves arg L(jw_cg) = -180 + pm, d arg L/dw (w_cg) = 0, |L(jw_cg)| = 1 for (Kp, Kd > 0, mu).
// Selection among several solutions: closed-loop stable ones first, then the smallest mu.
TuningResult tune_fopd(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                       const FopdTuningOptions& options = {});

struct PdTuningOptions {
  double derivative_filter_s = 0.0;  // Tf of Kp (1 + Kd s / (1 + Tf s)); 0 = ideal derivative
};

// Integer PD meeting |L(jw_cg)| = 1 and the phase margin (2 equations, 2 unknowns, closed form
// Kd w = tan(lead + atan(w Tf)) - w Tf); phase_slope reports how far from flat it is.
TuningResult tune_pd(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                     const PdTuningOptions& options = {});

// The integral's constraint, for the laws with one: its corner w_i = w_cg / corner_ratio is where
// |Ki (j w_i)^-lambda| = 1, so Ki = w_i^lambda. Below w_i the integral dominates the law (a
// constant load leaves no steady-state error), above it the proportional term does; the larger
// the ratio, the less phase the integral takes from the margin at w_cg and the slower it acts.
struct IntegralSpec {
  double corner_ratio = 10.0;  // w_cg / w_i, > 1
  double lambda = 1.0;         // integral order: fopid in (0, 2); pid 1
};

// C(s) = Kp (1 + Ki s^-lambda + Kd s^mu) with Ki from the integral's corner and (Kp, Kd, mu) from
// section 3's three constraints, as tune_fopd; the same selection rule. Derivation in
// tuning_integral.cpp. Gains of type kFoPid.
TuningResult tune_fopid(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                        const IntegralSpec& integral, const FopdTuningOptions& options = {});

// C(s) = Kp (1 + Ki / s + Kd s / (1 + Tf s)) with Ki from the integral's corner (lambda must be
// 1) and (Kp, Kd) from |L(jw_cg)| = 1 and the phase margin (closed form, as tune_pd); the
// phase slope says how far from flat it is. Gains of type kPid.
TuningResult tune_pid(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                      const IntegralSpec& integral, const PdTuningOptions& options = {});

}  // namespace bolter::analysis
