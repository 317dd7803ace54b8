// Geometry files: the shipped one loads and fits joints.yaml; bad files are refused with a
// message naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "bolter/kinematics/boom.hpp"
#include "bolter/testing/temp_dir.hpp"
#include "test_geometry.hpp"

namespace bk = bolter::kinematics;
using bk::test::hand_geometry_yaml;
using bk::test::replace;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Writes `text` to a real file and expects load_geometry to refuse it naming the file and `key`.
void expect_refused(const std::string& text, const std::string& key, const std::string& what) {
  // One directory per check, removed with it.
  const bolter::testing::TempDir dir("bad-geometry");
  const std::string path = dir.write("geometry.yaml", text).string();
  try {
    (void)bk::load_geometry(path);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const bk::GeometryError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

}  // namespace

TEST(GeometryFile, HandGeometryReadsEveryValue) {
  const bk::Geometry g = bk::test::hand_geometry();
  EXPECT_EQ(g.swing_pivot_m, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(g.lift_pivot_m, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(g.boom_length_m, 2.0);
  EXPECT_EQ(g.bit_offset_m, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(g.positioning_feed_extension_m, 0.3);
  const bk::CylinderTriangle& lift = g.joints[bk::kBoomLift];
  EXPECT_EQ(lift.base_arm_m, 0.6);
  EXPECT_EQ(lift.rod_arm_m, 0.8);
  EXPECT_EQ(lift.closed_length_m, 0.5);
  EXPECT_EQ(lift.stroke_m, 0.8);
  EXPECT_EQ(lift.direction, 1.0);
  EXPECT_EQ(lift.reference_extension_m, 0.5);
  EXPECT_NEAR(lift.reference_angle_rad, 30.0 * kDeg, 1e-15);
  EXPECT_EQ(g.joints[bk::kBoomExtend].stroke_m, 0.8);
  EXPECT_EQ(g.joints[bk::kDrillFeed].stroke_m, 0.8);
}

TEST(GeometryFile, ShippedGeometryFitsTheShippedJointLimits) {
  const bk::Limits l = bk::load_joint_limits(bk::test::params_dir() + "/joints.yaml");
  for (const bk::RodLimits& r : l) {  // joints.yaml: 20 mm clear of both ends of 1.1 m
    EXPECT_EQ(r.min_m, 0.02);
    EXPECT_EQ(r.max_m, 1.08);
  }
  const bk::Boom boom = bk::test::shipped_boom();
  EXPECT_EQ(boom.geometry().boom_length_m, 1.6);
  for (int i = 0; i < bk::kJointCount; ++i) EXPECT_EQ(boom.geometry().joints[i].stroke_m, 1.1);
}

TEST(GeometryFile, ShippedDrillPoseHoldsTheFeedVerticalBelowTheRoof) {
  const bk::Boom boom = bk::test::shipped_boom();
  // joints.yaml's drill pose [0.80, 0.55, 0.90, 0.40, 0.55, 0.30]. Lift: L = 1.45 + 0.80 = 2.25,
  // gamma = acos((1.7^2 + 1.5^2 - 2.25^2) / (2 1.7 1.5)) = acos(0.01520) = 89.129 deg; at the
  // reference L = 1.47, gamma = acos(0.58408) = 54.258 deg; lift = -5 + 34.871 = 29.871 deg.
  // The tilt is 29.87 deg at 0.40 (its reference): the feed pitch is 0.001 deg from vertical.
  // Swing and feed swing are at their zero references (0.55): no sideways component, so y is the
  // swing pivot's -1.0 exactly.
  const bk::ToolPose p = boom.forward({0.80, 0.55, 0.90, 0.40, 0.55, 0.30});
  EXPECT_LT(std::acos(p.direction.z()), 0.01 * kDeg);
  EXPECT_NEAR(p.position_m.y(), -1.0, 1e-12);
  // z = 1.2 + 0.15 + (1.6 + 0.9) sin(29.871 deg) + (0.3 + 0.3) = 3.1952: under the 3.5 m roof.
  EXPECT_NEAR(p.position_m.z(), 1.35 + 2.5 * std::sin(29.8714 * kDeg) + 0.6, 2e-5);
  EXPECT_LT(p.position_m.z(), 3.5);
}

TEST(GeometryFile, RefusesAMissingKey) {
  expect_refused(replace(hand_geometry_yaml(), "boom: {length_m: 2.0}\n", ""), "boom", "missing");
  expect_refused(replace(hand_geometry_yaml(), "rod_arm_m: 0.8, ", ""),
                 "joints.boom_lift.rod_arm_m", "missing");
  expect_refused(replace(hand_geometry_yaml(), "  drill_feed: {stroke_m: 0.8}\n", ""),
                 "joints.drill_feed", "missing");
}

TEST(GeometryFile, RefusesNaNAndNonNumbers) {
  expect_refused(replace(hand_geometry_yaml(), "length_m: 2.0", "length_m: .nan"), "boom.length_m",
                 "finite");
  expect_refused(
      replace(hand_geometry_yaml(), "swing_pivot_m: [0, 0, 1]", "swing_pivot_m: [0, .inf, 1]"),
      "base.swing_pivot_m[1]", "finite");
  expect_refused(replace(hand_geometry_yaml(), "length_m: 2.0", "length_m: two"), "boom.length_m",
                 "number");
  expect_refused(
      replace(hand_geometry_yaml(), "lift_pivot_m: [0.5, 0, 0]", "lift_pivot_m: [0.5, 0]"),
      "base.lift_pivot_m", "three numbers");
}

TEST(GeometryFile, RefusesNegativeAndZeroLengths) {
  expect_refused(replace(hand_geometry_yaml(), "rod_arm_m: 0.8", "rod_arm_m: -0.8"),
                 "joints.boom_lift.rod_arm_m", "positive");
  expect_refused(replace(hand_geometry_yaml(), "length_m: 2.0", "length_m: 0"), "boom.length_m",
                 "positive");
  expect_refused(
      replace(hand_geometry_yaml(), "boom_extend: {stroke_m: 0.8}", "boom_extend: {stroke_m: -1}"),
      "joints.boom_extend.stroke_m", "positive");
}

TEST(GeometryFile, RefusesATriangleThatCannotClose) {
  // a + b = 0.5 + 0.8 = 1.3 = the pin length at full stroke (0.5 + 0.8): a flat triangle.
  expect_refused(replace(hand_geometry_yaml(), "base_arm_m: 0.6", "base_arm_m: 0.5"),
                 "joints.boom_lift", "cannot close");
  // |a - b| = |0.2 - 0.8| = 0.6 > the closed length 0.5.
  expect_refused(replace(hand_geometry_yaml(), "base_arm_m: 0.6", "base_arm_m: 0.2"),
                 "joints.boom_lift", "cannot close");
}

TEST(GeometryFile, RefusesUnknownKeys) {
  expect_refused(
      replace(hand_geometry_yaml(), "boom: {length_m: 2.0}", "boom: {length_m: 2.0, lenght_m: 2}"),
      "boom.lenght_m", "unknown key");
  expect_refused(replace(hand_geometry_yaml(), "boom_extend:", "boom_telescope:"),
                 "joints.boom_telescope", "unknown key");
  expect_refused(hand_geometry_yaml() + "tool: {}\n", "tool", "unknown key");
  // A prismatic joint has no triangle.
  expect_refused(replace(hand_geometry_yaml(), "boom_extend: {stroke_m: 0.8}",
                         "boom_extend: {stroke_m: 0.8, base_arm_m: 1}"),
                 "joints.boom_extend.base_arm_m", "unknown key");
}

TEST(GeometryFile, RefusesOutOfRangeSettings) {
  expect_refused(replace(hand_geometry_yaml(), "direction: 1", "direction: 2"),
                 "joints.boom_lift.direction", "1 or -1");
  expect_refused(replace(hand_geometry_yaml(), "extension_m: 0.5", "extension_m: 0.9"),
                 "joints.boom_lift.reference.extension_m", "stroke");
  expect_refused(
      replace(hand_geometry_yaml(), "positioning_extension_m: 0.3", "positioning_extension_m: 0.9"),
      "feed.positioning_extension_m", "stroke");
  expect_refused(replace(hand_geometry_yaml(), "version: 1", "version: 2"), "version", "must be 1");
}

TEST(GeometryFile, RefusesMalformedAndUnreadableFiles) {
  expect_refused("boom: [1, 2\n", "", "malformed YAML");
  expect_refused("- 1\n- 2\n", "", "mapping");
  const std::string missing = testing::TempDir() + "no-such-geometry.yaml";
  try {
    (void)bk::load_geometry(missing);
    ADD_FAILURE();
  } catch (const bk::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(GeometryFile, BoomRefusesLimitsOutsideTheStroke) {
  bk::Limits l = bk::test::hand_limits();
  l[bk::kDrillTilt] = {0.02, 0.85};  // the stroke is 0.8
  try {
    bk::Boom b(bk::test::hand_geometry(), l);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drill_tilt"), std::string::npos) << e.what();
  }
  l[bk::kDrillTilt] = {0.5, 0.4};  // min > max
  EXPECT_THROW(bk::Boom(bk::test::hand_geometry(), l), std::invalid_argument);
}

TEST(GeometryFile, JointLimitsRefuseAJointsFileWithOtherNames) {
  std::ifstream in(bk::test::params_dir() + "/joints.yaml");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = replace(buffer.str(), "name: boom_swing", "name: boom_slew");
  const bolter::testing::TempDir dir("joints-renamed");
  const std::string path = dir.write("joints.yaml", text).string();
  try {
    (void)bk::load_joint_limits(path);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("boom_slew"), std::string::npos) << msg;
    EXPECT_NE(msg.find("boom_swing"), std::string::npos) << msg;
  }
}

TEST(GeometryFile, WithoutBoomsTheMachineHasTheRightBoomAndItsMirrorImage) {
  const bk::Geometry g = bk::test::hand_geometry();
  ASSERT_EQ(g.booms.size(), 2u);
  EXPECT_EQ(g.booms[0].name, "right");
  EXPECT_FALSE(g.booms[0].mirror);
  EXPECT_EQ(g.booms[1].name, "left");
  EXPECT_TRUE(g.booms[1].mirror);
  EXPECT_FALSE(g.booms[0].swing_pivot_m || g.booms[1].swing_pivot_m);
}

TEST(GeometryFile, BoomsAreReadInTheirOrderWithTheirPlacements) {
  const bk::Geometry g = bk::parse_geometry(
      hand_geometry_yaml() +
          "booms:\n  front: ~\n  rear: {mirror: true, swing_pivot_m: [-0.5, 1.25, 1.0]}\n"
          "  spare: {mirror: false}\n",
      "machine.yaml");
  ASSERT_EQ(g.booms.size(), 3u);
  EXPECT_EQ(g.booms[0].name, "front");
  EXPECT_FALSE(g.booms[0].mirror);
  EXPECT_EQ(g.booms[1].name, "rear");
  EXPECT_TRUE(g.booms[1].mirror);
  ASSERT_TRUE(g.booms[1].swing_pivot_m);
  EXPECT_EQ(*g.booms[1].swing_pivot_m, Eigen::Vector3d(-0.5, 1.25, 1.0));
  EXPECT_EQ(g.booms[2].name, "spare");
  EXPECT_FALSE(g.booms[2].mirror);
}

TEST(GeometryFile, RefusesBadBooms) {
  const std::string y = hand_geometry_yaml();
  expect_refused(y + "booms: {}\n", "booms", "at least one boom");
  expect_refused(y + "booms: [right, left]\n", "booms", "mapping");
  expect_refused(y + "booms: {Right: {}}\n", "booms", "not a boom's name");
  expect_refused(y + "booms: {right: {}, right: {mirror: true}}\n", "booms.right", "twice");
  expect_refused(y + "booms: {left: {mirror: yes}}\n", "booms.left.mirror", "true or false");
  expect_refused(y + "booms: {left: {mirrored: true}}\n", "booms.left.mirrored", "unknown key");
  expect_refused(y + "booms: {left: {swing_pivot_m: [0, 1]}}\n", "booms.left.swing_pivot_m",
                 "three numbers");
  expect_refused(y + "booms: {left: {swing_pivot_m: [0, .nan, 1]}}\n",
                 "booms.left.swing_pivot_m[1]", "finite");
}
