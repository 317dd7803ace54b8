#include "bolter/shaper_service/shaper_core.hpp"

#include <algorithm>

namespace bolter::shaper_service {

std::optional<Shaped> ShaperChannel::on_setpoint(std::uint64_t tick, double setpoint) noexcept {
  if (last_ && tick == last_->tick) {
    ++counters_.repeated;
    Shaped s = *last_;
    s.repeated = true;
    return s;
  }
  if (last_ && tick < last_->tick) {
    ++counters_.stale;
    return std::nullopt;
  }
  if (!last_) {
    if (shaper_) shaper_->reset(setpoint);
  } else {
    // Real-time gap: hold the last setpoint. After the longest delay's worth of held samples
    // the history holds nothing else, so a larger gap (a rogue tick number) costs no more.
    const std::uint64_t gap = tick - last_->tick - 1;
    counters_.gap_ticks += gap;
    for (std::uint64_t k = 0; k < std::min<std::uint64_t>(gap, max_delay_); ++k)
      push(last_->unshaped);
  }
  Shaped s;
  s.tick = tick;
  s.unshaped = setpoint;
  s.position = push(setpoint);
  ++counters_.shaped;
  last_ = s;
  return s;
}

}  // namespace bolter::shaper_service
