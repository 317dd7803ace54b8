#pragma once
// Geometries for the tests. The hand geometry has round dimensions so that poses follow from the
// triangle law and the link lengths by hand:
//   swing pivot (0, 0, 1), lift pivot (0.5, 0, 0) from it, boom 2.0 m, bit (0, 0, 0.5) in the
//   feed frame; every triangle a = 0.6, b = 0.8, closed length 0.5 m, stroke 0.8 m, so at a rod
//   extension of 0.5 m the pin length is 1.0 m and the triangle is the 3-4-5 right triangle
//   (gamma = 90 deg). References at 0.5 m: lift 30 deg, swing 0, tilt 30 deg, feed swing 0.
#include <string>

#include "bolter/kinematics/boom.hpp"

namespace bolter::kinematics::test {

std::string hand_geometry_yaml();
Geometry hand_geometry();
Limits hand_limits();  // [0.02, 0.78] m for every joint
Boom hand_boom();

// The shipped geometry with the limits of the shipped joints.yaml.
Boom shipped_boom();
std::string params_dir();

// Replaces the first occurrence of `from` in `text` (the test fails when there is none).
std::string replace(std::string text, const std::string& from, const std::string& to);

}  // namespace bolter::kinematics::test
