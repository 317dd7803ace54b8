// The planned path ahead (Planner::planned_at): for every later tick, exactly what step()
// outputs then when nothing new arrives, checked by stepping a copy of the planner; for a move,
// a move interrupted by another (its stop, then the new motion), a timed jog, rest, and a
// tool-space straight line on the shipped boom.
#include <gtest/gtest.h>

#include "bolter/planner/planner.hpp"
#include "planner_test_support.hpp"

namespace bolter::planner {
namespace {

namespace bk = bolter::kinematics;
using test::Harness;

// planned_at(k) of `p` as it is now, against the setpoints of a copy stepped to k, up to 200
// ticks beyond the planned end (at rest there).
void expect_path_is_the_future_setpoints(const Planner& p) {
  Planner copy = p;
  const std::uint64_t end = p.planned_end_tick();
  ASSERT_GE(end, p.last_tick());
  for (std::uint64_t k = p.last_tick() + 1; k <= end + 200; ++k) {
    const JointArray planned = p.planned_at(k);
    const ArmSetpoint& sp = copy.step(k);
    for (std::size_t j = 0; j < planned.size(); ++j)
      ASSERT_NEAR(planned[j], sp[j].position, 1e-12) << "tick " << k << " joint " << j + 1;
  }
  // And at rest from the end on.
  const JointArray rest = p.planned_at(end);
  for (std::size_t j = 0; j < rest.size(); ++j)
    EXPECT_NEAR(p.planned_at(end + 5000)[j], rest[j], 1e-12);
}

TEST(PlannedPath, IsTheMovesFutureSetpoints) {
  Harness h;
  h.submit(test::move_to(1, {0.9, 0.1, 0.5, 0.7, 0.2, 0.6}));
  h.run(300);  // mid-motion
  expect_path_is_the_future_setpoints(h.planner);
  EXPECT_GT(h.planner.planned_end_tick(), h.planner.last_tick());
}

TEST(PlannedPath, FollowsTheStopOfAnInterruptedMoveIntoTheNextOne) {
  Harness h;
  h.submit(test::move_to(1, {0.9, 0.9, 0.9, 0.9, 0.9, 0.9}));
  h.run(400);
  h.submit(test::move_to(2, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}));
  h.run(3);  // the stop of goal 1 runs; goal 2 starts when it ends
  ASSERT_EQ(h.planner.mode(), PlannerMode::kStopping);
  expect_path_is_the_future_setpoints(h.planner);
  // It ends at goal 2's target.
  const JointArray end = h.planner.planned_at(h.planner.planned_end_tick());
  EXPECT_NEAR(end[5], 0.6, 1e-12);
}

TEST(PlannedPath, IsATimedJogAndItsEnd) {
  Harness h;
  h.submit(test::jog(1, 3, 0.05, 0.8));
  h.run(100);
  expect_path_is_the_future_setpoints(h.planner);
}

TEST(PlannedPath, AtRestIsTheHold) {
  Harness h({0.2, 0.3, 0.4, 0.5, 0.6, 0.7});
  h.run(10);
  EXPECT_EQ(h.planner.planned_end_tick(), h.planner.last_tick());
  EXPECT_EQ(h.planner.planned_at(h.planner.last_tick() + 1000)[3], 0.5);
  expect_path_is_the_future_setpoints(h.planner);
}

TEST(PlannedPath, IsTheToolPathOfADrillAtGoal) {
  const std::string dir = BOLTER_PARAMS_DIR;
  const config::Params params = config::load_params(dir + "/joints.yaml");
  const bk::Boom boom(bk::load_geometry(dir + "/boom-geometry.yaml"),
                      bk::load_joint_limits(dir + "/joints.yaml"));
  Planner p(params, boom);
  // Two standoff points of deploy/plans/roof-3x3.yaml (tool_goals_test.cpp: a straight line).
  const bk::IkResult from = boom.inverse({1.95, -1.25, 3.0}, {0, 0, 1});
  ASSERT_EQ(from.status, bk::IkStatus::kOk) << from.reason;
  p.initialize(0, from.extensions);
  Goal g;
  g.id = 1;
  g.kind = GoalKind::GOAL_TOOL_POSE;
  g.tool_position = {2.65, -0.5, 3.0};
  g.tool_direction = {0, 0, 1};
  p.submit(g);
  for (std::uint64_t k = 1; k <= 500; ++k) p.step(k);
  ASSERT_EQ(p.mode(), PlannerMode::kMoving);
  expect_path_is_the_future_setpoints(p);
}

}  // namespace
}  // namespace bolter::planner
