// The planner's motions: synchronized moves within every joint's limits (property tests over
// random goals with a fixed seed), stops and interruptions, and jogs.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner_test_support.hpp"

namespace bolter::planner::test {
namespace {

using ::testing::HasSubstr;

// ------------------------------------------------------------------ moves

TEST(Move, AcceptedMoveReachesTheTargetAtRest) {
  Harness h;
  const JointArray target{0.7, 0.6, 0.3, 0.5, 0.9, 0.1};
  ASSERT_TRUE(h.submit(move_to(1, target)).queued);
  const auto done = h.run_until_done(1);
  ASSERT_NE(done, 0u);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  for (std::size_t i = 0; i < target.size(); ++i) {
    EXPECT_EQ(h.last[i].position, target[i]);  // exactly, not approximately
    EXPECT_EQ(h.last[i].velocity, 0.0);
    EXPECT_EQ(h.last[i].acceleration, 0.0);
  }
  // Completed at the first tick at or after the planned duration.
  const double planned = h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s;
  const auto accepted_tick = h.event(1, GoalState::GOAL_ACCEPTED).tick;
  EXPECT_EQ(done, accepted_tick + static_cast<std::uint64_t>(std::ceil(planned / kTs - 1e-9)));
  expect_within_limits(h.history);
}

TEST(Move, StartsAtRestFromTheHeldPosition) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.7, 0.6, 0.3, 0.5, 0.9, 0.1})).queued);
  // Due now: anchored at the last published tick (0), whose setpoint is the start at rest.
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACTIVE).tick, 0u);
  for (const auto& s : h.planner.setpoint()) {
    EXPECT_EQ(s.position, 0.5);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  h.tick();  // tick 1 is the first to move
  EXPECT_GT(h.last[0].position, 0.5);
  EXPECT_GT(h.last[0].velocity, 0.0);
}

TEST(Move, AllJointsFinishAtTheSameTick) {
  Harness h;
  const JointArray target{0.9, 0.45, 0.1, 0.52, 0.5, 0.2};  // joint 5 does not move
  ASSERT_TRUE(h.submit(move_to(1, target)).queued);
  const auto done = h.run_until_done(1);
  ASSERT_GE(h.history.size(), 2u);
  const auto& before = h.history[h.history.size() - 2].sp;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (i == 4) {
      EXPECT_EQ(before[i].position, 0.5);
      continue;
    }
    // Every moving joint is still short of its target one tick before completion.
    EXPECT_NE(before[i].position, target[i]) << "joint " << i + 1;
    EXPECT_GT(std::abs(before[i].velocity) + std::abs(before[i].acceleration), 0.0);
  }
  EXPECT_EQ(h.history.back().tick, done);
}

TEST(Move, OtherJointsAreTimeScaledCopiesOfTheSlowest) {
  // Joint 1 moves 0.4 m, joint 3 moves -0.2 m: x3 - x3(0) = -(1/2) (x1 - x1(0)) at every tick
  // (straight line in joint space).
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.3, 0.5, 0.5, 0.5})).queued);
  h.run_until_done(1);
  for (const auto& r : h.history) {
    EXPECT_NEAR(r.sp[2].position - 0.5, -0.5 * (r.sp[0].position - 0.5), 1e-15);
    EXPECT_NEAR(r.sp[2].velocity, -0.5 * r.sp[0].velocity, 1e-15);
  }
}

TEST(Move, TheSlowestJointSetsTheDuration) {
  // Joint 1 alone, 0.4 m with V = 0.2, A = 1, J = 10: Tj = 0.1 s, Ta = V/A + Tj = 0.3 s,
  // cruise 0.4/0.2 - 0.3 = 1.7 s, T = 2.3 s. Adding joint 3 with a shorter move leaves it.
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.3, 0.5, 0.5, 0.5})).queued);
  h.tick();
  EXPECT_NEAR(h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 2.3, 1e-12);
  // Joint 2 (V = 0.1, A = 0.5) moving 0.4 m: Tj = 0.05, Ta = 0.25, cruise 4 - 0.25 = 3.75,
  // T = 4.25 s; joint 1 moving as far is time-scaled to it.
  Harness h2;
  ASSERT_TRUE(h2.submit(move_to(1, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5})).queued);
  h2.tick();
  EXPECT_NEAR(h2.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 4.25, 1e-12);
  int slowest = 0;
  EXPECT_NEAR(h2.planner.minimum_move_duration({0.5, 0.5, 0.5, 0.5, 0.5, 0.5},
                                               {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, &slowest),
              4.25, 1e-12);
  EXPECT_EQ(slowest, 2);
}

