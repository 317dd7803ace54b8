#pragma once
// Reference feed-forward for a valve-controlled cylinder position loop, added to the feedback law
// outside the loop:  u = C(s) e + F(s) r.
//
// Gains. The plant is x/u = Kv / (s (s^2/wh^2 + 2 zh s/wh + 1)) (eq. 1, per unit normalised
// valve command), so the command that makes x follow r exactly is the plant's inverse
//   u_ff = (1/Kv) (r' + (2 zh / wh) r'' + (1 / wh^2) r''').
// The velocity term 1/Kv (command per m/s) is the one that matters: without it a type-1 loop
// tracks a ramp of velocity v with the constant error v / (Kp Kv). Kv, wh and zh are those of
// the deployed design model (services::JointSetup::design_plant: eq. 1, Table 1, a custom model,
// or the nonlinear cylinder's small-signal model, times gain_scale); a wrong Kv leaves the ramp
// error v (1 - Kv_true/Kv_model) / (Kp Kv_true) instead of v / (Kp Kv_true).
//
// The acceleration term 2 zh / (wh Kv) helps only while the reference accelerates: with the
// velocity term alone, 1 - F P = 1 - 1/(s^2/wh^2 + 2 zh s/wh + 1) ~ (2 zh / wh) s at low
// frequency, so a constant reference acceleration a leaves the error (2 zh / wh) a / (Kp Kv)
// (final-value theorem on a / s^3), which the acceleration term removes. It is small (at
// wh ~ 40-90 rad/s, zh ~ 0.1-0.4 it is a few ms of velocity lag) and it is only as right as zh,
// the least known of the three numbers, so it is a separate choice. The jerk term is left out:
// the planner's acceleration steps make r''' a train of impulses that the valve cannot follow.
//
// Poles. F acts on the reference only, so the closed loop's characteristic equation 1 + C P = 0
// (and every stability margin) is the same with or without it: feed-forward changes the
// reference-to-position transfer (C + F) P / (1 + C P), not its poles.
//
// Bumpless switching. Turning the feed-forward on (or off, or starting the law mid-motion with it
// on) ramps its weight linearly between 0 and 1 over ramp_ticks samples, so that the valve
// command at the switching tick differs from what the feedback law alone gives by at most
// |u_ff| / ramp_ticks (one feed-forward increment), and by no more than that on every tick of the
// ramp. ramp_ticks = 0 or 1 applies it in one sample (a jump of u_ff).
#include <algorithm>
#include <cstdint>

namespace bolter::controller {

struct FeedForwardParams {
  bool enabled = false;            // on at the law's first sample
  double velocity_gain = 0.0;      // 1/Kv, normalised command per m/s
  double acceleration_gain = 0.0;  // 2 zh / (wh Kv), command per m/s^2 (0: velocity only)
  std::uint64_t ramp_ticks = 0;    // weight 0 -> 1 over this many samples (0: at once)

  // The gains of the inverse of eq. 1 (header), velocity term only unless `acceleration`.
  static FeedForwardParams for_plant(double kv, double omega_h, double zeta_h, bool acceleration,
                                     double ramp_s, double ts_s) noexcept {
    FeedForwardParams p;
    p.enabled = true;
    p.velocity_gain = 1.0 / kv;
    p.acceleration_gain = acceleration ? 2.0 * zeta_h / (omega_h * kv) : 0.0;
    p.ramp_ticks = ramp_s > 0.0 ? static_cast<std::uint64_t>(ramp_s / ts_s + 0.5) : 0;
    return p;
  }
};

// The running feed-forward: weight and target, one sample per control tick. No allocation.
class FeedForward {
 public:
  FeedForward() = default;
  explicit FeedForward(const FeedForwardParams& p) noexcept
      : p_(p),
        on_(p.enabled),
        inc_(p.ramp_ticks > 1 ? 1.0 / static_cast<double>(p.ramp_ticks) : 1.0) {}

  // Ramp from the weight in effect towards on (1) or off (0), starting with the next sample.
  void set_enabled(bool on) noexcept { on_ = on; }
  // The law starts (activation from a held valve): the weight starts at 0 and ramps in.
  void restart() noexcept { weight_ = 0.0; }
  bool enabled() const noexcept { return on_; }
  double weight() const noexcept { return weight_; }
  const FeedForwardParams& params() const noexcept { return p_; }

  // One sample: advances the weight by 1/ramp_ticks towards its target, returns the command.
  double step(double velocity, double acceleration) noexcept {
    const double target = on_ ? 1.0 : 0.0;
    weight_ =
        weight_ < target ? std::min(target, weight_ + inc_) : std::max(target, weight_ - inc_);
    if (weight_ == 0.0) return 0.0;  // off: a non-finite reference derivative cannot reach u
    return weight_ * (p_.velocity_gain * velocity + p_.acceleration_gain * acceleration);
  }

 private:
  FeedForwardParams p_;
  bool on_ = false;
  double inc_ = 1.0;  // the weight's step per sample: 1 / ramp_ticks
  double weight_ = 0.0;
};

}  // namespace bolter::controller
