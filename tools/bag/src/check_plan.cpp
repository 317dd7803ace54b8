#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/replay_policy.hpp"
#include "bolter/config/params.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "bolter/services/transport_profile.hpp"

namespace bolter::bag {
namespace {

constexpr std::int64_t kMaxWritersPerTopic = 64;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw recorder::BagError(p.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void check_stored_params(std::string_view content, const std::string& where) {
  if (content.size() > kMaxStoredFileBytes)
    throw recorder::BagError(fmt::format("{}: content: {} bytes (at most {} accepted)", where,
                                         content.size(), kMaxStoredFileBytes));
  if (!valid_utf8(content)) throw recorder::BagError(where + ": content: not UTF-8 text");
  if (const auto depth = flow_nesting(content); depth > kMaxYamlNesting)
    throw recorder::BagError(fmt::format("{}: content: nested {} levels deep (at most {})", where,
                                         depth, kMaxYamlNesting));
  try {
    (void)config::parse_params(content, "params.yaml");
  } catch (const config::ConfigError& e) {
    throw recorder::BagError(where + ": " + e.what());
  }
}

std::string checked_recorded_params(const BagReader& bag) {
  const auto f = recorded_file(bag, "params");
  check_stored_params(f.content, fmt::format("{}: stored parameter file '{}'", bag.file().string(),
                                             printable(f.path, 256)));
  return f.content;
}

namespace {

// Every sample of the compared topics decodes: a malformed one is reported now, not after the
// replay ran.
template <class T>
void all_decode(const BagReader& bag, const std::string& topic) {
  const auto* t = bag.find_topic(topic);
  if (!t) return;
  recorder::SampleFilter f;
  f.topic_ids = {t->id};
  T s;
  bag.for_each_sample(f, [&](const recorder::SampleView& v) {
    if (!recorder::decode(v.data, s))
      throw recorder::BagError(fmt::format("{}: {}: sample {} (row id) is not a well-formed {}",
                                           bag.file().string(), topic, v.id, t->type_name));
    return true;
  });
}

}  // namespace

CheckPlan plan_check(const BagReader& bag, const CheckInputs& in) {
  const auto meta = bag.metadata();
  const auto mode_it = meta.find("mode");
  const std::string mode = mode_it != meta.end() ? mode_it->second : "";
  if (mode != "lockstep")
    throw recorder::BagError(
        bag.file().string() + ": check replays lockstep recordings only (this one is " +
        (mode.empty() ? std::string("of unknown mode: record with --meta mode={mode}")
                      : "'" + printable(mode, 64) + "'") +
        ")");
  CheckPlan plan;
  recorder::FileRow dep;
  if (in.deployment.empty()) dep = recorded_file(bag, "deployment");
  double ts = 0;
  if (in.params.empty()) {
    plan.params_text = checked_recorded_params(bag);
    ts = config::parse_params(plan.params_text, "params.yaml").sample_time_s();
    plan.params_file = in.work / "params.yaml";
  } else {
    plan.params_file = fs::absolute(in.params);
    ts = config::load_params(in.params.string()).sample_time_s();
  }
  // The recorded transport profile (bolter-recorder --profile), checked as strictly as the
  // services read it, for a replay that runs what the recording ran.
  for (const auto& f : bag.files())
    if (f.role == "transport_profile") {
      const auto where = fmt::format("{}: stored transport profile '{}'", bag.file().string(),
                                     printable(f.path, 256));
      if (f.content.size() > kMaxStoredFileBytes || !valid_utf8(f.content) ||
          flow_nesting(f.content) > kMaxYamlNesting)
        throw recorder::BagError(where + ": content: not a small UTF-8 YAML file");
      try {
        (void)services::parse_transport_profile(f.content, "transport_profile.yaml");
      } catch (const services::ProfileError& e) {
        throw recorder::BagError(where + ": " + e.what());
      }
      plan.profile_text = f.content;
      plan.profile_file = in.work / "transport_profile.yaml";
    }
  plan.replay = replay_plan(bag, ts);
  all_decode<msg::JointState>(bag, "bolter/joint_state");
  all_decode<msg::ValveCommand>(bag, "bolter/valve_command");

  std::vector<std::string> rec_args = {"--out",
                                       (in.work / "replay.bag").string(),
                                       "--overwrite",
                                       "--topics",
                                       "bolter/goal,bolter/goal_status,bolter/joint_state,"
                                       "bolter/valve_command",
                                       "--meta",
                                       "mode={mode}"};
  // A larger socket receive buffer: a recorder starved of CPU must not drop what it compares.
  if (!in.recorder_dds_config.empty())
    rec_args.insert(rec_args.end(),
                    {"--dds-vendor", "cyclone", "--dds-config", in.recorder_dds_config.string()});
  // READY once as many writers are matched as the recording had.
  std::map<std::int64_t, std::int64_t> writers_per_topic;
  for (const auto& w : bag.writers()) ++writers_per_topic[w.topic_id];
  for (const auto& name : in.topics)
    if (const auto* t = bag.find_topic(name)) {
      const auto n = writers_per_topic[t->id];
      if (n > kMaxWritersPerTopic)
        throw recorder::BagError(fmt::format("{}: writers: {} writers of {} (at most {})",
                                             bag.file().string(), n, name, kMaxWritersPerTopic));
      rec_args.insert(rec_args.end(), {"--expect", fmt::format("{}={}", name, n)});
    }
  // Mixed vendors: the writer's side may accept the recorder up to ~1 s after ours.
  const std::vector<std::string> mixed_args = {"--ready-delay-ms", "1500"};
  if (!in.deployment.empty()) {  // the user's own file: trusted as given
    const auto text = slurp(in.deployment);
    plan.deployment =
        replay_deployment(text, fs::absolute(in.deployment), plan.params_file, rec_args);
    if (plan.deployment.find("vendor: fast") != std::string::npos &&
        plan.deployment.find("vendor: cyclone") != std::string::npos) {
      rec_args.insert(rec_args.end(), mixed_args.begin(), mixed_args.end());
      plan.deployment =
          replay_deployment(text, fs::absolute(in.deployment), plan.params_file, rec_args);
    }
  } else {
    const auto where =
        fmt::format("{}: stored deployment '{}'", bag.file().string(), printable(dep.path, 256));
    auto built = trusted_replay_deployment(dep.content, where, plan.params_file, rec_args,
                                           plan.profile_file);
    if (built.mixed_vendors) {
      rec_args.insert(rec_args.end(), mixed_args.begin(), mixed_args.end());
      built = trusted_replay_deployment(dep.content, where, plan.params_file, rec_args,
                                        plan.profile_file);
    }
    plan.deployment = built.yaml;
  }
  return plan;
}

std::map<std::uint64_t, msg::ParameterChange> recorded_changes(const BagReader& bag, int joint) {
  // A recording made before the topic existed holds none (and a ControllerStatus of that time
  // has no answer fields to read).
  if (!bag.find_topic("bolter/parameter_change")) return {};
  std::map<std::uint64_t, std::uint64_t> accepted;  // request_id -> tick
  if (const auto* t = bag.find_topic("bolter/controller_status")) {
    recorder::SampleFilter f;
    f.topic_ids = {t->id};
    bag.for_each_sample(f, [&](const recorder::SampleView& v) {
      msg::ControllerStatus s;
      if (!recorder::decode(v.data, s))
        throw recorder::BagError(bag.file().string() + ": malformed bolter/controller_status");
      if (s.joint() == joint && s.change_result() == msg::CHANGE_ACCEPTED)
        accepted.try_emplace(s.change_id(), s.change_tick());
      return true;
    });
  }
  std::map<std::uint64_t, msg::ParameterChange> requests;  // request_id -> request
  if (const auto* t = bag.find_topic("bolter/parameter_change")) {
    recorder::SampleFilter f;
    f.topic_ids = {t->id};
    bag.for_each_sample(f, [&](const recorder::SampleView& v) {
      msg::ParameterChange m;
      if (!recorder::decode(v.data, m))
        throw recorder::BagError(bag.file().string() + ": malformed bolter/parameter_change");
      if (m.joint() == joint) requests.try_emplace(m.request_id(), m);
      return true;
    });
  }
  std::map<std::uint64_t, msg::ParameterChange> out;
  for (const auto& [id, tick] : accepted) {
    const auto r = requests.find(id);
    if (r == requests.end())
      throw recorder::BagError(fmt::format(
          "{}: joint {}'s controller took parameter change {} into effect at tick {}, but "
          "bolter/parameter_change holds no such request (the recording is incomplete)",
          bag.file().string(), joint, id, tick));
    auto m = r->second;
    m.at_tick(tick);
    if (!out.try_emplace(tick, m).second)
      throw recorder::BagError(
          fmt::format("{}: two parameter changes of joint {} took effect at tick {}",
                      bag.file().string(), joint, tick));
  }
  return out;
}

}  // namespace bolter::bag
