// Bolting plan files: the example plan's holes in the machine frame (computed by hand from the
// file's numbers and the frame transform of plan.hpp), strict validation naming the line, and
// the IK check that refuses a hole outside the workspace naming its line.
#include "bolter/bolting/plan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bolter/kinematics/clearance.hpp>
#include <cmath>
#include <numbers>

namespace bolter::bolting {
namespace {

using ::testing::HasSubstr;
const std::string kSource = BOLTER_SOURCE_DIR;
constexpr double kDeg = std::numbers::pi / 180.0;

kinematics::Boom shipped_boom() {
  return kinematics::Boom(kinematics::load_geometry(kSource + "/deploy/params/boom-geometry.yaml"),
                          kinematics::load_joint_limits(kSource + "/deploy/params/joints.yaml"));
}

std::string error_of(const std::string& text) {
  try {
    parse_plan(text, "p.yaml");
  } catch (const PlanError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

const std::string kHead = R"(version: 1
boom: right
roadway: {width_m: 5.0, height_m: 3.5}
machine: {along_m: 0.0, across_m: 0.0, heading_deg: 0.0}
drilling: {standoff_m: 0.1, depth_m: 0.4}
)";

TEST(PlanFile, TheExamplePlanIsThreeRowsOfThreeHolesOnTheRoof) {
  const Plan p = load_plan(kSource + "/deploy/plans/roof-3x3.yaml");
  ASSERT_EQ(p.holes.size(), 9u);
  EXPECT_EQ(p.boom, "right");
  EXPECT_DOUBLE_EQ(p.feed_travel_m(), 0.9);
  // The file: rows at 1.95 + 0.35 i, holes at -2.0 + 0.75 j, roof at 3.5; the machine sits at the
  // roadway's origin square to it, so the machine frame is the roadway frame.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Hole& h = p.holes[static_cast<std::size_t>(3 * i + j)];
      EXPECT_EQ(h.label, "row " + std::to_string(i + 1) + " hole " + std::to_string(j + 1));
      EXPECT_NEAR(h.collar_m.x(), 1.95 + 0.35 * i, 1e-12);
      EXPECT_NEAR(h.collar_m.y(), -2.0 + 0.75 * j, 1e-12);
      EXPECT_NEAR(h.collar_m.z(), 3.5, 1e-12);
      // The rib hole (j = 0) is 75 deg to the roof leaning to the right rib (-y): 15 deg off
      // vertical, d = (0, -sin 15, cos 15); the others are vertical.
      const double lean = j == 0 ? 15.0 * kDeg : 0.0;
      EXPECT_EQ(h.rib_hole, j == 0);
      EXPECT_NEAR(h.direction_m.y(), -std::sin(lean), 1e-12);
      EXPECT_NEAR(h.direction_m.z(), std::cos(lean), 1e-12);
      // Standoff: 0.5 m back down the axis from the collar.
      EXPECT_NEAR((h.collar_m - h.standoff_m).norm(), 0.5, 1e-12);
      EXPECT_NEAR((h.collar_m - h.standoff_m).dot(h.direction_m), 0.5, 1e-12);
    }
  }
}

TEST(PlanFile, MapsRoadwayCoordinatesIntoTheMachineFrame) {
  // Machine at along 1, across 0.2, turned 10 deg left: p_M = Rz(-10 deg) (p_R - (1, 0.2, 0)).
  // Hole at (3, -1): p_R - o = (2, -1.2); Rz(-a) (x, y) = (x cos a + y sin a, -x sin a + y cos a).
  const Plan p = parse_plan(R"(version: 1
boom: right
roadway: {width_m: 5.0, height_m: 3.5}
machine: {along_m: 1.0, across_m: 0.2, heading_deg: 10}
drilling: {standoff_m: 0.0, depth_m: 0.4}
holes:
  - {along_m: 3.0, across_m: -1.0, angle_to_roof_deg: 80, towards: face}
)",
                            "p.yaml");
  ASSERT_EQ(p.holes.size(), 1u);
  const double a = 10 * kDeg;
  const Hole& h = p.holes[0];
  EXPECT_NEAR(h.collar_m.x(), 2 * std::cos(a) - 1.2 * std::sin(a), 1e-12);
  EXPECT_NEAR(h.collar_m.y(), -2 * std::sin(a) - 1.2 * std::cos(a), 1e-12);
  EXPECT_NEAR(h.collar_m.z(), 3.5, 1e-12);
  // 80 deg to the roof towards the face: d_R = (sin 10, 0, cos 10); d_M = Rz(-10 deg) d_R =
  // (sin 10 cos 10, -sin 10 sin 10, cos 10).
  EXPECT_NEAR(h.direction_m.x(), std::sin(a) * std::cos(a), 1e-12);
  EXPECT_NEAR(h.direction_m.y(), -std::sin(a) * std::sin(a), 1e-12);
  EXPECT_NEAR(h.direction_m.z(), std::cos(a), 1e-12);
  EXPECT_EQ(h.line, 7);
}

