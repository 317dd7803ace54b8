#include "bolter/fractional/fractional_operator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bolter::fractional {

Method parse_method(const std::string& name) {
  if (name == "oustaloup") return Method::kOustaloup;
  if (name == "refined" || name == "refined_oustaloup") return Method::kRefinedOustaloup;
  if (name == "gl" || name == "grunwald_letnikov") return Method::kGrunwaldLetnikov;
  throw std::invalid_argument("unknown fractional method '" + name +
                              "' (expected oustaloup, refined or gl)");
}

const char* method_name(Method m) {
  switch (m) {
    case Method::kOustaloup:
      return "oustaloup";
    case Method::kRefinedOustaloup:
      return "refined";
    case Method::kGrunwaldLetnikov:
      return "gl";
  }
  return "?";
}

FractionalOperator::FractionalOperator(const OperatorSpec& spec, double sample_time_s)
    : spec_(spec) {
  if (!(std::isfinite(sample_time_s) && sample_time_s > 0.0)) {
    throw std::invalid_argument("fractional operator: sample time must be finite and > 0");
  }
  if (!(std::isfinite(spec.alpha) && spec.alpha > -1.0 && spec.alpha < 2.0)) {
    throw std::invalid_argument("fractional operator: alpha must be finite and in (-1, 2), got " +
                                std::to_string(spec.alpha));
  }
  if (spec.alpha == 0.0) {
    kind_ = Kind::kIdentity;
    return;
  }
  if (spec.method == Method::kGrunwaldLetnikov) {
    gl_ = GrunwaldLetnikov(spec.alpha, sample_time_s, spec.gl_memory);
    kind_ = Kind::kGl;
    return;
  }
  const double nyquist = std::numbers::pi / sample_time_s;
  if (!(spec.omega_high < nyquist)) {
    throw std::invalid_argument(
        "fractional operator: omega_high (" + std::to_string(spec.omega_high) +
        " rad/s) must be below the Nyquist frequency pi/Ts = " + std::to_string(nyquist) +
        " rad/s");
  }
  OustaloupSpec os;
  os.alpha = spec.alpha;
  os.omega_low = spec.omega_low;
  os.omega_high = spec.omega_high;
  os.order = spec.order;
  os.integer_pole_factor = spec.integer_pole_factor;
  os.variant = spec.method == Method::kRefinedOustaloup ? OustaloupVariant::kRefined
                                                        : OustaloupVariant::kClassic;
  sos_ = SosFilter::tustin(design_oustaloup(os), sample_time_s, spec.prewarp_rad_s);
  kind_ = Kind::kSos;
}

void FractionalOperator::reset() noexcept {
  sos_.reset();
  gl_.reset();
}

void FractionalOperator::set_steady_state(double x) noexcept {
  if (kind_ == Kind::kSos) sos_.set_steady_state(x);
  if (kind_ == Kind::kGl) gl_.fill(x);
}

double FractionalOperator::steady_state_gain() const noexcept {
  switch (kind_) {
    case Kind::kIdentity:
      return 1.0;
    case Kind::kSos:
      return sos_.dc_gain();
    case Kind::kGl:
      return gl_.steady_state_gain();
  }
  return 1.0;
}

std::complex<double> FractionalOperator::response(double omega) const {
  switch (kind_) {
    case Kind::kIdentity:
      return {1.0, 0.0};
    case Kind::kSos:
      return sos_.response(omega);
    case Kind::kGl:
      return gl_.response(omega);
  }
  return {1.0, 0.0};
}

}  // namespace bolter::fractional
