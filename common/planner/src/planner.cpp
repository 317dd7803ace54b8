#include "bolter/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace bolter::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A requested duration this much (relative) below the minimum still counts as feasible, so
// that asking for exactly the minimum duration the planner reported is accepted.
constexpr double kDurationTolerance = 1e-9;
// A motion whose remaining time is below this fraction of a tick ends at that tick.
constexpr double kEndTolerance = 1e-6;

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  std::array<char, 256> buf{};
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf.data(), buf.size(), fmt, args);
  va_end(args);
  return buf.data();
}

__attribute__((format(printf, 2, 3))) void format_into(std::array<char, 200>& out, const char* fmt,
                                                       ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(out.data(), out.size(), fmt, args);
  va_end(args);
}

}  // namespace

Planner::Planner(const config::Params& params, std::optional<kinematics::Boom> boom)
    : boom_(std::move(boom)), poses_(params.poses), ts_(params.sample_time_s()) {
  for (int i = 0; i < kJoints; ++i) {
    const config::JointConfig& j = params.joints[static_cast<std::size_t>(i)];
    JointLimits& l = limits_[static_cast<std::size_t>(i)];
    l.position_min = j.limits.position_min_m;
    l.position_max = j.limits.position_max_m;
    l.velocity = j.limits.velocity_max_m_s;
    l.acceleration = j.limits.acceleration_max_m_s2;
    // Without a configured jerk limit the jerk ramps take half the time to full speed:
    // t_ramp = (vmax / amax) / 2 and J = amax / t_ramp = 2 amax^2 / vmax.
    l.jerk = j.limits.jerk_max_m_s3.value_or(2.0 * l.acceleration * l.acceleration / l.velocity);
    // A stop never brakes softer than a motion accelerates (config also requires this).
    l.stop_deceleration = std::max(j.limits.stop_deceleration_m_s2, l.acceleration);
    names_[static_cast<std::size_t>(i)] = j.name;
  }
}

std::string Planner::joint_label(int id) const {
  return format("joint %d (%s)", id, names_[static_cast<std::size_t>(id - 1)].c_str());
}

void Planner::initialize(std::uint64_t tick, const JointArray& measured_positions) {
  for (double x : measured_positions) {
    if (!std::isfinite(x)) throw std::invalid_argument("planner: measured position is not finite");
  }
  hold_at(measured_positions);
  mode_ = PlannerMode::kHolding;
  last_tick_ = tick;
  motion_ = Motion{};
  next_ = Motion{};
  measurement_ = Measurement{};
}

void Planner::hold_at(const JointArray& positions) {
  hold_ = positions;
  for (int i = 0; i < kJoints; ++i) {
    out_[static_cast<std::size_t>(i)] = {positions[static_cast<std::size_t>(i)], 0.0, 0.0};
  }
}

