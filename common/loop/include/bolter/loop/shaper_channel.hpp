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
// on_setpoint runs on the middleware's thread: no allocation, locking or I/O.
#include <algorithm>
#include <cstdint>
#include <optional>

#include "bolter/services/tick_gate.hpp"
#include "bolter/shaping/sampled_shaper.hpp"

namespace bolter::loop {

struct Shaped {
  std::uint64_t tick = 0;
  double position = 0.0;  // shaped
  double unshaped = 0.0;  // the setpoint of that tick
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
  explicit ShaperChannel(std::optional<shaping::SampledShaper> shaper) noexcept
      : shaper_(std::move(shaper)) {
    if (shaper_)
      for (const auto& t : shaper_->taps())
        max_delay_ = std::max<std::uint64_t>(max_delay_, t.delay_samples);
  }

  std::optional<Shaped> on_setpoint(std::uint64_t tick, double setpoint) noexcept;

  bool active() const noexcept { return shaper_.has_value(); }
  const ShaperCounters& counters() const noexcept { return counters_; }
  const std::optional<Shaped>& last() const noexcept { return last_; }

 private:
  double push(double setpoint) noexcept { return shaper_ ? shaper_->update(setpoint) : setpoint; }

  std::optional<shaping::SampledShaper> shaper_;
  services::TickGate gate_;     // the tick contract: repeat, older, gap
  std::optional<Shaped> last_;  // the answer to gate_.last()
  ShaperCounters counters_;
  std::uint64_t max_delay_ = 0;  // the longest tap delay, samples: what a gap needs at most
};

}  // namespace bolter::loop
