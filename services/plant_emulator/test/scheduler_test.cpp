// The schedulers against a fake port and six fake controllers (a thread answering every
// published tick): where they hold, what they publish, when they end.
#include "bolter/plant_emulator/scheduler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "bolter/plant/hydraulic_params.hpp"

namespace pe = bolter::plant_emulator;
using namespace std::chrono_literals;

namespace {

constexpr double kTs = 1e-3;

pe::Engine make_engine() {
  const auto p = bolter::plant::paper_plant();
  auto j = [&] { return pe::JointModel::linear(p, kTs, 0.2); };
  return pe::Engine({j(), j(), j(), j(), j(), j()}, 3, kTs);
}

class FakePort : public pe::PlantPort {
 public:
  void publish(std::uint64_t k, const pe::Readings&, pe::Publisher) override {
    std::lock_guard lk(m_);
    published_.push_back(k);
    cv_.notify_all();
  }
  void stepped(std::uint64_t k, const pe::Readings&) override {
    std::lock_guard lk(m_);
    stepped_.push_back(k);
  }
  bool emergency_stop() override { return false; }
  bool prepare_hold(std::uint64_t) override { return true; }
  void run_state(pe::RunPhase phase, std::uint64_t k) override {
    std::lock_guard lk(m_);
    states_.emplace_back(phase, k);
    cv_.notify_all();
  }
  bool wait_ns(std::int64_t ns) override {
    std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
    return shutdown_.load();
  }
  bool shutdown_requested() override { return shutdown_.load(); }
  void warn(const std::string&) override { ++warnings_; }
  bool observes_references() override { return observes_.load(); }
  bool first_references_seen() override { return references_seen_.load(); }

  // Waits (up to 10 s) until the port has seen a hold before tick k.
  bool wait_paused(std::uint64_t k) {
    std::unique_lock lk(m_);
    return cv_.wait_for(lk, 10s, [&] {
      for (const auto& [ph, t] : states_)
        if (ph == pe::RunPhase::kPaused && t == k) return true;
      return false;
    });
  }
  // The newest published tick not yet answered, if any (for the fake controllers).
  bool next_to_answer(std::uint64_t& answered, std::uint64_t& k) {
    std::unique_lock lk(m_);
    cv_.wait_for(lk, 1ms);
    if (published_.empty() || (answered != ~0ull && published_.back() <= answered)) return false;
    k = answered = published_.back();
    return true;
  }
  std::vector<std::uint64_t> published() {
    std::lock_guard lk(m_);
    return published_;
  }
  std::vector<std::pair<pe::RunPhase, std::uint64_t>> states() {
    std::lock_guard lk(m_);
    return states_;
  }
  std::atomic<bool> shutdown_{false};
  std::atomic<int> warnings_{0};
  std::atomic<bool> observes_{false}, references_seen_{false};

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::uint64_t> published_, stepped_;
  std::vector<std::pair<pe::RunPhase, std::uint64_t>> states_;
};

// The scheduler on its own thread with six controllers answering each tick on another.
struct Rig {
  explicit Rig(std::vector<std::uint64_t> breakpoints, pe::SchedulerOptions o = slow_resend())
      : control(breakpoints), sched(engine, control, port, o) {
    runner = std::thread([this] {
      sched.run();
      finished = true;
    });
    controllers = std::thread([this] {
      std::uint64_t answered = ~0ull, k = 0;
      while (!finished)
        if (port.next_to_answer(answered, k))
          for (int j = 1; j <= pe::kJointCount; ++j) sched.on_command(j, {k, 0.0, false});
    });
  }
  ~Rig() {
    port.shutdown_ = true;
    runner.join();
    controllers.join();
  }
  static pe::SchedulerOptions slow_resend() {
    pe::SchedulerOptions o;
    o.resend_ms = 10000;  // no re-sends: each tick is published once
    return o;
  }
  bool wait_finished() {
    for (int i = 0; i < 10000 && !finished; ++i) std::this_thread::sleep_for(1ms);
    return finished;
  }
  pe::Engine engine = make_engine();
  FakePort port;
  pe::RunControl control;
  pe::LockstepScheduler sched;
  std::atomic<bool> finished{false};
  std::thread runner, controllers;
};

std::vector<std::uint64_t> ticks_from_to(std::uint64_t a, std::uint64_t b) {
  std::vector<std::uint64_t> v;
  for (auto k = a; k <= b; ++k) v.push_back(k);
  return v;
}

}  // namespace

TEST(LockstepScheduler, StepToTickHoldsExactlyBeforeTheStatedTick) {
  Rig rig({0});
  ASSERT_TRUE(rig.port.wait_paused(0));
  EXPECT_TRUE(rig.port.published().empty());  // nothing before the start
  rig.control.apply(1, pe::RunCommand::kStepToTick, 37);
  ASSERT_TRUE(rig.port.wait_paused(37));
  // Ticks 0..36 published once each; the engine is at 37, which is not published.
  EXPECT_EQ(rig.port.published(), ticks_from_to(0, 36));
  EXPECT_EQ(rig.sched.settled_tick(), 37u);
  rig.control.apply(2, pe::RunCommand::kStop, 0);
  ASSERT_TRUE(rig.wait_finished());
  EXPECT_EQ(rig.port.published(), ticks_from_to(0, 36));
  using P = pe::RunPhase;
  EXPECT_EQ(rig.port.states(), (std::vector<std::pair<P, std::uint64_t>>{
                                   {P::kPaused, 0}, {P::kRunning, 0}, {P::kPaused, 37}}));
}

