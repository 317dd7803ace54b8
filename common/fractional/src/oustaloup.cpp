#include "bolter/fractional/oustaloup.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::fractional {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("oustaloup: " + message);
}

// Appends the classic Oustaloup factors of s^alpha (|alpha| < 1) and multiplies the gain.
void append_classic(double alpha, const OustaloupSpec& spec, RealZpk& out) {
  const double wb = spec.omega_low;
  const double ratio = spec.omega_high / spec.omega_low;
  const int n = spec.order;
  const double cells = 2.0 * n + 1.0;
  for (int k = -n; k <= n; ++k) {
    out.zeros.push_back(wb * std::pow(ratio, (k + n + 0.5 * (1.0 - alpha)) / cells));
    out.poles.push_back(wb * std::pow(ratio, (k + n + 0.5 * (1.0 + alpha)) / cells));
  }
  out.gain *= std::pow(spec.omega_high, alpha);
}

// Edge corrections of the refined variant (derivation in the header).
void append_refinement(double alpha, const OustaloupSpec& spec, RealZpk& out) {
  const double wb = spec.omega_low;
  const double wh = spec.omega_high;
  // Upper: (1 + a s/wh)/(1 + b s/wh) = (a/b) (s + wh/a)/(s + wh/b), a = (1+alpha)/2, b =
  // (1-alpha)/2.
  const double a = 0.5 * (1.0 + alpha);
  const double b = 0.5 * (1.0 - alpha);
  out.zeros.push_back(wh / a);
  out.poles.push_back(wh / b);
  out.gain *= a / b;
  // Lower: (s + b wb) / (s + a wb), unit gain at high frequency.
  out.zeros.push_back(b * wb);
  out.poles.push_back(a * wb);
}

}  // namespace

std::complex<double> RealZpk::evaluate(std::complex<double> s) const {
  std::complex<double> g(gain, 0.0);
  for (std::size_t i = 0; i < zeros.size(); ++i) g *= (s + zeros[i]) / (s + poles[i]);
  return g;
}

void validate(const OustaloupSpec& spec) {
  require(std::isfinite(spec.alpha) && spec.alpha > -1.0 && spec.alpha < 2.0,
          "alpha must be finite and in (-1, 2), got " + std::to_string(spec.alpha));
  require(std::isfinite(spec.omega_low) && spec.omega_low > 0.0,
          "omega_low must be finite and > 0, got " + std::to_string(spec.omega_low));
  require(std::isfinite(spec.omega_high) && spec.omega_high > spec.omega_low,
          "omega_high must be finite and > omega_low, got " + std::to_string(spec.omega_high));
  require(spec.order >= 1 && spec.order <= kMaxOustaloupOrder,
          "order must be in [1, " + std::to_string(kMaxOustaloupOrder) + "], got " +
              std::to_string(spec.order));
  require(std::isfinite(spec.integer_pole_factor) && spec.integer_pole_factor > 1.0,
          "integer_pole_factor must be finite and > 1, got " +
              std::to_string(spec.integer_pole_factor));
}

RealZpk design_oustaloup(const OustaloupSpec& spec) {
  validate(spec);
  RealZpk out;
  double alpha = spec.alpha;
  if (alpha >= 1.0) {
    // s^alpha = s * s^(alpha-1), with s band-limited to wu s / (s + wu).
    const double wu = spec.integer_pole_factor * spec.omega_high;
    out.zeros.push_back(0.0);
    out.poles.push_back(wu);
    out.gain *= wu;
    alpha -= 1.0;
  }
  if (alpha != 0.0) {
    append_classic(alpha, spec, out);
    if (spec.variant == OustaloupVariant::kRefined) append_refinement(alpha, spec, out);
  }
  return out;
}

}  // namespace bolter::fractional
