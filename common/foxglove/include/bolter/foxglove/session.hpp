#pragma once
// One client of a Foxglove WebSocket bridge: what it subscribed to and advertised, and what it
// may do. Every frame it sends is judged here; a bad one is answered with a Status error and
// changes nothing (a malformed or oversized message, an unknown channel or subscription id, a
// subscription id in use, more subscriptions or client channels than the limits allow, a
// client channel on a topic clients may not write, data on a channel it never advertised).
// Outgoing samples pass admit(), which keeps each subscription at or below its rate, so a slow
// client is sent less rather than making the server wait. No socket, no DDS.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bolter/foxglove/protocol.hpp"

namespace bolter::foxglove {

struct SessionLimits {
  std::size_t max_text_bytes = 64 * 1024;
  std::size_t max_binary_bytes = 64 * 1024;
  std::size_t max_subscriptions = 128;  // the bridge's topics, per joint, with room
  std::size_t max_client_channels = 8;  // goals, e-stop, authority
  double max_rate_hz = 50.0;            // per subscription; 0 = every sample
};

class ClientSession {
 public:
  // channels: what the server advertised; writable_topics: the topics clients may publish to
  // (empty: none, and Server Info does not offer clientPublish).
  ClientSession(std::vector<ServerChannel> channels, std::set<std::string> writable_topics,
                SessionLimits limits = {});

  // The frames to send when the client connects: Server Info, then Advertise.
  std::vector<std::string> greeting(std::string_view server_name,
                                    std::string_view session_id) const;

  // A text frame: the Status errors to send back (empty when it was accepted).
  std::vector<std::string> on_text(std::string_view text);

  // A binary frame: what to publish (the topic and the payload, pointing into the frame), or
  // the Status error to send back.
  struct Publish {
    std::string topic;
    std::span<const std::uint8_t> payload;
  };
  std::variant<Publish, std::string> on_binary(std::span<const std::uint8_t> frame);

  // The subscription to send a sample of `channel_id` at `now_ns` to, or nothing (not
  // subscribed, or the sample would take the instance above max_rate_hz: each instance's
  // samples are admitted at most at the rate in the long run, any n + 1 of them at least
  // n / max_rate_hz - 1 / (2 max_rate_hz) apart; a channel marked every_sample is not limited).
  // `instance`: the sample's key (the bytes of its @key member; empty for a topic without
  // one), so that every joint of a keyed topic reaches the client at the rate, not only the
  // one that happens to be written first. At most kMaxInstances keys are told apart per
  // subscription; samples of further keys share one limit.
  std::optional<std::uint32_t> admit(std::uint32_t channel_id, std::uint64_t now_ns,
                                     std::string_view instance = {});
  static constexpr std::size_t kMaxInstances = 64;

  std::size_t subscription_count() const { return subscriptions_.size(); }
  bool subscribes_to(std::uint32_t channel_id) const {
    return subscription_of_.contains(channel_id);
  }
  std::size_t client_channel_count() const { return client_channels_.size(); }

 private:
  struct Subscription {
    std::uint32_t channel_id = 0;
    bool every_sample = false;  // its channel's (ServerChannel::every_sample)
    std::map<std::string, std::uint64_t, std::less<>> due_ns;  // the next sample's, by instance
  };
  std::vector<std::string> apply(const Subscribe& s);
  std::vector<std::string> apply(const Unsubscribe& u);
  std::vector<std::string> apply(const ClientAdvertise& a);
  std::vector<std::string> apply(const ClientUnadvertise& u);

  std::map<std::uint32_t, ServerChannel> channels_;  // by id
  std::set<std::string> writable_;
  SessionLimits limits_;
  std::uint64_t interval_ns_ = 0;
  std::map<std::uint32_t, Subscription> subscriptions_;     // by subscription id
  std::map<std::uint32_t, std::uint32_t> subscription_of_;  // channel id -> subscription id
  std::map<std::uint32_t, ClientChannel> client_channels_;  // by client channel id
};

}  // namespace bolter::foxglove
