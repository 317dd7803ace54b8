// bolter-transport-peer: one side of a transport integration test, run as its own process by
// transport-test.sh (inside tools/bolter-isolated). Every mode exits 0 when what it saw is
// exactly what the test expects and prints why not otherwise.
//
//   roundtrip-pub / roundtrip-sub   every topic of the catalogue (so every top-level IDL type):
//                                   generated samples must arrive bit for bit, typed and raw
//   late-pub / late-sub             transient-local history reaches a reader created afterwards
//   incompatible                    an incompatible QoS pair is reported, naming RELIABILITY
//   isolation-pub / isolation-sub   what a reader sees of other test groups
//   probe                           create one reader (for the bad-input tests)
//   backpressure-writer / -sink     a blocked keep-all write is refused, then written again
//                                   (backpressure_peer.cpp)
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <bolter/msgs/testing/sample_generator.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>

#include "backpressure.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
namespace bm = bolter::msgs;
using Bytes = std::vector<std::byte>;

constexpr auto kDiscoveryTimeout = 15s;  // cross-vendor discovery takes ~1.1 s; leave slack
constexpr auto kDeliveryTimeout = 20s;
constexpr auto kShutdownTimeout = 60s;  // peers waiting for SIGTERM give up after this
constexpr std::uint32_t kJoints = 6;

struct Common {
  bt::ParticipantOptions dds;
  std::string ready_file;  // created when this peer reached its "ready" point
  std::string wait_file;   // waited for before the main action
  std::uint64_t seed = 1;
};

void touch(const std::string& path) {
  if (!path.empty()) std::ofstream(path) << "ready\n";
}

