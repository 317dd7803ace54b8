#include "bolter/loop/shaper_channel.hpp"

#include <algorithm>

namespace bolter::loop {

std::optional<Shaped> ShaperChannel::on_setpoint(std::uint64_t tick, double setpoint,
                                                 double velocity, double acceleration) noexcept {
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
      if (shaper_) {
        shaper_->reset(setpoint);
        vel_.reset(velocity);
        acc_.reset(acceleration);
      }
      break;
    case services::TickArrival::kNext: {
      // Real-time gap: hold the last setpoint. After the longest delay's worth of held samples
      // the history holds nothing else, so a larger gap (a rogue tick number) costs no more.
      const std::uint64_t gap = gate_.gap(tick);
      counters_.gap_ticks += gap;
      for (std::uint64_t k = 0; k < std::min<std::uint64_t>(gap, max_delay_); ++k)
        push_all(last_->unshaped, last_velocity_, last_acceleration_);
      break;
    }
  }
  Shaped s;
  s.tick = tick;
  s.unshaped = setpoint;
  s.position = setpoint;
  shape(tick, s, velocity, acceleration);
  last_velocity_ = velocity;
  last_acceleration_ = acceleration;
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
  // The copies for the derivatives first: what `next` ends up holding is the replaced shaper.
  if (next) next_vel_ = next_acc_ = *next;
  std::swap(next_, next);
  staged_ = true;
  at_tick_ = at_tick;
  decay_ = decay;
}

void ShaperChannel::shape(std::uint64_t tick, Shaped& s, double v, double a) noexcept {
  bias_ *= decay_;
  bias_vel_ *= decay_;
  bias_acc_ *= decay_;
  const double setpoint = s.position;
  s.position = push(setpoint) + bias_;
  s.velocity = push_vel(v) + bias_vel_;
  s.acceleration = push_acc(a) + bias_acc_;
  if (!staged_ || tick < at_tick_) return;
  // The tick boundary: the new shaper continues from the old one's history (with the setpoint
  // just pushed); a pass-through has none, so the new one starts held at this setpoint.
  const bool was_shaping = shaper_.has_value();
  const auto handover = [&](shaping::SampledShaper& next, const shaping::SampledShaper& old,
                            double x) {
    if (!next_) return x;
    if (was_shaping)
      next.take_history(old);
    else
      next.reset(x);
    return next.output();
  };
  const double fresh =
      next_ ? handover(*next_, was_shaping ? *shaper_ : *next_, setpoint) : setpoint;
  const double fresh_vel = handover(next_vel_, vel_, v);
  const double fresh_acc = handover(next_acc_, acc_, a);
  std::swap(shaper_, next_);
  std::swap(vel_, next_vel_);
  std::swap(acc_, next_acc_);
  update_max_delay();
  bias_ = s.position - fresh;
  bias_vel_ = s.velocity - fresh_vel;
  bias_acc_ = s.acceleration - fresh_acc;
  staged_ = false;
  switched_at_ = tick;
  ++switches_;
}

}  // namespace bolter::loop
