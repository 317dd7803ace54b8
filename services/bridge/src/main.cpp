// bolter-bridge [--listen HOST:PORT] [--token-file FILE] [--rate-hz HZ] [--queue N]
//               [--web-root DIR] [--arms A,B | --arm A]
//
// Serves every topic of the catalogue (with --arms, every boom's copy of the per-arm ones under
// its name on the wire, bolter/ARM/...) to Foxglove (or any client of the Foxglove WebSocket
// protocol, subprotocol foxglove.websocket.v1), forwards what clients publish on bolter/goal,
// bolter/emergency_stop and bolter/authority_request, and serves the web HMI's files over
// plain HTTP on the same port (services/bridge/README.md). A thin adapter: one participant, a
// raw reader per topic that a client subscribes to, whose samples go to the WebSocket server
// (ws_server.hpp) from its DDS listener (goals, commands, events) or from this loop's polls
// (streams and statuses, rate-limited), and which judges every client frame with
// bolter::foxglove::ClientSession.
#include <fmt/format.h>

#include <algorithm>
#include <bolter/app/notify.hpp>
#include <bolter/app/paths.hpp>
#include <bolter/foxglove/protocol.hpp>
#include <bolter/log/log.hpp>
#include <bolter/msgs.hpp>
#include <bolter/msgs/idl_text.hpp>
#include <bolter/transport/cdr.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <boost/asio/ip/address.hpp>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bolter/services/profile_options.hpp"
#include "bolter/services/service_runtime.hpp"
#include "hmi_config.hpp"
#include "ws_server.hpp"

namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace bb = bolter::bridge;
namespace fg = bolter::foxglove;
using namespace std::chrono_literals;

namespace {

// The loop sleeps until a client's subscriptions change or the next poll of the stream readers
// is due; it looks at the shutdown flag (which a signal handler sets: it cannot notify a
// condition variable) and the heartbeat's time at least this often.
constexpr auto kLoopPeriod = 100ms;
// When the loop-rate streams are read at every tick (no view topics at the limit's rate), a
// rate-limited topic (streams and statuses: 1 kHz joint states, references, valve commands)
// has a reader that keeps the latest sample of each instance, taken this many times per
// --rate-hz period, rather than a listener called with every sample: a client is sent what the
// rate limit would have let through (each instance at most --rate-hz, its samples at most a
// quarter period old), and the bridge handles 4 x --rate-hz samples a second of each instance
// instead of every one. Goals, commands and events keep their listener: none may be missed.
constexpr double kPollsPerRatePeriod = 4.0;
constexpr double kHeartbeatPeriodS = 1.0;  // as the other services
// The topics a client may publish on (by their plain names: with --arms, every boom's copy of
// the per-arm ones). Who may move the machine is the planner's to decide (the goal's `source`
// says who sent it); the bridge forwards.
const std::set<std::string> kWritable = {"bolter/goal", "bolter/emergency_stop",
                                         "bolter/authority_request"};

// The topics the bridge serves: the catalogue under its plain names (one boom: the participant
// puts them on its --arm's topics), or with `arms` the machine's topics and each arm's copy of
// every per-arm topic, under its name on the wire, in the catalogue's order, arm by arm.
std::vector<bt::TopicInfo> served_topics(const std::vector<std::string>& arms) {
  std::vector<bt::TopicInfo> out;
  for (const auto& t : bt::topics()) {
    if (arms.empty() || !t.per_arm) {
      out.push_back(t);
      continue;
    }
    for (const auto& arm : arms) {
      bt::TopicInfo copy = t;
      copy.name = bt::arm_topic(arm, t);
      out.push_back(std::move(copy));
    }
  }
  return out;
}

// The plain name of a served topic ("bolter/left/goal" -> "bolter/goal").
std::string plain_name(const std::string& topic) {
  const auto split = bt::split_arm_topic(topic);
  return split ? split->second : topic;
}

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// HOST:PORT, HOST an IPv4 address, "localhost" or [IPv6].
std::pair<std::string, std::uint16_t> parse_listen(const std::string& s) {
  const auto colon = s.rfind(':');
  const auto bad = [&](const std::string& why) {
    return UsageError(
        fmt::format("--listen '{}': {} (expected HOST:PORT, e.g. 127.0.0.1:8765)", s, why));
  };
  if (colon == std::string::npos) throw bad("no port");
  std::string host = s.substr(0, colon);
  const std::string port = s.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  if (host == "localhost") host = "127.0.0.1";
  unsigned value = 0;
  const auto [end, err] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || err != std::errc{} || end != port.data() + port.size() || value > 65535)
    throw bad(fmt::format("'{}' is not a port number 0..65535", port));
  boost::system::error_code ec;
  boost::asio::ip::make_address(host, ec);
  if (ec) throw bad(fmt::format("'{}' is not an IP address", host));
  return {host, static_cast<std::uint16_t>(value)};
}

