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
  s.position = shape(tick, setpoint);
  ++counters_.shaped;
  gate_.answered(tick);
  last_ = s;
  return s;
}

void ShaperChannel::update_max_delay() noexcept {
  max_delay_ = 0;
  if (shaper_)
    for (const auto& t : shaper_->taps())
      max_delay_ = std::max<std::uint64_t>(max_delay_, t.delay_samples);
}

void ShaperChannel::stage(std::optional<shaping::SampledShaper>& next, std::uint64_t at_tick,
                          double decay) noexcept {
  std::swap(next_, next);
  staged_ = true;
  at_tick_ = at_tick;
  decay_ = decay;
}

double ShaperChannel::shape(std::uint64_t tick, double setpoint) noexcept {
  bias_ *= decay_;
  const double out = push(setpoint) + bias_;
  if (!staged_ || tick < at_tick_) return out;
  // The tick boundary: the new shaper continues from the old one's history (with the setpoint
  // just pushed); a pass-through has none, so the new one starts held at this setpoint.
  if (next_) {
    if (shaper_)
      next_->take_history(*shaper_);
    else
      next_->reset(setpoint);
  }
  const double fresh = next_ ? next_->output() : setpoint;
  std::swap(shaper_, next_);
  update_max_delay();
  bias_ = out - fresh;
  staged_ = false;
  switched_at_ = tick;
  ++switches_;
  return out;
}

}  // namespace bolter::loop
