#pragma once
// The kinematic chain in joint coordinates q (revolute joints: angle, rad; prismatic: rod
// extension, m): the bit position, the feed direction and their derivatives by q.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "bolter/kinematics/geometry.hpp"

namespace bolter::kinematics::detail {

using Coordinates = std::array<double, kJointCount>;

struct ChainPose {
  Eigen::Vector3d position;
  Eigen::Vector3d direction;
  Eigen::Vector3d lift_pivot;  // the chain's points before the bit, machine frame
  Eigen::Vector3d boom_tip;
  Eigen::Matrix<double, 6, kJointCount> jacobian;  // rows: position, direction; columns: q
};

void chain(const Geometry& g, const Coordinates& q, ChainPose& out);

}  // namespace bolter::kinematics::detail
