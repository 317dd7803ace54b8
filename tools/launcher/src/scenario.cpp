#include "bolter/launcher/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <bolter/goals/scenario_line.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace bolter::launcher {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
  throw ScenarioError(fmt::format("{}:{}: {}", file.string(), line, what));
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file,
                        goals::JointNames joints) {
  Scenario sc;
  sc.file = file;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool ended = false;
  // The arms with a plan ("": the one boom); after the first, only plans, confirms, end follow.
  std::set<std::string> plan_arms;
  double last_time = 0.0;
  while (std::getline(in, raw)) {
    ++line_no;
    const goals::LineResult r = goals::parse_scenario_line(raw, joints);
    if (!r.error.empty()) fail(file, line_no, r.error);
    if (!r.line) continue;  // blank or comment
    if (ended) fail(file, line_no, "a step after 'end' (end must be the last line)");
    const goals::ScenarioLine& l = *r.line;
    if (l.time_s < last_time)
      fail(file, line_no,
           fmt::format("time {} is earlier than the previous step's {}", l.time_s, last_time));
    last_time = l.time_s;
    if (l.is_end()) {
      sc.end_time_s = l.time_s;
      ended = true;
      continue;
    }
    ScenarioStep st;
    st.time_s = l.time_s;
    st.line = line_no;
    st.text = raw.substr(0, raw.find('#'));
    st.arm = l.arm;
    if (!l.plan.empty()) {
      if (!plan_arms.insert(l.arm).second)
        fail(file, line_no,
             l.arm.empty() ? std::string("a second plan line (a scenario runs one bolting plan "
                                         "per boom)")
                           : fmt::format("a second plan line for '{}' (a scenario runs one "
                                         "bolting plan per boom)",
                                         l.arm));
      const std::filesystem::path p = l.plan;
      st.plan = (p.is_relative() ? file.parent_path() / p : p).lexically_normal();
      sc.steps.push_back(st);
      continue;
    }
    if (l.confirm) {
      if (!plan_arms.count(l.arm))
        fail(file, line_no,
             l.arm.empty() ? std::string("confirm before any plan line (it answers a plan)")
                           : fmt::format("'{}: confirm' before a '{}: plan' line (it answers "
                                         "that boom's plan)",
                                         l.arm, l.arm));
      st.confirm = true;
      sc.steps.push_back(st);
      continue;
    }
    if (!plan_arms.empty())
      fail(file, line_no,
           "a goal after the plan line (the plan runs to its last hole: only confirm lines and "
           "end may follow it)");
    if (l.goal->kind == goals::Kind::kEstop)
      fail(file, line_no,
           "estop is not a scenario goal (the launcher sends planner goals; the emergency stop "
           "is bolter-console's 'estop on|off')");
    st.goal = *l.goal;
    st.expect_reject = l.expect_reject;
    sc.steps.push_back(st);
  }
  if (!ended) fail(file, line_no, "missing the final '<time_s> end' line");
  return sc;
}

Scenario parse_scenario_file(const std::filesystem::path& file, goals::JointNames joints) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), file, joints);
}

void check_arms(const Scenario& sc, const std::vector<std::string>& arms) {
  const std::string known = fmt::format("{}", fmt::join(arms, ", "));
  for (const auto& st : sc.steps) {
    // (A confirm line answers a plan of its own arm: the parser has checked that.)
    if (!st.plan.empty() && st.arm.empty() && arms.size() > 1)
      fail(sc.file, st.line,
           fmt::format("a plan line names its boom on a machine with several ({}): "
                       "'{} {}: plan FILE'",
                       known, st.time_s, arms.front()));
    if (st.arm.empty() || std::find(arms.begin(), arms.end(), st.arm) != arms.end()) continue;
    fail(sc.file, st.line,
         arms.empty() ? fmt::format("'{}:': the deployment has one boom (no 'arms' section); "
                                    "its goals name no arm",
                                    st.arm)
                      : fmt::format("'{}:' is not an arm of the deployment ({})", st.arm, known));
  }
}

}  // namespace bolter::launcher