SubmitResult Planner::submit(const Goal& goal) {
  event_count_ = 0;
  auto reject = [&](std::string reason) {
    GoalEvent& e = emit(goal.id, GoalState::GOAL_REJECTED, last_tick_);
    std::snprintf(e.reason.data(), e.reason.size(), "%s", reason.c_str());
    return SubmitResult{false, std::move(reason)};
  };
  if (estop_) return reject("emergency stop engaged: release it before sending goals");
  if (goal.id == 0) return reject("goal id 0 is reserved (no goal); use ids from 1");
  Pending p;
  p.id = goal.id;
  p.kind = goal.kind;
  p.effect_tick = goal.effect_tick;
  switch (goal.kind) {
    case GoalKind::GOAL_NAMED_POSE: {
      const auto it = std::find_if(poses_.begin(), poses_.end(),
                                   [&](const config::Pose& q) { return q.name == goal.pose_name; });
      if (it == poses_.end()) {
        std::string known;
        for (const auto& q : poses_) known += (known.empty() ? "" : ", ") + q.name;
        return reject("unknown pose '" + goal.pose_name +
                      "' (known: " + (known.empty() ? std::string("none") : known) + ")");
      }
      p.target = it->position_m;
      [[fallthrough]];
    }
    case GoalKind::GOAL_MOVE_JOINTS: {
      if (goal.kind == GoalKind::GOAL_MOVE_JOINTS) p.target = goal.target;
      for (int i = 1; i <= kJoints; ++i) {
        const double x = p.target[static_cast<std::size_t>(i - 1)];
        const JointLimits& l = limits_[static_cast<std::size_t>(i - 1)];
        if (!std::isfinite(x)) {
          return reject(format("%s target is not a finite number (%g)", joint_label(i).c_str(), x));
        }
        if (x < l.position_min || x > l.position_max) {
          return reject(format("%s target %g m is outside its position limits [%g, %g] m",
                               joint_label(i).c_str(), x, l.position_min, l.position_max));
        }
      }
      if (!std::isfinite(goal.duration_s) || goal.duration_s < 0.0) {
        return reject(
            format("requested duration %g s must be a finite number >= 0 (0 = as fast "
                   "as the limits allow)",
                   goal.duration_s));
      }
      p.duration_s = goal.duration_s;
      break;
    }
    case GoalKind::GOAL_JOG: {
      if (goal.jog_joint < 1 || goal.jog_joint > kJoints) {
        return reject(format("jog joint %d is not a joint id 1..6", goal.jog_joint));
      }
      const JointLimits& l = limits_[static_cast<std::size_t>(goal.jog_joint - 1)];
      const std::string label = joint_label(goal.jog_joint);
      if (!std::isfinite(goal.jog_velocity) || goal.jog_velocity == 0.0) {
        return reject(format("jog velocity of %s must be a non-zero finite number (m/s), got %g",
                             label.c_str(), goal.jog_velocity));
      }
      if (std::abs(goal.jog_velocity) > l.velocity) {
        return reject(format("jog velocity %g m/s of %s exceeds its velocity limit %g m/s",
                             goal.jog_velocity, label.c_str(), l.velocity));
      }
      if (!std::isfinite(goal.jog_duration_s) || goal.jog_duration_s < 0.0) {
        return reject(
            format("jog duration %g s must be a finite number >= 0 (0 = until the next "
                   "goal or the limit)",
                   goal.jog_duration_s));
      }
      p.jog_joint = goal.jog_joint;
      p.jog_velocity = goal.jog_velocity;
      p.jog_duration_s = goal.jog_duration_s;
      break;
    }
    case GoalKind::GOAL_STOP:
    case GoalKind::GOAL_HOLD:
      break;
    case GoalKind::GOAL_TOOL_POSE:
    case GoalKind::GOAL_FEED:
      if (std::string why = validate_tool(goal, p); !why.empty()) return reject(std::move(why));
      break;
    default:
      return reject(format("unknown goal kind %d", static_cast<int>(goal.kind)));
  }
  if (initialized() && p.effect_tick <= last_tick_) {
    // Due now: decided before the next tick (anchored at the last published setpoint).
    if (activate(p, last_tick_)) return {true, {}};
    return {false, events_[event_count_ - 1].reason.data()};
  }
  if (pending_count_ == kMaxPending) {
    return reject(format("too many goals waiting for their effect tick (%zu)", kMaxPending));
  }
  pending_[pending_count_++] = p;
  return {true, {}};
}

void Planner::set_emergency_stop(bool engaged) {
  event_count_ = 0;
  if (engaged == estop_) return;
  estop_ = engaged;
  if (!engaged) return;  // released: keep holding; new goals start from here
  // Freeze at the last published setpoint; everything running or scheduled is stopped.
  for (std::size_t i = 0; i < pending_count_; ++i) {
    std::snprintf(emit(pending_[i].id, GoalState::GOAL_REJECTED, last_tick_).reason.data(), 200,
                  "emergency stop engaged before it took effect");
  }
  pending_count_ = 0;
  for (const std::uint64_t id :
       {motion_.goal_id, next_.goal_id, stop_goal_id_, measurement_.goal_id}) {
    if (id != 0) {
      std::snprintf(emit(id, GoalState::GOAL_STOPPED, last_tick_).reason.data(), 200,
                    "emergency stop");
    }
  }
  JointArray frozen{};
  for (std::size_t i = 0; i < frozen.size(); ++i) frozen[i] = out_[i].position;
  motion_ = Motion{};
  next_ = Motion{};
  stop_goal_id_ = 0;
  measurement_ = Measurement{};
  hold_at(frozen);
  if (initialized()) mode_ = PlannerMode::kEmergencyHold;
}

GoalEvent& Planner::emit(std::uint64_t goal_id, GoalState state, std::uint64_t tick) {
  static GoalEvent overflow;  // only if kMaxEvents were exceeded, which the bounds rule out
  if (event_count_ == kMaxEvents) return overflow;
  GoalEvent& e = events_[event_count_++];
  e.goal_id = goal_id;
  e.state = state;
  e.tick = tick;
  e.planned_duration_s = 0.0;
  e.reason[0] = '\0';
  return e;
}