TEST(Move, ARequestedDurationStretchesTheMotion) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}, 5.0)).queued);
  const auto done = h.run_until_done(1);
  // Anchored at tick 0, 5 s = 5000 ticks later it is there.
  EXPECT_EQ(done, 5000u);
  EXPECT_NEAR(h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 5.0, 1e-12);
  expect_within_limits(h.history);
}

TEST(Move, ANamedPoseMovesToItsPositions) {
  Harness h;
  Goal g;
  g.id = 4;
  g.kind = GoalKind::GOAL_NAMED_POSE;
  g.pose_name = "far";
  ASSERT_TRUE(h.submit(g).queued);
  ASSERT_NE(h.run_until_done(4), 0u);
  EXPECT_EQ(positions(h.last), (JointArray{0.9, 0.8, 0.7, 0.6, 0.5, 0.4}));
}

TEST(Move, AMoveToWhereTheArmIsCompletesAtOnce) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.tick();
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
}

TEST(Move, RandomGoalsNeverExceedTheLimits) {
  // Property: 60 random targets in a row, each run to completion (fixed seed).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(kPosMin, kPosMax);
  std::uniform_int_distribution<int> slow(0, 3);
  Harness h;
  for (std::uint64_t id = 1; id <= 60; ++id) {
    JointArray t{};
    for (auto& x : t) x = pos(rng);
    const double duration = slow(rng) == 0 ? 12.0 : 0.0;  // sometimes stretched
    ASSERT_TRUE(h.submit(move_to(id, t, duration)).queued);
    ASSERT_NE(h.run_until_done(id), 0u);
    ASSERT_EQ(positions(h.last), t);
  }
  expect_within_limits(h.history);
}

// ------------------------------------------------------------------ stops and interruptions

TEST(Stop, AStopDeceleratesWithinTheStopDecelerationAndHolds) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.0, 0.5, 0.5, 0.5})).queued);
  h.run(1200);  // cruising: joint 1 at vmax
  ASSERT_NEAR(h.last[0].velocity, kVmax, 1e-12);
  const std::size_t from = h.history.size();
  ASSERT_TRUE(h.submit(stop(2)).queued);
  const auto done = h.run_until_done(2);
  ASSERT_NE(done, 0u);
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_STOPPED));
  EXPECT_THAT(h.event(1, GoalState::GOAL_STOPPED).reason_view(),
              HasSubstr("interrupted by goal 2"));
  EXPECT_THAT(h.states_of(2),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  double peak_decel = 0.0;
  for (std::size_t k = from; k < h.history.size(); ++k) {
    for (int j = 0; j < kJoints; ++j) {
      peak_decel =
          std::max(peak_decel, std::abs(h.history[k].sp[static_cast<std::size_t>(j)].acceleration));
    }
    // Stays on the line: joint 3 mirrors joint 1 (D3 = -D1).
    EXPECT_NEAR(h.history[k].sp[2].position - 0.5, -(h.history[k].sp[0].position - 0.5), 1e-15);
  }
  EXPECT_LE(peak_decel, kStopDecel * (1 + 1e-12));
  // Ramping the deceleration to Ad and back at J alone sheds Ad^2 / J = 0.144 m/s < 0.2 m/s,
  // so the stop holds the full stop deceleration for a while (the mutation-proof part: the
  // bound is reached, not just respected).
  EXPECT_NEAR(peak_decel, kStopDecel, 1e-9);
  // Then it holds still.
  const JointArray rest = positions(h.last);
  h.run(500);
  EXPECT_EQ(positions(h.last), rest);
  for (const auto& s : h.last) EXPECT_EQ(s.velocity, 0.0);
  expect_within_limits(h.history, /*allow_stop_decel=*/true);
}

TEST(Stop, StopDistanceMatchesTheClosedForm) {
  // Joint 1 only, cruising at v0 = 0.2 m/s; the stop limits in joint units: Ad = 1.2, J = 10.
  // Ramps of Ad/J = 0.12 s each, a plateau of t2 = (v0 - Ad^2/J)/Ad = 0.056/1.2 s, so
  // T = 0.24 + 0.056/1.2 s and the symmetric braking covers v0 T / 2.
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(1000);
  ASSERT_NEAR(h.last[0].velocity, kVmax, 1e-12);
  const double x0 = h.last[0].position;
  ASSERT_TRUE(h.submit(stop(2)).queued);
  h.run_until_done(2);
  const double stop_time =
      2.0 * kStopDecel / kJmax + (kVmax - kStopDecel * kStopDecel / kJmax) / kStopDecel;
  const double expected_distance = kVmax * stop_time / 2.0;
  // The stop is anchored at the last published setpoint (x0).
  EXPECT_NEAR(h.last[0].position - x0, expected_distance, 1e-12);
}

