#include "bolter/analysis/frequency_response.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "numeric.hpp"

namespace bolter::analysis {

std::vector<double> log_space(double lo, double hi, std::size_t n) {
  if (n < 2 || !(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) {
    throw std::invalid_argument("log_space: need n >= 2 and 0 < lo < hi (finite)");
  }
  std::vector<double> out(n);
  const double a = std::log(lo);
  const double b = std::log(hi);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = std::exp(a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1));
  }
  out.front() = lo;
  out.back() = hi;
  return out;
}

std::vector<FrequencyPoint> open_loop_response(const LinearPlant& plant,
                                               const ControllerGains& gains,
                                               const std::vector<double>& omegas_rad_s) {
  validate(plant);
  validate(gains);
  std::vector<FrequencyPoint> out;
  out.reserve(omegas_rad_s.size());
  double prev_arg = 0.0;
  double unwrapped = 0.0;
  for (std::size_t i = 0; i < omegas_rad_s.size(); ++i) {
    const double w = omegas_rad_s[i];
    if (!std::isfinite(w) || w <= 0.0 || (i > 0 && !(w > omegas_rad_s[i - 1]))) {
      throw std::invalid_argument("open_loop_response: frequencies must be > 0 and increasing");
    }
    const Complex l = open_loop(plant, gains, Complex(0.0, w));
    const double arg = std::arg(l);
    if (i == 0) {
      unwrapped = arg > 0.0 ? arg - 2.0 * std::numbers::pi : arg;
    } else {
      double d = arg - prev_arg;
      while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
      while (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
      unwrapped += d;
    }
    prev_arg = arg;
    out.push_back({w, l, 20.0 * std::log10(std::abs(l)), detail::rad2deg(unwrapped)});
  }
  return out;
}

double phase_slope(const LinearPlant& plant, const ControllerGains& gains, double omega_rad_s) {
  if (!std::isfinite(omega_rad_s) || omega_rad_s <= 0.0) {
    throw std::invalid_argument("phase_slope: omega must be finite and > 0");
  }
  const double h = 1e-5 * omega_rad_s;
  const Complex lp = open_loop(plant, gains, Complex(0.0, omega_rad_s + h));
  const Complex lm = open_loop(plant, gains, Complex(0.0, omega_rad_s - h));
  return std::arg(lp / lm) / (2.0 * h);  // arg of the ratio: no branch jump
}

}  // namespace bolter::analysis
