// bolter-bag feed-changes: the recorded parameter changes into a replay run (cli_support.hpp).
#include <fmt/format.h>

#include <bolter/app/notify.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>

#include "bolter/bag/bag_tools.hpp"
#include "cli_support.hpp"

namespace bolter::bag::cli {

namespace bt = bolter::transport;
using namespace std::chrono_literals;

namespace {

constexpr auto kResendPeriod = 100ms;  // a change topic is volatile: re-sent until answered

using Target = std::pair<ChangeTarget, int>;               // service, joint
using Key = std::tuple<ChangeTarget, int, std::uint64_t>;  // ... and request id
struct Answer {
  msg::ChangeResult result = msg::CHANGE_PENDING;
  std::uint64_t tick = 0;
  std::string reason;
};

// One service's (and joint's) recorded changes, fed one at a time: a service stages one change
// per joint, a second one before the first took effect would supersede it.
struct Queue {
  std::deque<EffectiveChange> changes;
  std::chrono::steady_clock::time_point sent_at{}, first_sent{};
};

}  // namespace

int feed_changes(const Recording& bag, const bt::ParticipantOptions& popts, const FeedOptions& o,
                 const bt::ShutdownSignal& shutdown) {
  std::map<Target, Queue> queues;
  for (auto& c : effective_changes(bag)) queues[{c.target, c.joint}].changes.push_back(c);
  auto participant = bt::Participant::create(popts);
  auto writer = participant.create_writer<msg::ParameterChange>("bolter/parameter_change");
  std::mutex m;
  std::map<Key, Answer> answers;
  // Status samples repeat the newest answer: a final one (accepted, refused) is kept.
  const auto note = [&](ChangeTarget t, int joint, std::uint64_t id, msg::ChangeResult r,
                        std::uint64_t tick, std::string reason) {
    if (id == 0) return;
    std::lock_guard lock(m);
    auto& a = answers[Key{t, joint, id}];
    if (a.result != msg::CHANGE_PENDING) return;
    a = {r, tick, std::move(reason)};
  };
  auto controller_reader = participant.create_reader<msg::ControllerStatus>(
      "bolter/controller_status",
      bt::ReaderOptions<msg::ControllerStatus>{.on_sample = [&](const msg::ControllerStatus& s) {
        note(ChangeTarget::kController, s.joint(), s.change_id(), s.change_result(),
             s.change_tick(), s.change_reason().to_string());
      }});
  auto shaper_reader = participant.create_reader<msg::ShaperStatus>(
      "bolter/shaper_status",
      bt::ReaderOptions<msg::ShaperStatus>{.on_sample = [&](const msg::ShaperStatus& s) {
        note(ChangeTarget::kShaper, s.joint(), s.change_id(), s.change_result(), s.change_tick(),
             s.change_reason().to_string());
      }});
  auto plant_reader = participant.create_reader<msg::PlantStatus>(
      "bolter/plant_status",
      bt::ReaderOptions<msg::PlantStatus>{.on_sample = [&](const msg::PlantStatus& s) {
        note(ChangeTarget::kPlant, s.joint(), s.change_id(), s.change_result(), s.change_tick(),
             s.change_reason().to_string());
      }});
  const auto answer_of = [&](const EffectiveChange& c) -> std::optional<Answer> {
    std::lock_guard lock(m);
    const auto it = answers.find(Key{c.target, c.joint, c.request.request_id()});
    if (it == answers.end()) return std::nullopt;
    return it->second;
  };
  const auto send = [&](Queue& q) {
    const auto now = std::chrono::steady_clock::now();
    if (q.sent_at == std::chrono::steady_clock::time_point{}) q.first_sent = now;
    q.sent_at = now;
    writer.write(q.changes.front().request);
  };
  std::size_t fed = 0, as_recorded = 0, refused = 0;
  bool ready = false;
  while (!shutdown.wait_for(10ms)) {
    bool all_answered = true;
    for (auto& [target, q] : queues) {
      while (!q.changes.empty()) {
        const auto& c = q.changes.front();
        const auto now = std::chrono::steady_clock::now();
        const auto a = answer_of(c);
        if (!a) {
          all_answered = false;
          if (q.sent_at != std::chrono::steady_clock::time_point{} &&
              now - q.first_sent > std::chrono::milliseconds(o.answer_timeout_ms)) {
            std::cout << fmt::format("bolter-bag feed-changes: error: {}: no answer within {} ms",
                                     describe(c), o.answer_timeout_ms)
                      << std::endl;
            return kExitReplayFailed;
          }
          if (now - q.sent_at >= kResendPeriod) send(q);
          break;
        }
        if (a->result == msg::CHANGE_PENDING) break;
        ++fed;
        if (a->result == msg::CHANGE_REFUSED) {
          ++refused;
          std::cout << fmt::format(
                           "bolter-bag feed-changes: warning: {}: refused by the replayed "
                           "service: {}",
                           describe(c), a->reason)
                    << std::endl;
        } else {
          if (a->tick == c.tick) ++as_recorded;
          std::cout << fmt::format(
                           "bolter-bag feed-changes: {}: in effect from tick {} "
                           "(recorded: {})",
                           describe(c), a->tick, c.tick)
                    << std::endl;
        }
        q.changes.pop_front();
        q.sent_at = q.first_sent = {};
      }
    }
    // The first change of each service and joint is staged before tick 0: the launcher
    // releases tick 0 only once every process of the run said READY.
    if (!ready && all_answered) {
      ready = true;
      std::cout << fmt::format("READY bolter-bag feed-changes: {} service joint(s) staged",
                               queues.size())
                << std::endl;
      bolter::app::notify_ready();
    }
  }
  std::cout << fmt::format(
                   "SUMMARY bolter-bag feed-changes: {} change(s) answered, {} in effect at "
                   "their recorded tick, {} refused",
                   fed, as_recorded, refused)
            << std::endl;
  return 0;
}

}  // namespace bolter::bag::cli
