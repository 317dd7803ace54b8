#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <bolter/transport/catalogue.hpp>
#include <cmath>
#include <map>
#include <set>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/replay_policy.hpp"
#include "bolter/goals/scenario_line.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "recorded.hpp"

namespace bolter::bag {
namespace msg = bolter::msg;

namespace {

// A goal of the recording as a scenario line (bolter::goals' canonical text). Its values come
// from a file, so each is checked to be what a line can hold (goals::from_message: finite
// numbers, a plain pose name; a joint id out of 1..6 is the launcher's to refuse): a pose name
// with a newline would otherwise add lines of its own to the scenario.
std::string goal_line(const Recording& bag, const msg::OperatorGoal& g, double ts, bool rejected,
                      const std::string& arm) {
  const auto bad = [&](const std::string& problem) {
    return recorder::BagError(
        fmt::format("{}: bolter/goal goal_id {}: {}", bag.file().string(), g.goal_id(), problem));
  };
  goals::ScenarioLine line;
  line.time_s = static_cast<double>(g.header().tick()) * ts;
  if (!std::isfinite(line.time_s))
    throw bad(fmt::format("header.tick: {} is not a finite number", line.time_s));
  goals::GoalResult r = goals::from_message(g);
  if (!r.goal) throw bad(r.error);  // from_message shows the fields printable
  line.goal = std::move(r.goal);
  line.expect_reject = rejected;
  line.arm = arm;
  return fmt::format("{}\n", goals::format(line));
}

}  // namespace

recorder::FileRow recorded_file(const Recording& bag, const std::string& role) {
  for (auto& f : bag.files())
    if (f.role == role) return f;
  throw recorder::BagError(bag.file().string() + ": the recording holds no " + role +
                           " file (record with bolter-recorder --" + role + " FILE, or give --" +
                           role + ")");
}

std::vector<std::string> recorded_arms(const Recording& bag) {
  std::set<std::string> arms;
  for (const auto& t : bag.topics())
    if (const auto split = transport::split_arm_topic(t.name);
        split && split->second == "bolter/joint_state")
      arms.insert(split->first);
  return {arms.begin(), arms.end()};
}

std::vector<std::string> arm_topics(const std::vector<std::string>& topics,
                                    const std::vector<std::string>& arms) {
  if (arms.empty()) return topics;
  std::vector<std::string> out;
  for (const auto& name : topics) {
    const auto* t = transport::find_topic(name);
    if (t == nullptr || !t->per_arm) {
      out.push_back(name);
      continue;
    }
    for (const auto& arm : arms) out.push_back(transport::arm_topic(arm, *t));
  }
  return out;
}

ReplayPlan replay_plan(const Recording& bag, double ts) {
  ReplayPlan plan;
  auto arms = recorded_arms(bag);
  const bool several = !arms.empty();
  if (!several) arms.emplace_back();  // one boom: the plain names
  // One goal and the arm it went to, by goal_id: re-deliveries collapse.
  std::map<std::uint64_t, std::pair<std::string, msg::OperatorGoal>> goals;
  std::map<std::uint64_t, bool> rejected;
  for (const auto& arm : arms) {
    const auto topic = [&](const char* plain) { return transport::arm_topic(arm, plain); };
    const auto states_topic = topic("bolter/joint_state");
    if (!bag.find_topic(states_topic))
      throw recorder::BagError(bag.file().string() + ": no " + states_topic + " recorded");
    const auto states = samples_of<msg::JointState>(bag, states_topic);
    if (states.empty())
      throw recorder::BagError(bag.file().string() + ": no joint state recorded on " +
                               states_topic);
    std::uint64_t ticks = 0;
    for (const auto& s : states) ticks = std::max(ticks, s.header().tick() + 1);
    // A replay runs as many ticks as the recording's last joint state: bounded by what the file
    // holds (at least one joint state per tick), so a forged tick cannot make it run for ever.
    if (ticks > states.size())
      throw recorder::BagError(fmt::format(
          "{}: {}: header.tick {} in a recording of {} joint states (a recorded run has one "
          "per joint and tick)",
          bag.file().string(), states_topic, ticks - 1, states.size()));
    plan.ticks = std::max(plan.ticks, ticks);
    for (const auto& s : samples_of<msg::GoalStatus>(bag, topic("bolter/goal_status")))
      if (s.state() == msg::GOAL_REJECTED) rejected[s.goal_id()] = true;
    for (auto& g : samples_of<msg::OperatorGoal>(bag, topic("bolter/goal")))
      if (!goals.emplace(g.goal_id(), std::pair{arm, g}).second && goals[g.goal_id()].first != arm)
        throw recorder::BagError(
            fmt::format("{}: goal_id {} was sent to two arms", bag.file().string(), g.goal_id()));
  }
  std::vector<std::pair<std::string, msg::OperatorGoal>> ordered;
  for (auto& [id, g] : goals) ordered.push_back(g);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) {
    return a.second.header().tick() < b.second.header().tick();
  });
  plan.scenario = fmt::format("# replay of {}: {} goals, {} ticks\n",
                              printable(bag.file().string()), ordered.size(), plan.ticks);
  for (const auto& [arm, g] : ordered)
    plan.scenario += goal_line(bag, g, ts, rejected.count(g.goal_id()) > 0, arm);
  goals::ScenarioLine end;
  end.time_s = static_cast<double>(plan.ticks) * ts;
  plan.scenario += fmt::format("{}\n", goals::format(end));
  plan.goals = ordered.size();
  return plan;
}

std::string replay_deployment(const std::string& yaml_text, const fs::path& original_file,
                              const fs::path& params,
                              const std::vector<std::string>& recorder_args) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw recorder::BagError(original_file.string() + ": not a deployment: " + e.what());
  }
  if (!root.IsMap() || !root["processes"] || !root["processes"].IsSequence())
    throw recorder::BagError(original_file.string() + ": not a deployment (no processes list)");
  root["params"] = fs::absolute(params).string();
  const auto base = original_file.parent_path();
  for (const char* key : {"transport_profile", "geometry"})  // the files it names, as given
    if (root[key] && root[key].IsScalar()) {
      const fs::path file = root[key].as<std::string>();
      if (file.is_relative()) root[key] = (base / file).lexically_normal().string();
    }
  YAML::Node processes(YAML::NodeType::Sequence);
  for (const auto& p : root["processes"]) {
    YAML::Node q = YAML::Clone(p);
    const auto service = q["service"] ? q["service"].as<std::string>() : std::string();
    if (fs::path(service).filename() == "bolter-recorder") continue;  // replaced below
    if (service.find('/') != std::string::npos && fs::path(service).is_relative())
      q["service"] = (base / service).lexically_normal().string();
    processes.push_back(q);
  }
  YAML::Node rec;
  rec["name"] = "replay_recorder";
  rec["service"] = "bolter-recorder";
  for (const auto& a : recorder_args) rec["args"].push_back(a);
  processes.push_back(rec);
  root["processes"] = processes;
  YAML::Emitter out;
  out << root;
  return std::string("# generated by bolter-bag check from ") + original_file.string() + "\n" +
         out.c_str() + "\n";
}

}  // namespace bolter::bag
