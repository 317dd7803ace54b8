#pragma once
// The setpoint planner of the six-joint arm (no DDS): operator goals in, one setpoint per joint
// and tick out.
//
// Motions. A point-to-point move of all six joints follows the straight line in joint space
//   x_i(t) = x0_i + D_i u(t),  D_i = target_i - x0_i,  u: 0 -> 1,
// where u(t) is one jerk-limited rest-to-rest profile (profile.hpp) whose limits are the
// tightest of the joints' own: V_u = min_i vmax_i/|D_i|, A_u = min_i amax_i/|D_i|,
// J_u = min_i jmax_i/|D_i|. So every joint starts and finishes at the same tick, the slowest
// joint sets the duration, the others are its time-scaled copies (|v_i| = |D_i| u' <= vmax_i),
// and a stop (below) stays on the line. When a joint has no jerk limit configured, it is taken
// as 2 amax^2 / vmax (the jerk ramps last half the time needed to reach full speed).
//
// Goals (each with an id and an effect tick T: the motion's time origin. The setpoint of tick T
// is where the goal starts from, the setpoint of T+1 the first that it changes; T = 0, or a tick
// the planner has already published, means the last published tick):
//   move / pose  the line above, optionally stretched to a requested duration;
//   jog          one joint at a constant velocity (|v| <= vmax) towards its position limit, or
//                over the distance v * jog_duration_s; it brakes to rest at the limit. The
//                same jog (joint and velocity) arriving while it runs continues it without a
//                stop, on to v * jog_duration_s from where it is (a station's deadman renewal);
//   stop / hold  the shortest jerk-limited deceleration to rest within each joint's
//                stop_deceleration_m_s2, along the current line, then hold (hold never jumps:
//                it is a stop; the immediate hold is the emergency stop).
// A goal that arrives during a motion first stops that motion (controlled, as above), then runs
// from where the stop ends; the interrupted goal reports stopped. A goal that is rejected
// disturbs nothing.
//
// Validation: what is wrong in itself (NaN/inf, targets outside the position limits, unknown
// pose, bad joint id, jog faster than the limit, negative durations, emergency stop engaged) is
// rejected by submit(); what depends on where the arm is (a requested duration shorter than the
// limits allow, a jog into the limit it is already at) is decided when the goal is activated:
// inside submit() for a goal due now (so its accepted/rejected status exists before the next
// tick, which lockstep runs rely on), or in the step that reaches its effect tick. Every
// rejection carries a reason naming the joint and the numbers.
//
// Per tick: step(tick) evaluates closed-form profiles; it never allocates (tested).
#include <array>
#include <bolter/msgs.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/kinematics/boom.hpp"
#include "bolter/planner/profile.hpp"
#include "bolter/planner/tool_path.hpp"

namespace bolter::planner {

inline constexpr int kJoints = config::kJointCount;
using JointArray = std::array<double, kJoints>;

struct JointSetpointSample {
  double position = 0.0;      // m
  double velocity = 0.0;      // m/s
  double acceleration = 0.0;  // m/s^2
};
using ArmSetpoint = std::array<JointSetpointSample, kJoints>;

// The IDL's goal kinds (GOAL_MOVE_JOINTS, GOAL_NAMED_POSE, GOAL_JOG, GOAL_STOP, GOAL_HOLD); a
// value outside them is rejected with its number.
using GoalKind = msg::GoalKind;

struct Goal {
  std::uint64_t id = 0;  // non-zero, chosen by the sender
  GoalKind kind = GoalKind::GOAL_HOLD;
  JointArray target{};            // kMoveJoints, m
  std::string pose_name;          // kNamedPose
  int jog_joint = 0;              // kJog, 1..6
  double jog_velocity = 0.0;      // kJog, m/s, signed
  double jog_duration_s = 0.0;    // kJog, 0 = to the limit (until the next goal)
  double duration_s = 0.0;        // kMoveJoints / kNamedPose: 0 = as fast as the limits allow
  std::uint64_t effect_tick = 0;  // motion time origin; 0 = the last published tick
  std::array<double, 3> tool_position{};   // GOAL_TOOL_POSE: the bit, machine frame, m
  std::array<double, 3> tool_direction{};  // GOAL_TOOL_POSE: the feed axis (any length)
  double feed_distance = 0.0;              // GOAL_FEED: m along the feed axis, signed
};

// The IDL's goal states (GOAL_ACCEPTED, GOAL_REJECTED, GOAL_ACTIVE, GOAL_COMPLETED,
// GOAL_STOPPED): one model from the planner to GoalStatus, names from its generated traits.
using GoalState = msg::GoalState;

struct GoalEvent {
  std::uint64_t goal_id = 0;
  GoalState state = GoalState::GOAL_ACCEPTED;
  std::uint64_t tick = 0;           // accepted/active: the motion's origin; completed: its end
  double planned_duration_s = 0.0;  // kAccepted: duration of the motion, s
  std::array<char, 200> reason{};   // NUL-terminated; empty for accepted/active/completed
  std::string_view reason_view() const { return reason.data(); }
};

struct SubmitResult {
  bool queued = false;  // accepted (decided now) or scheduled (decided at its effect tick)
  std::string reason;   // why not, when !queued
};

enum class PlannerMode { kUninitialized, kHolding, kMoving, kJogging, kStopping, kEmergencyHold };

class Planner {
 public:
  static constexpr std::size_t kMaxPending = 16;
  static constexpr std::size_t kMaxEvents = 2 * kMaxPending + 8;

