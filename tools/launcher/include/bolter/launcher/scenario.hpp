#pragma once
// A scenario is a list of timed operator goals, one per line:
//
//   # comment
//   <time_s> move <q1> ... <q6> [duration <s>]   six joint targets, m
//   <time_s> pose <NAME> [duration <s>]          a named pose of the planner's configuration
//   <time_s> jog <joint 1..6> <velocity m/s> [for <s>]
//   <time_s> stop                                controlled stop, then hold
//   <time_s> hold                                hold the current setpoints
//   <time_s> end                                 the run ends here (required, last line)
//
// Any goal line may end with "expect-reject" (the planner must reject it; the run fails if it
// accepts). Times are simulated seconds from the start of the run, non-decreasing.
#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace bolter::launcher {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScenarioStep {
  enum class Kind { kMove, kPose, kJog, kStop, kHold };
  double time_s = 0.0;
  Kind kind = Kind::kHold;
  std::array<double, 6> target{};  // kMove
  std::string pose;                // kPose
  int jog_joint = 0;               // kJog
  double jog_velocity = 0.0;       // kJog
  double jog_duration_s = 0.0;     // kJog, 0 = until the next goal
  double duration_s = 0.0;         // kMove/kPose, 0 = as fast as the limits allow
  bool expect_reject = false;
  int line = 0;      // for messages
  std::string text;  // the line as written
};

struct Scenario {
  std::filesystem::path file;
  std::vector<ScenarioStep> steps;
  double end_time_s = 0.0;
};

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file);
Scenario parse_scenario_file(const std::filesystem::path& file);

}  // namespace bolter::launcher
