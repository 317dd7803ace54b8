#pragma once
// Tool-space paths for the planner (no DDS): the drill bit on a straight line in the machine
// frame, solved through the inverse kinematics on a grid of the path parameter u in [0, 1].
//
// The line from the bit's pose (p0, d0) at the start rods q0 to the target (p1, d1):
//   p(u) = p0 + u (p1 - p0),   d(u) = d0 rotated towards d1 by u * angle(d0, d1)
// (the shortest rotation, so the feed turns at a constant rate). Each of the kGridPoints + 1
// grid points is solved seeded from the previous one (q0 for the first), the feed held at the
// target's extension: the rods follow the same branch of the IK the whole way. Between grid
// points the rods are interpolated linearly; the planner moves along u with its jerk-limited
// profile, so a stop of a path motion stays on the line.
//
// Time scaling. With g1_j = max |dq_j/du| and g2_j = max |d2q_j/du2| over the grid (finite
// differences), a profile with |u'| <= V, |u''| <= A keeps
//   |v_j| = |dq_j/du| |u'| <= g1_j V,   |a_j| <= g2_j V^2 + g1_j A,
// so V = min_j min(vmax_j / g1_j, sqrt(amax_j / (2 g2_j))) and A = min_j amax_j / (2 g1_j)
// hold every joint within its velocity and acceleration limits (each term at most half of
// amax). J = min_j jmax_j / g1_j bounds the first-order part of the joints' jerk.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "bolter/kinematics/boom.hpp"
#include "bolter/planner/profile.hpp"

namespace bolter::planner {

using Rods = kinematics::Extensions;

struct PathJointLimits {
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

class ToolPath {
 public:
  static constexpr int kGridPoints = 1000;

  ToolPath() { grid_.reserve(kGridPoints + 1); }

  // Solves the line from q0 to (p1, d1) with the feed at `feed_extension`. False (reason says
  // where and why) when a grid point's IK fails or the feed cannot turn along the shortest
  // rotation (d1 opposite d0); the grid is then unusable. Allocation-free once constructed.
  bool plan(const kinematics::Boom& boom, const Rods& q0, const Eigen::Vector3d& p1,
            const Eigen::Vector3d& d1, double feed_extension,
            const std::array<PathJointLimits, kinematics::kJointCount>& limits);

  // u-space limits that keep every joint within its limits (above).
  const ProfileLimits& limits() const { return u_limits_; }
  // The joint (1..6) whose limits set V (the pace), 0 if none moves.
  int pacing_joint() const { return pacing_joint_; }
  const std::string& reason() const { return reason_; }
  double length_m() const { return length_; }
  double turn_rad() const { return turn_; }
  bool valid() const { return valid_; }

  // Rods at u (clamped to [0, 1]) and their first and second derivatives by u (piecewise
  // linear interpolation; the derivatives are the grid's finite differences, interpolated).
  Rods at(double u) const;
  Rods d_du(double u) const;
  Rods d2_du2(double u) const;
  const Rods& end() const { return grid_.back(); }

 private:
  std::vector<Rods> grid_;
  std::vector<Rods> d1_, d2_;
  ProfileLimits u_limits_{};
  int pacing_joint_ = 0;
  std::string reason_;
  double length_ = 0.0;
  double turn_ = 0.0;
  bool valid_ = false;
};

}  // namespace bolter::planner
