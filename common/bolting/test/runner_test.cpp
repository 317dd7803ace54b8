// The hole-by-hole runner: per hole drill-at the standoff point, the operator's confirmation,
// approach and retract by standoff + depth (plan.hpp); the positioning error taken from the
// planner's completed status; a goal that does not complete ends the run.
#include "bolter/bolting/runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bolter::bolting {
namespace {

using ::testing::HasSubstr;

Plan two_holes() {
  return parse_plan(R"(version: 1
boom: right
roadway: {width_m: 5.0, height_m: 3.5}
machine: {along_m: 0.0, across_m: 0.0, heading_deg: 0.0}
drilling: {standoff_m: 0.1, depth_m: 0.4}
holes:
  - {along_m: 2.4, across_m: -1.0}
  - {along_m: 2.4, across_m: -1.6}
)",
                    "p.yaml");
}

TEST(PlanRunner, DrillsEachHoleAfterTheOperatorsConfirmation) {
  PlanRunner r(two_holes());
  for (int hole = 0; hole < 2; ++hole) {
    ASSERT_EQ(r.phase(), PlanRunner::Phase::kSend);
    // The standoff: 0.1 m below the collar (z 3.5) along the vertical axis.
    EXPECT_EQ(goals::format(r.goal()),
              hole == 0 ? "drill-at 2.4 -1 3.4 0 0 1" : "drill-at 2.4 -1.6 3.4 0 0 1");
    EXPECT_FALSE(r.confirm());  // nothing to confirm while positioning
    r.sent();
    EXPECT_EQ(r.phase(), PlanRunner::Phase::kWaitGoal);
    r.finished(true, "bit error 0.250 mm 0.0100 deg");
    EXPECT_EQ(r.phase(), PlanRunner::Phase::kWaitConfirm);
    EXPECT_THAT(r.describe(), HasSubstr("confirm to drill"));
    EXPECT_TRUE(r.confirm());
    EXPECT_EQ(goals::format(r.goal()), "approach 0.5");  // standoff + depth
    r.sent();
    r.finished(true, "");
    EXPECT_EQ(goals::format(r.goal()), "retract 0.5");
    r.sent();
    r.finished(true, "");
  }
  EXPECT_EQ(r.phase(), PlanRunner::Phase::kDone);
  ASSERT_EQ(r.results().size(), 2u);
  EXPECT_DOUBLE_EQ(r.results()[1].bit_error_mm, 0.25);
  EXPECT_DOUBLE_EQ(r.results()[1].angle_error_deg, 0.01);
}

TEST(PlanRunner, ARejectedGoalEndsTheRunWithItsReason) {
  PlanRunner r(two_holes());
  r.sent();
  r.finished(false, "drill-at 2.4 -1 3.4: unreachable (too far)");
  EXPECT_EQ(r.phase(), PlanRunner::Phase::kFailed);
  EXPECT_THAT(r.describe(), HasSubstr("hole 1/2"));
  EXPECT_THAT(r.failure(), HasSubstr("unreachable (too far)"));
}

TEST(BitError, IsReadFromThePlannersReason) {
  auto e = parse_bit_error("bit error 1.234 mm 0.0560 deg");
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->first, 1.234);
  EXPECT_DOUBLE_EQ(e->second, 0.056);
  EXPECT_FALSE(parse_bit_error("straight line"));
}

}  // namespace
}  // namespace bolter::bolting
