#pragma once
// A scenario is a list of timed operator goals, one per line: "TIME GOAL [expect-reject]",
// closed by "TIME end" (the grammar: common/goals/README.md). Times are simulated seconds from
// the start of the run, non-decreasing; end is the last line. A goal line ending in
// "expect-reject" must be rejected by the planner (the run fails if it accepts it). Joints are
// named when the deployment has a parameter file, else given by id.
//
// Bolting plans (lockstep): "TIME [ARM:] plan FILE" (relative to the scenario's folder) runs
// the plan hole by hole from TIME (common/bolting runner.hpp); each "TIME [ARM:] confirm" line
// is the operator's go-ahead at that plan's next confirmation point, given when the plan reaches
// it or at TIME, whichever is later. One plan per boom; the booms' plans run side by side. Plans
// are the scenario's last goals: only plan, confirm and end lines follow the first.
#include <bolter/goals/goals.hpp>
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
  double time_s = 0.0;
  goals::Goal goal;            // never kEstop (the launcher sends planner goals only)
  std::filesystem::path plan;  // a plan line: the bolting plan's file (absolute)
  bool confirm = false;        // a confirm line
  bool expect_reject = false;
  std::string arm;   // "ARM:" before the goal, plan or confirm: that boom's; empty: every boom's
  int line = 0;      // for messages
  std::string text;  // the line as written
};

struct Scenario {
  std::filesystem::path file;
  std::vector<ScenarioStep> steps;
  double end_time_s = 0.0;
  bool has_plan() const {
    for (const auto& s : steps)
      if (!s.plan.empty()) return true;
    return false;
  }
};

// `joints`: the joints' names in id order (jog by name); empty: ids only.
Scenario parse_scenario(const std::string& text, const std::filesystem::path& file,
                        goals::JointNames joints = {});
Scenario parse_scenario_file(const std::filesystem::path& file, goals::JointNames joints = {});

// Every arm a step names is one of `arms` (the deployment's; empty: a one-boom machine, where a
// step names none), and on a machine with several booms every plan and confirm line names its
// boom; throws ScenarioError naming the line.
void check_arms(const Scenario& sc, const std::vector<std::string>& arms);

}  // namespace bolter::launcher
