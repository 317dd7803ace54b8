#pragma once
// What every bolter service does around its hot path: wait until its endpoints are matched and
// print READY (the launcher's start-up handshake), publish a heartbeat, and format numbers for
// its summary line. DDS only through bolter::transport.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <bolter/transport/transport.hpp>

#include "bolter/services/transport_profile.hpp"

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

// A process's name on the machine's topics that name their sender (bolter/heartbeat,
// bolter/transport_profile): with an arm (ParticipantOptions::arm), "ARM.NAME", so that the
// two booms' shapers are two instances.
std::string arm_qualified(const transport::Participant& participant, std::string name);
std::string arm_qualified(const std::string& arm, std::string name);  // "" = no arm

// Heartbeat publisher for the main thread (call beat() every period_s); its service name is
// arm_qualified.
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

// Announces this process's transport profile on bolter/transport_profile and compares it with
// every other process's announcement as it arrives (reliable, transient-local: a process that
// starts later still sees the earlier ones, and they see it). A disagreement is logged as an
// error per topic and setting, naming the other process and its host
// ("shaper on host A (pid 12, profile 'lab'): topic bolter/reference/3 reliability best_effort,
// this process reliable"), and an agreement as one info line per peer. The process keeps
// running (common/service/README.md says why); disagreements() counts the peers that differ.
class ProfileAnnouncer {
 public:
  ProfileAnnouncer(transport::Participant& participant, std::string process,
                   const TransportProfile& profile);
  ProfileAnnouncer(const ProfileAnnouncer&) = delete;  // the reader's callback holds `this`
  ProfileAnnouncer& operator=(const ProfileAnnouncer&) = delete;
  int disagreements() const;
  const Announcement& announcement() const { return ours_; }

 private:
  struct State;
  Announcement ours_;
  std::shared_ptr<State> state_;
  transport::Writer<msg::TransportProfile> writer_;
  transport::Reader<msg::TransportProfile> reader_;
};

// The view topic of one loop-rate stream (transport_profile.hpp, view_topic): a writer that
// passes on the samples of the ticks that are multiples of `period_ticks` (view_period_ticks;
// 0: no view, nothing is created or written). The stream's writer writes every sample, this one
// is handed each of them too. A tick's samples leave together (a batching writer): once the
// `instances` the process writes per tick have been handed over (6 joints of a keyed topic, 1
// of a joint controller's command), or with the next tick's first sample if one went missing.
// Nothing is written while no reader is matched (a write costs the writer even then).
template <msgs::Message T>
class ViewWriter {
 public:
  ViewWriter() = default;
  ViewWriter(transport::Participant& participant, const std::string& topic,
             std::uint64_t period_ticks, int instances)
      : period_(period_ticks), instances_(instances) {
    if (period_ == 0) return;
    writer_ = participant.create_writer<T>(
        view_topic(topic), {.qos = view_qos(),
                            .on_status =
                                [readers = readers_](const transport::StatusEvent& e) {
                                  readers->store(e.status.matched, std::memory_order_relaxed);
                                },
                            .batch = true});
    readers_->store(writer_.status().matched, std::memory_order_relaxed);
  }
  void write(const T& sample) {
    const std::uint64_t tick = sample.header().tick();
    if (!on_view_tick(tick, period_)) return;
    if (readers_->load(std::memory_order_relaxed) == 0) return;
    if (pending_ > 0 && tick != pending_tick_) flush();
    writer_.write(sample);
    pending_tick_ = tick;
    if (++pending_ >= instances_) flush();
  }

 private:
  void flush() {
    writer_.flush();
    pending_ = 0;
  }
  std::uint64_t period_ = 0;
  int instances_ = 1;
  int pending_ = 0;  // written since the last flush, of pending_tick_
  std::uint64_t pending_tick_ = 0;
  // Shared with the writer's status callback, which outlives a move of this object.
  std::shared_ptr<std::atomic<int>> readers_ = std::make_shared<std::atomic<int>>(0);
  transport::Writer<T> writer_;
};

std::int64_t realtime_ns();
std::int64_t monotonic_ns();

}  // namespace bolter::services
