#include "bolter/fractional/exact.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace bolter::fractional {

std::complex<double> fractional_power(std::complex<double> s, double alpha) {
  if (s == std::complex<double>(0.0, 0.0)) {
    if (alpha > 0.0) return {0.0, 0.0};
    if (alpha == 0.0) return {1.0, 0.0};
    return {std::numeric_limits<double>::infinity(), 0.0};
  }
  return std::exp(alpha * std::log(s));
}

std::complex<double> exact_response(double omega, double alpha) {
  return std::polar(std::pow(omega, alpha), alpha * std::numbers::pi / 2.0);
}

}  // namespace bolter::fractional
