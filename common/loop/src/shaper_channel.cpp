#include "bolter/loop/shaper_channel.hpp"

#include <algorithm>

namespace bolter::loop {

std::optional<Shaped> ShaperChannel::on_setpoint(std::uint64_t tick, double setpoint) noexcept {
  switch (gate_.classify(tick)) {
    case services::TickArrival::kRepeat: {
      ++counters_.repeated;
      Shaped s = *last_;
      s.repeated = true;
      return s;
    }
    case services::TickArrival::kOlder:
      ++counters_.stale;
      return std::nullopt;
    case services::TickArrival::kFirst:
      if (shaper_) shaper_->reset(setpoint);
      break;
    case services::TickArrival::kNext: {
      // Real-time gap: hold the last setpoint. After the longest delay's worth of held samples
      // the history holds nothing else, so a larger gap (a rogue tick number) costs no more.
      const std::uint64_t gap = gate_.gap(tick);
      counters_.gap_ticks += gap;
      for (std::uint64_t k = 0; k < std::min<std::uint64_t>(gap, max_delay_); ++k)
        push(last_->unshaped);
      break;
    }
  }
  Shaped s;
  s.tick = tick;
  s.unshaped = setpoint;
  s.position = push(setpoint);
  ++counters_.shaped;
  gate_.answered(tick);
  last_ = s;
  return s;
}

}  // namespace bolter::loop
