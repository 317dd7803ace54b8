#include "test_geometry.hpp"

#include <gtest/gtest.h>

namespace bolter::kinematics::test {

std::string hand_geometry_yaml() {
  const std::string tri =
      "{base_arm_m: 0.6, rod_arm_m: 0.8, closed_length_m: 0.5, stroke_m: 0.8, direction: 1, ";
  return "version: 1\n"
         "description: hand-computable test geometry\n"
         "base: {swing_pivot_m: [0, 0, 1], lift_pivot_m: [0.5, 0, 0]}\n"
         "boom: {length_m: 2.0}\n"
         "feed: {bit_offset_m: [0, 0, 0.5], positioning_extension_m: 0.3}\n"
         "joints:\n"
         "  boom_lift: " +
         tri + "reference: {extension_m: 0.5, angle_deg: 30}}\n  boom_swing: " + tri +
         "reference: {extension_m: 0.5, angle_deg: 0}}\n"
         "  boom_extend: {stroke_m: 0.8}\n  drill_tilt: " +
         tri + "reference: {extension_m: 0.5, angle_deg: 30}}\n  drill_swing: " + tri +
         "reference: {extension_m: 0.5, angle_deg: 0}}\n"
         "  drill_feed: {stroke_m: 0.8}\n";
}

Geometry hand_geometry() { return parse_geometry(hand_geometry_yaml(), "hand.yaml"); }

Limits hand_limits() {
  Limits l{};
  l.fill({0.02, 0.78});
  return l;
}

Boom hand_boom() { return Boom(hand_geometry(), hand_limits()); }

std::string params_dir() { return BOLTER_PARAMS_DIR; }

Boom shipped_boom() {
  return Boom(load_geometry(params_dir() + "/boom-geometry.yaml"),
              load_joint_limits(params_dir() + "/joints.yaml"));
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace bolter::kinematics::test