  // Without a boom, tool-space goals (GOAL_TOOL_POSE, GOAL_FEED) are rejected.
  explicit Planner(const config::Params& params,
                   std::optional<kinematics::Boom> boom = std::nullopt);
  // Tool-space goals: the drill bit's pose. A GOAL_TOOL_POSE target is solved through the IK
  // (seeded from where the motion starts, the feed at the geometry's positioning extension);
  // an unreachable, out-of-limit or singular target is rejected with the IK's reason. The
  // motion is the straight line of tool_path.hpp when every grid point solves, else the joint
  // space line to the IK's solution; the accepted status's reason says which and why. GOAL_FEED
  // moves drill_feed alone (the bit moves along the feed axis, one to one). A tool-space goal
  // completes kSettleS after its motion ends, its status reason giving the bit's positioning
  // error from the measured rods (observe()) through the forward kinematics.
  // The shaped reference ends ~0.31 s after the setpoints (ZVD), and the loop's time constant is
  // ~1/(kp Kv) = 0.14 s (deploy/params/joints.yaml): 1.5 s leaves it more than eight of them.
  static constexpr double kSettleS = 1.5;
  // The measured rod extensions of a complete plant tick (the adapter: before step()).
  void observe(const JointArray& measured_positions);

  // Starts holding at the measured positions of plant tick `tick` (the first state seen).
  void initialize(std::uint64_t tick, const JointArray& measured_positions);
  bool initialized() const { return mode_ != PlannerMode::kUninitialized; }

  // Validates the goal; one due now (effect tick 0 or already published, planner initialized)
  // is activated at once, a later one is scheduled and activated by the step that needs it.
  // Goals due at the same tick are activated in the order submitted.
  SubmitResult submit(const Goal& goal);

  // Engaged: the setpoints freeze at the last published one (velocity 0) from now on, the
  // active and scheduled goals are stopped, new goals are rejected until released.
  void set_emergency_stop(bool engaged);
  bool emergency_stop() const { return estop_; }

  // The setpoint for plant tick `tick` (the planner is asked for tick k+1 on the state of tick
  // k). A tick at or before the last one returns the last setpoint again with no events.
  const ArmSetpoint& step(std::uint64_t tick);
  const ArmSetpoint& setpoint() const { return out_; }
  const std::optional<kinematics::Boom>& boom() const { return boom_; }
  // Events of the last call to submit, set_emergency_stop or step, in order.
  std::span<const GoalEvent> events() const { return {events_.data(), event_count_}; }
  // Goal the current setpoints serve (0 = none / holding).
  std::uint64_t active_goal_id() const { return motion_.goal_id; }
  PlannerMode mode() const { return mode_; }
  std::uint64_t last_tick() const { return last_tick_; }
  double sample_time_s() const { return ts_; }

  // Where the setpoints will be at `tick` (>= last_tick()) if no goal other than those
  // accepted arrives: along the running motion, then the one its stop hands over to, then at
  // rest at the end (planned_path.cpp). Goals still pending (a later effect tick) are not in
  // it. planned_end_tick(): the first tick from which the path is at rest.
  JointArray planned_at(std::uint64_t tick) const;
  std::uint64_t planned_end_tick() const;

  // A check of every motion a goal would make before it is accepted: given the path (rod
  // extensions at a tick, from the goal's tick until it is at rest, through the stop of what
  // runs now) and its first and last ticks, what is wrong with it (the goal is rejected with
  // that reason), or nothing. The clearance to a machine's other boom (clearance.hpp).
  using PathCheck = std::function<std::optional<std::string>(
      const std::function<JointArray(std::uint64_t)>& path, std::uint64_t from, std::uint64_t to)>;
  void set_path_check(PathCheck check) { path_check_ = std::move(check); }

  // Minimum duration of a move from `from` to `to` within the limits (0 if no joint moves),
  // and the joint (1..6) whose limits set it (0 if none).
  double minimum_move_duration(const JointArray& from, const JointArray& to,
                               int* slowest_joint = nullptr) const;

