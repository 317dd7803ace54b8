#include "bolter/planner_service/planner_adapter.hpp"

#include <cmath>

namespace bolter::planner_service {

namespace {

constexpr unsigned kAllJoints = (1u << planner::kJoints) - 1u;

msg::AuthorityDecision to_msg(planner::AuthorityDecision d) {
  switch (d) {
    case planner::AuthorityDecision::kNone:
      return msg::AUTHORITY_NO_DECISION;
    case planner::AuthorityDecision::kGranted:
      return msg::AUTHORITY_GRANTED;
    case planner::AuthorityDecision::kRefused:
      return msg::AUTHORITY_REFUSED;
    case planner::AuthorityDecision::kReleased:
      return msg::AUTHORITY_RELEASED;
    case planner::AuthorityDecision::kLapsed:
      return msg::AUTHORITY_LAPSED;
  }
  return msg::AUTHORITY_NO_DECISION;
}

planner::AuthorityAction from_msg(msg::AuthorityAction a) {
  switch (a) {
    case msg::AUTHORITY_REQUEST:
      return planner::AuthorityAction::kRequest;
    case msg::AUTHORITY_RELEASE:
      return planner::AuthorityAction::kRelease;
    case msg::AUTHORITY_KEEPALIVE:
      return planner::AuthorityAction::kKeepAlive;
  }
  return static_cast<planner::AuthorityAction>(a);  // refused by the arbiter with its number
}

}  // namespace

PlannerAdapter::PlannerAdapter(const config::Params& params, std::optional<kinematics::Boom> boom)
    : planner_(params, std::move(boom)),
      ts_(params.sample_time_s()),
      authority_(planner::CommandAuthority::timeout_ticks_of(params.planner.authority_timeout_s,
                                                             params.sample_time_s())) {
  statuses_.reserve(planner::Planner::kMaxEvents + 1);  // + a goal refused for authority
  fill_authority_state();
  authority_state_.reason("nobody holds command authority");
  for (int j = 0; j < planner::kJoints; ++j) {
    setpoints_[static_cast<std::size_t>(j)].joint(static_cast<std::uint8_t>(j + 1));
  }
}

std::int64_t PlannerAdapter::stamp_of(std::uint64_t tick) const {
  return stamp_offset_ns_ + std::llround(static_cast<double>(tick) * ts_ * 1e9);
}

void PlannerAdapter::fill_authority_state() {
  msg::AuthorityState& m = authority_state_;
  const planner::AuthorityEvent& e = authority_.last();
  m.header().seq(++authority_seq_);
  m.header().tick(setpoint_tick_);
  m.header().stamp_ns(stamp_of(setpoint_tick_));
  m.holder(authority_.holder());
  m.since_tick(authority_.held() ? authority_.since_tick() : 0);
  m.since_stamp_ns(authority_.held() ? stamp_of(authority_.since_tick()) : 0);
  m.timeout_ticks(authority_.timeout_ticks());
  m.timeout_s(static_cast<double>(authority_.timeout_ticks()) * ts_);
  m.decision(to_msg(e.decision));
  m.decision_station(e.station);
  m.decision_request_id(e.request_id);
  m.reason(e.reason);
  authority_changed_ = true;
}

void PlannerAdapter::collect_statuses() {
  statuses_.clear();
  for (const planner::GoalEvent& e : planner_.events()) {
    msg::GoalStatus s;
    s.header().seq(++status_seq_);
    s.header().tick(e.tick);
    s.header().stamp_ns(stamp_of(e.tick));
    s.goal_id(e.goal_id);
    s.state(e.state);
    s.reason(e.reason.data());
    s.planned_duration_s(e.planned_duration_s);
    if (e.state == planner::GoalState::GOAL_ACCEPTED) ++counters_.goals_accepted;
    if (e.state == planner::GoalState::GOAL_REJECTED) ++counters_.goals_rejected;
    statuses_.push_back(s);
  }
}

void PlannerAdapter::step_and_fill(std::uint64_t state_tick) {
  const std::uint64_t tick = state_tick + 1;
  if (authority_.tick(tick)) {  // a lapse (rare): the only work here that allocates
    setpoint_tick_ = tick;
    fill_authority_state();
  }
  const planner::ArmSetpoint& sp = planner_.step(tick);
  collect_statuses();
  const std::uint64_t goal = planner_.active_goal_id();
  for (std::size_t j = 0; j < setpoints_.size(); ++j) {
    msg::JointSetpoint& m = setpoints_[j];
    m.header().seq(++setpoint_seq_);
    m.header().tick(tick);
    m.header().stamp_ns(stamp_of(tick));
    m.goal_id(goal);
    m.position(sp[j].position);
    m.velocity(sp[j].velocity);
    m.acceleration(sp[j].acceleration);
  }
  setpoint_tick_ = tick;
  ++counters_.ticks;
}

void PlannerAdapter::fill_tool_state(std::uint64_t tick) {
  const auto& boom = planner_.boom();
  if (tool_period_ == 0 || !boom || tick % tool_period_ != 0) return;
  const kinematics::ToolPose pose = boom->forward(latest_positions_);
  msg::ToolState t;
  t.header().seq(++tool_seq_);
  t.header().tick(tick);
  t.header().stamp_ns(stamp_of(tick));
  for (int i = 0; i < 3; ++i) {
    t.position()[static_cast<std::size_t>(i)] = pose.position_m[i];
    t.direction()[static_cast<std::size_t>(i)] = pose.direction[i];
  }
  tool_state_ = t;
}

bool PlannerAdapter::on_joint_state(const msg::JointState& state) {
  statuses_.clear();
  authority_changed_ = false;
  tool_state_.reset();
  const int joint = state.joint();
  if (joint < 1 || joint > planner::kJoints || !std::isfinite(state.position())) {
    ++counters_.invalid_states;
    return false;
  }
  const unsigned bit = 1u << (joint - 1);
  const std::uint64_t tick = state.header().tick();

  if (!planner_.initialized()) {
    // Collect one complete tick: where the arm is when planning starts.
    if (!have_tick_ || tick != state_tick_) {
      have_tick_ = true;
      state_tick_ = tick;
      seen_mask_ = 0;
    }
    seen_mask_ |= bit;
    first_positions_[static_cast<std::size_t>(joint - 1)] = state.position();
    if (seen_mask_ != kAllJoints) return false;
    stamp_offset_ns_ =
        state.header().stamp_ns() - std::llround(static_cast<double>(tick) * ts_ * 1e9);
    planner_.initialize(tick, first_positions_);
    latest_positions_ = first_positions_;
    step_and_fill(tick);
    gate_.answered(tick);
    return true;
  }

  // The tick contract (services/tick_gate.hpp), per tick of six joint states: the first state of
  // a later tick is answered; the others of the same tick are not; the same joint's state again
  // is a re-send round, answered once with the same setpoints.
  switch (gate_.classify(tick)) {
    case services::TickArrival::kFirst:
    case services::TickArrival::kNext:
      // latest_positions_ holds the previous tick's six states (all of them in lockstep).
      if (state_tick_ + 1 == tick) fill_tool_state(state_tick_);
      planner_.observe(latest_positions_);
      latest_positions_[static_cast<std::size_t>(joint - 1)] = state.position();
      state_tick_ = tick;
      seen_mask_ = bit;
      step_and_fill(tick);
      gate_.answered(tick);
      return true;
    case services::TickArrival::kRepeat:
      latest_positions_[static_cast<std::size_t>(joint - 1)] = state.position();
      if ((seen_mask_ & bit) == 0) {
        seen_mask_ |= bit;  // another joint of the tick already answered
        return false;
      }
      seen_mask_ = bit;
      for (auto& m : setpoints_) m.header().seq(++setpoint_seq_);
      ++counters_.republished;
      return true;
    case services::TickArrival::kOlder:
      break;
  }
  ++counters_.stale_states;
  return false;
}

void PlannerAdapter::start_self_clocked(const planner::JointArray& positions,
                                        std::int64_t stamp_ns) {
  stamp_offset_ns_ = stamp_ns;
  planner_.initialize(0, positions);
  have_tick_ = true;
  state_tick_ = 0;
  gate_.answered(0);
}

bool PlannerAdapter::on_self_tick(std::uint64_t tick, std::int64_t stamp_ns) {
  statuses_.clear();
  authority_changed_ = false;
  if (!planner_.initialized() || gate_.classify(tick) != services::TickArrival::kNext) return false;
  // Keep stamps on the wall clock (the tick grid drifts from it when the host is late).
  stamp_offset_ns_ = stamp_ns - std::llround(static_cast<double>(tick) * ts_ * 1e9);
  state_tick_ = tick;
  step_and_fill(tick);
  gate_.answered(tick);
  return true;
}

void PlannerAdapter::on_goal(const msg::OperatorGoal& goal) {
  statuses_.clear();
  authority_changed_ = false;
  const std::string source = goal.source().to_string();
  auto [it, inserted] = last_goal_id_.try_emplace(source, 0);
  if (!inserted && goal.goal_id() <= it->second) {
    ++counters_.duplicate_goals;
    return;
  }
  it->second = goal.goal_id();

  const planner::GoalAuthority verdict = authority_.goal(source, goal.goal_id(), setpoint_tick_);
  if (verdict.granted) fill_authority_state();
  if (!verdict.allowed) {
    msg::GoalStatus s;
    s.header().seq(++status_seq_);
    s.header().tick(setpoint_tick_);
    s.header().stamp_ns(stamp_of(setpoint_tick_));
    s.goal_id(goal.goal_id());
    s.state(msg::GOAL_REJECTED);
    s.reason(verdict.reason);
    s.planned_duration_s(0.0);
    ++counters_.goals_rejected;
    ++counters_.goals_without_authority;
    statuses_.push_back(s);
    return;
  }

  planner::Goal g;
  g.id = goal.goal_id();
  g.kind = goal.kind();  // one outside the enum is rejected by the planner with its number
  g.target = goal.target();
  g.pose_name = goal.pose_name().to_string();
  g.jog_joint = goal.jog_joint();
  g.jog_velocity = goal.jog_velocity();
  g.jog_duration_s = goal.jog_duration_s();
  g.duration_s = goal.duration_s();
  g.effect_tick = goal.header().tick();
  for (std::size_t i = 0; i < 3; ++i) {  // idl/bolter.idl: target[] carries the tool pose
    g.tool_position[i] = goal.target()[i];
    g.tool_direction[i] = goal.target()[3 + i];
  }
  g.feed_distance = goal.target()[0];
  planner_.submit(g);
  collect_statuses();
}

void PlannerAdapter::on_emergency_stop(const msg::EmergencyStop& stop) {
  // Every station's stop, whoever holds command authority (its source is not asked).
  statuses_.clear();
  authority_changed_ = false;
  planner_.set_emergency_stop(stop.engaged());
  collect_statuses();
}

void PlannerAdapter::on_authority_request(const msg::AuthorityRequest& request) {
  statuses_.clear();
  authority_changed_ = false;
  if (authority_.request(request.station().to_string(), from_msg(request.action()),
                         request.request_id(), setpoint_tick_)) {
    fill_authority_state();
  }
}

}  // namespace bolter::planner_service
