#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/error.hpp>

#include <utility>
#include <vector>

namespace bolter::transport {

// The topics named in the comments of idl/bolter.idl. The unit tests check that every type
// named here exists in the IDL and every top-level IDL struct has a topic. Per arm (last field):
// what one boom's loop, planner and operator station exchange, command authority included (each
// boom has its own station in command); the machine's: what stops or paces every boom at once
// and what names its sender in the sample (heartbeats, transport profiles).
std::span<const TopicInfo> topics() {
  static const std::vector<TopicInfo> table = {
      {"bolter/goal", "bolter::msg::OperatorGoal", "goal", true},
      {"bolter/goal_status", "bolter::msg::GoalStatus", "goal", true},
      {"bolter/authority_request", "bolter::msg::AuthorityRequest", "status", true},
      {"bolter/authority_state", "bolter::msg::AuthorityState", "command", true},
      {"bolter/setpoint", "bolter::msg::JointSetpoint", "control", true},
      {"bolter/reference", "bolter::msg::ShapedReference", "control", true},
      {"bolter/shaper_status", "bolter::msg::ShaperStatus", "command", true},
      {"bolter/valve_command", "bolter::msg::ValveCommand", "control", true},
      {"bolter/joint_state", "bolter::msg::JointState", "control", true},
      {"bolter/parameter_change", "bolter::msg::ParameterChange", "status", true},
      {"bolter/controller_status", "bolter::msg::ControllerStatus", "status", true},
      {"bolter/plant_status", "bolter::msg::PlantStatus", "status", true},
      {"bolter/heartbeat", "bolter::msg::Heartbeat", "status"},
      {"bolter/emergency_stop", "bolter::msg::EmergencyStop", "command"},
      {"bolter/run_event", "bolter::msg::RunEvent", "event"},
      {"bolter/run_command", "bolter::msg::RunCommand", "goal"},
      {"bolter/run_state", "bolter::msg::RunState", "goal", true},
      {"bolter/arm_state", "bolter::msg::ArmState", "status", true},
      {"bolter/tool_state", "bolter::msg::ToolState", "status", true},
      {"bolter/transport_profile", "bolter::msg::TransportProfile", "command"},
  };
  return table;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const TopicInfo& t : topics())
    if (t.name == name) return &t;
  return nullptr;
}

const TopicInfo& topic_info(std::string_view name) {
  if (const TopicInfo* t = find_topic(name)) return *t;
  std::string known;
  for (const TopicInfo& t : topics()) known += (known.empty() ? "" : ", ") + t.name;
  throw Error("unknown topic '" + std::string(name) + "' (known: " + known + ")");
}

std::optional<std::string> arm_name_error(std::string_view arm) {
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (arm.empty() || arm.size() > 16)
    return "an arm's name has 1 to 16 characters, '" + std::string(arm) + "' has " +
           std::to_string(arm.size());
  if (!lower(arm.front()))
    return "an arm's name starts with a letter a-z: '" + std::string(arm) + "'";
  for (const char c : arm)
    if (!lower(c) && !digit(c) && c != '_')
      return "an arm's name has only a-z, 0-9 and '_': '" + std::string(arm) + "'";
  if (find_topic("bolter/" + std::string(arm)) != nullptr)
    return "an arm's name must not be a topic's: '" + std::string(arm) + "'";
  return std::nullopt;
}

namespace {
constexpr std::string_view kRoot = "bolter/";
}

std::string arm_topic(std::string_view arm, const TopicInfo& topic) {
  if (arm.empty() || !topic.per_arm) return topic.name;
  if (const auto error = arm_name_error(arm)) throw Error(*error);
  if (!std::string_view(topic.name).starts_with(kRoot))
    throw Error("topic '" + topic.name + "' is not under " + std::string(kRoot));
  return std::string(kRoot) + std::string(arm) + "/" + topic.name.substr(kRoot.size());
}

std::string arm_topic(std::string_view arm, std::string_view plain_name) {
  return arm_topic(arm, topic_info(plain_name));
}

std::optional<std::pair<std::string, std::string>> split_arm_topic(std::string_view name) {
  if (!name.starts_with(kRoot)) return std::nullopt;
  const std::string_view rest = name.substr(kRoot.size());
  const auto slash = rest.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  const std::string_view arm = rest.substr(0, slash);
  if (arm_name_error(arm)) return std::nullopt;
  return std::pair{std::string(arm), std::string(kRoot) + std::string(rest.substr(slash + 1))};
}

std::optional<TopicInfo> resolve_topic(std::string_view name) {
  if (const TopicInfo* t = find_topic(name)) return *t;
  const auto split = split_arm_topic(name);
  if (!split) return std::nullopt;
  const TopicInfo* plain = find_topic(split->second);
  if (plain == nullptr || !plain->per_arm) return std::nullopt;
  TopicInfo t = *plain;
  t.name = std::string(name);
  return t;
}

}  // namespace bolter::transport
