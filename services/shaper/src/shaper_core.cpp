#include "bolter/shaper_service/shaper_core.hpp"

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
    for (auto k = last_->tick + 1; k < tick; ++k) {  // real-time gap: hold the last setpoint
      push(last_->unshaped);
      ++counters_.gap_ticks;
    }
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