TEST(Stop, AStopWhileHoldingCompletesAtOnce) {
  Harness h;
  ASSERT_TRUE(h.submit(stop(9)).queued);
  h.tick();
  EXPECT_THAT(h.states_of(9),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
}

TEST(Stop, HoldIsAControlledStopToo) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(800);
  Goal hold;
  hold.id = 2;
  hold.kind = GoalKind::GOAL_HOLD;
  ASSERT_TRUE(h.submit(hold).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  expect_within_limits(h.history, true);
  EXPECT_EQ(h.last[0].velocity, 0.0);
}

TEST(Stop, ANewGoalDuringAMotionStopsItThenRunsFromTheStop) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.9, 0.1, 0.5, 0.5, 0.5})).queued);
  h.run(700);
  const JointArray second{0.2, 0.3, 0.8, 0.6, 0.4, 0.5};
  ASSERT_TRUE(h.submit(move_to(2, second)).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_STOPPED));
  EXPECT_THAT(h.states_of(2),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  // Active only after the stop: later than accepted.
  EXPECT_GT(h.event(2, GoalState::GOAL_ACTIVE).tick, h.event(2, GoalState::GOAL_ACCEPTED).tick);
  EXPECT_EQ(positions(h.last), second);
  expect_within_limits(h.history, true);
}

TEST(Stop, RandomInterruptionsKeepEverySampleWithinLimitsAndContinuous) {
  // Property: goals of every kind arriving at random ticks, mostly in the middle of motions.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(kPosMin, kPosMax);
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> wait(1, 1500);
  std::uniform_int_distribution<int> joint(1, 6);
  std::uniform_real_distribution<double> vel(-0.1, 0.1);
  Harness h;
  for (std::uint64_t id = 1; id <= 150; ++id) {
    const int k = kind(rng);
    if (k < 6) {
      JointArray t{};
      for (auto& x : t) x = pos(rng);
      h.submit(move_to(id, t));
    } else if (k < 8) {
      const double v = vel(rng);
      h.submit(jog(id, joint(rng), v == 0.0 ? 0.05 : v));
    } else {
      h.submit(stop(id));
    }
    h.run(wait(rng));
  }
  h.submit(stop(1000));
  h.run_until_done(1000);
  expect_within_limits(h.history, true);
  // Every accepted goal ended in exactly one of completed / stopped (or is the last one).
  for (std::uint64_t id = 1; id <= 150; ++id) {
    const auto s = h.states_of(id);
    if (s.empty() || s.front() == GoalState::GOAL_REJECTED) continue;
    const auto ends = std::count_if(s.begin(), s.end(), [](GoalState x) {
      return x == GoalState::GOAL_COMPLETED || x == GoalState::GOAL_STOPPED;
    });
    EXPECT_EQ(ends, 1) << "goal " << id;
  }
}

// ------------------------------------------------------------------ jog

TEST(Jog, JogsAtTheRequestedVelocityAndStopsAtTheLimit) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, 0.15)).queued);
  h.run(2000);
  EXPECT_NEAR(h.last[2].velocity, 0.15, 1e-12);  // cruising at the jog velocity
  ASSERT_NE(h.run_until_done(1), 0u);
  EXPECT_EQ(h.last[2].position, kPosMax);
  EXPECT_EQ(h.last[2].velocity, 0.0);
  for (int j : {0, 1, 3, 4, 5}) EXPECT_EQ(h.last[static_cast<std::size_t>(j)].position, 0.5);
  expect_within_limits(h.history);
}

TEST(Jog, AJogWithADurationCoversVelocityTimesDuration) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 1, -0.1, 2.0)).queued);
  ASSERT_NE(h.run_until_done(1), 0u);
  EXPECT_NEAR(h.last[0].position, 0.5 - 0.1 * 2.0, 1e-15);
}

TEST(Jog, AJogIntoTheLimitItIsAtIsRejected) {
  Harness h({1.0, 0.5, 0.5, 0.5, 0.5, 0.5});
  const SubmitResult r = h.submit(jog(1, 1, 0.1));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason,
            "joint 1 (lift) is at its upper position limit 1 m: it cannot jog further up");
  ASSERT_TRUE(h.has(1, GoalState::GOAL_REJECTED));
  EXPECT_EQ(h.event(1, GoalState::GOAL_REJECTED).reason_view(), r.reason);
  ASSERT_TRUE(h.submit(jog(2, 1, -0.1, 1.0)).queued);  // the other way is fine
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_FALSE(h.has(2, GoalState::GOAL_REJECTED));
}

TEST(Jog, AStopEndsAJog) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 4, 0.2)).queued);
  h.run(1000);
  ASSERT_TRUE(h.submit(stop(2)).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_LT(h.last[3].position, kPosMax);
  EXPECT_EQ(h.last[3].velocity, 0.0);
  expect_within_limits(h.history, true);
}

}  // namespace
}  // namespace bolter::planner::test