JointArray Planner::positions_of(const Motion& m, const ProfileState& u) const {
  const double s = std::clamp(u.position, 0.0, 1.0);
  if (m.path >= 0) return paths_[static_cast<std::size_t>(m.path)].at(s);
  JointArray x{};
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = m.origin[i] + m.delta[i] * s;
  return x;
}

void Planner::write_output(const Motion& m, const ProfileState& u) {
  const double s = std::clamp(u.position, 0.0, 1.0);
  if (m.path >= 0) {
    // Chain rule along the path: q' = q_u u', q'' = q_uu u'^2 + q_u u''.
    const ToolPath& p = paths_[static_cast<std::size_t>(m.path)];
    const JointArray q = p.at(s), q1 = p.d_du(s), q2 = p.d2_du2(s);
    for (std::size_t i = 0; i < out_.size(); ++i) {
      out_[i].position = q[i];
      out_[i].velocity = q1[i] * u.velocity;
      out_[i].acceleration = q2[i] * u.velocity * u.velocity + q1[i] * u.acceleration;
    }
    return;
  }
  for (std::size_t i = 0; i < out_.size(); ++i) {
    out_[i].position = m.origin[i] + m.delta[i] * s;
    out_[i].velocity = m.delta[i] * u.velocity;
    out_[i].acceleration = m.delta[i] * u.acceleration;
  }
}

Planner::Motion Planner::stop_of(const Motion& m, std::uint64_t tick) const {
  const double t = static_cast<double>(tick - m.start_tick) * ts_;
  const ProfileState u = m.profile.at(t);
  Motion s = m;
  s.kind = Motion::Kind::kStop;
  s.profile = JerkProfile::stop_from(u, m.stop_limits.acceleration, m.stop_limits.jerk);
  s.start_tick = tick;
  s.end = positions_of(m, s.profile.final_state());
  return s;
}

bool Planner::plan_move(const Pending& g, const JointArray& from, Motion& out,
                        GoalEvent& rejection) {
  ProfileLimits u{kInf, kInf, kInf};
  double stop_decel = kInf;
  JointArray delta{};
  for (std::size_t i = 0; i < delta.size(); ++i) {
    delta[i] = g.target[i] - from[i];
    const double d = std::abs(delta[i]);
    if (d == 0.0) continue;
    const JointLimits& l = limits_[i];
    u.velocity = std::min(u.velocity, l.velocity / d);
    u.acceleration = std::min(u.acceleration, l.acceleration / d);
    u.jerk = std::min(u.jerk, l.jerk / d);
    stop_decel = std::min(stop_decel, l.stop_deceleration / d);
  }
  int slowest = 0;
  const double t_min = minimum_move_duration(from, g.target, &slowest);
  if (g.duration_s > 0.0 && g.duration_s < t_min * (1.0 - kDurationTolerance)) {
    const auto& name = names_[static_cast<std::size_t>(slowest - 1)];
    format_into(rejection.reason,
                "requested duration %g s is shorter than the %.4g s the limits allow (joint %d "
                "(%s) is the slowest)",
                g.duration_s, t_min, slowest, name.c_str());
    return false;
  }
  out = Motion{};
  out.kind = Motion::Kind::kMove;
  out.goal_id = g.id;
  out.origin = from;
  out.delta = delta;
  out.end = g.target;
  if (slowest == 0) {
    out.profile = JerkProfile::dwell(0.0, g.duration_s);  // nothing moves: just wait
    out.stop_limits = {1.0, 1.0, 1.0};
  } else {
    out.profile = JerkProfile::rest_to_rest(1.0, u, g.duration_s);
    out.stop_limits = {u.velocity, stop_decel, u.jerk};
  }
  return true;
}

double Planner::minimum_move_duration(const JointArray& from, const JointArray& to,
                                      int* slowest_joint) const {
  // Each joint alone needs at least its own minimum time; the shared line profile needs the
  // tightest u-space limits, which is at least the largest of these.
  ProfileLimits u{kInf, kInf, kInf};
  double slowest_time = -1.0;
  int slowest = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double d = std::abs(to[i] - from[i]);
    if (d == 0.0) continue;
    const JointLimits& l = limits_[i];
    u.velocity = std::min(u.velocity, l.velocity / d);
    u.acceleration = std::min(u.acceleration, l.acceleration / d);
    u.jerk = std::min(u.jerk, l.jerk / d);
    const double t_i = JerkProfile::minimum_duration(d, {l.velocity, l.acceleration, l.jerk});
    if (t_i > slowest_time) {
      slowest_time = t_i;
      slowest = static_cast<int>(i) + 1;
    }
  }
  if (slowest_joint) *slowest_joint = slowest;
  return slowest == 0 ? 0.0 : JerkProfile::minimum_duration(1.0, u);
}

