// The planner's jogs (planner.hpp): one joint at a constant velocity towards its limit or over
// v * jog_duration_s, and the continuation of a running jog by the same jog again, which is how
// an operator's station holds a jog alive (a deadman: the station renews a short timed jog while
// the button is held, and a station that goes silent stops within that time).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bolter/planner/planner.hpp"

namespace bolter::planner {

namespace {

// A joint this close to a position limit counts as at it (m): far below any sensor resolution.
constexpr double kAtLimitTolerance = 1e-9;
// A continued jog takes over when its state at the tick equals the running one's to rounding:
// both profiles are the same motion up to the tick (same origin, start, v, a and jerk limits).
constexpr double kSamePosition = 1e-9;      // m
constexpr double kSameVelocity = 1e-9;      // m/s
constexpr double kSameAcceleration = 1e-6;  // m/s^2

}  // namespace

bool Planner::plan_jog(const Pending& g, const JointArray& from, Motion& out,
                       GoalEvent& rejection) {
  const std::size_t j = static_cast<std::size_t>(g.jog_joint - 1);
  const JointLimits& l = limits_[j];
  const double x0 = from[j];
  const bool up = g.jog_velocity > 0.0;
  const double limit = up ? l.position_max : l.position_min;
  if (up ? x0 >= limit - kAtLimitTolerance : x0 <= limit + kAtLimitTolerance) {
    std::snprintf(rejection.reason.data(), rejection.reason.size(),
                  "joint %d (%s) is at its %s position limit %g m: it cannot jog further %s",
                  g.jog_joint, names_[j].c_str(), up ? "upper" : "lower", limit,
                  up ? "up" : "down");
    return false;
  }
  double target = limit;
  if (g.jog_duration_s > 0.0) {
    const double x = x0 + g.jog_velocity * g.jog_duration_s;
    target = up ? std::min(x, limit) : std::max(x, limit);
  }
  const double dist = std::abs(target - x0);
  out = Motion{};
  out.kind = Motion::Kind::kJog;
  out.goal_id = g.id;
  out.jog_joint = g.jog_joint;
  out.jog_velocity = g.jog_velocity;
  out.origin = from;
  out.delta[j] = target - x0;
  out.end = from;
  out.end[j] = target;
  const ProfileLimits u{std::abs(g.jog_velocity) / dist, l.acceleration / dist, l.jerk / dist};
  out.profile = JerkProfile::rest_to_rest(1.0, u);
  out.stop_limits = {u.velocity, l.stop_deceleration / dist, u.jerk};
  return true;
}

// A jog of the same joint at the same velocity while one runs: when the running jog is still in
// its acceleration or cruise, a jog planned from the same origin and start tick on to where g
// would end from here (x_now + v * jog_duration_s, or the limit) is the same motion up to this
// tick (its acceleration phase and cruise are equal) and takes over without a stop: the
// running goal reports stopped ("continued by"), g accepted and active. Otherwise (decelerating
// already, or not going further) the general rule applies: stop, then g.
bool Planner::continue_jog(const Pending& g, std::uint64_t tick) {
  if (motion_.kind != Motion::Kind::kJog || next_.kind != Motion::Kind::kNone ||
      stop_goal_id_ != 0 || g.jog_joint != motion_.jog_joint ||
      g.jog_velocity != motion_.jog_velocity)
    return false;
  const std::size_t j = static_cast<std::size_t>(g.jog_joint - 1);
  const JointLimits& l = limits_[j];
  const bool up = g.jog_velocity > 0.0;
  const double limit = up ? l.position_max : l.position_min;
  const double t = static_cast<double>(tick - motion_.start_tick) * ts_;
  const ProfileState u = motion_.profile.at(t);
  const double origin = motion_.origin[j];
  const double x_now = origin + motion_.delta[j] * u.position;
  double target = limit;
  if (g.jog_duration_s > 0.0) {
    const double x = x_now + g.jog_velocity * g.jog_duration_s;
    target = up ? std::min(x, limit) : std::max(x, limit);
  }
  if (std::abs(target - origin) <= std::abs(motion_.delta[j])) return false;
  Pending from_origin = g;
  from_origin.jog_duration_s = (target - origin) / g.jog_velocity;
  Motion extended;
  GoalEvent unused;
  if (!plan_jog(from_origin, motion_.origin, extended, unused)) return false;
  const ProfileState w = extended.profile.at(t);
  const double d0 = motion_.delta[j], d1 = extended.delta[j];
  if (std::abs(d0 * u.position - d1 * w.position) > kSamePosition ||
      std::abs(d0 * u.velocity - d1 * w.velocity) > kSameVelocity ||
      std::abs(d0 * u.acceleration - d1 * w.acceleration) > kSameAcceleration)
    return false;
  extended.goal_id = g.id;
  extended.start_tick = motion_.start_tick;
  if (measurement_.goal_id != 0) finish_measurement(tick);
  GoalEvent& accepted = emit(g.id, GoalState::GOAL_ACCEPTED, tick);
  accepted.planned_duration_s = std::max(0.0, extended.profile.duration() - t);
  std::snprintf(accepted.reason.data(), accepted.reason.size(), "continues jog goal %llu",
                static_cast<unsigned long long>(motion_.goal_id));
  GoalEvent& stopped = emit(motion_.goal_id, GoalState::GOAL_STOPPED, tick);
  std::snprintf(stopped.reason.data(), stopped.reason.size(), "continued by jog goal %llu",
                static_cast<unsigned long long>(g.id));
  motion_ = extended;
  emit(g.id, GoalState::GOAL_ACTIVE, tick);
  return true;
}

}  // namespace bolter::planner
