#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <map>
#include <thread>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/replay_policy.hpp"
#include "bolter/config/params.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "bolter/services/service_runtime.hpp"
#include "cli_support.hpp"

namespace bolter::bag::cli {

namespace br = bolter::recorder;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace bb = bolter::bag;
using namespace std::chrono_literals;

int play(const br::Recording& bag, bt::ParticipantOptions popts, const PlayOptions& o,
         const bt::ShutdownSignal& shutdown) {
  popts.extra_topics = bs::service_topics();
  // The view topics (common/service/README.md), as the recorded writers wrote them: a stream's
  // samples of the ticks that are multiples of the profile's period at the recording's sample
  // time (its parameter file; without one there is no period to keep and no view is played),
  // every controller status.
  std::uint64_t view_period = 0;
  try {
    const auto params = bolter::config::parse_params(bb::recorded_file(bag, "params").content,
                                                     "the recording's params.yaml");
    view_period = bs::view_period_ticks(o.profile, params.sample_time_s());
  } catch (const br::BagError&) {
    std::cerr << "bolter-bag play: the recording holds no parameter file: no view topics\n";
  } catch (const bolter::config::ConfigError& e) {
    std::cerr << "bolter-bag play: no view topics: " << e.what() << "\n";
  }
  auto participant = bt::Participant::create(popts);
  struct View {
    bt::RawWriter writer;
    std::uint64_t period;  // ticks (transport_profile.hpp view_period_of)
  };
  std::map<std::int64_t, View> views;
  std::map<std::int64_t, bt::RawWriter> writers;
  std::map<std::int64_t, const br::Codec*> codecs;  // only well-formed samples are published
  std::vector<std::int64_t> ids;
  for (const auto& t : bag.topics()) {
    if (!o.topics.empty() && std::find(o.topics.begin(), o.topics.end(), t.name) == o.topics.end())
      continue;
    // The recorded processes' transport profiles describe processes that are gone: played to a
    // live system they would be compared as if they were its peers. Only when asked for.
    if (o.topics.empty() && t.name == "bolter/transport_profile") continue;
    const auto* info = bt::find_topic(t.name);
    if (!info) {
      bool per_joint = false;
      for (const auto& pj : bs::per_joint_topics()) per_joint = per_joint || pj.name == t.name;
      if (!per_joint) {
        std::cerr << "bolter-bag play: skipping '" << bb::printable(t.name, 256)
                  << "' (not a topic of this build)\n";
        continue;
      }
    }
    if (participant.topic_info(t.name).type_name != t.type_name) {
      std::cerr << "bolter-bag play: skipping '" << bb::printable(t.name, 256) << "': recorded as "
                << bb::printable(t.type_name, 256) << ", this build's topic carries "
                << participant.topic_info(t.name).type_name << "\n";
      continue;
    }
    // The topic's profile without the deadline: a paused or slowed replay is not a fault.
    auto qos = bt::qos_profile(participant.topic_info(t.name).default_profile).with_deadline({});
    if (o.reliable) {  // still matches best-effort readers
      qos.reliability = bt::Reliability::kReliable;
      qos.history = bt::History::kKeepAll;
    }
    writers.emplace(t.id, participant.create_raw_writer(t.name, {.qos = qos}));
    if (const auto period = bs::view_period_of(t.name, view_period); period > 0)
      views.emplace(t.id, View{participant.create_raw_writer(
                                   bs::view_topic(t.name),
                                   {.qos = o.reliable ? qos : bs::view_qos()}),  // as its topic's
                               period});
    codecs[t.id] = br::find_codec(t.type_name);
    ids.push_back(t.id);
  }
  for (const auto& name : o.topics)
    if (!bag.find_topic(name))
      throw br::BagError("--topics: '" + name + "' is not in the recording");
  if (writers.empty()) throw br::BagError("nothing to play (no known topic selected)");
  std::this_thread::sleep_for(std::chrono::milliseconds(o.wait_ms));  // discovery
  std::cout << fmt::format("READY bolter-bag play {} topics", writers.size()) << std::endl;

  std::int64_t t0 = 0;
  bag.for_each_sample({}, [&](const br::SampleView& v) {
    t0 = v.receive_ns;
    return false;
  });
  br::SampleFilter filter;
  filter.topic_ids = ids;
  filter.receive_from_ns = t0 + static_cast<std::int64_t>(o.start_s * 1e9);
  if (o.end_s > 0) filter.receive_to_ns = t0 + static_cast<std::int64_t>(o.end_s * 1e9);
  std::uint64_t total = 0;
  bag.for_each_sample(filter, [&](const br::SampleView&) {
    ++total;
    return true;
  });
  const auto show = progress_printer("played", o.progress);
  std::uint64_t played = 0, skipped = 0;
  do {
    std::optional<std::int64_t> first;
    timespec wall0{};
    ::clock_gettime(CLOCK_MONOTONIC, &wall0);
    const auto wall0_ns = static_cast<std::int64_t>(wall0.tv_sec) * 1000000000 + wall0.tv_nsec;
    std::uint64_t n = 0;
    bag.for_each_sample(filter, [&](const br::SampleView& v) {
      if (shutdown.requested()) return false;
      if (!first) first = v.receive_ns;
      // The recorded spacing, scaled by 1 / rate, on the monotonic clock.
      const auto due =
          wall0_ns + static_cast<std::int64_t>(static_cast<double>(v.receive_ns - *first) / o.rate);
      const timespec ts{static_cast<time_t>(due / 1000000000), static_cast<long>(due % 1000000000)};
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      const auto* codec = codecs.at(v.topic_id);
      if (!codec || !codec->valid(v.data)) {
        ++skipped;
        return true;
      }
      writers.at(v.topic_id).write(v.data);
      if (const auto view = views.find(v.topic_id); view != views.end())
        if (const auto h = codec->header(v.data);
            h && bs::on_view_tick(h->tick, view->second.period))
          view->second.writer.write(v.data);
      ++played;
      if (show) show(++n, total);
      return true;
    });
  } while (o.loop && !shutdown.requested());
  for (auto& [id, w] : writers)
    if (w.qos().reliability == bt::Reliability::kReliable) w.wait_for_acks(2s);
  if (skipped > 0)
    std::cerr << fmt::format(
        "bolter-bag play: skipped {} malformed sample(s) (not well-formed CDR of their type)\n",
        skipped);
  std::cout << fmt::format("SUMMARY bolter-bag play samples={}", played) << std::endl;
  return 0;
}

}  // namespace bolter::bag::cli