 private:
  struct JointLimits {
    double position_min = 0.0;
    double position_max = 0.0;
    double velocity = 0.0;
    double acceleration = 0.0;
    double jerk = 0.0;
    double stop_deceleration = 0.0;
  };
  struct Pending {
    std::uint64_t id = 0;
    GoalKind kind = GoalKind::GOAL_HOLD;
    JointArray target{};
    int jog_joint = 0;
    double jog_velocity = 0.0;
    double jog_duration_s = 0.0;
    double duration_s = 0.0;
    std::uint64_t effect_tick = 0;
    std::array<double, 3> tool_position{};
    std::array<double, 3> tool_direction{};
    double feed_distance = 0.0;
  };
  // A motion along x = origin + delta * u(t), u from profile, t = (tick - start_tick) Ts.
  struct Motion {
    enum class Kind { kNone, kMove, kJog, kStop } kind = Kind::kNone;
    std::uint64_t goal_id = 0;
    JointArray origin{};
    JointArray delta{};
    JerkProfile profile;
    ProfileLimits stop_limits{};  // u-space limits a stop of this motion uses
    std::uint64_t start_tick = 0;
    JointArray end{};   // positions at the end (exact target for moves)
    int path = -1;      // index into paths_: the rods follow that tool path along u
    bool tool = false;  // a tool-space goal: measured when it settles
    Eigen::Vector3d tool_target{0, 0, 0};
    Eigen::Vector3d tool_direction{0, 0, 1};
    int jog_joint = 0;  // a jog's joint and velocity (jog.cpp: continue_jog)
    double jog_velocity = 0.0;
  };
  // A tool-space goal whose motion ended: completed with the measured bit error at `due`.
  struct Measurement {
    std::uint64_t goal_id = 0;
    std::uint64_t due = 0;
    Eigen::Vector3d target{0, 0, 0};
    Eigen::Vector3d direction{0, 0, 1};
  };

  JointArray positions_of(const Motion& m, const ProfileState& u) const;
  // The path along `first` (kind kNone: none) until its end, then along `then` from its
  // start_tick, then at rest at its end (planned_path.cpp).
  JointArray path_through(const Motion& first, const Motion& then, std::uint64_t tick) const;
  void write_output(const Motion& m, const ProfileState& u);
  // A stop of `m` from its state at `tick`.
  Motion stop_of(const Motion& m, std::uint64_t tick) const;
  bool plan_move(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection);
  // Jogs (jog.cpp). continue_jog: a running jog continued by g without a stop, if it can be.
  bool plan_jog(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection);
  bool continue_jog(const Pending& g, std::uint64_t tick);
  // Tool-space goals (tool_goals.cpp); `note` is the accepted status's reason.
  bool plan_tool(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection,
                 GoalEvent& note);
  bool plan_feed(const Pending& g, const JointArray& from, Motion& out, GoalEvent& rejection,
                 GoalEvent& note);
  std::string validate_tool(const Goal& goal, Pending& p) const;
  void finish_measurement(std::uint64_t tick);
  bool activate(const Pending& g, std::uint64_t anchor);
  // Completes (and hands over) every motion that ends at or before `tick`.
  void settle(std::uint64_t tick);
  std::uint64_t end_tick(const Motion& m) const;
  void write_at(std::uint64_t tick);
  void start_motion(Motion m, std::uint64_t tick);
  void hold_at(const JointArray& positions);
  GoalEvent& emit(std::uint64_t goal_id, GoalState state, std::uint64_t tick);
  std::string joint_label(int id) const;

  PathCheck path_check_;
  std::optional<kinematics::Boom> boom_;
  std::array<ToolPath, 2> paths_{};  // the running motion's and the newly planned one's
  JointArray observed_{};
  bool have_observed_ = false;
  Measurement measurement_;  // goal_id 0: none

  std::array<JointLimits, kJoints> limits_{};
  std::array<std::string, kJoints> names_{};
  std::vector<config::Pose> poses_;
  double ts_ = 1e-3;

  PlannerMode mode_ = PlannerMode::kUninitialized;
  Motion motion_;                   // what the setpoints follow now (kind kNone = holding)
  Motion next_;                     // started when the current stop ends (kind kNone = none)
  std::uint64_t stop_goal_id_ = 0;  // a stop/hold goal that completes when the arm is at rest
  JointArray hold_{};
  ArmSetpoint out_{};
  std::uint64_t last_tick_ = 0;  // the last tick whose setpoint was computed

  std::array<Pending, kMaxPending> pending_{};
  std::size_t pending_count_ = 0;

  bool estop_ = false;

  std::array<GoalEvent, kMaxEvents> events_{};
  std::size_t event_count_ = 0;
};

std::string_view to_string(PlannerMode m);

}  // namespace bolter::planner
