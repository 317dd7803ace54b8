#pragma once
// The planner service's per-tick logic, without DDS: bolter messages in, bolter messages out,
// bolter::planner in between. main.cpp only wires this to bolter::transport.
//
// Timing (services/planner/README.md): the JointState of plant tick k triggers the setpoints
// of tick k+1 (header.tick = k+1). Before the first complete tick (all six joints' states of
// one tick) the planner does not know where the arm is and publishes nothing; it then holds the
// measured positions. A repeated state of a tick already answered (the emulator re-sends in
// lockstep after a loss) re-publishes the same setpoints; an older tick is ignored.
//
// Goals: per source (OperatorGoal.source), a goal_id at or below the highest one already
// taken is a duplicate (transient-local history, re-delivery) and is ignored. header.tick is
// the goal's effect tick (planner.hpp), 0 = now.
//
// Command authority (bolter/planner/authority.hpp): after the duplicate check, a goal from a
// station (OperatorGoal.source) that does not hold authority is rejected with the reason; one
// sent when nobody holds it grants its station authority. Requests (bolter/authority_request)
// and lapses are decided at setpoint_tick(), the planner's tick, so a lockstep run decides them
// on its ticks. The emergency stop is not a goal: it is obeyed from every station.
#include <array>
#include <bolter/msgs.hpp>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/planner/authority.hpp"
#include "bolter/planner/planner.hpp"
#include "bolter/services/tick_gate.hpp"

namespace bolter::planner_service {

struct AdapterCounters {
  std::uint64_t ticks = 0;            // setpoint sets computed
  std::uint64_t republished = 0;      // setpoint sets re-published for a repeated state
  std::uint64_t stale_states = 0;     // states of an older tick, ignored
  std::uint64_t invalid_states = 0;   // bad joint id or non-finite position, ignored
  std::uint64_t duplicate_goals = 0;  // goal ids already taken from that source
  std::uint64_t goals_accepted = 0;
  std::uint64_t goals_rejected = 0;
  std::uint64_t goals_without_authority = 0;  // of goals_rejected: the station had no authority
};

class PlannerAdapter {
 public:
  // Without a boom (no geometry file) tool-space goals are rejected by the planner.
  explicit PlannerAdapter(const config::Params& params,
                          std::optional<kinematics::Boom> boom = std::nullopt);

  // bolter/joint_state. True when setpoints() holds a set to publish now.
  bool on_joint_state(const msg::JointState& state);
  // Self-clocked runs (no plant): start holding `positions` at tick 0, then one call per period
  // with the tick just "reached" and its wall-clock stamp; always true after start.
  void start_self_clocked(const planner::JointArray& positions, std::int64_t stamp_ns);
  bool on_self_tick(std::uint64_t tick, std::int64_t stamp_ns);

  // bolter/goal and bolter/emergency_stop. Statuses to publish are in statuses().
  void on_goal(const msg::OperatorGoal& goal);
  void on_emergency_stop(const msg::EmergencyStop& stop);
  // bolter/authority_request: decided at setpoint_tick().
  void on_authority_request(const msg::AuthorityRequest& request);

  // bolter/authority_state: the current state (its first value before any decision), and
  // whether the last call changed it (publish it then).
  const msg::AuthorityState& authority_state() const { return authority_state_; }
  bool authority_changed() const { return authority_changed_; }
  const planner::CommandAuthority& authority() const { return authority_; }

  // Outputs of the last call (setpoints: of the last call that returned true).
  std::span<const msg::JointSetpoint> setpoints() const { return setpoints_; }
  // bolter/tool_state: with a boom, the bit's pose of every tick that is a multiple of
  // `period_ticks` (0: none), from the measured positions through the forward kinematics. Set
  // by on_joint_state when it answers the tick after such a tick (whose six states it then
  // holds), empty otherwise.
  void set_tool_state_period(std::uint64_t period_ticks) { tool_period_ = period_ticks; }
  const std::optional<msg::ToolState>& tool_state() const { return tool_state_; }
  std::span<const msg::GoalStatus> statuses() const { return statuses_; }

  bool initialized() const { return planner_.initialized(); }
  bool emergency_stop() const { return planner_.emergency_stop(); }
  const planner::Planner& planner() const { return planner_; }
  // A check of every motion-making goal's path (planner.hpp; the clearance to the other boom).
  void set_path_check(planner::Planner::PathCheck check) {
    planner_.set_path_check(std::move(check));
  }
  const AdapterCounters& counters() const { return counters_; }
  // The tick of the last setpoints computed (0 before any).
  std::uint64_t setpoint_tick() const { return setpoint_tick_; }

 private:
  void step_and_fill(std::uint64_t state_tick);
  void collect_statuses();
  std::int64_t stamp_of(std::uint64_t tick) const;
  void fill_authority_state();

  planner::Planner planner_;
  double ts_;
  std::array<msg::JointSetpoint, planner::kJoints> setpoints_{};
  std::vector<msg::GoalStatus> statuses_;  // capacity reserved: no allocation per tick
  std::uint64_t setpoint_seq_ = 0;
  std::uint64_t status_seq_ = 0;
  std::uint64_t setpoint_tick_ = 0;

  // The tick whose states are being seen, and which joints have reported it; gate_ judges a
  // state's tick against the last one answered once initialised.
  services::TickGate gate_;
  bool have_tick_ = false;
  std::uint64_t state_tick_ = 0;
  unsigned seen_mask_ = 0;
  planner::JointArray first_positions_{};
  // The newest measured position per joint: at the first state of tick k it holds tick k-1's
  // (complete in lockstep), which the planner measures tool-space goals with.
  planner::JointArray latest_positions_{};
  // stamp_ns - tick * Ts of the plant's states: simulated (0) in lockstep, the epoch in real time.
  std::int64_t stamp_offset_ns_ = 0;

  std::map<std::string, std::uint64_t> last_goal_id_;  // per source
  planner::CommandAuthority authority_;
  msg::AuthorityState authority_state_;
  std::uint64_t authority_seq_ = 0;
  bool authority_changed_ = false;
  AdapterCounters counters_;
  std::uint64_t tool_period_ = 0;
  std::optional<msg::ToolState> tool_state_;
  std::uint64_t tool_seq_ = 0;
  void fill_tool_state(std::uint64_t tick);  // of latest_positions_, at `tick`
};

}  // namespace bolter::planner_service
