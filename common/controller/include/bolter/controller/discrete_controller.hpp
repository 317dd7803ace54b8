#pragma once
// A discrete controller for one joint: pd, pid, fopd or fopid (gains.hpp) at a fixed sample time.
//
//   e_k = r_k - y_k
//   v_k = Kp e_k + Kp Kd D_k + I_k + b_k + c_k + f_k,  u_k = clamp(v_k, output_min, output_max)
//   D_k: integer  Kd-less derivative  s/(1 + Tf s)  (backward Euler or Tustin),
//        fractional  s^mu  (refined/classic Oustaloup SOS or Gruenwald-Letnikov)
//   I_k = I_{k-1} + Kp Ki (Ts/2) (g_k + g_{k-1}),  g = e (pid) or s^(1-lambda) e (fopid)
//         (trapezoidal integrator in output units, so changing Ki never bumps the output)
//   b_k = transfer bias of laws without integrator, decays by exp(-Ts / bumpless_decay_s)
//   f_k = a feed-forward command given with the sample (feed_forward.hpp; 0 without): outside
//         the loop, it is clamped with the rest, counts for the clamping anti-windup's test and
//         for back-calculation, and never enters I or b (bumpless transfers ignore it)
//   c_k = J sat(e_k / e_w): dead-band compensation (J = deadband_jump, e_w = deadband_window_m;
//         J = 0: off). Outside the window it adds +-J, the valve's overlap, so the opening is
//         Kp e beyond the overlap; inside it ramps linearly through zero, a continuous map of e,
//         so a noisy error near zero moves the command by at most J/e_w per metre of noise and
//         cannot make it chatter between +-J. Part of the law for bumpless transfers: switching
//         it on or off (a parameter change) leaves that sample's output unchanged, the jump
//         going into I (integral laws) or b. Against a valve with overlap db (output units) and
//         J = db, a loop at rest stalls only where the opening is zero: inside the window
//         |(Kp + J/e_w) e| <= db, i.e. |e| <= e_w db / (db + Kp e_w) < e_w, against |e| <= db/Kp
//         without compensation. The ramp raises the small-error loop gain to Kp + J/e_w: choose
//         e_w so that this gain is still stable on the design model.
//
// Lifecycle: configure(params) -> activate(measurement, current_output) -> update(r, y)...
//   * configure() validates and designs everything (the only place that allocates). While active
//     the new parameters take effect at the next update() bumplessly: that sample's output equals
//     what the old law would have produced, the difference going into I (integral laws) or b.
//     If the discretisation changed (type, orders, approximation, Tf, Ts) the new filters start
//     in the steady state of the current error.
//   * activate(): the first update() seeds every filter in the steady state of its error (no
//     derivative kick) and sets I or b so that its output equals current_output.
//   * reset(): cold start from zero state (the linear law from rest, as a continuous simulation).
//   * update() does no allocation, no locking, no I/O; non-finite inputs hold the last output and
//     set status().input_invalid. Not thread-safe: call configure() and update() from one thread.
#include <complex>
#include <cstdint>
#include <string>

#include "bolter/controller/controller_params.hpp"
#include "bolter/fractional/fractional_operator.hpp"

namespace bolter::controller {

struct ControllerStatus {
  double unsaturated_output = 0.0;  // v_k
  bool saturated_high = false;
  bool saturated_low = false;
  bool input_invalid = false;
  std::uint64_t saturated_samples = 0;  // since the last activate()/reset()
  bool saturated() const noexcept { return saturated_high || saturated_low; }
};

struct ConfigureResult {
  std::string error;  // empty on success
  bool ok() const noexcept { return error.empty(); }
  explicit operator bool() const noexcept { return ok(); }
};

class DiscreteController {
 public:
  DiscreteController() = default;

  [[nodiscard]] ConfigureResult configure(const ControllerParams& params);

  // configure() split in two for a running loop: prepare() validates and designs (allocates) on
  // any thread; adopt() hands the design over on the loop's thread without allocating, with
  // configure()'s bumpless transfer at the next update(). The design replaced (or a parameter
  // change adopted before but not yet transferred) goes back into `design`, to be destroyed off
  // the loop's thread.
  class Prepared;
  [[nodiscard]] static ConfigureResult prepare(const ControllerParams& params, Prepared& design);
  void adopt(Prepared& design) noexcept;
  void activate(double current_measurement, double current_output) noexcept;
  void deactivate() noexcept { active_ = false; }
  void reset() noexcept;  // active, zero state, no bias

  double update(double reference, double measurement) noexcept {
    return update(reference, measurement, 0.0);
  }
  // The same with the feed-forward command f_k (non-finite: 0).
  double update(double reference, double measurement, double feedforward) noexcept;

  bool configured() const noexcept { return configured_; }
  bool active() const noexcept { return active_; }
  const ControllerParams& params() const noexcept { return design_.params; }
  const ControllerStatus& status() const noexcept { return status_; }
  double last_output() const noexcept { return last_output_; }
  double integrator() const noexcept { return integrator_; }
  double bias() const noexcept { return bias_; }

  // Discrete frequency response from e to u of the linear law (no limits, no bias):
  // Kp (1 + Kd D(e^{jwTs}) + Ki I(e^{jwTs})).
  std::complex<double> frequency_response(double omega) const;

 private:
  // First-order derivative d_k = a d_{k-1} + b (e_k - e_{k-1}) = b (1 - q) / (1 - a q) e.
  struct IntegerDerivative {
    double a = 0.0, b = 0.0;
    double e_prev = 0.0, d_prev = 0.0;
    double step(double e) noexcept {
      d_prev = fractional::SosFilter::flush(a * d_prev + b * (e - e_prev));
      e_prev = e;
      return d_prev;
    }
  };
  struct Design {
    ControllerParams params;
    IntegerDerivative integer_derivative;
    fractional::FractionalOperator fractional_derivative;  // s^mu (fractional laws)
    fractional::FractionalOperator integral_part;          // s^(1-lambda) (fopid)
    double bias_decay = 0.0;                               // exp(-Ts / tau)
  };
  enum class Transfer { kNone, kActivation, kParameterChange };

  static Design make_design(const ControllerParams& params);
  static bool same_discretisation(const ControllerParams& a, const ControllerParams& b);
  void seed(Design& d, double e) noexcept;
  double derivative_step(Design& d, double e) noexcept;
  double integral_input_step(Design& d, double e) noexcept;
  static double deadband_step(const ControllerParams& p, double e) noexcept;  // c_k
  double law_step(double e) noexcept;       // one ordinary sample with design_
  double transfer_step(double e) noexcept;  // activation or parameter change
  double finish(double v) noexcept;         // clamp, status, bookkeeping

  void take(Design& d) noexcept;

  Design design_{};
  Design pending_{};
  bool configured_ = false;
  bool active_ = false;
  Transfer transfer_ = Transfer::kNone;
  bool pending_structural_ = false;
  double activation_output_ = 0.0;
  double integrator_ = 0.0;
  double integral_input_prev_ = 0.0;  // g_{k-1}
  double bias_ = 0.0;
  double last_derivative_ = 0.0;  // D_k of the last law_step
  double last_output_ = 0.0;
  double last_unsaturated_ = 0.0;
  double feedforward_ = 0.0;  // f_k of the sample being computed
  ControllerStatus status_{};
};

class DiscreteController::Prepared {
 public:
  bool empty() const noexcept { return !valid_; }
  const ControllerParams& params() const noexcept { return design_.params; }

 private:
  friend class DiscreteController;
  Design design_{};
  bool valid_ = false;
};

}  // namespace bolter::controller
