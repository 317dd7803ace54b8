// The planner's goals: when they take effect, the emergency stop, rejections with reasons, and
// no allocation per tick.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner_test_support.hpp"

#include <bolter/testing/allocation_counter.hpp>

namespace bolter::planner::test {
namespace {

using ::testing::HasSubstr;

// ------------------------------------------------------------------ timing

TEST(Timing, AGoalTakesEffectAtItsTick) {
  Harness h;
  Goal g = move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5});
  g.effect_tick = 100;
  ASSERT_TRUE(h.submit(g).queued);
  h.run(100);  // tick 100 is the motion's origin: still the start
  EXPECT_TRUE(h.events.empty());
  EXPECT_EQ(h.last[0].position, 0.5);
  h.tick();  // tick 101: the first setpoint it changes
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACCEPTED).tick, 100u);
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACTIVE).tick, 100u);
  EXPECT_GT(h.last[0].position, 0.5);
}

TEST(Timing, SetpointsDependOnlyOnTicksNotOnWhenStepIsCalled) {
  // Three planners given the same goal for tick 50 at different times (long before, a little
  // before, and at tick 50 itself, decided at once) produce the same setpoints bit for bit
  // (deterministic lockstep replays).
  Harness a;
  Harness b;
  Harness c;
  Goal g = move_to(1, {0.9, 0.2, 0.5, 0.7, 0.5, 0.5});
  g.effect_tick = 50;
  a.submit(g);
  b.run(30);
  b.submit(g);
  c.run(50);
  ASSERT_TRUE(c.submit(g).queued);
  EXPECT_TRUE(c.has(1, GoalState::GOAL_ACCEPTED));  // decided before tick 51 is asked for
  a.run(4000);
  b.run(4000 - 30);
  c.run(4000 - 50);
  ASSERT_EQ(a.history.size(), b.history.size());
  ASSERT_EQ(a.history.size(), c.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    ASSERT_EQ(positions(a.history[k].sp), positions(b.history[k].sp)) << "tick " << k + 1;
    ASSERT_EQ(positions(a.history[k].sp), positions(c.history[k].sp)) << "tick " << k + 1;
  }
}

TEST(Timing, ARepeatedTickReturnsTheSameSetpointWithoutEvents) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(10);
  const ArmSetpoint before = h.last;
  const ArmSetpoint& again = h.planner.step(h.now);
  EXPECT_TRUE(h.planner.events().empty());
  EXPECT_EQ(again[0].position, before[0].position);
  h.planner.step(h.now - 3);  // older: ignored too
  EXPECT_EQ(h.planner.setpoint()[0].position, before[0].position);
}

TEST(Timing, SkippedTicksAreEvaluatedAtTheirTime) {
  // Real-time runs can miss states: the setpoint for tick k is the profile at k Ts regardless.
  Harness a;
  Harness b;
  a.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}));
  b.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}));
  a.run(600);
  b.tick();
  b.planner.step(600);
  EXPECT_EQ(a.last[0].position, b.planner.setpoint()[0].position);
}

// ------------------------------------------------------------------ emergency stop

