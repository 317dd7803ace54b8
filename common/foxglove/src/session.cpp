#include "bolter/foxglove/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bolter::foxglove {

namespace {

std::string error(std::string_view what) { return status(Level::kError, what); }

}  // namespace

ClientSession::ClientSession(std::vector<ServerChannel> channels,
                             std::set<std::string> writable_topics, SessionLimits limits)
    : writable_(std::move(writable_topics)), limits_(limits) {
  for (auto& c : channels) channels_.emplace(c.id, std::move(c));
  if (limits_.max_rate_hz > 0 && std::isfinite(limits_.max_rate_hz))
    interval_ns_ = static_cast<std::uint64_t>(std::llround(1e9 / limits_.max_rate_hz));
}

std::vector<std::string> ClientSession::greeting(std::string_view server_name,
                                                 std::string_view session_id) const {
  std::vector<ServerChannel> list;
  for (const auto& [id, c] : channels_) list.push_back(c);
  return {server_info(server_name, !writable_.empty(), session_id), advertise(list)};
}

std::vector<std::string> ClientSession::on_text(std::string_view text) {
  auto parsed = parse_text(text, limits_.max_text_bytes);
  if (const auto* e = std::get_if<ParseError>(&parsed)) return {error(e->what)};
  return std::visit([this](const auto& op) { return apply(op); }, std::get<ClientOp>(parsed));
}

// A request is taken whole or not at all: every entry is checked before any is applied.
std::vector<std::string> ClientSession::apply(const Subscribe& s) {
  std::set<std::uint32_t> ids, channels;
  for (const auto& [id, channel] : s.subscriptions) {
    if (!channels_.contains(channel))
      return {error(fmt::format("subscribe: channel {} was never advertised", channel))};
    if (subscriptions_.contains(id) || !ids.insert(id).second)
      return {error(fmt::format("subscribe: subscription id {} is in use", id))};
    if (subscription_of_.contains(channel) || !channels.insert(channel).second)
      return {error(fmt::format("subscribe: channel {} is subscribed already", channel))};
  }
  if (subscriptions_.size() + s.subscriptions.size() > limits_.max_subscriptions)
    return {error(fmt::format("subscribe: more than {} subscriptions", limits_.max_subscriptions))};
  for (const auto& [id, channel] : s.subscriptions) {
    subscriptions_[id] = {channel, channels_.at(channel).every_sample, {}};
    subscription_of_[channel] = id;
  }
  return {};
}

std::vector<std::string> ClientSession::apply(const Unsubscribe& u) {
  for (const auto id : u.subscription_ids)
    if (!subscriptions_.contains(id))
      return {error(fmt::format("unsubscribe: no subscription {}", id))};
  for (const auto id : u.subscription_ids) {
    const auto it = subscriptions_.find(id);
    if (it == subscriptions_.end()) continue;  // named twice in one request
    subscription_of_.erase(it->second.channel_id);
    subscriptions_.erase(it);
  }
  return {};
}

std::vector<std::string> ClientSession::apply(const ClientAdvertise& a) {
  std::set<std::uint32_t> ids;
  for (const auto& c : a.channels) {
    if (!writable_.contains(c.topic))
      return {
          error(fmt::format("advertise: clients may not publish to '{}'", c.topic.substr(0, 128)))};
    if (c.encoding != "cdr")
      return {error(fmt::format("advertise: encoding '{}' on '{}': this server takes cdr",
                                c.encoding.substr(0, 32), c.topic))};
    if (client_channels_.contains(c.id) || !ids.insert(c.id).second)
      return {error(fmt::format("advertise: client channel id {} is in use", c.id))};
  }
  if (client_channels_.size() + a.channels.size() > limits_.max_client_channels)
    return {
        error(fmt::format("advertise: more than {} client channels", limits_.max_client_channels))};
  for (const auto& c : a.channels) client_channels_[c.id] = c;
  return {};
}

std::vector<std::string> ClientSession::apply(const ClientUnadvertise& u) {
  for (const auto id : u.channel_ids)
    if (!client_channels_.contains(id))
      return {error(fmt::format("unadvertise: no client channel {}", id))};
  for (const auto id : u.channel_ids) client_channels_.erase(id);
  return {};
}

std::variant<ClientSession::Publish, std::string> ClientSession::on_binary(
    std::span<const std::uint8_t> frame) {
  auto parsed = parse_binary(frame, limits_.max_binary_bytes);
  if (const auto* e = std::get_if<ParseError>(&parsed)) return error(e->what);
  const auto& d = std::get<ClientData>(parsed);
  const auto it = client_channels_.find(d.channel_id);
  if (it == client_channels_.end())
    return error(
        fmt::format("message data on client channel {}, which was never advertised", d.channel_id));
  return Publish{it->second.topic, d.payload};
}

std::optional<std::uint32_t> ClientSession::admit(std::uint32_t channel_id, std::uint64_t now_ns,
                                                  std::string_view instance) {
  const auto s = subscription_of_.find(channel_id);
  if (s == subscription_of_.end()) return std::nullopt;
  auto& sub = subscriptions_.at(s->second);
  if (sub.every_sample) return s->second;
  // The generic cell rate algorithm (virtual scheduling; ITU-T I.371): `due` is when the next
  // sample of the instance is due at the rate, T after the last one's due time (or after it,
  // when it came late). A sample is admitted from due - T/2 on. Any n + 1 admitted samples of an
  // instance then span at least n T - T/2, so the long-run rate is at most 1 / T, while a
  // stream at exactly the rate passes whole although each sample arrives up to a poll late.
  const std::uint64_t interval = interval_ns_;
  const std::uint64_t tolerance = interval / 2;
  auto& due = sub.due_ns;
  auto it = due.find(instance);
  if (it == due.end() && due.size() >= kMaxInstances) it = due.find(std::string_view{});
  if (it == due.end()) {
    due.emplace(due.size() >= kMaxInstances ? std::string{} : std::string(instance),
                now_ns + interval);
    return s->second;
  }
  // A due time further ahead than one interval and the tolerance: the clock went back.
  const bool clock_went_back = it->second > now_ns + interval + tolerance;
  if (!clock_went_back && now_ns + tolerance < it->second) return std::nullopt;
  it->second = (clock_went_back ? now_ns : std::max(it->second, now_ns)) + interval;
  return s->second;
}

}  // namespace bolter::foxglove
