#pragma once
// The plant emulator's two schedulers without DDS: when the engine advances, when a tick's
// state is published and where the run holds (RunControl). What moves samples is the adapter's
// PlantPort (src/emulator.cpp: DDS).
//
//   LockstepScheduler  tick k+1 once all six commands for tick k are in. Unpaced, the step runs
//                      in the command callback (no thread hop); paced (pace > 0) or before a
//                      hold, run()'s thread publishes the next tick at its wall-clock time. A
//                      state is re-sent after resend_ms without progress; after
//                      lockstep_timeout_ms (10 s at tick 0) the missing joints are held.
//   RealtimeScheduler  run()'s thread advances at every deadline with the newest command of
//                      each joint, counting late and missing commands; holds only before tick 0.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "bolter/plant_emulator/engine.hpp"
#include "bolter/plant_emulator/round_timer.hpp"
#include "bolter/plant_emulator/run_control.hpp"
#include "bolter/services/concurrency.hpp"

namespace bolter::plant_emulator {

using Readings = std::array<JointReading, kJointCount>;

// The thread that publishes: the command callback or run()'s (one outbox each, no allocation).
enum class Publisher { kCallback, kMain };

class PlantPort {
 public:
  virtual ~PlantPort() = default;
  virtual void publish(std::uint64_t k, const Readings& readings, Publisher from) = 0;
  // The engine stepped from tick k, whose readings were `before`.
  virtual void stepped(std::uint64_t k, const Readings& before) = 0;
  virtual bool emergency_stop() = 0;
  // Before a hold at tick k is announced; false: shut down.
  virtual bool prepare_hold(std::uint64_t k) = 0;
  virtual void run_state(RunPhase phase, std::uint64_t k) = 0;
  // Waits up to ns; true once shutdown is requested.
  virtual bool wait_ns(std::int64_t ns) = 0;
  virtual bool shutdown_requested() = 0;
  virtual void kick() {}  // the process watchdog
  virtual void warn(const std::string& message) = 0;
  // Lockstep: the shaped references of tick 1 are the answer to tick 0's state through the
  // planner and the shaper, so when they are observed (asked on run()'s thread as tick 0 is
  // published) tick 0 is left only once they have been seen for every joint (asked with the
  // scheduler's lock held: loads only). Until then tick 0's re-sends repeat its state, and a
  // state or setpoint lost at start-up, discovery's busiest moment, is sent again.
  virtual bool observes_references() { return false; }
  virtual bool first_references_seen() { return true; }
};

struct SchedulerOptions {
  std::uint64_t ticks = 0;  // end at this tick (0 = never)
  double pace = 0.0;        // lockstep: 1.0 = real time, 0 = as fast as possible
  double resend_ms = 20.0;
  double lockstep_timeout_ms = 2000.0;
  std::uint64_t warmup_ticks = 0;  // real time: left out of on-time share and latency
};

struct SchedulerCounters {
  std::uint64_t resends = 0, lockstep_timeouts = 0, duplicates = 0, other_tick = 0;
  std::uint64_t on_time_ticks = 0, overruns = 0;
  std::array<std::uint64_t, kJointCount> late{}, missing{};  // real time
};

std::int64_t monotonic_now_ns();

class Scheduler {
 public:
  Scheduler(Engine& engine, RunControl& control, PlantPort& port, const SchedulerOptions& o)
      : engine_(engine), control_(control), port_(port), o_(o) {}
  virtual ~Scheduler() = default;
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // A joint's command (middleware thread).
  virtual void on_command(int joint, const ValveInput& in) = 0;
  // Runs until the end tick, a RUN_STOP or shutdown.
  virtual void run() = 0;
  // The engine's tick once no step is in flight.
  virtual std::uint64_t settled_tick() { return engine_.tick(); }
  const SchedulerCounters& counters() const { return c_; }
  // When tick 0 was published (after the hold before it, which is start-up).
  std::int64_t start_ns() const { return start_ns_; }

 protected:
  // Holds before tick k until released; false when the run ends there (stop or shutdown).
  bool hold(std::uint64_t k);
  bool end_reached(std::uint64_t k) const {
    return (o_.ticks > 0 && k >= o_.ticks) || control_.stop_requested();
  }
  Engine& engine_;
  RunControl& control_;
  PlantPort& port_;
  SchedulerOptions o_;
  SchedulerCounters c_;
  std::int64_t start_ns_ = 0;
};

class LockstepScheduler : public Scheduler {
 public:
  using Scheduler::Scheduler;
  void on_command(int joint, const ValveInput& in) override;
  void run() override;
  std::uint64_t settled_tick() override;

 private:
  bool ready_locked();
  void step_locked();
  bool after_step_locked(Readings& copy);
  void step_when_ready();
  void begin_and_publish(std::uint64_t k);
  void advance_missing(std::uint64_t progress, double timeout_ms);

  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  services::SpinFlag lock_;
  LockstepCollector collector_;
  std::atomic<std::uint64_t> progress_{0};
  std::atomic<std::uint64_t> handoff_{kNone};  // the tick run()'s thread is to publish
  std::atomic<bool> done_{false};
  std::atomic<bool> wait_first_references_{false};
  Readings cb_copy_{}, main_copy_{};
};

class RealtimeScheduler : public Scheduler {
 public:
  RealtimeScheduler(Engine& engine, RunControl& control, PlantPort& port, const SchedulerOptions& o)
      : Scheduler(engine, control, port, o), round_timer_(o.warmup_ticks) {}
  void on_command(int joint, const ValveInput& in) override;
  void run() override;
  RoundTimer::Summary round_summary() const { return round_timer_.summary(); }

 private:
  std::array<CommandMailbox, kJointCount> mailboxes_;
  RoundTimer round_timer_;
};

}  // namespace bolter::plant_emulator
