#include "bolter/foxglove/protocol.hpp"

#include <fmt/format.h>

#include <limits>
#include <nlohmann/json.hpp>

namespace bolter::foxglove {

namespace {

using nlohmann::json;

// Thrown inside the parser only; parse_text turns it into a ParseError.
struct Bad {
  std::string what;
};

const json& field(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) throw Bad{fmt::format("'{}' is missing", name)};
  return *it;
}

// A JSON number as a uint32 id; `name` is the field it came from, for the message.
std::uint32_t to_id(const json& v, const char* name) {
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw Bad{fmt::format("'{}' must be a whole number", name)};
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max())
      throw Bad{fmt::format("'{}' {} is beyond uint32", name, u)};
    return static_cast<std::uint32_t>(u);
  }
  const auto s = v.get<std::int64_t>();
  if (s < 0 || s > std::numeric_limits<std::uint32_t>::max())
    throw Bad{fmt::format("'{}' {} is beyond uint32", name, s)};
  return static_cast<std::uint32_t>(s);
}

std::uint32_t id_of(const json& j, const char* name) { return to_id(field(j, name), name); }

std::string string_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_string()) throw Bad{fmt::format("'{}' must be a string", name)};
  return v.get<std::string>();
}

const json& array_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_array()) throw Bad{fmt::format("'{}' must be an array", name)};
  return v;
}

std::vector<std::uint32_t> ids_of(const json& j, const char* name) {
  std::vector<std::uint32_t> out;
  for (const auto& v : array_of(j, name)) out.push_back(to_id(v, name));
  return out;
}

ClientOp op_of(const json& j) {
  if (!j.is_object()) throw Bad{"a text message must be a JSON object"};
  const std::string op = string_of(j, "op");
  if (op == "subscribe") {
    Subscribe s;
    for (const auto& e : array_of(j, "subscriptions")) {
      if (!e.is_object()) throw Bad{"each of 'subscriptions' must be an object"};
      s.subscriptions.emplace_back(id_of(e, "id"), id_of(e, "channelId"));
    }
    return s;
  }
  if (op == "unsubscribe") return Unsubscribe{ids_of(j, "subscriptionIds")};
  if (op == "advertise") {
    ClientAdvertise a;
    for (const auto& e : array_of(j, "channels")) {
      if (!e.is_object()) throw Bad{"each of 'channels' must be an object"};
      a.channels.push_back({id_of(e, "id"), string_of(e, "topic"), string_of(e, "encoding"),
                            e.contains("schemaName") ? string_of(e, "schemaName") : std::string()});
    }
    return a;
  }
  if (op == "unadvertise") return ClientUnadvertise{ids_of(j, "channelIds")};
  throw Bad{
      fmt::format("op '{}' is not one this server takes (subscribe, unsubscribe, "
                  "advertise, unadvertise)",
                  op.substr(0, 64))};
}

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

std::variant<ClientOp, ParseError> parse_text(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes)
    return ParseError{
        fmt::format("text message of {} bytes is over the limit of {}", text.size(), max_bytes)};
  // nlohmann's parser and destructor keep their own stacks (no recursion per nesting level),
  // so max_bytes bounds the work a hostile frame can cause (tests/fuzz, fuzz_foxglove).
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return ParseError{"text message is not valid JSON"};
  try {
    return op_of(j);
  } catch (const Bad& b) {
    return ParseError{b.what};
  } catch (const json::exception& e) {
    return ParseError{e.what()};
  }
}

std::variant<ClientData, ParseError> parse_binary(std::span<const std::uint8_t> frame,
                                                  std::size_t max_bytes) {
  if (frame.size() > max_bytes)
    return ParseError{
        fmt::format("binary message of {} bytes is over the limit of {}", frame.size(), max_bytes)};
  if (frame.empty()) return ParseError{"empty binary message"};
  if (frame[0] != 0x01)
    return ParseError{
        fmt::format("binary opcode 0x{:02x} is not Client Message Data (0x01)", frame[0])};
  if (frame.size() < 5) return ParseError{"Client Message Data shorter than its channel id"};
  std::uint32_t channel = 0;
  for (int i = 0; i < 4; ++i) channel |= std::uint32_t{frame[1 + i]} << (8 * i);
  return ClientData{channel, frame.subspan(5)};
}

std::string server_info(std::string_view name, bool client_publish, std::string_view session_id) {
  json j = {{"op", "serverInfo"},
            {"name", name},
            {"capabilities", client_publish ? json::array({"clientPublish"}) : json::array()},
            {"sessionId", session_id}};
  if (client_publish) j["supportedEncodings"] = json::array({"cdr"});
  return j.dump();
}

std::string advertise(std::span<const ServerChannel> channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "omgidl"}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise(std::span<const std::uint32_t> channel_ids) {
  return json{{"op", "unadvertise"},
              {"channelIds", std::vector<std::uint32_t>(channel_ids.begin(), channel_ids.end())}}
      .dump();
}

std::string status(Level level, std::string_view message) {
  // Invalid UTF-8 from a client's text (quoted in an error) is replaced, not thrown on.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

void message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                  std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& out) {
  out.clear();
  out.reserve(13 + payload.size());
  out.push_back(0x01);
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.insert(out.end(), payload.begin(), payload.end());
}

}  // namespace bolter::foxglove
