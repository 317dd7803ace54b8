#pragma once
// What every bolter service does around its hot path: wait until its endpoints are matched and
// print READY (the launcher's start-up handshake), publish a heartbeat, and format numbers for
// its summary line. DDS only through bolter::transport.
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <bolter/transport/transport.hpp>

namespace bolter::services {

// One endpoint the service must see matched before it is ready.
struct MatchRequirement {
  std::string what;              // e.g. "bolter/valve_command readers"
  std::function<int()> matched;  // current matched count
  int required = 1;
};

template <class E>
MatchRequirement requirement(const E& endpoint, int required, std::string what) {
  return {std::move(what), [&endpoint] { return endpoint.status().matched; }, required};
}

// The READY gate of a service that keeps working while it waits (the planner beats its heartbeat
// meanwhile): poll() from the main loop; the first time every requirement holds it prints
// "READY <service>[ <detail>] (all endpoints matched after S s)" on stdout, tells systemd READY=1
// (bolter/app/notify.hpp) and returns true, as every later call does. While not ready, every
// `report_after` it logs what is still missing.
class ReadyGate {
 public:
  ReadyGate(std::string service, std::vector<MatchRequirement> reqs, std::string detail = {},
            std::chrono::milliseconds report_after = std::chrono::seconds(5));
  bool poll();
  bool ready() const { return ready_; }

 private:
  std::string service_;
  std::vector<MatchRequirement> reqs_;
  std::string detail_;
  std::chrono::milliseconds report_after_;
  std::chrono::steady_clock::time_point t0_;
  std::chrono::steady_clock::time_point next_report_;
  bool ready_ = false;
};

// Waits (polling every 10 ms, keeping systemd's watchdog up) until every requirement holds, then
// prints "READY <service> ..." on stdout, tells systemd READY=1 (bolter/app/notify.hpp) and
// returns true; false if the shutdown signal arrived first.
// Every `report_after` without success it prints what is still missing (to stderr).
bool wait_until_ready(const std::string& service, const std::vector<MatchRequirement>& reqs,
                      const transport::ShutdownSignal& shutdown,
                      std::chrono::milliseconds report_after = std::chrono::seconds(5));

// Heartbeat publisher for the main thread (call beat() every period_s).
class Heartbeat {
 public:
  Heartbeat(transport::Participant& participant, std::string service, double period_s);
  // `tick`: the service's current tick, for consoles that line heartbeats up with the loop.
  void beat(msg::HealthLevel level, const std::string& message, std::uint64_t tick = 0);
  double period_s() const { return period_s_; }

 private:
  transport::Writer<msg::Heartbeat> writer_;
  std::string service_;
  std::string vendor_;
  std::string host_;
  double period_s_;
  std::uint64_t seq_ = 0;
};

// Per-joint hot-path topics. The catalogue's bolter/joint_state and bolter/reference carry all
// six joints as keyed instances, so a controller subscribed there is woken for six states and
// six references per tick and drops ten of them. The emulator and the shaper therefore also
// publish each joint's sample on its own topic, "bolter/joint_state/<j>" and
// "bolter/reference/<j>" (same type and QoS profile), which the controllers subscribe to; the
// catalogue topics stay complete for the planner, consoles and recorders.
enum class TopicLayout { kPerJoint, kKeyed };
TopicLayout parse_topic_layout(const std::string& name);  // "per-joint" | "keyed"
std::string joint_topic(const std::string& base,
                        int joint);  // joint_topic("bolter/joint_state", 3)
// The twelve per-joint topics, for ParticipantOptions::extra_topics.
std::vector<transport::TopicInfo> per_joint_topics();

// QoS of the hot-path endpoints (--hot-qos: the per-joint states and references, read only by
// the controllers; --command-qos: bolter/valve_command, which recorders may read too):
//   "control"     the catalogue's profile: best-effort, keep-last 1, 3 ms deadline;
//   "no-deadline" the same without the deadline (the default of both options). Fast DDS re-arms a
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
// Writer and reader must agree: a writer without a deadline does not match a reader that
// requests one, and a best-effort writer does not match a reliable reader.
std::optional<transport::QosProfile> hot_path_qos(const std::string& name);
// The names hot_path_qos takes, for the services' option checks.
const std::vector<std::string>& hot_path_qos_names();

std::int64_t realtime_ns();
std::int64_t monotonic_ns();

}  // namespace bolter::services
