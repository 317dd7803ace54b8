#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/error.hpp>

#include <vector>

namespace bolter::transport {

// The topics named in the comments of idl/bolter.idl. The unit tests check that every type
// named here exists in the IDL and every top-level IDL struct has a topic.
std::span<const TopicInfo> topics() {
  static const std::vector<TopicInfo> table = {
      {"bolter/goal", "bolter::msg::OperatorGoal", "goal"},
      {"bolter/goal_status", "bolter::msg::GoalStatus", "goal"},
      {"bolter/authority_request", "bolter::msg::AuthorityRequest", "status"},
      {"bolter/authority_state", "bolter::msg::AuthorityState", "command"},
      {"bolter/setpoint", "bolter::msg::JointSetpoint", "control"},
      {"bolter/reference", "bolter::msg::ShapedReference", "control"},
      {"bolter/shaper_status", "bolter::msg::ShaperStatus", "command"},
      {"bolter/valve_command", "bolter::msg::ValveCommand", "control"},
      {"bolter/joint_state", "bolter::msg::JointState", "control"},
      {"bolter/parameter_change", "bolter::msg::ParameterChange", "status"},
      {"bolter/controller_status", "bolter::msg::ControllerStatus", "status"},
      {"bolter/plant_status", "bolter::msg::PlantStatus", "status"},
      {"bolter/heartbeat", "bolter::msg::Heartbeat", "status"},
      {"bolter/emergency_stop", "bolter::msg::EmergencyStop", "command"},
      {"bolter/run_event", "bolter::msg::RunEvent", "event"},
      {"bolter/run_command", "bolter::msg::RunCommand", "goal"},
      {"bolter/run_state", "bolter::msg::RunState", "goal"},
      {"bolter/arm_state", "bolter::msg::ArmState", "status"},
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

}  // namespace bolter::transport
