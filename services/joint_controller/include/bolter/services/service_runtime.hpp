#pragma once
// What every bolter service does around its hot path: wait until its endpoints are matched and
// print READY (the launcher's start-up handshake), publish a heartbeat, and format numbers for
// its summary line. DDS only through bolter::transport.
#include <chrono>
#include <functional>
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

// Waits (polling every 10 ms) until every requirement holds, then prints
// "READY <service> ..." on stdout and returns true; false if the shutdown signal arrived first.
// Every `report_after` without success it prints what is still missing (to stderr).
bool wait_until_ready(const std::string& service, const std::vector<MatchRequirement>& reqs,
                      const transport::ShutdownSignal& shutdown,
                      std::chrono::milliseconds report_after = std::chrono::seconds(5));

// Heartbeat publisher for the main thread (call beat() every period_s).
class Heartbeat {
 public:
  Heartbeat(transport::Participant& participant, std::string service, double period_s);
  void beat(msg::HealthLevel level, const std::string& message);
  double period_s() const { return period_s_; }

 private:
  transport::Writer<msg::Heartbeat> writer_;
  std::string service_;
  std::string vendor_;
  std::string host_;
  double period_s_;
  std::uint64_t seq_ = 0;
};

std::int64_t realtime_ns();
std::int64_t monotonic_ns();

}  // namespace bolter::services
