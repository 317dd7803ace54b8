#pragma once
// Lockstep run control without DDS: where the plant emulator pauses and what releases it.
//
// The scheduler asks pause_before(k) before it publishes tick k; if true it holds there
// (enter_pause(k), announcing RUN_PAUSED) until released(k). What pauses:
//  - a breakpoint (--breakpoints, --wait-start = 0): released by a RESUME with tick >= k, which
//    may arrive before the pause (a late-starting plant receives the start from history);
//  - a STEP_TO_TICK target t: the first tick >= t not yet published; released like a request;
//  - a PAUSE request: the next tick; released by a RESUME with tick >= k or a STEP_TO_TICK sent
//    after the pause began. A PAUSE revokes RESUMEs sent before it.
// STOP releases any pause and ends the run before the next tick. Commands are taken once each,
// in header.seq order: a seq not above the newest taken is ignored (a re-delivered history).
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace bolter::plant_emulator {

// As idl/bolter.idl's RunCommandKind (src/main.cpp checks the values at compile time).
enum class RunCommand : std::uint8_t { kResume = 0, kPause = 1, kStepToTick = 2, kStop = 3 };
// As idl/bolter.idl's RunPhase.
enum class RunPhase : std::uint8_t { kPaused = 0, kRunning = 1, kEnded = 2 };

class RunControl {
 public:
  static constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();

  explicit RunControl(const std::vector<std::uint64_t>& breakpoints = {});

  // Any thread. False when the command was not taken (seq not newer than the newest taken).
  bool apply(std::uint64_t seq, RunCommand command, std::uint64_t tick);

  // The scheduler, before publishing tick k: must it hold there?
  bool pause_before(std::uint64_t k) const;
  // The scheduler holds before tick k from now on.
  void enter_pause(std::uint64_t k);
  // While holding before tick k: may it publish k now?
  bool released(std::uint64_t k) const;
  // Leaves the pause (after released()); a reached step target is used up.
  void leave_pause(std::uint64_t k);
  // STOP taken: end before the next tick.
  bool stop_requested() const;
  // header.seq of the newest command taken (0: none).
  std::uint64_t newest_seq() const;

 private:
  mutable std::mutex m_;
  std::set<std::uint64_t> breakpoints_;
  std::uint64_t released_ = kNone;  // highest tick a RESUME released
  std::optional<std::uint64_t> step_target_;
  bool pause_requested_ = false;
  bool stop_ = false;
  std::uint64_t paused_at_ = kNone;
  std::uint64_t newest_seq_ = 0;
};

}  // namespace bolter::plant_emulator
