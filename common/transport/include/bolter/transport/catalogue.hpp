#pragma once

#include <optional>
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
  // A per-arm topic exists once per boom of the machine, under the boom's name (arm_topic());
  // the others are the machine's: the emergency stop, run control, heartbeats, transport
  // profiles and the recordings' markers.
  bool per_arm = false;
};

// Every topic of bolter (the topic comments in idl/bolter.idl), in IDL order.
std::span<const TopicInfo> topics();

// Looks a topic up; nullptr / Error (naming the topic and listing the known ones) when unknown.
const TopicInfo* find_topic(std::string_view name);
const TopicInfo& topic_info(std::string_view name);

// Arms. A machine with several booms runs one copy of the per-arm topics per boom, named
// "bolter/<arm>/<topic>": "bolter/joint_state" of arm "left" is "bolter/left/joint_state", and a
// per-joint topic "bolter/joint_state/3" is "bolter/left/joint_state/3". A name prefix, not a
// DDS partition, so that recordings, the bridge's channels and DDS Security's grants tell the
// arms apart by topic name alone, the same on both vendors. An empty arm is a one-boom
// machine's: the plain names.

// What is wrong with an arm's name (1..16 of [a-z0-9_], a letter first), or nothing.
std::optional<std::string> arm_name_error(std::string_view arm);
// `topic` as arm `arm` names it: itself when the arm is empty or the topic is the machine's.
std::string arm_topic(std::string_view arm, const TopicInfo& topic);
// The same for a catalogue topic by its plain name (topic_info: throws Error when unknown).
std::string arm_topic(std::string_view arm, std::string_view plain_name);
// Splits an arm's copy of a topic ("bolter/left/goal") into the arm and the plain name
// ("bolter/goal"); nothing when `name` has no valid arm segment. Whether the plain name is a
// per-arm topic is the caller's to check.
std::optional<std::pair<std::string, std::string>> split_arm_topic(std::string_view name);
// A catalogue topic or an arm's copy of a per-arm one, with its full name; nothing if neither.
std::optional<TopicInfo> resolve_topic(std::string_view name);

}  // namespace bolter::transport