void Planner::start_motion(Motion m, std::uint64_t tick) {
  m.start_tick = tick;
  motion_ = m;
}

bool Planner::activate(const Pending& g, std::uint64_t tick) {
  settle(tick);
  if (g.kind == GoalKind::GOAL_JOG && continue_jog(g, tick)) return true;
  const bool moving = motion_.kind != Motion::Kind::kNone;
  const bool stopping = motion_.kind == Motion::Kind::kStop;
  // Where the arm will be at rest when this goal's own motion starts.
  Motion stop;
  JointArray from = hold_;
  if (stopping) {
    from = motion_.end;
  } else if (moving) {
    stop = stop_of(motion_, tick);
    from = stop.end;
  }

  Motion planned;
  GoalEvent rejection;
  GoalEvent note;
  bool ok = true;
  double planned_duration = 0.0;
  switch (g.kind) {
    case GoalKind::GOAL_MOVE_JOINTS:
    case GoalKind::GOAL_NAMED_POSE:
      ok = plan_move(g, from, planned, rejection);
      planned_duration = planned.profile.duration();
      break;
    case GoalKind::GOAL_JOG:
      ok = plan_jog(g, from, planned, rejection);
      planned_duration = planned.profile.duration();
      break;
    case GoalKind::GOAL_TOOL_POSE:
      ok = plan_tool(g, from, planned, rejection, note);
      planned_duration = planned.profile.duration();
      break;
    case GoalKind::GOAL_FEED:
      ok = plan_feed(g, from, planned, rejection, note);
      planned_duration = planned.profile.duration();
      break;
    default:
      break;
    case GoalKind::GOAL_STOP:
    case GoalKind::GOAL_HOLD:
      if (stopping) {
        planned_duration =
            motion_.profile.duration() - static_cast<double>(tick - motion_.start_tick) * ts_;
      } else if (moving) {
        planned_duration = stop.profile.duration();
      }
      break;
  }
  const bool makes_motion = g.kind != GoalKind::GOAL_STOP && g.kind != GoalKind::GOAL_HOLD;
  if (ok && makes_motion && path_check_) {
    // The path this goal makes: what runs now, to rest (its stop), then its own motion.
    const Motion first = stopping ? motion_ : moving ? stop : Motion{};
    Motion then = planned;
    then.start_tick = first.kind == Motion::Kind::kNone ? tick : end_tick(first);
    const auto path = [&](std::uint64_t k) { return path_through(first, then, k); };
    if (auto why = path_check_(path, tick, end_tick(then))) {
      format_into(rejection.reason, "%s", why->c_str());
      ok = false;
    }
  }
  if (!ok) {
    GoalEvent& e = emit(g.id, GoalState::GOAL_REJECTED, tick);
    e.reason = rejection.reason;
    return false;  // nothing running is disturbed
  }
  if (measurement_.goal_id != 0) finish_measurement(tick);  // measured when superseded
  GoalEvent& accepted = emit(g.id, GoalState::GOAL_ACCEPTED, tick);
  accepted.planned_duration_s = std::max(0.0, planned_duration);
  accepted.reason = note.reason;

  // Everything this goal supersedes reports stopped.
  if (next_.kind != Motion::Kind::kNone) {
    format_into(emit(next_.goal_id, GoalState::GOAL_STOPPED, tick).reason,
                "superseded by goal %llu before it started", static_cast<unsigned long long>(g.id));
    next_ = Motion{};
  }
  if (stop_goal_id_ != 0) {
    format_into(emit(stop_goal_id_, GoalState::GOAL_STOPPED, tick).reason,
                "superseded by goal %llu", static_cast<unsigned long long>(g.id));
    stop_goal_id_ = 0;
  }
  if (moving && !stopping) {
    format_into(emit(motion_.goal_id, GoalState::GOAL_STOPPED, tick).reason,
                "interrupted by goal %llu", static_cast<unsigned long long>(g.id));
    motion_ = stop;
  }
  if (motion_.kind != Motion::Kind::kNone) motion_.goal_id = g.id;  // the stop now serves g

  const bool is_stop = g.kind == GoalKind::GOAL_STOP || g.kind == GoalKind::GOAL_HOLD;
  if (is_stop) {
    if (motion_.kind == Motion::Kind::kNone) {
      emit(g.id, GoalState::GOAL_ACTIVE, tick);
      emit(g.id, GoalState::GOAL_COMPLETED, tick);  // already at rest
    } else {
      stop_goal_id_ = g.id;
      emit(g.id, GoalState::GOAL_ACTIVE, tick);
    }
  } else if (motion_.kind == Motion::Kind::kNone) {
    start_motion(planned, tick);
    emit(g.id, GoalState::GOAL_ACTIVE, tick);
  } else {
    next_ = planned;  // active when the stop ends
  }
  return true;
}

