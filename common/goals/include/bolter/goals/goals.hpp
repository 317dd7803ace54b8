#pragma once
// The operator-goal language shared by the console, the launcher's scenarios and bolter-bag's
// replay scenarios (grammar: common/goals/README.md). Text -> Goal -> OperatorGoal and back;
// DDS-free (the generated message classes are plain data).
//
//   auto r = bolter::goals::parse("jog boom_lift 0.05 for 2", joint_names);
//   if (!r.goal) fail(r.error);          // the error quotes the offending word
//   format(*r.goal) == "jog 1 0.05 for 2"  // canonical text; parse(format(g)) == g
#include <array>
#include <bolter/msgs.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::goals {

enum class Kind { kMove, kPose, kJog, kStop, kHold, kEstop, kToolPose, kFeed };

struct Goal {
  Kind kind = Kind::kHold;
  std::array<double, 6> targets{};        // kMove: joint targets, m
  std::string pose;                       // kPose: a pose of the planner's parameter file
  int joint = 0;                          // kJog: joint id 1..6
  double velocity = 0.0;                  // kJog: m/s, signed, not 0
  double jog_seconds = 0.0;               // kJog: 0 = until the next goal (or the joint's limit)
  double duration = 0.0;                  // kMove/kPose: 0 = as fast as the limits allow
  bool engage = false;                    // kEstop: on (true) / off
  std::array<double, 3> tool_position{};  // kToolPose: the bit, machine frame, m
  std::array<double, 3> tool_direction{0.0, 0.0, 1.0};  // kToolPose: the feed axis (not 0)
  double feed = 0.0;  // kFeed: m along the feed axis, not 0 (+ approach, - retract)
  bool operator==(const Goal&) const = default;
};

// Joint names in id order (names[0] is joint 1); empty: joints by id only.
using JointNames = std::span<const std::string>;

// A goal, or an error message naming the offending word (no file/line prefix).
struct GoalResult {
  std::optional<Goal> goal;
  std::string error;
};

// The goal commands: move, pose, jog, stop, hold, estop, drill-at, approach, retract.
bool is_goal_command(std::string_view word);
std::string_view goal_commands();  // "move, pose, jog, stop, hold, estop, drill-at, ..."

// One goal from its words (`words[0]` is the command).
GoalResult parse(std::span<const std::string> words, JointNames names = {});
// One goal from a line; text after '#' is a comment.
GoalResult parse(std::string_view text, JointNames names = {});

// Canonical text: shortest round-trip numbers, joints by id, "for S" for a timed jog, zero
// durations left out. parse(format(g)) == g for every goal parse returns.
std::string format(const Goal& g);

// The goal's fields of an OperatorGoal (kind, target, pose_name, jog_*, duration_s); header,
// goal_id and source are the sender's. Not for kEstop (throws std::invalid_argument).
msg::OperatorGoal to_message(const Goal& g);
// A received/recorded goal, or an error naming the field that text cannot hold (an unknown
// kind, a non-finite number, a negative duration, a pose name that is not one plain word).
// Ranges (joint 1..6, velocity not 0) stay the planner's to judge: they are kept as they are.
GoalResult from_message(const msg::OperatorGoal& m);

// "accepted", "rejected", ... (the IDL's enumerator names without GOAL_, lower case);
// "?" for a value outside the enum.
std::string_view state_name(msg::GoalState s);

// The goal commands' help lines (console help, README).
std::string_view help_text();

// Splits a line into words, dropping text after '#'.
std::vector<std::string> split_words(std::string_view line);

// A finite number written in full, or an error "WHAT: 'word' is not a (finite) number".
std::optional<double> parse_number(const std::string& word, std::string_view what,
                                   std::string& error);

}  // namespace bolter::goals
