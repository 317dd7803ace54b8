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
// Bumpless switching. Each term has its own weight: switching the mode (none, velocity,
// acceleration; or starting the law mid-motion with it on) ramps each weight whose target changed
// linearly between 0 and 1 over ramp_ticks samples, so that the valve command at the switching
// tick differs from what it would be without the switch by at most one increment of the terms
// that move, (|v / Kv| + |a 2 zh / (wh Kv)|) / ramp_ticks, and by no more than that on every tick
// of the ramp. ramp_ticks = 0 or 1 applies it in one sample (a jump of the terms switched).
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace bolter::controller {

// The terms fed forward: none, the velocity term, or the velocity and the acceleration terms.
enum class FeedForwardMode { kNone, kVelocity, kAcceleration };

inline constexpr std::array<std::string_view, 3> kFeedForwardModeNames = {"none", "velocity",
                                                                          "acceleration"};
constexpr std::string_view mode_name(FeedForwardMode m) noexcept {
  return kFeedForwardModeNames[static_cast<std::size_t>(m)];
}
// The mode of a name of kFeedForwardModeNames; nullopt for any other text.
constexpr std::optional<FeedForwardMode> parse_feedforward_mode(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFeedForwardModeNames.size(); ++i)
    if (kFeedForwardModeNames[i] == name) return static_cast<FeedForwardMode>(i);
  return std::nullopt;
}

struct FeedForwardParams {
  FeedForwardMode mode = FeedForwardMode::kNone;  // the terms on at the law's first sample
  double velocity_gain = 0.0;                     // 1/Kv, normalised command per m/s
  double acceleration_gain = 0.0;  // 2 zh / (wh Kv), command per m/s^2 (weighted by the mode)
  std::uint64_t ramp_ticks = 0;    // a weight 0 -> 1 over this many samples (0: at once)

  bool enabled() const noexcept { return mode != FeedForwardMode::kNone; }

  // The gains of the inverse of eq. 1 (header), both always, so that a running law can switch
  // to any mode; `mode` says which terms are on at the start.
  static FeedForwardParams for_plant(double kv, double omega_h, double zeta_h, FeedForwardMode mode,
                                     double ramp_s, double ts_s) noexcept {
    FeedForwardParams p;
    p.mode = mode;
    p.velocity_gain = 1.0 / kv;
    p.acceleration_gain = 2.0 * zeta_h / (omega_h * kv);
    p.ramp_ticks = ramp_s > 0.0 ? static_cast<std::uint64_t>(ramp_s / ts_s + 0.5) : 0;
    return p;
  }
};

// The running feed-forward: weights and targets, one sample per control tick. No allocation.
class FeedForward {
 public:
  FeedForward() = default;
  explicit FeedForward(const FeedForwardParams& p) noexcept
      : p_(p),
        mode_(p.mode),
        inc_(p.ramp_ticks > 1 ? 1.0 / static_cast<double>(p.ramp_ticks) : 1.0) {}

  // Ramp each term's weight from the one in effect towards the mode's, from the next sample on.
  void set_mode(FeedForwardMode mode) noexcept { mode_ = mode; }
  // The law starts (activation from a held valve): the weights start at 0 and ramp in.
  void restart() noexcept { wv_ = wa_ = 0.0; }
  FeedForwardMode mode() const noexcept { return mode_; }
  bool enabled() const noexcept { return mode_ != FeedForwardMode::kNone; }
  double weight() const noexcept { return wv_; }               // of the velocity term
  double acceleration_weight() const noexcept { return wa_; }  // of the acceleration term
  const FeedForwardParams& params() const noexcept { return p_; }
  double increment() const noexcept { return inc_; }  // a weight's step per sample

  // One sample: advances each weight by 1/ramp_ticks towards its target, returns the command.
  double step(double velocity, double acceleration) noexcept {
    toward(wv_, mode_ != FeedForwardMode::kNone);
    toward(wa_, mode_ == FeedForwardMode::kAcceleration);
    // A term at weight 0 is left out: a non-finite reference derivative cannot reach u. Equal
    // weights (off, on, ramping both) scale the sum, as one weight over both terms does.
    double u = 0.0;
    if (wv_ == wa_) {
      if (wv_ != 0.0) u = wv_ * (p_.velocity_gain * velocity + p_.acceleration_gain * acceleration);
    } else {
      if (wv_ != 0.0) u += wv_ * (p_.velocity_gain * velocity);
      if (wa_ != 0.0) u += wa_ * (p_.acceleration_gain * acceleration);
    }
    return u;
  }

 private:
  void toward(double& w, bool on) const noexcept {
    const double target = on ? 1.0 : 0.0;
    w = w < target ? std::min(target, w + inc_) : std::max(target, w - inc_);
  }
  FeedForwardParams p_;
  FeedForwardMode mode_ = FeedForwardMode::kNone;
  double inc_ = 1.0;  // a weight's step per sample: 1 / ramp_ticks
  double wv_ = 0.0, wa_ = 0.0;
};

}  // namespace bolter::controller
