#include "bolter/goals/scenario_line.hpp"

#include <fmt/format.h>

namespace bolter::goals {

LineResult parse_scenario_line(std::string_view text, JointNames names) {
  LineResult r;
  std::vector<std::string> w = split_words(text);
  if (w.empty()) return r;
  ScenarioLine l;
  std::string error;
  const auto t = parse_number(w[0], "time", error);
  if (!t) {
    // A console command file's line has no time: say how a scenario line reads.
    r.error = fmt::format(
        "{} (a scenario line is 'TIME GOAL', e.g. '0.5 pose home', or 'TIME end')", error);
    return r;
  }
  if (*t < 0) {
    r.error = fmt::format("time: '{}' is negative", w[0]);
    return r;
  }
  l.time_s = *t;
  if (w.size() < 2) {
    r.error = fmt::format("nothing after the time '{}' (expected 'TIME GOAL' or 'TIME end')", w[0]);
    return r;
  }
  if (w[1].size() > 1 && w[1].back() == ':') {
    // Which arms exist is the deployment's (the launcher checks the name against it).
    l.arm = w[1].substr(0, w[1].size() - 1);
    w.erase(w.begin() + 1);
    if (w.size() < 2 || w[1] == "end") {
      r.error = fmt::format(
          "'{}:' needs a goal, plan or confirm after it (e.g. '1.0 {}: pose drill'; end is "
          "every boom's)",
          l.arm, l.arm);
      return r;
    }
  }
  if (w.back() == "expect-reject") {
    l.expect_reject = true;
    w.pop_back();
    if (w.size() < 2) {
      r.error = "expect-reject needs a goal before it (e.g. '0.5 pose drill expect-reject')";
      return r;
    }
  }
  if (w[1] == "plan" || w[1] == "confirm") {
    const bool plan = w[1] == "plan";
    if (l.expect_reject || w.size() != (plan ? 3u : 2u)) {
      r.error = plan ? std::string("plan needs one FILE (a bolting plan, common/bolting)")
                     : fmt::format("confirm takes no arguments, got '{}'",
                                   w.size() > 2 ? w[2] : std::string("expect-reject"));
      return r;
    }
    if (plan)
      l.plan = w[2];
    else
      l.confirm = true;
    r.line = l;
    return r;
  }
  if (w[1] == "end") {
    if (w.size() > 2 || l.expect_reject) {
      r.error = fmt::format("end takes no arguments, got '{}'",
                            w.size() > 2 ? w[2] : std::string("expect-reject"));
      return r;
    }
    r.line = l;
    return r;
  }
  GoalResult g = parse(std::span<const std::string>(w).subspan(1), names);
  if (!g.goal) {
    r.error = std::move(g.error);
    return r;
  }
  l.goal = std::move(g.goal);
  r.line = std::move(l);
  return r;
}

std::string format(const ScenarioLine& l) {
  const std::string arm = l.arm.empty() ? "" : l.arm + ": ";
  if (!l.plan.empty()) return fmt::format("{} {}plan {}", l.time_s, arm, l.plan);
  if (l.confirm) return fmt::format("{} {}confirm", l.time_s, arm);
  return fmt::format("{} {}{}{}", l.time_s, arm, l.goal ? format(*l.goal) : std::string("end"),
                     l.expect_reject ? " expect-reject" : "");
}

}  // namespace bolter::goals
