#include "bolter/loop/controller_core.hpp"

namespace bolter::loop {

std::optional<Command> ControllerCore::compute(std::uint64_t tick, const Reference& reference,
                                               double position, bool hold) noexcept {
  Command c;
  c.state_tick = tick;
  c.reference = reference.position;
  c.measurement = position;
  c.hold = hold;
  if (hold) {
    c.spool = 0.0;
    ++counters_.holds;
  } else {
    if (counters_.computed == 0 && waited_for_plant_) ++counters_.takeovers;
    law_.before_update(tick);
    law_.reference_derivatives(reference.velocity, reference.acceleration);
    c.spool = law_.update(reference.position, position);
    ++counters_.computed;
    if (law_.saturated()) ++counters_.saturated;
  }
  counters_.missed_inputs += gate_.gap(tick);
  gate_.answered(tick);
  last_ = c;
  pending_tick_.reset();
  return c;
}

std::optional<Command> ControllerCore::try_lockstep() noexcept {
  if (!pending_tick_) return std::nullopt;
  const auto k = *pending_tick_;
  if (k == 0) return compute(k, Reference{pending_position_, 0.0, 0.0}, pending_position_, false);
  const auto r = references_.get(k);
  if (!r) return std::nullopt;
  return compute(k, *r, pending_position_, false);
}

std::optional<Command> ControllerCore::on_state(std::uint64_t tick, double position,
                                                bool plant_timed_out) noexcept {
  switch (gate_.classify(tick)) {
    case services::TickArrival::kRepeat: {  // the emulator re-sent this tick
      ++counters_.repeated;
      Command c = *last_;
      c.repeated = true;
      return c;
    }
    case services::TickArrival::kOlder:
      ++counters_.stale_inputs;
      return std::nullopt;
    case services::TickArrival::kFirst:
    case services::TickArrival::kNext:
      break;
  }
  if (mode_ == LoopMode::kLockstep) {
    pending_tick_ = tick;
    pending_position_ = position;
    return try_lockstep();
  }
  // Real time: answer now with the newest reference at or before this tick.
  if (!fallback_reference_) fallback_reference_ = position;  // the tick-0 hold rule
  const auto r = references_.latest_at_or_before(tick);
  // Not started yet and the plant holds our valve: hold (command 0, what the plant applies
  // anyway) until it applies our commands; then the law starts from that 0.
  const bool wait_for_plant = plant_timed_out && counters_.computed == 0;  // law not run yet
  waited_for_plant_ = waited_for_plant_ || wait_for_plant;
  // No reference yet: the tick-0 rule (regulate to the first position), except for a restarted
  // controller (it waited for the plant): mid-motion its first reference is far from that
  // position, and starting the law on the fallback would make it a step of the whole tracking
  // error, derivative kick included. It holds until a reference arrives.
  if (!r) {
    return compute(tick, Reference{*fallback_reference_, 0.0, 0.0}, position,
                   waited_for_plant_ && counters_.computed == 0);
  }
  if (r->tick != tick) ++counters_.missed_inputs;
  const bool too_old = tick - r->tick > static_cast<std::uint64_t>(input_timeout_ticks_);
  return compute(tick, r->value, position, too_old || wait_for_plant);
}

std::optional<Command> ControllerCore::on_reference(std::uint64_t tick,
                                                    const Reference& reference) noexcept {
  const auto arrival = gate_.classify(tick);
  if (mode_ == LoopMode::kLockstep &&
      (arrival == services::TickArrival::kRepeat || arrival == services::TickArrival::kOlder)) {
    ++counters_.stale_inputs;
    return std::nullopt;
  }
  references_.put(tick, reference);
  if (mode_ == LoopMode::kLockstep && pending_tick_ && *pending_tick_ == tick)
    return try_lockstep();
  return std::nullopt;
}

}  // namespace bolter::loop
