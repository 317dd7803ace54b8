#pragma once
// The per-tick logic of one joint controller, without DDS (services/README.md, timing
// contract): command k is computed once both the state of tick k and the reference of tick k
// are held; tick 0 uses the measured position as its reference (hold).
//
// lockstep : waits for the reference of exactly tick k (buffered in a ring when it comes first).
//            A repeated state for the tick already answered re-publishes the same command.
// realtime : answers every new state at once with the newest reference at or before k (a
//            missed input is counted when it is not the reference of k). Until the first
//            reference arrives it regulates to the first measured position (the tick-0 rule);
//            a reference older than input_timeout_ticks puts the output in hold (valve
//            centred, hold = true). A controller that has not run its law yet (a restarted
//            process) answers hold while the plant reports that it holds the valve for missing
//            commands (JOINT_COMMAND_TIMEOUT in the state), so that the law is activated, from
//            the held valve's 0, only once the plant applies its commands and a reference has
//            arrived (not on the tick-0 rule's fallback): a bumpless takeover.
//            A running controller whose commands were cut off keeps its law's state.
//
// on_state / on_reference run on the middleware's thread: no allocation, locking or I/O.
#include <cstdint>
#include <optional>

#include "bolter/services/tick_gate.hpp"
#include "bolter/services/tick_ring.hpp"

namespace bolter::loop {

// The discrete control law the core drives (an adapter over bolter::controller).
class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // One sample: reference and measurement (m) in, valve command out (already limited).
  virtual double update(double reference, double measurement) noexcept = 0;
  // True when the last update() clamped its output.
  virtual bool saturated() const noexcept { return false; }
  // Called before the update() of tick `tick` (the tick boundary where a parameter change
  // waiting for this tick takes effect).
  virtual void before_update(std::uint64_t tick) noexcept { (void)tick; }
  // Called before each update() with the reference's derivatives (m/s, m/s^2) for the law's
  // feed-forward; 0 for a reference the core made up (tick 0, the real-time fallback).
  virtual void reference_derivatives(double velocity, double acceleration) noexcept {
    (void)velocity;
    (void)acceleration;
  }
};

// A reference sample: the shaped position and its derivatives (ShapedReference).
struct Reference {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

enum class LoopMode { kLockstep, kRealtime };

struct Command {
  std::uint64_t state_tick = 0;
  double spool = 0.0;
  bool hold = false;
  double reference = 0.0;
  double measurement = 0.0;
  bool repeated = false;  // a re-publication of an already computed command
};

struct CoreCounters {
  std::uint64_t computed = 0;       // control-law updates
  std::uint64_t repeated = 0;       // re-published commands for repeated states
  std::uint64_t stale_inputs = 0;   // states/references older than the last answered tick
  std::uint64_t missed_inputs = 0;  // ticks without a fresh state or reference
  std::uint64_t holds = 0;          // ticks answered with hold (realtime: references missing
                                    // or the plant timed our commands out)
  std::uint64_t takeovers = 0;      // first law update after waiting for a held valve
  std::uint64_t saturated = 0;      // updates whose output was clamped
};

class ControllerCore {
 public:
  static constexpr std::size_t kRingSize = 16;

  ControllerCore(ControlLaw& law, LoopMode mode, int input_timeout_ticks) noexcept
      : law_(law), mode_(mode), input_timeout_ticks_(input_timeout_ticks) {}

  // plant_timed_out: the state says the plant holds this valve for missing commands.
  std::optional<Command> on_state(std::uint64_t tick, double position,
                                  bool plant_timed_out = false) noexcept;
  std::optional<Command> on_reference(std::uint64_t tick, double position) noexcept {
    return on_reference(tick, Reference{position, 0.0, 0.0});
  }
  std::optional<Command> on_reference(std::uint64_t tick, const Reference& reference) noexcept;

  const CoreCounters& counters() const noexcept { return counters_; }
  const std::optional<Command>& last() const noexcept { return last_; }
  LoopMode mode() const noexcept { return mode_; }

 private:
  std::optional<Command> compute(std::uint64_t tick, const Reference& reference, double position,
                                 bool hold) noexcept;
  std::optional<Command> try_lockstep() noexcept;

  ControlLaw& law_;
  LoopMode mode_;
  int input_timeout_ticks_;
  services::TickRing<kRingSize, Reference> references_;
  std::optional<std::uint64_t> pending_tick_;  // lockstep: state waiting for its reference
  double pending_position_ = 0.0;
  std::optional<double> fallback_reference_;  // realtime: first measured position
  bool waited_for_plant_ = false;             // realtime: held before the first law update
  services::TickGate gate_;                   // the tick contract: repeat, older, gap
  std::optional<Command> last_;               // the answer to gate_.last()
  CoreCounters counters_;
};

}  // namespace bolter::loop
