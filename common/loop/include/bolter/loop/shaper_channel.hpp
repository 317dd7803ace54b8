#pragma once
// The per-tick logic of the shaping service for one joint, without DDS (services/README.md):
// the setpoint of tick k+1 in, the shaped reference of tick k+1 out, exactly one shaper update
// per tick.
//   - the first setpoint fills the shaper's history (the planner holds the initial position
//     until its first goal, so the history is that held value: a bumpless start);
//   - a repeated setpoint for the tick just shaped re-publishes the same reference;
//   - an older tick is ignored (counted);
//   - a gap (ticks skipped, real time only) feeds the last setpoint for the missing ticks (at
//     most the longest delay's worth), so the convolution's delays stay in ticks of the plant.
// Position, velocity and acceleration are shaped by the same impulse train (three histories, the
// same taps): the shaper is linear and time-invariant, so the shaped velocity is the derivative
// of the shaped position whenever the planner's velocity is the derivative of its position, and
// likewise for the acceleration. The feed-forward of the joint controllers uses them.
// on_setpoint runs on the middleware's thread: no allocation, locking or I/O.
#include <algorithm>
#include <cstdint>
#include <optional>

#include "bolter/services/tick_gate.hpp"
#include "bolter/shaping/sampled_shaper.hpp"

namespace bolter::loop {

struct Shaped {
  std::uint64_t tick = 0;
  double position = 0.0;      // shaped
  double velocity = 0.0;      // shaped, m/s
  double acceleration = 0.0;  // shaped, m/s^2
  double unshaped = 0.0;      // the setpoint of that tick
  bool repeated = false;
};

struct ShaperCounters {
  std::uint64_t shaped = 0;
  std::uint64_t repeated = 0;
  std::uint64_t stale = 0;
  std::uint64_t gap_ticks = 0;
};

class ShaperChannel {
 public:
  // shaper = nullopt: pass-through (the reference is the setpoint).
  // Copies the shaper for the velocity and acceleration histories (allocates).
  explicit ShaperChannel(std::optional<shaping::SampledShaper> shaper)
      : shaper_(std::move(shaper)) {
    if (shaper_) vel_ = acc_ = next_vel_ = next_acc_ = *shaper_;
    update_max_delay();
  }

  std::optional<Shaped> on_setpoint(std::uint64_t tick, double setpoint) noexcept {
    return on_setpoint(tick, setpoint, 0.0, 0.0);
  }
  std::optional<Shaped> on_setpoint(std::uint64_t tick, double position, double velocity,
                                    double acceleration) noexcept;

  // A shaper change (bolter/parameter_change), designed off the hot path: `next` (nullopt:
  // pass-through) replaces the running shaper at the first tick >= at_tick (0: the next one).
  // The switch is bumpless: the new shaper takes over the history of the old one, the reference
  // of the switching tick is the old shaper's, and the difference decays by `decay` per tick
  // (a transfer bias, as the controllers' parameter changes). Swaps only: what it replaces ends
  // up in `next` (and a change staged before and not yet taken over is replaced). The velocity
  // and acceleration histories switch with it, with biases decaying the same way; their copies
  // of `next` are copy-assigned into storage the channel keeps, so staging allocates only for a
  // shaper with a longer memory than any the channel has held.
  void stage(std::optional<shaping::SampledShaper>& next, std::uint64_t at_tick,
             double decay) noexcept;
  bool staged() const noexcept { return staged_; }
  // How many staged changes took effect, and the tick of the last one.
  std::uint64_t switches() const noexcept { return switches_; }
  std::optional<std::uint64_t> switched_at() const noexcept { return switched_at_; }

  bool active() const noexcept { return shaper_.has_value(); }
  const ShaperCounters& counters() const noexcept { return counters_; }
  const std::optional<Shaped>& last() const noexcept { return last_; }

 private:
  double push(double p) noexcept { return shaper_ ? shaper_->update(p) : p; }
  double push_vel(double v) noexcept { return shaper_ ? vel_.update(v) : v; }
  double push_acc(double a) noexcept { return shaper_ ? acc_.update(a) : a; }
  void push_all(double p, double v, double a) noexcept {
    push(p);
    push_vel(v);
    push_acc(a);
  }
  void shape(std::uint64_t tick, Shaped& s, double v, double a) noexcept;
  void update_max_delay() noexcept;

  std::optional<shaping::SampledShaper> shaper_;
  // The same taps on the derivatives, in use while shaper_ is set (kept as storage otherwise).
  shaping::SampledShaper vel_, acc_;
  double last_velocity_ = 0.0, last_acceleration_ = 0.0;  // unshaped, of the last setpoint
  services::TickGate gate_;                               // the tick contract: repeat, older, gap
  std::optional<Shaped> last_;                            // the answer to gate_.last()
  ShaperCounters counters_;
  std::uint64_t max_delay_ = 0;  // the longest tap delay, samples: what a gap needs at most
  std::optional<shaping::SampledShaper> next_;  // staged
  shaping::SampledShaper next_vel_, next_acc_;  // its copies, in use while next_ is set
  bool staged_ = false;
  std::uint64_t at_tick_ = 0;
  double decay_ = 0.0;
  double bias_ = 0.0, bias_vel_ = 0.0, bias_acc_ = 0.0;  // transfer biases since the last switch
  std::optional<std::uint64_t> switched_at_;
  std::uint64_t switches_ = 0;
};

}  // namespace bolter::loop