bool is_loopback(const std::string& host) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(host, ec);
  return !ec && a.is_loopback();
}

// The token: the file's first line without surrounding white space; at least 16 characters.
std::string read_token(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError(fmt::format("--token-file {}: cannot read it", file));
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r");
  const auto last = line.find_last_not_of(" \t\r");
  const std::string token =
      first == std::string::npos ? std::string{} : line.substr(first, last - first + 1);
  if (token.size() < 16)
    throw UsageError(fmt::format(
        "--token-file {}: the token (its first line) must have at least 16 characters, it has {}",
        file, token.size()));
  if (token.find_first_of("&# ") != std::string::npos)
    throw UsageError(fmt::format(
        "--token-file {}: the token must not contain '&', '#' or spaces (it goes in a URL)", file));
  return token;
}

// The bridge's reader QoS: the topic's profile, matching every writer the system may use on it
// (no deadline). A rate-limited topic's reader (streams, statuses) is best-effort, which every
// writer matches: a sample the bridge misses is one a client at the limit would mostly not have
// been sent, and a reliable reader would have each writer's samples acknowledged, a datagram
// back to the writer, which wakes it, for every sample. Goals, commands and events stay
// reliable (every_sample): none may be missed.
bt::QosProfile bridge_qos(const bt::TopicInfo& topic, bool every_sample, bool polled) {
  bt::QosProfile q = bt::qos_profile(topic.default_profile);
  if (!every_sample) q.reliability = bt::Reliability::kBestEffort;
  q.deadline.reset();
  if (polled) {  // the latest sample of each instance, nothing older
    q.history = bt::History::kKeepLast;
    q.depth = 1;
  }
  q.name = "bridge(" + topic.default_profile + ")";
  return q;
}

// What is wrong with a client's payload for `topic`, checked by the transport's decoder against
// the IDL's bounds before it goes on the network.
template <class T>
std::optional<std::string> check_payload(const std::string& topic,
                                         std::span<const std::uint8_t> payload) {
  T sample;
  if (bt::decode_cdr({reinterpret_cast<const std::byte*>(payload.data()), payload.size()}, sample))
    return std::nullopt;
  return fmt::format("{}: {} bytes are not a valid CDR (XCDR1) {}", topic, payload.size(),
                     bt::topic_info(topic).type_name);
}

// Where a sample's key is, for the per-instance rate limit: every keyed type of bolter.idl has
// its @key member first, a uint8 joint or a bounded string (read off the type's IDL text, the
// schema the channel advertises). Anything else is treated as one instance.
enum class KeyKind { kNone, kUint8, kString };

KeyKind key_kind(const std::string& idl, const std::string& type_name) {
  const std::string name = type_name.substr(type_name.rfind(':') + 1);
  const std::regex first_member(
      fmt::format(R"(struct\s+{}\s*\{{\s*@key\s+(uint8|string)\b)", name));
  std::smatch m;
  if (!std::regex_search(idl, m, first_member)) return KeyKind::kNone;
  return m[1] == "uint8" ? KeyKind::kUint8 : KeyKind::kString;
}

// The key's bytes in an XCDR1 sample (4-byte encapsulation header, then the first member).
std::string_view key_of(KeyKind kind, std::span<const std::byte> cdr) {
  const auto* p = reinterpret_cast<const char*>(cdr.data());
  if (kind == KeyKind::kUint8 && cdr.size() > 4) return {p + 4, 1};
  if (kind == KeyKind::kString && cdr.size() >= 8) {
    const auto b = [&](std::size_t i) { return static_cast<std::uint32_t>(cdr[i]); };
    const bool little = cdr[1] == std::byte{1};
    const std::uint32_t n = little ? b(4) | b(5) << 8 | b(6) << 16 | b(7) << 24
                                   : b(7) | b(6) << 8 | b(5) << 16 | b(4) << 24;
    return {p + 8, std::min<std::size_t>(n, cdr.size() - 8)};
  }
  return {};
}

