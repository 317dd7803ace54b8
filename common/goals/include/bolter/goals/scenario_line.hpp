#pragma once
// A scenario line: a goal command with a time in front, "T [ARM:] COMMAND [expect-reject]"
// (ARM: the boom it is for on a machine with several; without it, every boom), a bolting
// plan "T [ARM:] plan FILE" (common/bolting), the operator's go-ahead at a plan's confirmation
// point "T [ARM:] confirm", or the closing "T end" (common/goals/README.md). The file-level rules
// (non-decreasing times, end last) are the scenario reader's.
#include <optional>
#include <string>
#include <string_view>

#include "bolter/goals/goals.hpp"

namespace bolter::goals {

struct ScenarioLine {
  double time_s = 0.0;         // simulated seconds from the start of the run, >= 0
  std::string arm;             // "left:": the boom the goal is for; empty: every boom
  std::optional<Goal> goal;    // nullopt: "end", "plan" or "confirm"
  bool expect_reject = false;  // the planner must reject this goal
  std::string plan;            // "plan FILE": the file as written
  bool confirm = false;        // "confirm"
  bool is_end() const { return !goal && plan.empty() && !confirm; }
  bool operator==(const ScenarioLine&) const = default;
};

// A line, or an error naming the offending word; a blank or comment line gives neither.
struct LineResult {
  std::optional<ScenarioLine> line;
  std::string error;
};

LineResult parse_scenario_line(std::string_view text, JointNames names = {});

// Canonical text, "T [ARM: ]COMMAND[ expect-reject]", "T [ARM: ]plan FILE",
// "T [ARM: ]confirm" or "T end" (no newline).
std::string format(const ScenarioLine& l);

}  // namespace bolter::goals
