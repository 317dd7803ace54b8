// A station's deadman jog: the same timed jog renewed while it runs continues it without a stop
// (planner.hpp, jog.cpp), and one that is not renewed ends within its duration.
#include "planner_test_support.hpp"

namespace bolter::planner::test {
namespace {

// The test arm's joint 3: vmax 0.2 m/s, amax 1 m/s^2, jerk 10 m/s^3. A jog at v = 0.1 m/s
// reaches v after a jerk-limited ramp of v / a + a / j = 0.1 + 0.1 = 0.2 s.
constexpr double kV = 0.1;
constexpr double kRenewS = 0.5;  // each goal: jog for 0.5 s from where the joint is

TEST(Jog, TheSameJogRenewedWhileItRunsContinuesWithoutAStop) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, kV, kRenewS)).queued);
  h.run(200);
  // Renewed every 200 ticks, well inside the 0.5 s each renewal asks for.
  std::uint64_t renewed_at = 0;
  double x_renewed = 0.0;
  for (std::uint64_t id = 2; id <= 6; ++id) {
    ASSERT_TRUE(h.submit(jog(id, 3, kV, kRenewS)).queued);
    renewed_at = h.now;
    x_renewed = h.last[2].position;
    h.run(200);
  }
  // From the end of the ramp to the last renewal the joint cruised at exactly v: no renewal
  // slowed it down.
  for (const auto& r : h.history) {
    if (r.tick >= 250 && r.tick <= renewed_at + 100) {
      ASSERT_NEAR(r.sp[2].velocity, kV, 1e-12) << "tick " << r.tick;
    }
  }
  for (std::uint64_t id = 1; id <= 5; ++id) {
    EXPECT_EQ(h.event(id, GoalState::GOAL_STOPPED).reason_view(),
              "continued by jog goal " + std::to_string(id + 1));
    EXPECT_EQ(h.event(id + 1, GoalState::GOAL_ACCEPTED).reason_view(),
              "continues jog goal " + std::to_string(id));
    EXPECT_TRUE(h.has(id + 1, GoalState::GOAL_ACTIVE));
  }
  ASSERT_NE(h.run_until_done(6), 0u);
  EXPECT_TRUE(h.has(6, GoalState::GOAL_COMPLETED));
  // The last renewal asked for v * 0.5 s more from where the joint was when it came.
  EXPECT_NEAR(h.last[2].position, x_renewed + kV * kRenewS, 1e-12);
  EXPECT_EQ(h.last[2].velocity, 0.0);
  expect_within_limits(h.history);
}

// Not renewed, a timed jog is a rest-to-rest profile over v D: with the jerk-limited ramps it
// takes D + v / a + a / j = 0.5 + 0.1 + 0.1 = 0.7 s, so a station that goes silent has its
// joint at rest 0.7 s after its last jog at the latest.
TEST(Jog, AJogThatIsNotRenewedEndsWithinItsDuration) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, kV, kRenewS)).queued);
  const std::uint64_t done = h.run_until_done(1);
  EXPECT_NEAR(static_cast<double>(done) * kTs, kRenewS + kV / kAmax + kAmax / kJmax, 2 * kTs);
  EXPECT_NEAR(h.last[2].position, 0.5 + kV * kRenewS, 1e-12);
}

TEST(Jog, AJogTheOtherWayStopsTheRunningOneFirst) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, kV, kRenewS)).queued);
  h.run(300);
  ASSERT_TRUE(h.submit(jog(2, 3, -kV, kRenewS)).queued);
  EXPECT_EQ(h.event(1, GoalState::GOAL_STOPPED).reason_view(), "interrupted by goal 2");
  ASSERT_NE(h.run_until_done(2), 0u);
  expect_within_limits(h.history, true);
}

// A renewal continues a jog only while the jog so far is also the start of the longer one (its
// ramp or cruise). A jog of 5 mm, too short to reach v (it would take v^2 / a = 10 mm to
// ramp up and down), is a pure jerk profile of 4 (d / 2j)^(1/3) = 0.252 s that brakes from
// its midpoint on: renewed at 0.15 s, it is stopped first.
TEST(Jog, ARenewalOfAJogThatIsAlreadyBrakingStopsItFirst) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, kV, 0.05)).queued);
  h.run(10);
  ASSERT_GT(h.last[2].acceleration, 0.0);
  h.run(140);
  ASSERT_LT(h.last[2].acceleration, 0.0);  // braking
  ASSERT_GT(h.last[2].velocity, 0.0);      // not at rest yet
  ASSERT_TRUE(h.submit(jog(2, 3, kV, kRenewS)).queued);
  EXPECT_EQ(h.event(1, GoalState::GOAL_STOPPED).reason_view(), "interrupted by goal 2");
  ASSERT_NE(h.run_until_done(2), 0u);
  expect_within_limits(h.history, true);
}

}  // namespace
}  // namespace bolter::planner::test
