#include "bolter/kinematics/boom.hpp"

#include <cmath>
#include <stdexcept>

#include "bolter/config/params.hpp"
#include "chain.hpp"

namespace bolter::kinematics {
namespace detail {
namespace {

Eigen::Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
Eigen::Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

}  // namespace

void chain(const Geometry& g, const Coordinates& q, ChainPose& out) {
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  // Elevation lifts the boom: a positive boom_lift turns the boom axis from x towards z.
  const Eigen::Matrix3d r1 = rot_z(q[kBoomSwing]);
  const Eigen::Vector3d p1 = g.swing_pivot_m + r1 * g.lift_pivot_m;
  const Eigen::Matrix3d r2 = r1 * rot_y(-q[kBoomLift]);
  const Eigen::Vector3d p2 = p1 + r2 * ex * (g.boom_length_m + q[kBoomExtend]);
  const Eigen::Matrix3d r3 = r2 * rot_y(q[kDrillTilt]);
  const Eigen::Matrix3d r4 = r3 * rot_x(q[kDrillSwing]);
  const Eigen::Vector3d d = r4.col(2);
  const Eigen::Vector3d p = p2 + r4 * (g.bit_offset_m + ez * q[kDrillFeed]);
  out.position = p;
  out.direction = d;
  out.lift_pivot = p1;
  out.boom_tip = p2;

  auto revolute = [&](int j, const Eigen::Vector3d& axis, const Eigen::Vector3d& through) {
    out.jacobian.col(j) << axis.cross(p - through), axis.cross(d);
  };
  revolute(kBoomSwing, ez, g.swing_pivot_m);
  revolute(kBoomLift, -(r1 * ey), p1);
  revolute(kDrillTilt, r2.col(1), p2);
  revolute(kDrillSwing, r3.col(0), p2);
  out.jacobian.col(kBoomExtend) << r2.col(0), Eigen::Vector3d::Zero();
  out.jacobian.col(kDrillFeed) << d, Eigen::Vector3d::Zero();
}

}  // namespace detail

std::string_view to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kOutOfLimits:
      return "out of limits";
    case IkStatus::kSingular:
      return "singular";
  }
  return "?";
}

Boom::Boom(Geometry geometry, const Limits& limits)
    : geometry_(std::move(geometry)), limits_(limits) {
  for (int i = 0; i < kJointCount; ++i) {
    const RodLimits& l = limits_[static_cast<std::size_t>(i)];
    const double stroke = geometry_.joints[static_cast<std::size_t>(i)].stroke_m;
    if (!(std::isfinite(l.min_m) && std::isfinite(l.max_m) && l.min_m >= 0.0 && l.min_m < l.max_m &&
          l.max_m <= stroke)) {
      throw std::invalid_argument(std::string(joint_name(i)) + ": limits [" +
                                  std::to_string(l.min_m) + ", " + std::to_string(l.max_m) +
                                  "] m must satisfy 0 <= min < max <= the stroke of " +
                                  std::to_string(stroke) + " m in " + geometry_.source);
    }
  }
}

std::array<double, kJointCount> Boom::joint_coordinates(const Extensions& s) const {
  std::array<double, kJointCount> q{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    q[i] = is_revolute(static_cast<int>(i)) ? geometry_.joints[i].angle(s[i]) : s[i];
  }
  return q;
}

ToolPose Boom::forward(const Extensions& s) const {
  const ForwardResult f = forward_with_jacobian(s);
  return f.pose;
}

ForwardResult Boom::forward_with_jacobian(const Extensions& s) const {
  detail::ChainPose c;
  detail::chain(geometry_, joint_coordinates(s), c);
  ForwardResult f{{c.position, c.direction}, c.jacobian};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (is_revolute(static_cast<int>(i))) {
      f.jacobian.col(static_cast<Eigen::Index>(i)) *= geometry_.joints[i].angle_rate(s[i]);
    }
  }
  return f;
}

Extensions Boom::middle() const {
  Extensions m{};
  for (std::size_t i = 0; i < kJointCount; ++i) m[i] = 0.5 * (limits_[i].min_m + limits_[i].max_m);
  return m;
}

Limits load_joint_limits(const std::string& joints_yaml_path) {
  return joint_limits(config::load_params(joints_yaml_path), joints_yaml_path);
}

Limits joint_limits(const config::Params& p, const std::string& joints_yaml_path) {
  Limits l{};
  for (int i = 0; i < kJointCount; ++i) {
    const config::JointConfig& j = p.joint(i + 1);
    if (j.name != joint_name(i)) {
      throw std::invalid_argument(joints_yaml_path + ": joint " + std::to_string(i + 1) +
                                  " is named '" + j.name + "'; the boom model expects '" +
                                  std::string(joint_name(i)) + "'");
    }
    l[static_cast<std::size_t>(i)] = {j.limits.position_min_m, j.limits.position_max_m};
  }
  return l;
}

}  // namespace bolter::kinematics
