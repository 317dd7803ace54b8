#pragma once
// The Foxglove WebSocket protocol (subprotocol `foxglove.websocket.v1`), the part a bolter
// bridge speaks: the server's Server Info, Advertise, Status and binary Message Data, and the
// client's Subscribe, Unsubscribe, Client Advertise, Client Unadvertise and binary Client
// Message Data (the protocol specification's "JSON messages" and "Binary messages"). Text and
// bytes only: no socket, no DDS.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace bolter::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

// A topic the server offers: CDR messages with the type's OMG IDL as schema (the encodings
// Foxglove reads for DDS data: message encoding "cdr", schema encoding "omgidl").
struct ServerChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;  // "bolter::msg::JointState"
  std::string schema;       // the IDL text defining it
  // Every sample to every subscriber, never rate-limited (SessionLimits::max_rate_hz): events
  // such as goal statuses, of which a client must not miss one.
  bool every_sample = false;
  // The latest sample of each instance is kept and sent to a new subscription at once: a topic
  // whose DDS durability is transient-local (an e-stop, the command authority, the run's state),
  // which a DDS reader created later would also receive. The bridge's reader may exist already
  // when a client subscribes, so the bridge answers for it (services/bridge/src/ws_server.hpp).
  bool latched = false;
};

// ---------------------------------------------------------------- client -> server
struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (id, channelId)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
using ClientOp = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise>;

// Binary Client Message Data (opcode 0x01): the payload points into the frame.
struct ClientData {
  std::uint32_t channel_id = 0;
  std::span<const std::uint8_t> payload;
};

// What is wrong with a frame, in words for the client's status message.
struct ParseError {
  std::string what;
};

// One text frame from a client: a JSON object whose `op` is one of the four above, every field
// of the right type. Anything else (not JSON, not an object, an unknown op, a missing or
// mistyped field, an id outside uint32, more than max_bytes) is a ParseError naming it.
std::variant<ClientOp, ParseError> parse_text(std::string_view text, std::size_t max_bytes);
// One binary frame from a client: opcode 0x01, uint32 channel id (little-endian), payload.
std::variant<ClientData, ParseError> parse_binary(std::span<const std::uint8_t> frame,
                                                  std::size_t max_bytes);

// ---------------------------------------------------------------- server -> client
// Server Info: capabilities ["clientPublish"] when clients may publish (then
// supportedEncodings ["cdr"]).
std::string server_info(std::string_view name, bool client_publish, std::string_view session_id);
std::string advertise(std::span<const ServerChannel> channels);
std::string unadvertise(std::span<const std::uint32_t> channel_ids);
enum class Level { kInfo = 0, kWarning = 1, kError = 2 };
std::string status(Level level, std::string_view message);
// Binary Message Data: opcode 0x01, uint32 subscription id, uint64 timestamp (ns), payload;
// replaces `out`.
void message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                  std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& out);

}  // namespace bolter::foxglove
