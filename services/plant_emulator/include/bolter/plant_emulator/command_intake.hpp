#pragma once
// How the plant emulator takes valve commands, without DDS (services/README.md):
//  - LockstepCollector: the six commands answering the current tick; the tick may advance only
//    when all six are in. Commands for other ticks and duplicates are ignored (a re-sent state
//    makes the controllers repeat their command, which must not count twice).
//  - CommandMailbox: real time; the newest command of one joint, written by the middleware
//    thread and read at the tick deadline by the pacing thread, lock-free (a sequence counter
//    around relaxed atomics, so a torn read is retried, never used).
//  - ValveGuard: the safe-state decision per joint and tick: what spool the valve gets and
//    which JointState flags are raised.
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>

namespace bolter::plant_emulator {

inline constexpr int kJointCount = 6;

// Status bits, as in idl/bolter.idl (JOINT_*; src/main.cpp checks them against the IDL at
// compile time: this library does not include the generated message code).
inline constexpr std::uint32_t kAtLowerStop = 1;
inline constexpr std::uint32_t kAtUpperStop = 2;
inline constexpr std::uint32_t kValveHeld = 4;
inline constexpr std::uint32_t kCommandTimeout = 8;
inline constexpr std::uint32_t kCommandInvalid = 16;
inline constexpr std::uint32_t kSpoolSaturated = 32;
inline constexpr std::uint32_t kEmergencyStop = 64;

struct ValveInput {
  std::uint64_t state_tick = 0;
  double spool = 0.0;
  bool hold = false;
};

class LockstepCollector {
 public:
  enum class Offer { kAccepted, kDuplicate, kOtherTick, kBadJoint };

  void begin(std::uint64_t tick) noexcept {
    tick_ = tick;
    mask_ = 0;
  }
  // joint 1..6
  Offer offer(int joint, const ValveInput& in) noexcept {
    if (joint < 1 || joint > kJointCount) return Offer::kBadJoint;
    if (in.state_tick != tick_) return Offer::kOtherTick;
    const unsigned bit = 1u << (joint - 1);
    if (mask_ & bit) return Offer::kDuplicate;
    mask_ |= bit;
    inputs_[static_cast<std::size_t>(joint - 1)] = in;
    return Offer::kAccepted;
  }
  bool complete() const noexcept { return mask_ == (1u << kJointCount) - 1; }
  bool has(int joint) const noexcept { return (mask_ >> (joint - 1)) & 1u; }
  const ValveInput& input(int joint) const noexcept {
    return inputs_[static_cast<std::size_t>(joint - 1)];
  }
  std::uint64_t tick() const noexcept { return tick_; }

 private:
  std::uint64_t tick_ = 0;
  unsigned mask_ = 0;
  std::array<ValveInput, kJointCount> inputs_{};
};

class CommandMailbox {
 public:
  // Single writer (the reader's listener thread).
  void store(const ValveInput& in) noexcept {
    const auto s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    tick_.store(in.state_tick, std::memory_order_relaxed);
    spool_.store(in.spool, std::memory_order_relaxed);
    hold_.store(in.hold, std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }
  // The newest command and its version (number of stores so far); nullopt before the first.
  struct Snapshot {
    ValveInput input;
    std::uint64_t version = 0;
  };
  std::optional<Snapshot> load() const noexcept {
    for (;;) {
      const auto s0 = seq_.load(std::memory_order_acquire);
      if (s0 & 1u) continue;
      Snapshot snap;
      snap.input.state_tick = tick_.load(std::memory_order_relaxed);
      snap.input.spool = spool_.load(std::memory_order_relaxed);
      snap.input.hold = hold_.load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) != s0) continue;
      if (s0 == 0) return std::nullopt;
      snap.version = s0 / 2;
      return snap;
    }
  }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> tick_{0};
  std::atomic<double> spool_{0.0};
  std::atomic<bool> hold_{false};
};

struct ValveDecision {
  double spool = 0.0;
  std::uint32_t flags = 0;
};

struct GuardCounters {
  std::uint64_t missing = 0;   // ticks without a fresh command
  std::uint64_t invalid = 0;   // rejected commands (not finite or outside [-1, 1])
  std::uint64_t timeouts = 0;  // ticks held because commands stopped
  std::uint64_t holds = 0;     // ticks centred on the controller's request
};

class ValveGuard {
 public:
  explicit ValveGuard(int command_timeout_ticks = 3) noexcept : timeout_(command_timeout_ticks) {}

  // fresh: the command that arrived for this tick (lockstep) or since the last deadline (real
  // time); nullopt when none did. Missing commands keep the last valid spool (zero-order hold)
  // for up to command_timeout_ticks ticks, then the valve is centred.
  ValveDecision decide(const std::optional<ValveInput>& fresh) noexcept {
    ValveDecision d;
    if (fresh) {
      if (!std::isfinite(fresh->spool) || std::abs(fresh->spool) > 1.0) {
        ++counters_.invalid;
        held_spool_ = 0.0;  // never hold on to a value we could not trust
        streak_ = 0;
        d.flags = kCommandInvalid | kValveHeld;
        return d;
      }
      streak_ = 0;
      seen_ = true;
      if (fresh->hold) {
        ++counters_.holds;
        held_spool_ = 0.0;
        d.flags = kValveHeld;
        return d;
      }
      held_spool_ = fresh->spool;
      d.spool = fresh->spool;
      if (std::abs(d.spool) >= 1.0) d.flags |= kSpoolSaturated;
      return d;
    }
    ++counters_.missing;
    ++streak_;
    if (!seen_ || streak_ > timeout_) {
      if (seen_) {
        ++counters_.timeouts;
        d.flags = kCommandTimeout;
      }
      d.flags |= kValveHeld;
      return d;
    }
    d.spool = held_spool_;
    return d;
  }

  const GuardCounters& counters() const noexcept { return counters_; }

 private:
  int timeout_;
  int streak_ = 0;
  bool seen_ = false;
  double held_spool_ = 0.0;
  GuardCounters counters_;
};

}  // namespace bolter::plant_emulator
