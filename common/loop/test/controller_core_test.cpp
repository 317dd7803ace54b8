#include "bolter/loop/controller_core.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace jc = bolter::loop;

namespace {

// A law that records its inputs and returns a recognisable command: u = 10 (r - y).
class RecordingLaw : public jc::ControlLaw {
 public:
  double update(double r, double y) noexcept override {
    calls.push_back({r, y});
    return 10.0 * (r - y);
  }

  struct Call {
    double r, y;
  };
  std::vector<Call> calls;
};

constexpr int kTimeout = 3;

}  // namespace

TEST(ControllerCore, TickZeroUsesTheMeasuredPositionAsReference) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kLockstep, kTimeout);
  const auto c = core.on_state(0, 0.25);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->state_tick, 0u);
  EXPECT_DOUBLE_EQ(c->reference, 0.25);
  EXPECT_DOUBLE_EQ(c->spool, 0.0);  // zero error at the hold
  ASSERT_EQ(law.calls.size(), 1u);
}

TEST(ControllerCore, LockstepWaitsForTheReferenceOfTheSameTickInEitherOrder) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kLockstep, kTimeout);
  core.on_state(0, 0.0);
  // State first, then its reference.
  EXPECT_FALSE(core.on_state(1, 0.01).has_value());
  EXPECT_FALSE(core.on_reference(2, 0.5).has_value());  // ahead: buffered, not used for tick 1
  const auto c1 = core.on_reference(1, 0.2);
  ASSERT_TRUE(c1.has_value());
  EXPECT_EQ(c1->state_tick, 1u);
  EXPECT_DOUBLE_EQ(c1->spool, 10.0 * (0.2 - 0.01));
  // Reference of tick 2 came first: the state of tick 2 is answered at once.
  const auto c2 = core.on_state(2, 0.03);
  ASSERT_TRUE(c2.has_value());
  EXPECT_DOUBLE_EQ(c2->reference, 0.5);
  EXPECT_EQ(law.calls.size(), 3u);
}

TEST(ControllerCore, RepeatedStateRepublishesWithoutASecondUpdate) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kLockstep, kTimeout);
  core.on_state(0, 0.1);
  const auto again = core.on_state(0, 0.1);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->repeated);
  EXPECT_EQ(law.calls.size(), 1u);
  EXPECT_EQ(core.counters().repeated, 1u);
  // Older inputs are ignored and counted.
  core.on_reference(1, 0.1);
  core.on_state(1, 0.1);
  EXPECT_FALSE(core.on_state(0, 0.1).has_value());
  EXPECT_FALSE(core.on_reference(1, 0.7).has_value());
  EXPECT_EQ(core.counters().stale_inputs, 2u);
  EXPECT_EQ(law.calls.size(), 2u);
}

TEST(ControllerCore, RealtimeUsesTheNewestReferenceAndHoldsWhenItIsTooOld) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kRealtime, kTimeout);
  // No reference yet: regulate to the first measured position.
  auto c = core.on_state(5, 0.4);
  ASSERT_TRUE(c.has_value());
  EXPECT_DOUBLE_EQ(c->reference, 0.4);
  EXPECT_FALSE(c->hold);
  core.on_reference(6, 0.5);
  c = core.on_state(6, 0.41);
  EXPECT_DOUBLE_EQ(c->reference, 0.5);
  // References stop: ticks 7..9 reuse tick 6's (age <= 3), tick 10 holds.
  for (std::uint64_t k = 7; k <= 9; ++k) {
    c = core.on_state(k, 0.42);
    EXPECT_FALSE(c->hold) << k;
    EXPECT_DOUBLE_EQ(c->reference, 0.5);
  }
  c = core.on_state(10, 0.42);
  EXPECT_TRUE(c->hold);
  EXPECT_DOUBLE_EQ(c->spool, 0.0);
  EXPECT_EQ(core.counters().holds, 1u);
  EXPECT_EQ(core.counters().missed_inputs, 4u);  // ticks 7, 8, 9, 10 without their reference
}

// A controller that has not run its law yet (a restarted process) answers hold while the
// plant reports that it holds the valve for missing commands, and runs the law from the first
// state without that flag (one takeover). Once running, the flag no longer holds it: a running
// controller whose commands were cut off keeps its law (its state stays valid).
TEST(ControllerCore, RealtimeWaitsForThePlantToApplyItsCommandsBeforeStartingTheLaw) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kRealtime, kTimeout);
  for (std::uint64_t k = 1; k <= 3; ++k) {
    core.on_reference(k, 0.5);
    const auto c = core.on_state(k, 0.4, /*plant_timed_out=*/true);
    ASSERT_TRUE(c.has_value());
    EXPECT_TRUE(c->hold) << k;
    EXPECT_DOUBLE_EQ(c->spool, 0.0);
  }
  EXPECT_TRUE(law.calls.empty());
  core.on_reference(4, 0.5);
  auto c = core.on_state(4, 0.4, false);
  EXPECT_FALSE(c->hold);
  EXPECT_DOUBLE_EQ(c->spool, 10.0 * (0.5 - 0.4));
  EXPECT_EQ(core.counters().takeovers, 1u);
  EXPECT_EQ(core.counters().holds, 3u);
  core.on_reference(5, 0.5);
  c = core.on_state(5, 0.4, true);  // cut off later: the law keeps running
  EXPECT_FALSE(c->hold);
  EXPECT_EQ(law.calls.size(), 2u);
  EXPECT_EQ(core.counters().takeovers, 1u);
}

