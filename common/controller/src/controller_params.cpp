#include "bolter/controller/controller_params.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace bolter::controller {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const char* type_name(ControllerType type) {
  switch (type) {
    case ControllerType::kPd:
      return "pd";
    case ControllerType::kPid:
      return "pid";
    case ControllerType::kFoPd:
      return "fopd";
    case ControllerType::kFoPid:
      return "fopid";
  }
  return "?";
}

std::string validate(const ControllerParams& p) {
  const ControllerGains& g = p.gains;
  const std::string law = type_name(g.type);
  if (law == "?") return "gains.type is not a known controller type";
  if (!std::isfinite(g.kp)) return "gains.kp must be finite, got " + num(g.kp);
  if (!std::isfinite(g.kd)) return "gains.kd must be finite, got " + num(g.kd);
  if (has_integral(g) && !std::isfinite(g.ki)) return "gains.ki must be finite, got " + num(g.ki);
  if (is_fractional(g.type) && !(std::isfinite(g.mu) && g.mu > 0.0 && g.mu < 2.0)) {
    return "gains.mu must be in (0, 2) for " + law + ", got " + num(g.mu);
  }
  if (g.type == ControllerType::kFoPid &&
      !(std::isfinite(g.lambda) && g.lambda > 0.0 && g.lambda < 2.0)) {
    return "gains.lambda must be in (0, 2) for fopid, got " + num(g.lambda);
  }
  if (!is_fractional(g.type)) {
    if (!(std::isfinite(g.derivative_filter_s) && g.derivative_filter_s >= 0.0)) {
      return "gains.derivative_filter_s must be finite and >= 0, got " + num(g.derivative_filter_s);
    }
    if (p.derivative == DerivativeDiscretization::kTustin && g.derivative_filter_s == 0.0 &&
        g.kd != 0.0) {
      return "gains.derivative_filter_s must be > 0 with the Tustin derivative (an unfiltered "
             "Tustin derivative has a pole at z = -1); use backward Euler or add a filter";
    }
  }
  if (!(std::isfinite(p.sample_time_s) && p.sample_time_s > 0.0)) {
    return "sample_time_s must be finite and > 0, got " + num(p.sample_time_s);
  }
  if (std::isnan(p.output_min) || std::isnan(p.output_max) || !(p.output_min < p.output_max)) {
    return "output limits must satisfy output_min < output_max, got [" + num(p.output_min) + ", " +
           num(p.output_max) + "]";
  }
  if (p.anti_windup == AntiWindup::kBackCalculation &&
      !(std::isfinite(p.tracking_time_s) && p.tracking_time_s > 0.0)) {
    return "tracking_time_s must be finite and > 0 for back-calculation anti-windup, got " +
           num(p.tracking_time_s);
  }
  if (!(std::isfinite(p.bumpless_decay_s) && p.bumpless_decay_s >= 0.0)) {
    return "bumpless_decay_s must be finite and >= 0, got " + num(p.bumpless_decay_s);
  }
  if (!(std::isfinite(p.deadband_jump) && p.deadband_jump >= 0.0)) {
    return "deadband_jump must be finite and >= 0, got " + num(p.deadband_jump);
  }
  if (std::isfinite(p.output_max) && p.deadband_jump >= p.output_max) {
    return "deadband_jump must be below output_max (" + num(p.output_max) + "), got " +
           num(p.deadband_jump);
  }
  if (!(std::isfinite(p.deadband_window_m) && p.deadband_window_m > 0.0)) {
    return "deadband_window_m must be finite and > 0, got " + num(p.deadband_window_m);
  }
  if (is_fractional(g.type)) {
    const FractionalApproximation& a = p.approximation;
    if (a.method == fractional::Method::kGrunwaldLetnikov) {
      if (a.gl_memory < 1) return "approximation.gl_memory must be >= 1 sample";
    } else {
      const double nyquist = std::numbers::pi / p.sample_time_s;
      if (!(std::isfinite(a.omega_low) && a.omega_low > 0.0)) {
        return "approximation.omega_low must be finite and > 0, got " + num(a.omega_low);
      }
      if (!(std::isfinite(a.omega_high) && a.omega_high > a.omega_low)) {
        return "approximation.omega_high must be finite and > omega_low, got " + num(a.omega_high);
      }
      if (!(a.omega_high < nyquist)) {
        return "approximation.omega_high (" + num(a.omega_high) +
               " rad/s) must be below the Nyquist frequency pi/Ts = " + num(nyquist) + " rad/s";
      }
      if (a.order < 1 || a.order > fractional::kMaxOustaloupOrder) {
        return "approximation.order must be in [1, " +
               std::to_string(fractional::kMaxOustaloupOrder) + "], got " + std::to_string(a.order);
      }
      if (!(std::isfinite(a.prewarp_rad_s) && a.prewarp_rad_s >= 0.0 &&
            a.prewarp_rad_s < nyquist)) {
        return "approximation.prewarp_rad_s must be in [0, pi/Ts), got " + num(a.prewarp_rad_s);
      }
      if (!(std::isfinite(a.integer_pole_factor) && a.integer_pole_factor > 1.0)) {
        return "approximation.integer_pole_factor must be > 1, got " + num(a.integer_pole_factor);
      }
    }
  }
  return {};
}

}  // namespace bolter::controller