TEST(PlanFile, MalformedLinesAreRefusedNamingTheLine) {
  EXPECT_EQ(error_of(kHead + "holes:\n  - {along_m: 2.0, across_m: -1.0, depth: 3}\n"),
            "p.yaml:7: holes[0]: unknown key 'depth' (known here: across_m, along_m, "
            "angle_to_roof_deg, towards)");
  EXPECT_EQ(error_of(kHead + "holes:\n  - {along_m: 2.0, across_m: -one}\n"),
            "p.yaml:7: holes[0].across_m: must be a number (got '-one')");
  EXPECT_EQ(error_of(kHead + "holes:\n  - {along_m: 2.0}\n"),
            "p.yaml:7: holes[0].across_m: missing");
  EXPECT_EQ(
      error_of(kHead + "holes:\n  - {along_m: 2.0, across_m: -2.6}\n"),
      "p.yaml:7: hole 1: the collar -2.6 m across is not inside the roadway (ribs at +-2.5 m)");
  EXPECT_EQ(error_of(kHead + "holes:\n  - {along_m: 2.0, across_m: -1, angle_to_roof_deg: 80}\n"),
            "p.yaml:7: holes[0]: a hole at 80 deg to the roof needs 'towards' (right_rib, "
            "left_rib, face, outby)");
  EXPECT_EQ(error_of(kHead + "holes:\n  - {along_m: .nan, across_m: -1}\n"),
            "p.yaml:7: holes[0].along_m: must be finite");
  EXPECT_EQ(error_of(kHead), "p.yaml:1: plan: no holes (give a pattern, a holes list or both)");
  EXPECT_THAT(error_of("version: 1\nboom: middle\n"),
              HasSubstr("p.yaml:2: plan.boom: 'middle' is not one of left, right"));
  EXPECT_THAT(error_of(kHead + "holes: [\n"), HasSubstr("p.yaml:"));
  EXPECT_THAT(error_of(kHead + "pattern:\n  rows: {count: 2.5, first_along_m: 2, spacing_m: 1}\n"),
              HasSubstr("p.yaml:7: pattern.rows.count: must be a whole number"));
}

TEST(PlanCheck, TheExamplePlanIsInsideTheWorkspace) {
  const kinematics::Boom boom = shipped_boom();
  const Plan p = load_plan(kSource + "/deploy/plans/roof-3x3.yaml");
  const auto rods = check(p, boom);
  ASSERT_EQ(rods.size(), p.holes.size());
  // Each solution puts the bit on the standoff point with the feed along the hole (FK).
  for (std::size_t i = 0; i < rods.size(); ++i) {
    const kinematics::ToolPose at = boom.forward(rods[i]);
    EXPECT_LT((at.position_m - p.holes[i].standoff_m).norm(), 1e-6) << i;
    EXPECT_LT((at.direction - p.holes[i].direction_m).norm(), 1e-6) << i;
  }
}

