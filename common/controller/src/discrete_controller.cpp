#include "bolter/controller/discrete_controller.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <type_traits>
#include <utility>

namespace bolter::controller {

// adopt() swaps designs on the loop's thread: a move that could copy would allocate there.
static_assert(std::is_nothrow_move_constructible_v<DiscreteController::Prepared> &&
              std::is_nothrow_move_assignable_v<DiscreteController::Prepared>);

DiscreteController::Design DiscreteController::make_design(const ControllerParams& p) {
  Design d;
  d.params = p;
  const double ts = p.sample_time_s;
  const double tf = p.gains.derivative_filter_s;
  if (p.derivative == DerivativeDiscretization::kBackwardEuler) {
    // s/(1 + Tf s), s -> (1 - q)/Ts:  (1 - q) / ((Ts + Tf) - Tf q).
    d.integer_derivative.a = tf / (tf + ts);
    d.integer_derivative.b = 1.0 / (tf + ts);
  } else {
    // s -> c (1 - q)/(1 + q):  c (1 - q) / ((1 + Tf c) + (1 - Tf c) q).
    const double c = 2.0 / ts;
    d.integer_derivative.a = (tf * c - 1.0) / (tf * c + 1.0);
    d.integer_derivative.b = c / (1.0 + tf * c);
  }
  if (is_fractional(p.gains.type)) {
    fractional::OperatorSpec os;
    os.method = p.approximation.method;
    os.omega_low = p.approximation.omega_low;
    os.omega_high = p.approximation.omega_high;
    os.order = p.approximation.order;
    os.prewarp_rad_s = p.approximation.prewarp_rad_s;
    os.integer_pole_factor = p.approximation.integer_pole_factor;
    os.gl_memory = p.approximation.gl_memory;
    os.alpha = p.gains.mu;
    d.fractional_derivative = fractional::FractionalOperator(os, ts);
    if (p.gains.type == ControllerType::kFoPid) {
      // s^-lambda = (1/s) s^(1-lambda); 1 - lambda in (-1, 1), 0 for an integer integral.
      os.alpha = 1.0 - p.gains.lambda;
      d.integral_part = fractional::FractionalOperator(os, ts);
    }
  }
  d.bias_decay = p.bumpless_decay_s > 0.0 ? std::exp(-ts / p.bumpless_decay_s) : 0.0;
  return d;
}

bool DiscreteController::same_discretisation(const ControllerParams& a, const ControllerParams& b) {
  if (a.gains.type != b.gains.type || a.sample_time_s != b.sample_time_s) return false;
  if (!is_fractional(a.gains.type)) {
    return a.derivative == b.derivative &&
           a.gains.derivative_filter_s == b.gains.derivative_filter_s;
  }
  const FractionalApproximation& x = a.approximation;
  const FractionalApproximation& y = b.approximation;
  const bool same_approx =
      x.method == y.method && x.omega_low == y.omega_low && x.omega_high == y.omega_high &&
      x.order == y.order && x.prewarp_rad_s == y.prewarp_rad_s &&
      x.integer_pole_factor == y.integer_pole_factor && x.gl_memory == y.gl_memory;
  const bool same_lambda =
      a.gains.type != ControllerType::kFoPid || a.gains.lambda == b.gains.lambda;
  return same_approx && a.gains.mu == b.gains.mu && same_lambda;
}

ConfigureResult DiscreteController::configure(const ControllerParams& params) {
  Prepared p;
  if (auto r = prepare(params, p); !r) return r;
  adopt(p);
  return {};
}

ConfigureResult DiscreteController::prepare(const ControllerParams& params, Prepared& out) {
  const std::string error = validate(params);
  if (!error.empty()) return {error};
  try {
    out.design_ = make_design(params);
  } catch (const std::exception& e) {
    return {e.what()};
  }
  out.valid_ = true;
  return {};
}

void DiscreteController::adopt(Prepared& p) noexcept {
  if (!p.valid_) return;
  take(p.design_);
  // What p holds now is the replaced design (or nothing useful): never adopted twice.
  p.valid_ = false;
}

// Swaps only (the filters' storage moves, nothing is allocated).
void DiscreteController::take(Design& d) noexcept {
  if (!configured_ || !active_ || transfer_ == Transfer::kActivation) {
    // Nothing is running on the old design: take the new one as is (activation seeds it).
    std::swap(design_, d);
    configured_ = true;
    return;
  }
  pending_structural_ = !same_discretisation(design_.params, d.params);
  std::swap(pending_, d);
  transfer_ = Transfer::kParameterChange;
}

void DiscreteController::activate(double /*current_measurement*/, double current_output) noexcept {
  // The measurement is not needed: the first update() sees it together with the reference and
  // seeds the filters with that error.
  if (!configured_) return;
  // A parameter change still waiting for its transfer sample is simply taken over: activation
  // seeds the filters anyway.
  if (transfer_ == Transfer::kParameterChange) std::swap(design_, pending_);
  active_ = true;
  transfer_ = Transfer::kActivation;
  activation_output_ = std::isfinite(current_output) ? current_output : 0.0;
  last_output_ = activation_output_;
  last_unsaturated_ = activation_output_;
  status_ = {};
}

void DiscreteController::reset() noexcept {
  if (!configured_) return;
  if (transfer_ == Transfer::kParameterChange) std::swap(design_, pending_);
  transfer_ = Transfer::kNone;
  active_ = true;
  design_.integer_derivative.e_prev = 0.0;
  design_.integer_derivative.d_prev = 0.0;
  design_.fractional_derivative.reset();
  design_.integral_part.reset();
  integrator_ = 0.0;
  integral_input_prev_ = 0.0;
  bias_ = 0.0;
  last_derivative_ = 0.0;
  last_output_ = 0.0;
  last_unsaturated_ = 0.0;
  status_ = {};
}

void DiscreteController::seed(Design& d, double e) noexcept {
  d.integer_derivative.e_prev = e;
  d.integer_derivative.d_prev = 0.0;
  d.fractional_derivative.set_steady_state(e);
  d.integral_part.set_steady_state(e);
}

double DiscreteController::derivative_step(Design& d, double e) noexcept {
  return is_fractional(d.params.gains.type) ? d.fractional_derivative.step(e)
                                            : d.integer_derivative.step(e);
}

double DiscreteController::integral_input_step(Design& d, double e) noexcept {
  return d.params.gains.type == ControllerType::kFoPid ? d.integral_part.step(e) : e;
}

double DiscreteController::deadband_step(const ControllerParams& p, double e) noexcept {
  if (p.deadband_jump == 0.0) return 0.0;
  return p.deadband_jump * std::clamp(e / p.deadband_window_m, -1.0, 1.0);
}

double DiscreteController::law_step(double e) noexcept {
  const ControllerParams& p = design_.params;
  const ControllerGains& g = p.gains;
  bias_ = fractional::SosFilter::flush(bias_ * design_.bias_decay);
  const double d = derivative_step(design_, e);
  last_derivative_ = d;
  double increment = 0.0;
  if (has_integral(g)) {
    const double gi = integral_input_step(design_, e);
    increment = g.kp * g.ki * 0.5 * p.sample_time_s * (gi + integral_input_prev_);
    integral_input_prev_ = gi;
    if (p.anti_windup == AntiWindup::kBackCalculation) {
      increment += p.sample_time_s / p.tracking_time_s * (last_output_ - last_unsaturated_);
    }
  }
  const double rest = g.kp * e + g.kp * g.kd * d + bias_ + deadband_step(p, e);
  double integrator = integrator_ + increment;
  double v = rest + integrator;
  if (p.anti_windup == AntiWindup::kClamping &&
      ((v + feedforward_ > p.output_max && increment > 0.0) ||
       (v + feedforward_ < p.output_min && increment < 0.0))) {
    integrator = integrator_;
    v = rest + integrator;
  }
  integrator_ = integrator;
  return v;
}

double DiscreteController::transfer_step(double e) noexcept {
  double target;
  double d;
  if (transfer_ == Transfer::kActivation) {
    seed(design_, e);
    target = activation_output_;
    d = derivative_step(design_, e);
    integral_input_prev_ = integral_input_step(design_, e);
  } else {
    target = law_step(e);  // what the old law outputs now
    if (pending_structural_) {
      std::swap(design_, pending_);
      seed(design_, e);
      d = derivative_step(design_, e);
      integral_input_prev_ = integral_input_step(design_, e);
    } else {
      // Same filters, new gains/limits: keep the filter states just advanced.
      design_.params = pending_.params;
      design_.bias_decay = pending_.bias_decay;
      d = last_derivative_;
    }
  }
  transfer_ = Transfer::kNone;
  last_derivative_ = d;
  const ControllerGains& g = design_.params.gains;
  const double raw = g.kp * e + g.kp * g.kd * d + deadband_step(design_.params, e);
  if (has_integral(g)) {
    integrator_ = target - raw;
    bias_ = 0.0;
  } else {
    integrator_ = 0.0;
    bias_ = target - raw;
  }
  return target;
}

double DiscreteController::finish(double v) noexcept {
  const ControllerParams& p = design_.params;
  const double u = std::clamp(v, p.output_min, p.output_max);
  status_.unsaturated_output = v;
  status_.saturated_high = v > p.output_max;
  status_.saturated_low = v < p.output_min;
  if (status_.saturated()) ++status_.saturated_samples;
  last_output_ = u;
  last_unsaturated_ = v;
  return u;
}

double DiscreteController::update(double reference, double measurement,
                                  double feedforward) noexcept {
  status_.input_invalid = false;
  if (!active_) return last_output_;
  if (!std::isfinite(reference) || !std::isfinite(measurement)) {
    status_.input_invalid = true;
    return last_output_;
  }
  feedforward_ = std::isfinite(feedforward) ? feedforward : 0.0;
  const double e = reference - measurement;
  const double v = transfer_ == Transfer::kNone ? law_step(e) : transfer_step(e);
  return finish(v + feedforward_);
}

std::complex<double> DiscreteController::frequency_response(double omega) const {
  const ControllerParams& p = design_.params;
  const ControllerGains& g = p.gains;
  const std::complex<double> q = std::polar(1.0, -omega * p.sample_time_s);
  std::complex<double> d;
  if (is_fractional(g.type)) {
    d = design_.fractional_derivative.response(omega);
  } else {
    const IntegerDerivative& id = design_.integer_derivative;
    d = id.b * (1.0 - q) / (1.0 - id.a * q);
  }
  std::complex<double> c = 1.0 + g.kd * d;
  if (has_integral(g)) {
    std::complex<double> i = 0.5 * p.sample_time_s * (1.0 + q) / (1.0 - q);
    if (g.type == ControllerType::kFoPid) i *= design_.integral_part.response(omega);
    c += g.ki * i;
  }
  return g.kp * c;
}

}  // namespace bolter::controller
