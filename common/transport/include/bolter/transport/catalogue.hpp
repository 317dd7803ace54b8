#pragma once

#include <span>
#include <string>
#include <string_view>

namespace bolter::transport {

// One topic of the system: its name, the IDL type it carries and the QoS profile its endpoints
// use unless they ask for another.
struct TopicInfo {
  std::string name;             // e.g. "bolter/joint_state"
  std::string type_name;        // IDL type, e.g. "bolter::msg::JointState"
  std::string default_profile;  // a name accepted by qos_profile()
};

// Every topic of bolter (the topic comments in idl/bolter.idl), in IDL order.
std::span<const TopicInfo> topics();

// Looks a topic up; nullptr / Error (naming the topic and listing the known ones) when unknown.
const TopicInfo* find_topic(std::string_view name);
const TopicInfo& topic_info(std::string_view name);

}  // namespace bolter::transport
