#include "bolter/shaping/shaper.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ei_design.hpp"

namespace bolter::shaping {
namespace {

using std::numbers::pi;

void require_mode(double omega_rad_s, double zeta, const char* who) {
  if (!std::isfinite(omega_rad_s) || omega_rad_s <= 0.0) {
    throw std::invalid_argument(std::string(who) + ": omega must be finite and > 0 rad/s, got " +
                                std::to_string(omega_rad_s));
  }
  if (!std::isfinite(zeta) || zeta < 0.0 || zeta >= 1.0) {
    throw std::invalid_argument(std::string(who) + ": zeta must be in [0, 1), got " +
                                std::to_string(zeta));
  }
}

// Impulses a_k * w^k at k * spacing, normalized to unit sum (the damped ZV family: the
// undamped polynomial's zeros at the design mode are kept exactly by the weights w^k).
std::vector<Impulse> weighted_train(const std::vector<double>& a, double w, double spacing) {
  std::vector<Impulse> out;
  double sum = 0.0;
  double wk = 1.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    out.push_back({static_cast<double>(k) * spacing, a[k] * wk});
    sum += a[k] * wk;
    wk *= w;
  }
  for (auto& imp : out) imp.amplitude /= sum;
  return out;
}

}  // namespace

std::string_view to_string(ShaperType type) {
  switch (type) {
    case ShaperType::kZv:
      return "zv";
    case ShaperType::kZvd:
      return "zvd";
    case ShaperType::kZvdd:
      return "zvdd";
    case ShaperType::kMzv:
      return "mzv";
    case ShaperType::kEi:
      return "ei";
    case ShaperType::kEi2Hump:
      return "ei2";
    case ShaperType::kEi3Hump:
      return "ei3";
  }
  return "?";
}

ShaperType parse_shaper_type(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "zv") return ShaperType::kZv;
  if (n == "zvd") return ShaperType::kZvd;
  if (n == "zvdd") return ShaperType::kZvdd;
  if (n == "mzv") return ShaperType::kMzv;
  if (n == "ei") return ShaperType::kEi;
  if (n == "ei2" || n == "2hei" || n == "ei-2hump" || n == "2hump-ei") return ShaperType::kEi2Hump;
  if (n == "ei3" || n == "3hei" || n == "ei-3hump" || n == "3hump-ei") return ShaperType::kEi3Hump;
  throw std::invalid_argument("unknown shaper type '" + std::string(name) +
                              "' (expected zv, zvd, zvdd, mzv, ei, ei2, ei3)");
}

double Shaper::dc_gain() const {
  double s = 0.0;
  for (const auto& imp : impulses) s += imp.amplitude;
  return s;
}

Shaper design_shaper(ShaperType type, double omega_rad_s, double zeta, double tolerance) {
  require_mode(omega_rad_s, zeta, "design_shaper");
  const bool ei_family =
      type == ShaperType::kEi || type == ShaperType::kEi2Hump || type == ShaperType::kEi3Hump;
  if (ei_family && (!std::isfinite(tolerance) || tolerance <= 0.0 || tolerance >= 0.3)) {
    throw std::invalid_argument("design_shaper: EI tolerance V must be in (0, 0.3), got " +
                                std::to_string(tolerance));
  }
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double half_period = pi / (omega_rad_s * root);  // T_d / 2
  const double k = std::exp(-zeta * pi / root);
  Shaper s;
  s.type = type;
  s.omega_rad_s = omega_rad_s;
  s.zeta = zeta;
  s.tolerance = ei_family ? tolerance : 0.0;
  switch (type) {
    case ShaperType::kZv:
      s.impulses = weighted_train({1.0, 1.0}, k, half_period);
      break;
    case ShaperType::kZvd:
      s.impulses = weighted_train({1.0, 2.0, 1.0}, k, half_period);
      break;
    case ShaperType::kZvdd:
      s.impulses = weighted_train({1.0, 3.0, 3.0, 1.0}, k, half_period);
      break;
    case ShaperType::kMzv:
      // Zeros of 1 + sqrt2 z + z^2 at z = exp(+-j 3pi/4): spacing 3 T_d / 8.
      s.impulses =
          weighted_train({1.0, std::numbers::sqrt2, 1.0}, std::pow(k, 0.75), 0.75 * half_period);
      break;
    case ShaperType::kEi:
    case ShaperType::kEi2Hump:
    case ShaperType::kEi3Hump: {
      const int humps = type == ShaperType::kEi ? 1 : (type == ShaperType::kEi2Hump ? 2 : 3);
      s.impulses = detail::design_ei_normalized(humps, zeta, tolerance);
      for (auto& imp : s.impulses) imp.time_s /= omega_rad_s;
      break;
    }
  }
  return s;
}

double residual_vibration(std::span<const Impulse> impulses, double omega_rad_s, double zeta) {
  require_mode(omega_rad_s, zeta, "residual_vibration");
  if (impulses.empty()) throw std::invalid_argument("residual_vibration: no impulses");
  const std::complex<double> q(zeta * omega_rad_s, omega_rad_s * std::sqrt(1.0 - zeta * zeta));
  const double t_last = impulses.back().time_s;
  std::complex<double> r(0.0, 0.0);
  for (const auto& imp : impulses) r += imp.amplitude * std::exp(q * (imp.time_s - t_last));
  return std::abs(r);
}

double residual_vibration(const Shaper& shaper, double frequency_ratio) {
  if (!std::isfinite(frequency_ratio) || frequency_ratio <= 0.0) {
    throw std::invalid_argument("residual_vibration: frequency ratio must be finite and > 0");
  }
  return residual_vibration(shaper.impulses, frequency_ratio * shaper.omega_rad_s, shaper.zeta);
}

std::vector<SensitivityPoint> sensitivity_curve(const Shaper& shaper, double ratio_lo,
                                                double ratio_hi, std::size_t n) {
  if (n < 2 || !(ratio_lo > 0.0) || !(ratio_hi > ratio_lo) || !std::isfinite(ratio_hi)) {
    throw std::invalid_argument(
        "sensitivity_curve: need n >= 2 and 0 < ratio_lo < ratio_hi (finite)");
  }
  std::vector<SensitivityPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r =
        ratio_lo + (ratio_hi - ratio_lo) * static_cast<double>(i) / static_cast<double>(n - 1);
    out[i] = {r, residual_vibration(shaper, r)};
  }
  return out;
}

double insensitivity(const Shaper& shaper, double level) {
  if (!std::isfinite(level) || level <= 0.0) {
    throw std::invalid_argument("insensitivity: level must be finite and > 0");
  }
  const double lim = level * (1.0 + 1e-9);  // EI designs sit exactly at V = level at ratio 1
  if (residual_vibration(shaper, 1.0) > lim) return 0.0;
  // Walk outwards in small steps to the first ratio above the level, then bisect the edge.
  auto edge = [&](double dir) {
    constexpr double kStep = 1e-3;
    double inside = 1.0;
    for (int i = 1; i < 5000; ++i) {
      const double r = 1.0 + dir * kStep * i;
      if (r <= 1e-6) return 1e-6;
      if (residual_vibration(shaper, r) > lim) {
        double lo = inside;
        double hi = r;
        for (int b = 0; b < 60; ++b) {
          const double m = 0.5 * (lo + hi);
          (residual_vibration(shaper, m) > lim ? hi : lo) = m;
        }
        return 0.5 * (lo + hi);
      }
      inside = r;
    }
    return inside;
  };
  return edge(1.0) - edge(-1.0);
}

}  // namespace bolter::shaping