TEST(LockstepScheduler, BreakpointsHoldInTurnAndTheRunEndsAtItsTickCount) {
  auto o = Rig::slow_resend();
  o.ticks = 60;
  Rig rig({0, 25}, o);
  ASSERT_TRUE(rig.port.wait_paused(0));
  rig.control.apply(1, pe::RunCommand::kResume, 0);
  ASSERT_TRUE(rig.port.wait_paused(25));
  EXPECT_EQ(rig.port.published(), ticks_from_to(0, 24));
  rig.control.apply(2, pe::RunCommand::kResume, 25);
  ASSERT_TRUE(rig.wait_finished());
  // The end tick is reached, never published: 0..59 are, and the engine stepped 60 times.
  EXPECT_EQ(rig.port.published(), ticks_from_to(0, 59));
  EXPECT_EQ(rig.sched.settled_tick(), 60u);
  EXPECT_EQ(rig.sched.counters().lockstep_timeouts, 0u);
  EXPECT_EQ(rig.port.warnings_.load(), 0);
}

// Tick 1's references are the answer to tick 0's state (planner, shaper). When they are
// observed, tick 0 is left only once they have been seen, though every command of tick 0 is
// held; meanwhile tick 0's state is re-sent (every 5 ms here) for a peer that lost it. Then the
// run goes on as any other: no timeout, no warning.
TEST(LockstepScheduler, TickZeroIsLeftOnlyOnceTickOnesReferencesAreSeen) {
  auto o = Rig::slow_resend();
  o.resend_ms = 5;
  o.ticks = 20;
  Rig rig({0}, o);
  ASSERT_TRUE(rig.port.wait_paused(0));
  rig.port.observes_ = true;  // asked as tick 0 is published, after the hold
  rig.control.apply(1, pe::RunCommand::kResume, 0);
  std::this_thread::sleep_for(100ms);
  const auto waiting = rig.port.published();
  EXPECT_EQ(rig.sched.settled_tick(), 0u);
  ASSERT_GE(waiting.size(), 3u);  // about 20 re-sends in 100 ms; 3 leave room for a slow host
  EXPECT_EQ(waiting, std::vector<std::uint64_t>(waiting.size(), 0));
  rig.port.references_seen_ = true;
  ASSERT_TRUE(rig.wait_finished());
  auto expected = std::vector<std::uint64_t>(rig.sched.counters().resends + 1, 0);
  for (std::uint64_t k = 1; k < 20; ++k) expected.push_back(k);
  EXPECT_EQ(rig.port.published(), expected);  // tick 0 and its re-sends, then 1..19 once each
  EXPECT_EQ(rig.sched.counters().lockstep_timeouts, 0u);
  EXPECT_EQ(rig.port.warnings_.load(), 0);
}

// Without observed references (a plant without a shaper) tick 0 is left on its commands alone.
TEST(LockstepScheduler, WithoutObservedReferencesTickZeroIsLeftOnItsCommands) {
  auto o = Rig::slow_resend();
  o.ticks = 20;
  Rig rig({0}, o);
  ASSERT_TRUE(rig.port.wait_paused(0));
  rig.control.apply(1, pe::RunCommand::kResume, 0);  // observes_ false, references_seen_ false
  ASSERT_TRUE(rig.wait_finished());
  EXPECT_EQ(rig.port.published(), ticks_from_to(0, 19));
  EXPECT_EQ(rig.sched.counters().lockstep_timeouts, 0u);
}

TEST(LockstepScheduler, PauseHoldsAtTheNextTickAndResumeGoesOn) {
  auto o = Rig::slow_resend();
  o.ticks = 100000;
  Rig rig({0}, o);
  ASSERT_TRUE(rig.port.wait_paused(0));
  rig.control.apply(1, pe::RunCommand::kResume, 0);
  std::this_thread::sleep_for(20ms);
  rig.control.apply(2, pe::RunCommand::kPause, 0);
  // The hold is at some tick p; nothing at or after p is published during it.
  std::uint64_t p = 0;
  for (int i = 0; i < 10000 && p == 0; ++i) {
    for (const auto& [ph, t] : rig.port.states())
      if (ph == pe::RunPhase::kPaused && t > 0) p = t;
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_GT(p, 0u);
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(rig.port.published().back(), p - 1);
  rig.control.apply(3, pe::RunCommand::kResume, p);
  for (int i = 0; i < 10000 && rig.port.published().back() < p + 10; ++i)
    std::this_thread::sleep_for(1ms);
  EXPECT_GE(rig.port.published().back(), p + 10);
}

TEST(RealtimeScheduler, HoldsBeforeTickZeroThenRunsToItsTickCount) {
  pe::Engine engine = make_engine();
  FakePort port;
  pe::RunControl control({0});
  pe::SchedulerOptions o;
  o.ticks = 20;
  pe::RealtimeScheduler sched(engine, control, port, o);
  std::thread runner([&] { sched.run(); });
  ASSERT_TRUE(port.wait_paused(0));
  EXPECT_TRUE(port.published().empty());
  control.apply(1, pe::RunCommand::kResume, 0);
  runner.join();
  // No commands at all: every tick of every joint counts as missing; 0..19 published.
  EXPECT_EQ(port.published(), ticks_from_to(0, 19));
  EXPECT_EQ(engine.tick(), 20u);
  for (auto m : sched.counters().missing) EXPECT_EQ(m, 20u);
}