TEST(PlanCheck, TheLeftBoomsPlanIsTheRightOnesMirrorImageAndInsideTheMirroredBoomsWorkspace) {
  // roof-3x3-left.yaml is roof-3x3.yaml reflected in the roadway's centreline (the machine on
  // it, heading 0): hole by hole, the same collar and axis with y negated.
  const Plan right = load_plan(kSource + "/deploy/plans/roof-3x3.yaml");
  const Plan left = load_plan(kSource + "/deploy/plans/roof-3x3-left.yaml");
  EXPECT_EQ(left.boom, "left");
  ASSERT_EQ(left.holes.size(), right.holes.size());
  const Eigen::Vector3d flip(1.0, -1.0, 1.0);
  for (std::size_t i = 0; i < left.holes.size(); ++i) {
    EXPECT_LT((left.holes[i].collar_m - right.holes[i].collar_m.cwiseProduct(flip)).norm(), 1e-12)
        << i;
    EXPECT_LT((left.holes[i].direction_m - right.holes[i].direction_m.cwiseProduct(flip)).norm(),
              1e-12)
        << i;
    EXPECT_EQ(left.holes[i].rib_hole, right.holes[i].rib_hole) << i;
  }
  // The left boom: the shipped geometry file's left boom is its right one's mirror image.
  const kinematics::Boom right_boom = shipped_boom();
  const kinematics::Boom left_boom(kinematics::mirrored(right_boom.geometry()),
                                   right_boom.limits());
  const auto rods = check(left, left_boom);
  ASSERT_EQ(rods.size(), left.holes.size());
  for (std::size_t i = 0; i < rods.size(); ++i)
    EXPECT_LT((left_boom.forward(rods[i]).position_m - left.holes[i].standoff_m).norm(), 1e-6) << i;
  // Not inside the right boom's: its first hole is across the machine.
  EXPECT_THROW(check(left, right_boom), PlanError);
}

TEST(PlanCheck, AHoleOutsideTheWorkspaceIsRefusedNamingItsLine) {
  const kinematics::Boom boom = shipped_boom();
  // Line 8: 6 m ahead of the machine, beyond the boom's reach (x <= 3.2 m, kinematics README).
  const Plan p = parse_plan(kHead +
                                "holes:\n  - {along_m: 2.4, across_m: -1.0}\n"
                                "  - {along_m: 6.0, across_m: -1.0}\n",
                            "p.yaml");
  try {
    check(p, boom);
    FAIL() << "accepted";
  } catch (const PlanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.yaml:8: hole 2 (hole 2) is outside the workspace"));
    EXPECT_THAT(e.what(), HasSubstr("unreachable"));
  }
}

TEST(PlanCheck, AFeedTravelBeyondTheFeedsStrokeIsRefused) {
  const kinematics::Boom boom = shipped_boom();
  // joints.yaml: drill_feed 0.02 ... 1.08 m; standoff 0.1 + depth 1.0 = 1.1 m > 1.06 m.
  const Plan p = parse_plan(R"(version: 1
boom: right
roadway: {width_m: 5.0, height_m: 3.5}
machine: {along_m: 0.0, across_m: 0.0, heading_deg: 0.0}
drilling: {standoff_m: 0.1, depth_m: 1.0}
holes:
  - {along_m: 2.4, across_m: -1.0}
)",
                            "p.yaml");
  EXPECT_THROW(
      {
        try {
          check(p, boom);
        } catch (const PlanError& e) {
          EXPECT_THAT(e.what(),
                      HasSubstr("p.yaml:7: hole 1 (hole 1): the feed would travel 1.1 m"));
          throw;
        }
      },
      PlanError);
}

}  // namespace
}  // namespace bolter::bolting