int run(int argc, char** argv) {
  CLI::App app{"bolter-bridge: the system's topics over the Foxglove WebSocket protocol"};
  bolter::log::Program log_program{"bolter-bridge"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  popts.name = "bridge";
  bt::add_transport_options(app, popts);
  std::string listen = "127.0.0.1:8765", token_file;
  double rate_hz = 50.0;
  std::size_t queue = 256;
  app.add_option("--listen", listen,
                 "HOST:PORT to serve on (default 127.0.0.1:8765; port 0: any free port). An "
                 "address other than loopback needs --token-file");
  app.add_option("--token-file", token_file,
                 "File whose first line is the token a client must give (ws://HOST:PORT/"
                 "?token=...) to publish goals and emergency stops; without it a client is "
                 "read-only")
      ->check(CLI::ExistingFile);
  app.add_option("--rate-hz", rate_hz,
                 "Most samples per second sent to one subscription (default 50; 0: every sample)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--queue", queue,
                 "Frames queued per client before its oldest sample is dropped (default 256)")
      ->check(CLI::Range(std::size_t{8}, std::size_t{1} << 20));
  app.add_option("--name", popts.name, "This bridge's name: its heartbeat's service");
  std::vector<std::string> arms;
  bt::add_arms_option(app, arms,
                      "The machine's booms, e.g. right,left: every per-arm topic is served once "
                      "per arm under its name on the wire (bolter/ARM/...), with the machine's "
                      "topics; clients may publish on each arm's goal and authority request");
  std::string params_file;
  app.add_option("--params", params_file,
                 "The deployment's parameter file, given to every service by bolter-launch "
                 "(the web HMI's joint names, limits and named poses)")
      ->check(CLI::ExistingFile);
  // The installed (or source tree's) plans and geometry, as the console defaults to them.
  std::string plans_dir, geometry_file;
  try {
    plans_dir = (bolter::app::self().data_dir / "plans").string();
    geometry_file = (bolter::app::self().data_dir / "params" / "boom-geometry.yaml").string();
  } catch (const bolter::app::LayoutError&) {
  }
  app.add_option("--plans", plans_dir,
                 "Directory of the bolting plans the web HMI offers (every *.yaml, each checked "
                 "through its boom's inverse kinematics; '' for none)")
      ->capture_default_str();
  app.add_option("--geometry", geometry_file,
                 "The machine's boom geometry file: the plans' holes are checked through the IK "
                 "of its boom of each plan's 'boom'")
      ->capture_default_str();
  std::string web_root;
  app.add_option("--web-root", web_root,
                 "Directory of the web HMI served over HTTP on the same port (default: the one "
                 "installed with the binaries)");
  // Announced like every process's (bolter/transport_profile); the bridge's readers match any.
  bs::ProfileOptions profile_opts(app, {});
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  const bs::TransportProfile profile = profile_opts.resolve();
  if (const auto error = bt::arms_error(arms, popts.arm)) throw UsageError(*error);
  // The loop-rate streams come from their view topics when those carry at least what a client
  // may be sent (transport_profile.hpp): a sample every 1 / view_rate_hz instead of every
  // tick. A limit above the views' rate, or none, needs every sample of the streams.
  const bool from_views = rate_hz > 0 && rate_hz <= profile.view_rate_hz;
  if (from_views)
    spdlog::info("loop-rate streams from their view topics at {} Hz (transport profile '{}')",
                 profile.view_rate_hz, profile.name);
  else
    spdlog::info(
        "loop-rate streams: every sample (--rate-hz {}, the transport profile's "
        "view_rate_hz {})",
        rate_hz, profile.view_rate_hz);
  popts.extra_topics = bs::service_topics();

  bb::ServerOptions so;
  std::tie(so.host, so.port) = parse_listen(listen);
  if (!token_file.empty()) so.token = read_token(token_file);
  if (!so.token && !is_loopback(so.host))
    throw UsageError(fmt::format(
        "--listen {}: an address other than loopback needs --token-file FILE (the token a "
        "client must give to publish goals and emergency stops)",
        listen));
  so.limits.max_rate_hz = rate_hz;
  // A period of the limit, within 1 to 20 ms: a client at 50 Hz gets each sample at most 20 ms
  // after the bridge did, and the I/O thread and each client wake 50 times a second, not per
  // sample. A flush then carries one view tick's samples of every writer (written in the same
  // millisecond) and the statuses that came since: one send per client and view period.
  if (rate_hz > 0)
    so.flush_period = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::clamp<std::chrono::duration<double>>(std::chrono::duration<double>(1.0 / rate_hz), 1ms,
                                                  20ms));
  so.max_queued_frames = queue;
  const auto catalogue = served_topics(arms);
  for (const auto& t : catalogue)
    if (kWritable.count(plain_name(t.name))) so.writable_topics.insert(t.name);
  try {
    so.site = bb::hmi_site(web_root, {params_file, arms, plans_dir, geometry_file});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::mutex wake_mutex;
  std::condition_variable wake;
  bool subscriptions_changed = false;  // guarded by wake_mutex
  so.on_subscriptions_changed = [&] {
    {
      const std::lock_guard lock(wake_mutex);
      subscriptions_changed = true;
    }
    wake.notify_one();
  };
  for (std::size_t i = 0; i < catalogue.size(); ++i) {
    const auto& t = catalogue[i];
    // The schema of a topic: its type's IDL text, the same a recording carries. Goals,
    // commands and events (a goal status, an authority decision, an e-stop) are few and none
    // may be missed: not rate-limited (streams and statuses are).
    // A transient-local topic's latest samples are kept for clients that subscribe later.
    so.channels.push_back(
        {static_cast<std::uint32_t>(i + 1), t.name, t.type_name,
         bolter::msgs::idl_definition(t.type_name),
         t.default_profile == "goal" || t.default_profile == "command" ||
             t.default_profile == "event",
         bt::qos_profile(t.default_profile).durability == bt::Durability::kTransientLocal});
    if (so.channels.back().schema.empty())
      throw std::runtime_error(
          fmt::format("{}: no IDL definition of {} in this build", t.name, t.type_name));
  }

  std::vector<KeyKind> keys;
  for (std::size_t i = 0; i < catalogue.size(); ++i)
    keys.push_back(key_kind(so.channels[i].schema, catalogue[i].type_name));

  bt::ShutdownSignal shutdown;
  auto participant = bt::Participant::create(popts);
  const bs::ProfileAnnouncer announcer(participant, popts.name, profile);
  // Client publishes arrive on the server's thread; the writers are used there only.
  std::map<std::string, bt::RawWriter> writers;
  for (const auto& topic : so.writable_topics)
    writers.emplace(topic, participant.create_raw_writer(topic));

  const auto publish = [&](const std::string& topic,
                           std::span<const std::uint8_t> payload) -> std::optional<std::string> {
    const auto it = writers.find(topic);
    if (it == writers.end()) return fmt::format("{}: clients may not publish here", topic);
    const std::string plain = plain_name(topic);
    auto error = plain == "bolter/goal" ? check_payload<bolter::msg::OperatorGoal>(topic, payload)
                 : plain == "bolter/emergency_stop"
                     ? check_payload<bolter::msg::EmergencyStop>(topic, payload)
                     : check_payload<bolter::msg::AuthorityRequest>(topic, payload);
    if (error) return error;
    try {
      it->second.write({reinterpret_cast<const std::byte*>(payload.data()), payload.size()});
    } catch (const std::exception& e) {
      return fmt::format("{}: not published: {}", topic, e.what());
    }
    spdlog::info("client published {} bytes on {}", payload.size(), topic);
    return std::nullopt;
  };
  bb::Server server(so, publish);
  // Polled: the rate-limited topics while the loop-rate streams come at every tick. From their
  // views, every topic comes at a few tens of samples a second per instance at most (statuses,
  // heartbeats, views), and a listener hands each over as it arrives: no poll wakes the bridge.
  std::vector<bool> polled(catalogue.size(), false);
  for (std::size_t i = 0; i < catalogue.size(); ++i)
    polled[i] = !from_views && rate_hz > 0 && !so.channels[i].every_sample;
  const bool polling = std::find(polled.begin(), polled.end(), true) != polled.end();
  // A sample of topic i to the server (channel i + 1), from a listener or a poll; declared
  // before the readers, whose listeners call it.
  const auto forward = [&server, &keys](std::size_t i, std::uint64_t stamp_ns,
                                        std::span<const std::byte> cdr) {
    server.broadcast(static_cast<std::uint32_t>(i + 1), stamp_ns, cdr, key_of(keys[i], cdr));
  };
  // A topic's reader exists while at least one client subscribes to its channel (the channels
  // are advertised from the catalogue and the IDL, without one): a topic nobody watches costs
  // neither the bridge nor its writers anything. Declared after the server, which the
  // listeners use, so that they are deleted first.
  std::vector<bt::RawReader> readers(catalogue.size());
  const auto update_readers = [&] {
    std::vector<bool> wanted(catalogue.size(), false);
    for (const std::uint32_t id : server.subscribed_channels())
      if (id >= 1 && id <= catalogue.size()) wanted[id - 1] = true;
    for (std::size_t i = 0; i < catalogue.size(); ++i) {
      const auto& t = catalogue[i];
      if (wanted[i] == static_cast<bool>(readers[i])) continue;
      if (!wanted[i]) {
        readers[i] = {};  // waits for a listener call that is running
        spdlog::info("{}: no client subscribes, reader deleted", t.name);
        continue;
      }
      bt::RawSampleCallback on_sample;
      if (!polled[i])
        on_sample = [&forward, i](std::span<const std::byte> cdr, const bt::RawSampleInfo&) {
          forward(i, static_cast<std::uint64_t>(bs::realtime_ns()), cdr);
        };
      const std::string source =
          from_views && bs::has_view(t.name) ? bs::view_topic(t.name) : t.name;
      try {
        readers[i] = participant.create_raw_reader(
            source, {.qos = bridge_qos(t, so.channels[i].every_sample, polled[i]),
                     .on_sample = std::move(on_sample)});
        spdlog::info("{}: subscribed, reader of {} created", t.name, source);
      } catch (const std::exception& e) {
        spdlog::error("{}: cannot create the reader a client subscribed to: {}", t.name, e.what());
      }
    }
  };
  std::cout << fmt::format("READY bridge listen={}:{} channels={} token={} web={}", so.host,
                           server.port(), so.channels.size(), so.token ? "yes" : "no",
                           so.site.root.empty() ? "none" : so.site.root.string())
            << std::endl;
  bolter::app::notify_ready();

  // The polled readers' samples, stamped when taken (at most a quarter rate period late).
  const auto poll_readers = [&] {
    const auto now = static_cast<std::uint64_t>(bs::realtime_ns());
    for (std::size_t i = 0; i < catalogue.size(); ++i) {
      if (!polled[i] || !readers[i]) continue;
      readers[i].take_each(
          [&](std::span<const std::byte> cdr, const bt::RawSampleInfo&) { forward(i, now, cdr); });
    }
  };
  using Clock = std::chrono::steady_clock;
  // Between 1 ms (a limit above 250 Hz: the loop's own rate bounds it) and kLoopPeriod.
  const Clock::duration loop_period =
      polling ? std::clamp<Clock::duration>(
                    std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(1.0 / (kPollsPerRatePeriod * rate_hz))),
                    1ms, kLoopPeriod)
              : Clock::duration(kLoopPeriod);
  bs::Heartbeat heartbeat(participant, popts.name, kHeartbeatPeriodS);
  auto next_beat = Clock::now();
  auto next_poll = Clock::now() + loop_period;
  while (!shutdown.requested()) {
    bool changed = false;
    {
      std::unique_lock lock(wake_mutex);
      wake.wait_until(lock, next_poll, [&] { return subscriptions_changed; });
      changed = std::exchange(subscriptions_changed, false);
    }
    if (changed) update_readers();
    if (const auto now = Clock::now(); now >= next_poll) {
      poll_readers();
      next_poll += loop_period;
      if (next_poll < now) next_poll = now + loop_period;  // late: no burst of polls
    }
    bolter::app::watchdog().kick();
    if (const auto now = Clock::now(); now >= next_beat) {
      const auto s = server.stats();
      const auto n = std::count_if(readers.begin(), readers.end(),
                                   [](const bt::RawReader& r) { return static_cast<bool>(r); });
      heartbeat.beat(bolter::msg::HEALTH_OK,
                     fmt::format("{} clients, {} readers, {} samples sent, {} dropped, {} refused",
                                 s.clients, n, s.sent, s.dropped, s.refused));
      next_beat += std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(kHeartbeatPeriodS));
    }
  }
  const auto s = server.stats();
  std::cout << fmt::format(
                   "SUMMARY bridge connections={} sent={} dropped={} refused={} published={}",
                   s.connections, s.sent, s.dropped, s.refused, s.published)
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
