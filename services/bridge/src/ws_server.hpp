#pragma once
// The bridge's WebSocket server (Boost.Beast, one I/O thread): accepts clients that ask for the
// subprotocol foxglove.websocket.v1 (and answers a plain HTTP GET from a StaticSite: the web
// HMI), gives each one a bolter::foxglove::ClientSession, and sends
// it the samples its subscriptions admit through a bounded queue. No DDS: the service hands
// samples in with broadcast() and takes client publishes through the Publish callback.
//
// Threads: broadcast() is called from DDS listener threads and the service's poll loop (several
// at once) and never waits for a client: it locks one client at a time for as long as admit()
// and a queue push take, and a client whose queue is full loses its oldest sample (counted in
// Stats::dropped). Everything else, the Publish and subscription callbacks included, runs on
// the I/O thread, which writes a rate-limited channel's samples every flush_period.
//
// Latched channels (ServerChannel::latched): broadcast() also keeps a copy of the latest sample
// of each instance (at most ClientSession::kMaxInstances per channel), and a subscription to
// such a channel is sent those copies when it is made, before any newer sample.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "bolter/foxglove/protocol.hpp"
#include "bolter/foxglove/session.hpp"
#include "static_files.hpp"

namespace bolter::bridge {

struct ServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (port() says which)
  // When set, a client must present it (`?token=...` on the upgrade request) to publish; without
  // a token it is read-only, and with a wrong one its upgrade is refused (HTTP 401).
  std::optional<std::string> token;
  std::string server_name = "bolter-bridge";
  std::vector<foxglove::ServerChannel> channels;
  std::set<std::string> writable_topics;
  foxglove::SessionLimits limits;
  std::size_t max_queued_frames = 256;    // per client; beyond it the oldest sample is dropped
  std::size_t max_frame_bytes = 1 << 20;  // a larger frame closes the connection (code 1009)
  // A sample of a rate-limited channel (not every_sample) waits in its client's queue for the
  // next flush, at most this long: the I/O thread then wakes once a period for all of them
  // (a burst of the loop's view samples together), rather than once per sample. Samples of
  // every_sample channels (goals, commands, events) and every reply go out at once. 0: at once.
  std::chrono::nanoseconds flush_period{0};
  // What a plain HTTP request (no WebSocket upgrade) gets: the web HMI (static_files.hpp). Its
  // files are served without a token (they hold none); the WebSocket behind them asks for it.
  StaticSite site;
  // Called on the I/O thread after a client's text frame (which may subscribe or unsubscribe)
  // and after a client is gone: the moments subscribed_channels() may change. Must not block.
  std::function<void()> on_subscriptions_changed;
};

struct ServerStats {
  std::size_t clients = 0;
  std::uint64_t connections = 0;  // accepted since start
  std::uint64_t sent = 0;         // message data frames queued for clients
  std::uint64_t dropped = 0;      // samples dropped from a full client queue
  std::uint64_t refused = 0;      // client frames answered with an error status
  std::uint64_t published = 0;    // client messages handed to the Publish callback and accepted
};

class Server {
 public:
  // Writes one client message to `topic`; returns what is wrong with it (sent back to the
  // client as an error status) or nothing when it was published.
  using Publish =
      std::function<std::optional<std::string>(const std::string&, std::span<const std::uint8_t>)>;

  // Binds and listens (throws std::runtime_error naming the address when it cannot), then
  // serves on its own thread until destroyed.
  Server(ServerOptions options, Publish publish);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;
  // A sample of channel `channel_id`, received at `receive_ns`, to every client subscribed
  // (`instance`: its key, for the per-instance rate limit; ClientSession::admit).
  void broadcast(std::uint32_t channel_id, std::uint64_t receive_ns, std::span<const std::byte> cdr,
                 std::string_view instance = {});
  ServerStats stats() const;
  // The channels at least one client subscribes to (ascending ids).
  std::vector<std::uint32_t> subscribed_channels() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

// Equal in time independent of where `a` and `b` differ (a token must not leak by timing).
bool constant_time_equal(std::string_view a, std::string_view b);

}  // namespace bolter::bridge
