// The planner's tool-space goals (planner.hpp): drill-at through the inverse kinematics, on the
// straight line of tool_path.hpp or in joint space; approach/retract along the feed axis; the
// bit's measured positioning error once a tool-space motion has settled.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "bolter/planner/planner.hpp"

namespace bolter::planner {

namespace {

// The path's first grid point and the rods the motion starts from must agree (the IK seeded
// at a solution returns it): a larger difference would be a jump in the setpoints.
constexpr double kStartTolerance = 1e-6;

void copy_reason(std::array<char, 200>& out, const std::string& text) {
  const std::size_t n = std::min(text.size(), out.size() - 1);
  std::copy_n(text.begin(), n, out.begin());
  out[n] = '\0';
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

std::string Planner::validate_tool(const Goal& goal, Pending& p) const {
  if (!boom_)
    return "tool-space goals need the boom's geometry (the planner runs without --geometry)";
  if (goal.kind == GoalKind::GOAL_FEED) {
    if (!std::isfinite(goal.feed_distance) || goal.feed_distance == 0.0)
      return fmt::format("feed distance {} m must be a non-zero finite number", goal.feed_distance);
    p.feed_distance = goal.feed_distance;
    return {};
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(goal.tool_position[i]) || !std::isfinite(goal.tool_direction[i]))
      return fmt::format("drill-at {} {} {} along {} {} {}: not finite numbers",
                         goal.tool_position[0], goal.tool_position[1], goal.tool_position[2],
                         goal.tool_direction[0], goal.tool_direction[1], goal.tool_direction[2]);
  }
  if (vec(goal.tool_direction).norm() == 0.0) return "drill-at: the feed direction is 0 0 0";
  if (!std::isfinite(goal.duration_s) || goal.duration_s < 0.0)
    return fmt::format("requested duration {} s must be a finite number >= 0", goal.duration_s);
  p.tool_position = goal.tool_position;
  p.tool_direction = goal.tool_direction;
  p.duration_s = goal.duration_s;
  return {};
}

bool Planner::plan_tool(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection,
                        GoalEvent& note) {
  const Eigen::Vector3d p1 = vec(g.tool_position);
  const Eigen::Vector3d d1 = vec(g.tool_direction).normalized();
  const double feed = boom_->geometry().positioning_feed_extension_m;
  kinematics::IkOptions opt;
  opt.seed = from;
  const kinematics::IkResult ik = boom_->inverse(p1, d1, opt);
  if (ik.status != kinematics::IkStatus::kOk) {
    copy_reason(rejection.reason, fmt::format("drill-at {} {} {}: {} ({})", p1.x(), p1.y(), p1.z(),
                                              kinematics::to_string(ik.status), ik.reason));
    return false;
  }
  // Straight line when the feed starts at the positioning extension (the line holds it there)
  // and every grid point solves; otherwise the joint-space line to the IK's solution.
  const int slot = motion_.path == 0 ? 1 : 0;
  ToolPath& path = paths_[static_cast<std::size_t>(slot)];
  std::array<PathJointLimits, kJoints> pl{};
  for (std::size_t i = 0; i < pl.size(); ++i)
    pl[i] = {limits_[i].velocity, limits_[i].acceleration, limits_[i].jerk};
  std::string why;
  bool line = false;
  if (std::abs(from[kinematics::kDrillFeed] - feed) > kStartTolerance) {
    why = fmt::format("the feed is at {:.3f} m, not retracted to {:.3f} m", from[5], feed);
  } else if (!path.plan(*boom_, from, p1, d1, feed, pl)) {
    why = path.reason();
  } else {
    line = true;
    for (std::size_t i = 0; i < from.size(); ++i)
      if (std::abs(path.at(0.0)[i] - from[i]) > kStartTolerance) line = false;
    if (!line) why = "the line's first IK solution differs from the start";
  }

  Pending joint_goal = g;
  joint_goal.target = line ? path.end() : ik.extensions;
  if (!line) {
    joint_goal.duration_s = g.duration_s;
    if (!plan_move(joint_goal, from, out, rejection)) return false;
    copy_reason(note.reason, fmt::format("joint space: {}", why));
  } else {
    const ProfileLimits& u = path.limits();
    const double t_min = JerkProfile::minimum_duration(1.0, u);
    if (g.duration_s > 0.0 && g.duration_s < t_min * (1.0 - 1e-9)) {
      copy_reason(rejection.reason,
                  fmt::format("requested duration {} s is shorter than the {:.4g} s the straight "
                              "line allows (joint {} sets the pace)",
                              g.duration_s, t_min, path.pacing_joint()));
      return false;
    }
    out = Motion{};
    out.kind = Motion::Kind::kMove;
    out.goal_id = g.id;
    out.origin = from;
    out.end = path.end();
    out.path = slot;
    out.profile = JerkProfile::rest_to_rest(1.0, u, g.duration_s);
    double stop_ratio = std::numeric_limits<double>::infinity();
    for (const JointLimits& l : limits_)
      stop_ratio = std::min(stop_ratio, l.stop_deceleration / l.acceleration);
    out.stop_limits = {u.velocity, u.acceleration * stop_ratio, u.jerk};
    copy_reason(note.reason, fmt::format("{} in {:.3f} s (joint {} sets the pace)", path.reason(),
                                         out.profile.duration(), path.pacing_joint()));
  }
  out.tool = true;
  out.tool_target = p1;
  out.tool_direction = d1;
  return true;
}

bool Planner::plan_feed(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection,
                        GoalEvent& note) {
  const std::size_t f = kinematics::kDrillFeed;
  Pending joint_goal = g;
  joint_goal.target = from;
  joint_goal.target[f] = from[f] + g.feed_distance;
  const JointLimits& l = limits_[f];
  if (joint_goal.target[f] < l.position_min - 1e-12 ||
      joint_goal.target[f] > l.position_max + 1e-12) {
    copy_reason(rejection.reason,
                fmt::format("{} {} m: the feed would go to {:.4f} m, outside its position limits "
                            "[{}, {}] m",
                            g.feed_distance > 0 ? "approach" : "retract", std::abs(g.feed_distance),
                            joint_goal.target[f], l.position_min, l.position_max));
    return false;
  }
  joint_goal.duration_s = 0.0;
  if (!plan_move(joint_goal, from, out, rejection)) return false;
  // The bit moves along the feed axis one to one with drill_feed: a straight line.
  const kinematics::ToolPose end = boom_->forward(joint_goal.target);
  out.tool = true;
  out.tool_target = end.position_m;
  out.tool_direction = end.direction;
  copy_reason(note.reason, fmt::format("straight line along the feed axis: {} m (drill_feed "
                                       "alone)",
                                       g.feed_distance));
  return true;
}

void Planner::observe(const JointArray& measured_positions) {
  observed_ = measured_positions;
  have_observed_ = true;
}

void Planner::finish_measurement(std::uint64_t tick) {
  const Measurement m = measurement_;
  measurement_ = Measurement{};
  JointArray rods{};
  for (std::size_t i = 0; i < rods.size(); ++i) rods[i] = out_[i].position;
  if (have_observed_) rods = observed_;
  for (std::size_t i = 0; i < rods.size(); ++i) {
    const auto& l = boom_->limits()[i];
    rods[i] = std::clamp(rods[i], std::min(0.0, l.min_m), boom_->geometry().joints[i].stroke_m);
  }
  const kinematics::ToolPose at = boom_->forward(rods);
  const double e = (at.position_m - m.target).norm();
  const double a =
      std::atan2(at.direction.cross(m.direction).norm(), at.direction.dot(m.direction));
  std::array<char, 200> text{};
  copy_reason(text, fmt::format("bit error {:.3f} mm {:.4f} deg{}", e * 1e3, deg(a),
                                have_observed_ ? "" : " (setpoints: no joint states)"));
  emit(m.goal_id, GoalState::GOAL_COMPLETED, tick).reason = text;
}

}  // namespace bolter::planner