// A restarted controller whose references have not arrived yet when the plant starts applying
// its commands keeps holding: starting the law on the first measured position (the tick-0 rule)
// and then meeting the real reference, mid-motion 12 mm away, would step the valve by the
// whole error (faults.killed_controller_restarted_bumplessly once saw a first command of
// 3.6 Kp |e|: the step's fractional-derivative kick on top of the proportional part).
TEST(ControllerCore, RestartedControllerHoldsUntilItsFirstReference) {
  RecordingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kRealtime, kTimeout);
  auto c = core.on_state(1, 0.4, /*plant_timed_out=*/true);
  EXPECT_TRUE(c->hold);
  c = core.on_state(2, 0.4, false);  // the plant applies our hold; still no reference
  EXPECT_TRUE(c->hold);
  EXPECT_DOUBLE_EQ(c->spool, 0.0);
  EXPECT_TRUE(law.calls.empty());
  core.on_reference(3, 0.412);
  c = core.on_state(3, 0.4, false);
  EXPECT_FALSE(c->hold);
  ASSERT_EQ(law.calls.size(), 1u);
  EXPECT_DOUBLE_EQ(law.calls[0].r, 0.412);  // the law starts on the real reference
  EXPECT_EQ(core.counters().takeovers, 1u);
  EXPECT_EQ(core.counters().holds, 2u);
}

TEST(ControllerCore, TickRingKeepsTheNewestPerSlotAndFindsTheLatest) {
  bolter::services::TickRing<4> ring;
  ring.put(1, 1.0);
  ring.put(2, 2.0);
  ring.put(5, 5.0);  // same slot as 1: replaces it
  EXPECT_FALSE(ring.get(1).has_value());
  EXPECT_EQ(ring.get(5), 5.0);
  const auto f = ring.latest_at_or_before(4);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->tick, 2u);
  EXPECT_FALSE(ring.latest_at_or_before(0).has_value());
}

namespace {
// Records the reference derivatives handed over before each update.
class DerivativeLaw : public jc::ControlLaw {
 public:
  void reference_derivatives(double v, double a) noexcept override {
    velocity = v;
    acceleration = a;
  }
  double update(double, double) noexcept override {
    seen.push_back({velocity, acceleration});
    return 0.0;
  }
  double velocity = -1.0, acceleration = -1.0;
  std::vector<std::pair<double, double>> seen;
};
}  // namespace

// The feed-forward's inputs travel with the reference of their tick (buffered in the ring when
// the reference comes first), and a reference the core makes up (tick 0: the measured
// position; real time before the first reference) has none.
TEST(ControllerCore, ReferenceDerivativesReachTheLawWithTheirTick) {
  DerivativeLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kLockstep, kTimeout);
  core.on_state(0, 0.0);
  core.on_reference(1, {0.01, 0.2, 3.0});
  core.on_reference(2, {0.02, 0.4, 6.0});
  core.on_state(1, 0.0);
  core.on_state(2, 0.0);
  ASSERT_EQ(law.seen.size(), 3u);
  EXPECT_EQ(law.seen[0], std::make_pair(0.0, 0.0));
  EXPECT_EQ(law.seen[1], std::make_pair(0.2, 3.0));
  EXPECT_EQ(law.seen[2], std::make_pair(0.4, 6.0));

  DerivativeLaw rt_law;
  jc::ControllerCore rt(rt_law, jc::LoopMode::kRealtime, kTimeout);
  rt.on_state(0, 0.0);  // no reference yet: the first position, no velocity
  rt.on_reference(1, {0.01, 0.2, 3.0});
  rt.on_state(1, 0.0);
  rt.on_state(2, 0.0);  // a missed reference: the newest one, with its derivatives
  ASSERT_EQ(rt_law.seen.size(), 3u);
  EXPECT_EQ(rt_law.seen[0], std::make_pair(0.0, 0.0));
  EXPECT_EQ(rt_law.seen[1], std::make_pair(0.2, 3.0));
  EXPECT_EQ(rt_law.seen[2], std::make_pair(0.2, 3.0));
}
