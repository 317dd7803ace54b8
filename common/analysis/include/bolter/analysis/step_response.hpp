#pragma once
// Accurate continuous-time unit-step response of the closed loop T(s) = L / (1 + L), integer or
// fractional, from the exact T(s) (no approximation of s^mu):
//   kTalbot   : y(t) = 1 + sum_k Res_k e^{p_k t} + Talbot inversion of the remainder
//               Y(s) - 1/s - sum_k Res_k / (s - p_k), where p_k are the closed-loop poles on the
//               principal sheet (stability.hpp) and Res_k = N(p_k) / (p_k Q'(p_k)). The remainder
//               is analytic off the cut (-inf, 0], which the fixed Talbot contour encloses.
//   kBromwich : y(t) = e^{ct}/pi * int_0^inf Re[Y(c + jw) e^{jwt}] dw on the vertical line
//               Re s = c to the right of every pole, trapezoid rule (its error is exactly the
//               time aliases e^{-2kcT} y(t + 2kT), made ~1e-11) truncated where the tail is
//               below the tolerance. Uses only T(s) = L/(1+L) from the contract headers on that
//               line (no roots, no Q), hence an independent check. Accuracy degrades for
//               t < 1e-3 * (largest requested t).
// With a shaper in front the output is sum_i A_i y(t - t_i) (linearity), each term evaluated
// exactly at its own shifted time.
#include <optional>
#include <vector>

#include "bolter/analysis/loop.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::analysis {

enum class InversionMethod { kTalbot, kBromwich };

struct StepOptions {
  InversionMethod method = InversionMethod::kTalbot;
  int talbot_points = 32;            // M of the fixed Talbot rule (double precision optimum ~32)
  double bromwich_tolerance = 1e-9;  // absolute truncation tolerance per time point
  std::optional<shaping::Shaper> shaper;
};

struct StepResponse {
  std::vector<double> time_s;  // 0, dt, 2 dt, ..., duration (inclusive, n = round(T/dt) + 1)
  std::vector<double> output;  // y(t), unit step (or shaped unit step) reference
  bool stable = false;         // from the argument principle
  double final_value = 0.0;    // T(0) = 1 for these loops when stable; NaN when unstable
};

// Throws std::invalid_argument for invalid plant/gains, duration <= 0, dt <= 0 or dt > duration.
StepResponse closed_loop_step(const LinearPlant& plant, const ControllerGains& gains,
                              double duration_s, double dt_s, const StepOptions& options = {});

// Unit-step response at arbitrary times (t < 0 gives 0), same methods.
std::vector<double> closed_loop_step_at(const LinearPlant& plant, const ControllerGains& gains,
                                        const std::vector<double>& times_s,
                                        const StepOptions& options = {});

}  // namespace bolter::analysis
