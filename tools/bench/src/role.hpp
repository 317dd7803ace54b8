// One side (ping or pong) of a round-trip setup, run as its own process by the orchestrator.
//
// Protocol with the orchestrator, one line each on the report descriptor (fd 3):
//   READY [port=N]   entities exist (the UDP pong says which port it listens on)
//   MATCHED ms=X     this process's writer and reader are both matched, X ms after start
//   RESULT {json}    ping only: the summary of the measured round trips
// The ping waits for "GO" on stdin after MATCHED, which the orchestrator sends once both sides
// reported MATCHED (so neither side measures against a half-discovered peer). The pong runs
// until SIGTERM or SIGINT and then deletes its entities, so nothing is left in /dev/shm.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace bolter::bench {

// Serialized size of one bolter::msg::JointState sample: 4 B encapsulation header, joint (1 B)
// + 7 B padding to the 8-aligned SampleHeader (3 x 8 B), 5 doubles (40 B), status_flags (4 B):
// 4 + 8 + 24 + 40 + 4 = 80 B. The UDP rows send this many bytes; the ddsperf rows use a KS
// sample of the same size.
inline constexpr std::size_t kJointStateWireBytes = 80;

struct RoleConfig {
  std::string role;        // "ping" or "pong"
  std::string impl;        // "udp", "raw" (vendor API only) or "transport" (the project's API)
  std::string vendor;      // "fast" or "cyclone" (ignored for udp)
  std::string qos;         // transport profile name: "control", "command" or "status"
  std::string topic_ping;  // ping -> pong
  std::string topic_pong;  // pong -> ping
  int domain = 0;
  std::size_t warmup = 1000;
  std::size_t round_trips = 20000;
  int udp_port = 0;
  std::chrono::milliseconds resend_after{100};
  std::chrono::milliseconds match_timeout{15000};
  std::chrono::milliseconds run_timeout{60000};
};

// What each implementation provides. A pong endpoint echoes every sample it receives from its
// receive callback; a ping endpoint calls the on_echo function with the sequence number of every
// sample it receives and sends pings through send().
class Endpoint {
 public:
  Endpoint() = default;
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;
  virtual ~Endpoint() = default;
  // True once this process's writer and reader are both matched with the peer.
  virtual bool matched() = 0;
  virtual void send(std::uint64_t seq) = 0;
  // Extra READY information (the UDP pong's port), empty by default.
  virtual std::string ready_info() { return {}; }
};

using OnEcho = std::function<void(std::uint64_t seq)>;

std::unique_ptr<Endpoint> make_udp_endpoint(const RoleConfig& cfg, OnEcho on_echo);
std::unique_ptr<Endpoint> make_raw_fast_endpoint(const RoleConfig& cfg, OnEcho on_echo);
std::unique_ptr<Endpoint> make_raw_cyclone_endpoint(const RoleConfig& cfg, OnEcho on_echo);
std::unique_ptr<Endpoint> make_transport_endpoint(const RoleConfig& cfg, OnEcho on_echo);

// Runs one side to the end; returns the process exit status.
int run_role(const RoleConfig& cfg);

}  // namespace bolter::bench
