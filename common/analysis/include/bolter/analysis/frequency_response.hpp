#pragma once
// Frequency-response utilities on the exact L(jw).
#include <cstddef>
#include <vector>

#include "bolter/analysis/loop.hpp"

namespace bolter::analysis {

struct FrequencyPoint {
  double omega_rad_s = 0.0;
  Complex value;              // L(jw)
  double magnitude_db = 0.0;  // 20 log10 |L|
  double phase_deg = 0.0;     // continuous (unwrapped) from the first frequency of the sweep
};

// n >= 2 logarithmically spaced points in [lo, hi], 0 < lo < hi.
std::vector<double> log_space(double lo, double hi, std::size_t n);

// L(jw) at the given increasing frequencies, phase unwrapped along the sweep. The first point's
// phase is the principal arg, moved into (-360, 0] (a type-1 loop starts near -90 deg).
std::vector<FrequencyPoint> open_loop_response(const LinearPlant& plant,
                                               const ControllerGains& gains,
                                               const std::vector<double>& omegas_rad_s);

// d arg L(jw) / dw in rad per rad/s, by a central difference of the exact complex arg
// (relative step 1e-5; valid away from |L| = 0).
double phase_slope(const LinearPlant& plant, const ControllerGains& gains, double omega_rad_s);

}  // namespace bolter::analysis