bool wait_for_file(const std::string& path, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

template <bm::Message T>
Bytes cdr(const T& sample) {
  Bytes out;
  bt::detail::type_support<T>().serialize(&sample, out);
  return out;
}

// Calls f.template operator()<T>(topic) for each catalogue topic, with its C++ type.
template <class F>
void for_each_topic(F&& f) {
  [&]<class... T>(bm::TypeList<T...>*) {
    (
        [&] {
          for (const bt::TopicInfo& t : bt::topics())
            if (t.type_name == bm::type_name<T>()) f.template operator()<T>(t);
        }(),
        ...);
  }(static_cast<bm::AllStructs*>(nullptr));
}

// Sample i of a topic in the round-trip test: keyed types spread over the six joints.
template <bm::Message T>
T roundtrip_sample(std::uint64_t seed, std::uint32_t i) {
  return bm::testing::make_sample<T>(seed * 1000003 + i, 1 + i % kJoints);
}

// The round-trip QoS: reliable and keep-all so every sample must arrive (the profiles
// themselves are tested by the unit tests and the late-joiner/incompatible cases).
bt::QosProfile roundtrip_qos() {
  bt::QosProfile q = bt::qos_profile("status");
  q.name = "roundtrip";
  q.history = bt::History::kKeepAll;
  return q;
}

// ------------------------------------------------------------------ round trip

// Writes a burst into a keep-all history: a reader slow to acknowledge (a loaded machine)
// blocks the writer, and a write blocked past its blocking time is refused (WriteTimeout) without
// being written. Writing it again is the remedy; only a reader silent for the whole delivery
// timeout fails the test.
template <class Write>
void write_through_backpressure(Write&& write) {
  const auto end = std::chrono::steady_clock::now() + kDeliveryTimeout;
  for (;;) {
    try {
      return write();
    } catch (const bt::WriteTimeout&) {
      if (std::chrono::steady_clock::now() > end) throw;
    }
  }
}

int roundtrip_pub(const Common& c, std::uint32_t count, bool raw) {
  auto p = bt::Participant::create(c.dds);
  std::vector<std::function<void()>> write_all;
  std::vector<std::function<bool()>> wait_matched, wait_acks;
  for_each_topic([&]<class T>(const bt::TopicInfo& topic) {
    if (raw) {
      auto w = std::make_shared<bt::RawWriter>(
          p.create_raw_writer(topic.name, {.qos = roundtrip_qos()}));
      write_all.push_back([w, &c, count] {
        for (std::uint32_t i = 0; i < count; ++i)
          write_through_backpressure([&] { w->write(cdr(roundtrip_sample<T>(c.seed, i))); });
      });
      wait_matched.push_back([w] { return w->wait_for_matched(2, kDiscoveryTimeout); });
      wait_acks.push_back([w] { return w->wait_for_acks(kDeliveryTimeout); });
    } else {
      auto w =
          std::make_shared<bt::Writer<T>>(p.create_writer<T>(topic.name, {.qos = roundtrip_qos()}));
      write_all.push_back([w, &c, count] {
        for (std::uint32_t i = 0; i < count; ++i)
          write_through_backpressure([&] { w->write(roundtrip_sample<T>(c.seed, i)); });
      });
      wait_matched.push_back([w] { return w->wait_for_matched(2, kDiscoveryTimeout); });
      wait_acks.push_back([w] { return w->wait_for_acks(kDeliveryTimeout); });
    }
  });
  for (auto& m : wait_matched)
    if (!m()) {
      fmt::print(stderr, "roundtrip-pub: a writer did not match the typed and raw readers\n");
      return 1;
    }
  // The subscriber creates the file once all its readers matched our writers: only then is
  // the match known on both sides (cross-vendor, the writer side sees it ~1 s earlier).
  if (!wait_for_file(c.wait_file, kDiscoveryTimeout)) {
    fmt::print(stderr, "roundtrip-pub: subscriber never became ready\n");
    return 1;
  }
  for (auto& w : write_all) w();
  for (auto& a : wait_acks)
    if (!a()) {
      fmt::print(stderr, "roundtrip-pub: samples not acknowledged\n");
      return 1;
    }
  fmt::print("roundtrip-pub[{}]: wrote {} samples on each of {} topics ({})\n",
             bt::to_string(p.vendor()), count, write_all.size(), raw ? "raw" : "typed");
  return 0;
}

struct TopicResult {
  std::string topic;
  std::vector<Bytes> expected;  // in write order
  std::vector<std::uint32_t> instance_of;
  std::mutex mutex;
  std::vector<Bytes> typed, raw;  // in arrival order
  bool complete() {
    std::lock_guard lock(mutex);
    return typed.size() >= expected.size() && raw.size() >= expected.size();
  }
};

// Same multiset as expected, and within each instance in write order.
std::string compare(const TopicResult& r, const std::vector<Bytes>& got, const char* how) {
  if (got.size() != r.expected.size())
    return fmt::format("{} {}: {} samples, expected {}", r.topic, how, got.size(),
                       r.expected.size());
  std::map<std::uint32_t, std::vector<std::size_t>> order;  // instance -> indices received
  for (const Bytes& b : got) {
    const auto it = std::find(r.expected.begin(), r.expected.end(), b);
    if (it == r.expected.end())
      return fmt::format("{} {}: a sample ({} bytes) matches none written", r.topic, how, b.size());
    const auto index = static_cast<std::size_t>(it - r.expected.begin());
    order[r.instance_of[index]].push_back(index);
  }
  for (const auto& [instance, indices] : order) {
    if (!std::is_sorted(indices.begin(), indices.end()) ||
        std::adjacent_find(indices.begin(), indices.end()) != indices.end())
      return fmt::format("{} {}: instance {} out of order or duplicated", r.topic, how, instance);
  }
  return {};
}

int roundtrip_sub(const Common& c, std::uint32_t count) {
  auto p = bt::Participant::create(c.dds);
  std::vector<std::shared_ptr<TopicResult>> results;
  std::vector<std::function<bool()>> wait_matched;
  std::vector<std::function<void()>> poll_raw;
  std::vector<std::shared_ptr<void>> keep;  // endpoints stay alive until the end
  for_each_topic([&]<class T>(const bt::TopicInfo& topic) {
    auto r = std::make_shared<TopicResult>();
    r->topic = topic.name;
    for (std::uint32_t i = 0; i < count; ++i) {
      r->expected.push_back(cdr(roundtrip_sample<T>(c.seed, i)));
      r->instance_of.push_back(bm::is_keyed<T>() ? 1 + i % kJoints : 0);
    }
    // Typed, listener-driven: the path services use.
    auto typed = std::make_shared<bt::Reader<T>>(
        p.create_reader<T>(topic.name, {.qos = roundtrip_qos(), .on_sample = [r](const T& s) {
                                          Bytes b = cdr(s);
                                          std::lock_guard lock(r->mutex);
                                          r->typed.push_back(std::move(b));
                                        }}));
    // Raw, polled: the path a recorder uses.
    auto raw =
        std::make_shared<bt::RawReader>(p.create_raw_reader(topic.name, {.qos = roundtrip_qos()}));
    poll_raw.push_back([r, raw] {
      Bytes b;
      while (raw->take(b)) {
        // Re-encode through the typed class: the sender's padding bytes are unspecified.
        T s;
        const bool ok = bt::detail::type_support<T>().deserialize(b.data(), b.size(), &s);
        std::lock_guard lock(r->mutex);
        r->raw.push_back(ok ? cdr(s) : Bytes{});
      }
    });
    wait_matched.push_back([typed, raw] {
      return typed->wait_for_matched(1, kDiscoveryTimeout) &&
             raw->wait_for_matched(1, kDiscoveryTimeout);
    });
    keep.push_back(typed);
    keep.push_back(raw);
    results.push_back(r);
  });
  for (auto& m : wait_matched)
    if (!m()) {
      fmt::print(stderr, "roundtrip-sub: a reader did not match the publisher\n");
      return 1;
    }
  touch(c.ready_file);
  const auto end = std::chrono::steady_clock::now() + kDeliveryTimeout;
  for (;;) {
    for (auto& poll : poll_raw) poll();
    if (std::all_of(results.begin(), results.end(), [](auto& r) { return r->complete(); })) break;
    if (std::chrono::steady_clock::now() > end) break;
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(200ms);  // anything beyond `count` would be a duplicate: catch it
  for (auto& poll : poll_raw) poll();
  int failures = 0;
  for (auto& r : results) {
    std::lock_guard lock(r->mutex);
    for (const auto& [got, how] : {std::pair{&r->typed, "typed"}, std::pair{&r->raw, "raw"}}) {
      const std::string problem = compare(*r, *got, how);
      if (!problem.empty()) {
        fmt::print(stderr, "roundtrip-sub: {}\n", problem);
        ++failures;
      }
    }
  }
  fmt::print("roundtrip-sub[{}]: {} topics x {} samples, typed and raw: {}\n",
             bt::to_string(p.vendor()), results.size(), count,
             failures == 0 ? "all exact" : fmt::format("{} failures", failures));
  return failures == 0 ? 0 : 1;
}

// ------------------------------------------------------------------ late joiner

constexpr std::uint32_t kGoals = 3;
constexpr std::uint32_t kShaperRounds = 2;

bolter::msg::OperatorGoal late_goal(std::uint64_t seed, std::uint32_t i) {
  return bm::testing::make_sample<bolter::msg::OperatorGoal>(seed * 7919 + i);
}
bolter::msg::ShaperStatus late_shaper(std::uint64_t seed, std::uint32_t round,
                                      std::uint32_t joint) {
  return bm::testing::make_sample<bolter::msg::ShaperStatus>(seed * 7919 + 100 + round * 10 + joint,
                                                             joint);
}

int late_pub(const Common& c) {
  bt::ShutdownSignal shutdown;
  auto p = bt::Participant::create(c.dds);
  auto goals = p.create_writer<bolter::msg::OperatorGoal>("bolter/goal");            // "goal"
  auto shaper = p.create_writer<bolter::msg::ShaperStatus>("bolter/shaper_status");  // "command"
  for (std::uint32_t i = 0; i < kGoals; ++i) goals.write(late_goal(c.seed, i));
  for (std::uint32_t round = 0; round < kShaperRounds; ++round)
    for (std::uint32_t j = 1; j <= kJoints; ++j) shaper.write(late_shaper(c.seed, round, j));
  touch(c.ready_file);  // everything is written before any reader exists
  if (!shutdown.wait_for(kShutdownTimeout)) {
    fmt::print(stderr, "late-pub: never told to stop\n");
    return 1;
  }
  fmt::print("late-pub[{}]: stopped by signal {}\n", bt::to_string(p.vendor()),
             shutdown.signal_number());
  return 0;
}

int late_sub(const Common& c) {
  auto p = bt::Participant::create(c.dds);
  auto goals = p.create_reader<bolter::msg::OperatorGoal>("bolter/goal");
  auto shaper = p.create_reader<bolter::msg::ShaperStatus>("bolter/shaper_status");
  if (!goals.wait_for_matched(1, kDiscoveryTimeout) ||
      !shaper.wait_for_matched(1, kDiscoveryTimeout)) {
    fmt::print(stderr, "late-sub: readers did not match the writers\n");
    return 1;
  }
  std::vector<Bytes> got_goals;
  std::map<std::uint32_t, std::vector<Bytes>> got_shaper;  // joint -> samples
  const auto drain = [&] {
    goals.take_all([&](const bolter::msg::OperatorGoal& g) { got_goals.push_back(cdr(g)); });
    shaper.take_all(
        [&](const bolter::msg::ShaperStatus& s) { got_shaper[s.joint()].push_back(cdr(s)); });
  };
  const auto end = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while ((got_goals.size() < kGoals || got_shaper.size() < kJoints) &&
         std::chrono::steady_clock::now() < end) {
    goals.wait_for_data(10ms);
    drain();
  }
  std::this_thread::sleep_for(300ms);  // extras (older shaper samples) would show up now
  drain();

  int failures = 0;
  const auto fail = [&](const std::string& what) {
    fmt::print(stderr, "late-sub: {}\n", what);
    ++failures;
  };
  // "goal" is keep-last 8 >= 3: the late joiner gets the whole history, oldest first, so
  // the last one it receives is the last goal written.
  std::vector<Bytes> want_goals;
  for (std::uint32_t i = 0; i < kGoals; ++i) want_goals.push_back(cdr(late_goal(c.seed, i)));
  if (got_goals != want_goals)
    fail(fmt::format("received {} goals, not the {} written in order", got_goals.size(), kGoals));
  // "command" is keep-last 1 per instance: exactly one sample per joint, the last round's.
  for (std::uint32_t j = 1; j <= kJoints; ++j) {
    const auto it = got_shaper.find(j);
    const Bytes want = cdr(late_shaper(c.seed, kShaperRounds - 1, j));
    if (it == got_shaper.end() || it->second.size() != 1 || it->second.front() != want)
      fail(fmt::format("joint {}: {} shaper samples, expected only the last one written", j,
                       it == got_shaper.end() ? 0 : it->second.size()));
  }
  if (got_shaper.size() != kJoints) fail(fmt::format("{} shaper instances", got_shaper.size()));
  fmt::print("late-sub[{}]: {} goals, {} shaper instances: {}\n", bt::to_string(p.vendor()),
             got_goals.size(), got_shaper.size(), failures == 0 ? "as expected" : "WRONG");
  return failures == 0 ? 0 : 1;
}

// ------------------------------------------------------------------ incompatible QoS

// Writer offers best-effort, reader requests reliable: incompatible on RELIABILITY only.
int incompatible(const Common& c, const std::string& side) {
  bt::ShutdownSignal shutdown;
  auto p = bt::Participant::create(c.dds);
  const bt::QosProfile& status = bt::qos_profile("status");
  std::function<bt::EndpointStatus()> get;
  std::shared_ptr<void> endpoint;
  if (side == "writer") {
    auto w = std::make_shared<bt::Writer<bolter::msg::Heartbeat>>(
        p.create_writer<bolter::msg::Heartbeat>(
            "bolter/heartbeat", {.qos = status.with_reliability(bt::Reliability::kBestEffort)}));
    get = [w] { return w->status(); };
    endpoint = w;
  } else {
    auto r = std::make_shared<bt::Reader<bolter::msg::Heartbeat>>(
        p.create_reader<bolter::msg::Heartbeat>("bolter/heartbeat", {.qos = status}));
    get = [r] { return r->status(); };
    endpoint = r;
  }
  const auto end = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  bt::EndpointStatus s = get();
  while (s.incompatible_qos == 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(10ms);
    s = get();
  }
  touch(c.ready_file);  // the other side may still need us alive to see the mismatch
  shutdown.wait_for(kShutdownTimeout);
  s = get();
  fmt::print("incompatible {}[{}]: incompatible_qos={} policy='{}' matched={}\n", side,
             bt::to_string(p.vendor()), s.incompatible_qos, s.last_incompatible_policy, s.matched);
  return s.incompatible_qos >= 1 && s.last_incompatible_policy == "RELIABILITY" && s.matched == 0
             ? 0
             : 1;
}

// ------------------------------------------------------------------ isolation

constexpr auto kHeartbeatPeriod = 20ms;

int isolation_pub(const Common& c, std::uint32_t group) {
  bt::ShutdownSignal shutdown;
  auto p = bt::Participant::create(c.dds);
  auto w = p.create_writer<bolter::msg::Heartbeat>("bolter/heartbeat");
  for (std::uint64_t i = 0; !shutdown.wait_for(kHeartbeatPeriod); ++i)
    w.write(bm::testing::make_sample<bolter::msg::Heartbeat>(i, group));  // service = group
  return 0;
}

int isolation_sub(const Common& c, std::uint32_t group, const std::string& expect,
                  std::chrono::milliseconds window) {
  auto p = bt::Participant::create(c.dds);
  const std::string own = "instance-" + std::to_string(group);
  std::mutex mutex;
  std::uint64_t own_samples = 0, foreign_samples = 0;
  int max_matched = 0;
  auto r = p.create_reader<bolter::msg::Heartbeat>(
      "bolter/heartbeat",
      {.on_status =
           [&](const bt::StatusEvent& e) {
             std::lock_guard lock(mutex);
             max_matched = std::max(max_matched, e.status.matched);
           },
       .on_sample =
           [&](const bolter::msg::Heartbeat& h) {
             std::lock_guard lock(mutex);
             (std::string(h.service()) == own ? own_samples : foreign_samples) += 1;
           }});
  const auto first_end = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while (std::chrono::steady_clock::now() < first_end) {
    {
      std::lock_guard lock(mutex);
      if (own_samples > 0) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  // Observe for a window longer than cross-vendor discovery, so that in the shared control
  // run the other group's writer is certainly seen.
  std::this_thread::sleep_for(window);
  std::lock_guard lock(mutex);
  fmt::print("isolation-sub group {} [{}]: own={} foreign={} max_matched={} (expect {})\n", group,
             bt::to_string(p.vendor()), own_samples, foreign_samples, max_matched, expect);
  touch(c.ready_file);
  const bool isolated = own_samples > 0 && foreign_samples == 0 && max_matched == 1;
  const bool shared = own_samples > 0 && foreign_samples > 0 && max_matched >= 2;
  return (expect == "isolated" ? isolated : shared) ? 0 : 1;
}

// ------------------------------------------------------------------ probe (bad input)

int probe(const Common& c, const std::string& topic, const std::string& profile) {
  auto p = bt::Participant::create(c.dds);
  auto r = p.create_reader<bolter::msg::JointState>(topic, profile);
  fmt::print("probe: created a JointState reader on '{}'\n", topic);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bolter transport integration-test peer"};
  app.require_subcommand(1);
  Common c;
  bt::add_transport_options(app, c.dds);
  app.add_option("--ready-file", c.ready_file, "file to create when ready");
  app.add_option("--wait-file", c.wait_file, "file to wait for before acting");
  app.add_option("--seed", c.seed, "seed of the generated samples (same on both sides)");
  std::uint32_t count = 24;
  bool raw = false;
  std::string side, expect = "isolated", topic, profile;
  std::uint32_t group = 1;
  int window_ms = 2500;

  auto* rt_pub = app.add_subcommand("roundtrip-pub", "write generated samples on every topic");
  rt_pub->add_option("--count", count, "samples per topic");
  rt_pub->add_flag("--raw", raw, "write serialized bytes through raw writers");
  auto* rt_sub = app.add_subcommand("roundtrip-sub", "check them, typed and raw");
  rt_sub->add_option("--count", count, "samples per topic");
  auto* l_pub = app.add_subcommand("late-pub", "write goals and shaper status, then wait");
  auto* l_sub = app.add_subcommand("late-sub", "join late and check the history received");
  auto* inc = app.add_subcommand("incompatible", "one side of an incompatible QoS pair");
  inc->add_option("--side", side)->required()->check(CLI::IsMember({"writer", "reader"}));
  auto* i_pub = app.add_subcommand("isolation-pub", "heartbeats of one test group");
  i_pub->add_option("--group", group)->required();
  auto* i_sub = app.add_subcommand("isolation-sub", "count own and foreign heartbeats");
  i_sub->add_option("--group", group)->required();
  i_sub->add_option("--expect", expect)->check(CLI::IsMember({"isolated", "shared"}));
  i_sub->add_option("--window-ms", window_ms);
  auto* pr = app.add_subcommand("probe", "create one JointState reader");
  pr->add_option("--topic", topic)->required();
  pr->add_option("--profile", profile);
  std::string count_file, blocked_file;
  auto* bp_w = app.add_subcommand("backpressure-writer", "write until refused, then again");
  bp_w->add_option("--count-file", count_file, "file to announce the samples written in")
      ->required();
  bp_w->add_option("--blocked-file", blocked_file, "file to create once a write was refused")
      ->required();
  auto* bp_s = app.add_subcommand("backpressure-sink", "receive and check every sample");
  bp_s->add_option("--count-file", count_file, "file the writer announces its samples in")
      ->required();
  CLI11_PARSE(app, argc, argv);

  try {
    c.dds.name = "transport-peer-" + app.get_subcommands().front()->get_name();
    if (*rt_pub) return roundtrip_pub(c, count, raw);
    if (*rt_sub) return roundtrip_sub(c, count);
    if (*l_pub) return late_pub(c);
    if (*l_sub) return late_sub(c);
    if (*inc) return incompatible(c, side);
    if (*i_pub) return isolation_pub(c, group);
    if (*i_sub) return isolation_sub(c, group, expect, std::chrono::milliseconds(window_ms));
    if (*pr) return probe(c, topic, profile);
    if (*bp_w)
      return bt::testing::backpressure_writer(c.dds, c.ready_file, c.wait_file, blocked_file,
                                              count_file);
    if (*bp_s) return bt::testing::backpressure_sink(c.dds, c.ready_file, count_file);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bolter-transport-peer: {}\n", e.what());
    return 1;
  }
  return 2;
}