TEST(EmergencyStop, FreezesTheSetpointsAndStopsEveryGoal) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  Goal later = move_to(2, {0.1, 0.5, 0.5, 0.5, 0.5, 0.5});
  later.effect_tick = 5000;
  ASSERT_TRUE(h.submit(later).queued);
  h.run(1000);
  const double frozen = h.last[0].position;
  h.estop(true);
  h.tick();
  EXPECT_EQ(h.planner.mode(), PlannerMode::kEmergencyHold);
  EXPECT_EQ(h.last[0].position, frozen);
  EXPECT_EQ(h.last[0].velocity, 0.0);
  EXPECT_THAT(h.event(1, GoalState::GOAL_STOPPED).reason_view(), HasSubstr("emergency stop"));
  EXPECT_TRUE(h.has(2, GoalState::GOAL_REJECTED));
  const SubmitResult r = h.submit(move_to(3, {0.2, 0.5, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_THAT(r.reason, HasSubstr("emergency stop engaged"));
  h.run(100);
  EXPECT_EQ(h.last[0].position, frozen);
  // Released: still holding; new goals start from the frozen point.
  h.estop(false);
  h.tick();
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);
  ASSERT_TRUE(h.submit(move_to(4, {0.2, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  ASSERT_NE(h.run_until_done(4), 0u);
  EXPECT_EQ(h.last[0].position, 0.2);
}

// ------------------------------------------------------------------ rejections

SubmitResult submit_to_fresh(const Goal& g) {
  Planner p(test_params());
  p.initialize(0, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  return p.submit(g);
}

TEST(Rejection, NonFiniteTargets) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto r = submit_to_fresh(move_to(1, {0.5, 0.5, nan, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "joint 3 (joint3) target is not a finite number (nan)");
  r = submit_to_fresh(move_to(1, {0.5, inf, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(r.reason, "joint 2 (swing) target is not a finite number (inf)");
}

TEST(Rejection, TargetsOutsideThePositionLimits) {
  auto r = submit_to_fresh(move_to(1, {1.2, 0.5, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "joint 1 (lift) target 1.2 m is outside its position limits [0, 1] m");
  r = submit_to_fresh(move_to(1, {0.5, 0.5, 0.5, 0.5, 0.5, -0.01}));
  EXPECT_EQ(r.reason, "joint 6 (joint6) target -0.01 m is outside its position limits [0, 1] m");
  // The limits themselves are reachable.
  EXPECT_TRUE(submit_to_fresh(move_to(1, {0.0, 1.0, 0.5, 0.5, 0.5, 0.5})).queued);
}

TEST(Rejection, UnknownPoseListsTheKnownOnes) {
  Goal g;
  g.id = 1;
  g.kind = GoalKind::GOAL_NAMED_POSE;
  g.pose_name = "hom";
  const auto r = submit_to_fresh(g);
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "unknown pose 'hom' (known: home, far)");
}

TEST(Rejection, BadJogJointVelocityOrDuration) {
  EXPECT_EQ(submit_to_fresh(jog(1, 0, 0.1)).reason, "jog joint 0 is not a joint id 1..6");
  EXPECT_EQ(submit_to_fresh(jog(1, 7, 0.1)).reason, "jog joint 7 is not a joint id 1..6");
  EXPECT_EQ(submit_to_fresh(jog(1, 2, 0.15)).reason,
            "jog velocity 0.15 m/s of joint 2 (swing) exceeds its velocity limit 0.1 m/s");
  EXPECT_THAT(submit_to_fresh(jog(1, 2, 0.0)).reason, HasSubstr("must be a non-zero finite"));
  EXPECT_THAT(submit_to_fresh(jog(1, 2, std::nan(""))).reason, HasSubstr("non-zero finite"));
  EXPECT_THAT(submit_to_fresh(jog(1, 2, 0.05, -1.0)).reason,
              HasSubstr("jog duration -1 s must be a finite number >= 0"));
}

TEST(Rejection, NegativeOrNonFiniteDuration) {
  EXPECT_THAT(submit_to_fresh(move_to(1, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5}, -2.0)).reason,
              HasSubstr("requested duration -2 s must be a finite number >= 0"));
  EXPECT_THAT(submit_to_fresh(move_to(1, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5}, std::nan(""))).reason,
              HasSubstr("requested duration nan s"));
}

TEST(Rejection, RequestedDurationTooShortForTheLimits) {
  // Joint 2 moving 0.4 m needs 4.25 s (see TheSlowestJointSetsTheDuration); 2 s is too short.
  Harness h;
  const SubmitResult r = h.submit(move_to(1, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, 2.0));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason,
            "requested duration 2 s is shorter than the 4.25 s the limits allow (joint 2 (swing) "
            "is the slowest)");
  EXPECT_EQ(h.event(1, GoalState::GOAL_REJECTED).reason_view(), r.reason);
  // Exactly the minimum is fine.
  ASSERT_TRUE(h.submit(move_to(2, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, 4.25)).queued);
  h.tick();
  EXPECT_TRUE(h.has(2, GoalState::GOAL_ACCEPTED));
}

TEST(Rejection, ARejectedGoalDoesNotDisturbTheRunningMotion) {
  Harness a;
  Harness b;
  const JointArray target{0.9, 0.7, 0.5, 0.5, 0.5, 0.5};
  a.submit(move_to(1, target));
  b.submit(move_to(1, target));
  a.run(500);
  b.run(500);
  b.submit(move_to(2, {0.1, 0.1, 0.5, 0.5, 0.5, 0.5}, 0.01));  // too short: rejected
  a.run_until_done(1);
  b.run_until_done(1);
  ASSERT_TRUE(b.has(2, GoalState::GOAL_REJECTED));
  EXPECT_EQ(b.states_of(1).back(), GoalState::GOAL_COMPLETED);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    ASSERT_EQ(positions(a.history[k].sp), positions(b.history[k].sp)) << "tick " << k;
  }
}

TEST(Rejection, GoalIdZeroAndAFullQueue) {
  EXPECT_THAT(submit_to_fresh(move_to(0, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5})).reason,
              HasSubstr("goal id 0 is reserved"));
  Planner p(test_params());
  p.initialize(0, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  for (std::uint64_t id = 1; id <= Planner::kMaxPending; ++id) {
    Goal g = stop(id);
    g.effect_tick = 1000;
    ASSERT_TRUE(p.submit(g).queued);
  }
  Goal g = stop(99);
  g.effect_tick = 1000;
  EXPECT_THAT(p.submit(g).reason, HasSubstr("too many goals waiting"));
  EXPECT_TRUE(p.submit(stop(100)).queued);  // one due now needs no room in the queue
}

TEST(Rejection, UnknownGoalKind) {
  Goal g;
  g.id = 1;
  g.kind = static_cast<GoalKind>(42);
  EXPECT_EQ(submit_to_fresh(g).reason, "unknown goal kind 42");
}

// ------------------------------------------------------------------ real-time habits

TEST(RealTime, StepDoesNotAllocate) {
  Harness h;
  h.history.reserve(100000);
  h.events.reserve(1000);
  // A move, a preempting move, a stop and a jog, all activated inside step().
  h.submit(move_to(1, {0.9, 0.1, 0.5, 0.8, 0.2, 0.5}));
  Goal g2 = move_to(2, {0.2, 0.8, 0.5, 0.2, 0.8, 0.5});
  g2.effect_tick = 800;
  h.submit(g2);
  Goal g3 = stop(3);
  g3.effect_tick = 2500;
  h.submit(g3);
  Goal g4 = jog(4, 3, 0.1);
  g4.effect_tick = 4000;
  h.submit(g4);
  ASSERT_TRUE(bolter::testing::counter_counts());
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (std::uint64_t k = 1; k <= 12000; ++k) h.planner.step(k);
            }),
            0);
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);  // the jog reached the limit
}

TEST(Lifecycle, StepBeforeInitializeIsAnError) {
  Planner p(test_params());
  EXPECT_FALSE(p.initialized());
  EXPECT_THROW(p.step(1), std::logic_error);
  EXPECT_THROW(p.initialize(0, {0, 0, std::nan(""), 0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::planner::test