std::uint64_t Planner::end_tick(const Motion& m) const {
  // The first tick at or after the end (a profile that ends on a tick, a requested 5 s, may sum
  // to a hair above it).
  const double ticks = m.profile.duration() / ts_ - kEndTolerance;
  return m.start_tick + static_cast<std::uint64_t>(std::max(0.0, std::ceil(ticks)));
}

void Planner::settle(std::uint64_t tick) {
  // Bounded: a stop hands over to at most one motion, which cannot hand over again.
  for (int round = 0; round < 3 && motion_.kind != Motion::Kind::kNone; ++round) {
    const std::uint64_t end = end_tick(motion_);
    if (end > tick) return;
    hold_ = motion_.end;  // rest exactly at its end
    if (motion_.kind == Motion::Kind::kStop) {
      if (next_.kind != Motion::Kind::kNone) {
        next_.origin = hold_;  // equal by construction; this makes the hand-over exact
        start_motion(next_, end);
        emit(next_.goal_id, GoalState::GOAL_ACTIVE, end);
        next_ = Motion{};
        continue;
      }
      if (stop_goal_id_ != 0) {
        emit(stop_goal_id_, GoalState::GOAL_COMPLETED, end);
        stop_goal_id_ = 0;
      }
    } else if (motion_.tool) {
      // Completed once settled, with the bit's measured error (finish_measurement).
      measurement_ = {motion_.goal_id,
                      end + static_cast<std::uint64_t>(std::llround(kSettleS / ts_)),
                      motion_.tool_target, motion_.tool_direction};
    } else {
      emit(motion_.goal_id, GoalState::GOAL_COMPLETED, end);
    }
    motion_ = Motion{};
  }
}

void Planner::write_at(std::uint64_t tick) {
  switch (motion_.kind) {
    case Motion::Kind::kNone:
      hold_at(hold_);
      mode_ = PlannerMode::kHolding;
      return;
    case Motion::Kind::kMove:
      mode_ = PlannerMode::kMoving;
      break;
    case Motion::Kind::kJog:
      mode_ = PlannerMode::kJogging;
      break;
    case Motion::Kind::kStop:
      mode_ = PlannerMode::kStopping;
      break;
  }
  const double t = static_cast<double>(tick - motion_.start_tick) * ts_;
  write_output(motion_, motion_.profile.at(t));
}

const ArmSetpoint& Planner::step(std::uint64_t tick) {
  if (!initialized()) throw std::logic_error("planner: step() before initialize()");
  event_count_ = 0;
  if (tick <= last_tick_) return out_;
  if (estop_) {
    last_tick_ = tick;
    hold_at(hold_);
    mode_ = PlannerMode::kEmergencyHold;
    return out_;
  }
  // Activate goals whose origin has been reached (in submission order), each anchored at its
  // effect tick or the last published tick, whichever is later; keep the others in order.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pending_count_; ++i) {
    const Pending g = pending_[i];
    if (g.effect_tick < tick) {
      activate(g, std::max(g.effect_tick, last_tick_));
    } else {
      pending_[kept++] = g;
    }
  }
  pending_count_ = kept;
  settle(tick);
  if (measurement_.goal_id != 0 && tick >= measurement_.due) finish_measurement(tick);
  write_at(tick);
  last_tick_ = tick;
  return out_;
}

std::string_view to_string(PlannerMode m) {
  switch (m) {
    case PlannerMode::kUninitialized:
      return "uninitialized";
    case PlannerMode::kHolding:
      return "holding";
    case PlannerMode::kMoving:
      return "moving";
    case PlannerMode::kJogging:
      return "jogging";
    case PlannerMode::kStopping:
      return "stopping";
    case PlannerMode::kEmergencyHold:
      return "emergency_hold";
  }
  return "?";
}

}  // namespace bolter::planner
