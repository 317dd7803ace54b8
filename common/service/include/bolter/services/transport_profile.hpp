#pragma once
// The deployment's transport profile: the topic layout and the QoS of every topic, the one
// choice every process of a deployment must make alike (a best-effort writer does not match a
// reliable reader, a writer without a deadline does not match a reader that asks for one, a
// per-joint reader never hears a keyed-only writer). The catalogue (bolter/transport/catalogue.hpp)
// stays the one declaration of the topics and their default QoS; a profile picks among the
// existing options:
//
//   # deploy/profiles/default.yaml
//   name: default            # label, [A-Za-z0-9_.-]{1,64}
//   layout: per-joint        # per-joint | keyed
//   hot_qos: no-deadline     # control | no-deadline | reliable | reliable-no-deadline
//   command_qos: no-deadline # the same names, for bolter/valve_command
//   view_rate_hz: 50         # the loop-rate streams' copies for live views, Hz; 0: none
//
// Every key is required; an unknown key, a missing key or a bad value is a ProfileError naming
// the file, the key and the accepted values. No DDS here: the announcement on
// bolter/transport_profile (profile_announcer.hpp) carries what announcement_of() builds, and
// compare() says where two announcements disagree.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/qos.hpp>

namespace bolter::services {

class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Per-joint hot-path topics. The catalogue's bolter/joint_state and bolter/reference carry all
// six joints as keyed instances, so a controller subscribed there is woken for six states and
// six references per tick and drops ten of them. The emulator and the shaper therefore also
// publish each joint's sample on its own topic, "bolter/joint_state/<j>" and
// "bolter/reference/<j>" (same type and QoS profile), which the controllers subscribe to; the
// catalogue topics stay complete for the planner, consoles and recorders.
enum class TopicLayout { kPerJoint, kKeyed };
TopicLayout parse_topic_layout(const std::string& name);  // "per-joint" | "keyed"
const char* to_string(TopicLayout layout);
std::string joint_topic(const std::string& base,
                        int joint);  // joint_topic("bolter/joint_state", 3)
// The twelve per-joint topics, for ParticipantOptions::extra_topics.
std::vector<transport::TopicInfo> per_joint_topics();

// QoS of the hot-path endpoints (hot_qos: the controllers' state and reference topics;
// command_qos: bolter/valve_command, which recorders may read too):
//   "control"     the catalogue's profile: best-effort, keep-last 1, 3 ms deadline;
//   "no-deadline" the same without the deadline (the default of both). Fast DDS re-arms a
//                 deadline timer on its event thread for every sample written and received,
//                 which halves the lockstep rate of the plant + six controllers loop and
//                 raises the real-time p99 of the Fast DDS loop by about a third; in lockstep the
//                 deadline has no meaning anyway (simulated time), and the emulator's command
//                 timeout covers real time;
//   "reliable"    control, reliable (Cyclone's best-effort path wakes a garbage-collector
//                 thread per sample), with the deadline;
//   "reliable-no-deadline"  reliable without the deadline: the raw floor loop's QoS
//                 (tools/bench), for lockstep, where the deadline's per-sample timer
//                 bookkeeping costs Cyclone too (measured in tools/launcher/README.md).
// nullopt = the topic's own catalogue profile. Throws std::invalid_argument for another name.
std::optional<transport::QosProfile> hot_path_qos(const std::string& name);
const std::vector<std::string>& hot_path_qos_names();

// View topics. A live view (the bridge, a plot) wants a loop-rate stream at a few tens of Hz,
// but a DDS reader is sent every sample its writers write: at 1 kHz, one datagram per joint
// and tick, each a wake-up of the reader's receive thread, and one more send for every writer.
// So each writer of a loop-rate stream (the catalogue's topics of profile "control":
// setpoints, references, valve commands, joint states) also writes the samples of the ticks
// that are multiples of a period (view_period_ticks) to "<topic>/view", same type, best-effort
// without a deadline, keep-last 1: "bolter/joint_state/view", an arm's
// "bolter/left/joint_state/view". Readers that want every sample (controllers, planner,
// recorder) keep reading the topic itself.
// The joint controllers' bolter/controller_status (20 Hz each) has a view too, with every
// status: the topic is reliable (a parameter change's answer must arrive), and a reliable
// writer wakes its event thread at each write for every reader it has, so six of them cost the
// loop more for one live view than all the streams' views together.
std::string view_topic(const std::string& topic);  // view_topic("bolter/joint_state")
// Whether a catalogue topic, or an arm's copy of one ("bolter/left/joint_state"), has a view
// topic (a loop-rate stream, or bolter/controller_status).
bool has_view(const std::string& topic);
// The ticks between two samples of `topic`'s view given the streams' (view_period_ticks): the
// same for a loop-rate stream; for bolter/controller_status, whose statuses come at most at the
// view rate, 1 (each one); 0 when there is no view.
std::uint64_t view_period_of(const std::string& topic, std::uint64_t stream_period_ticks);
// The five view topics.
std::vector<transport::TopicInfo> view_topics();
// The QoS of a view topic's writers and readers.
transport::QosProfile view_qos();
// Whether the sample of `tick` goes to the view topic (view_period_ticks; 0: none does).
constexpr bool on_view_tick(std::uint64_t tick, std::uint64_t period_ticks) {
  return period_ticks != 0 && tick % period_ticks == 0;
}

// The topics beyond the catalogue that a service may use, for ParticipantOptions::
// extra_topics: the per-joint topics and the view topics.
std::vector<transport::TopicInfo> service_topics();

struct TransportProfile {
  std::string name = "default";
  TopicLayout layout = TopicLayout::kPerJoint;
  std::string hot_qos = "no-deadline";
  std::string command_qos = "no-deadline";
  double view_rate_hz = 50.0;  // 0: no view topics
  bool operator==(const TransportProfile&) const = default;
};

// `origin` names the text in messages (the file). Throws ProfileError.
TransportProfile parse_transport_profile(const std::string& yaml_text, const std::string& origin);
TransportProfile load_transport_profile(const std::filesystem::path& file);
// The profile as a file parse_transport_profile reads back (the launcher writes one per run).
std::string to_yaml(const TransportProfile& profile);
// The ticks between two samples of a view topic: 1 / (view_rate_hz * sample time), rounded;
// 0 when the profile has no view topics. Throws ProfileError when view_rate_hz is above the
// loop's rate (1 / sample_time_s).
std::uint64_t view_period_ticks(const TransportProfile& profile, double sample_time_s);

// The QoS every topic of the deployment gets under a profile: the catalogue's topics (with
// command_qos on bolter/valve_command, and hot_qos on the keyed bolter/joint_state and
// bolter/reference in the keyed layout) plus, in the per-joint layout, the twelve per-joint
// topics with hot_qos, and the view topics with their rate unless view_rate_hz is 0. Sorted by
// topic name.
struct TopicSetting {
  std::string topic;
  transport::QosProfile qos;
  std::string chosen_by;  // the profile key that decides it ("hot_qos", ...) or "catalogue"
  std::optional<double> rate_hz{};  // a view topic's
};
std::vector<TopicSetting> topic_settings(const TransportProfile& profile);
// "bolter/reference/3 reliability=best_effort durability=volatile history=keep_last(1)
// deadline=none" (a view topic's ends with " rate_hz=50"): one announcement line.
std::string settings_line(const TopicSetting& setting);

// One process's announcement (the fields of msg::TransportProfile).
struct Announcement {
  std::string process;
  std::string host;
  std::uint32_t pid = 0;
  std::string profile;
  std::string digest;
  std::vector<std::string> settings;
};
Announcement announcement_of(const TransportProfile& profile, std::string process, std::string host,
                             std::uint32_t pid);
// 16 lower-case hex digits: FNV-1a 64 over the lines, each followed by '\n'.
std::string digest_of(const std::vector<std::string>& lines);

// One topic on which two announcements disagree. `setting` is a QoS policy name
// ("reliability", "durability", "history", "deadline"), "layout" when the topic is in only one
// of the two (value "absent" on the side without it), or "announcement" for a malformed line.
struct Disagreement {
  std::string topic;
  std::string setting;
  std::string theirs;
  std::string ours;
};
// Empty when the two agree (same digest and same lines). Sorted by topic, then setting.
std::vector<Disagreement> compare(const Announcement& ours, const Announcement& theirs);
// "shaper on host A (pid 12, profile 'lab'): topic bolter/reference/3 reliability best_effort,
// this process reliable"
std::string describe(const Announcement& theirs, const Disagreement& d);

}  // namespace bolter::services
