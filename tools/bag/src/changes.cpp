#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "recorded.hpp"

namespace bolter::bag {

namespace {

using Key = std::tuple<ChangeTarget, int, std::uint64_t>;  // target, joint, request id

}  // namespace

ChangeTarget target_of(msg::ParameterChangeKind kind) {
  return kind == msg::CHANGE_SHAPER ? ChangeTarget::kShaper
         : kind == msg::CHANGE_LOAD ? ChangeTarget::kPlant
                                    : ChangeTarget::kController;
}

namespace {}  // namespace

std::string_view to_string(ChangeTarget t) {
  return t == ChangeTarget::kController ? "controller"
         : t == ChangeTarget::kShaper   ? "shaper"
                                        : "plant";
}

std::string describe(const EffectiveChange& c) {
  return fmt::format("parameter change {} of joint {}'s {}", c.request.request_id(), c.joint,
                     to_string(c.target));
}

std::vector<EffectiveChange> effective_changes(const Recording& bag, bool with_requests) {
  // A recording made before the topic existed holds none (and a status of that time has no
  // answer fields to read).
  if (with_requests && !bag.find_topic("bolter/parameter_change")) return {};
  // The first CHANGE_ACCEPTED answer of each request: status samples repeat the last answer.
  std::map<Key, std::uint64_t> accepted;
  for_each_decoded<msg::ControllerStatus>(bag, "bolter/controller_status", [&](const auto& s) {
    if (s.change_id() != 0 && s.change_result() == msg::CHANGE_ACCEPTED)
      accepted.try_emplace(Key{ChangeTarget::kController, s.joint(), s.change_id()},
                           s.change_tick());
  });
  for_each_decoded<msg::ShaperStatus>(bag, "bolter/shaper_status", [&](const auto& s) {
    if (s.change_id() != 0 && s.change_result() == msg::CHANGE_ACCEPTED)
      accepted.try_emplace(Key{ChangeTarget::kShaper, s.joint(), s.change_id()}, s.change_tick());
  });
  for_each_decoded<msg::PlantStatus>(bag, "bolter/plant_status", [&](const auto& s) {
    if (s.change_id() != 0 && s.change_result() == msg::CHANGE_ACCEPTED)
      accepted.try_emplace(Key{ChangeTarget::kPlant, s.joint(), s.change_id()}, s.change_tick());
  });
  std::map<Key, msg::ParameterChange> requests;  // the first sample of each (re-sends repeat it)
  if (with_requests)                             // the answers alone need no pass over the requests
    for_each_decoded<msg::ParameterChange>(bag, "bolter/parameter_change", [&](const auto& m) {
      requests.try_emplace(Key{target_of(m.kind()), m.joint(), m.request_id()}, m);
    });
  std::vector<EffectiveChange> out;
  for (const auto& [key, tick] : accepted) {
    const auto& [target, joint, id] = key;
    if (!with_requests) {
      EffectiveChange c{target, joint, tick, {}};
      c.request.request_id(id);
      c.request.joint(static_cast<std::uint8_t>(joint));
      c.request.at_tick(tick);
      out.push_back(std::move(c));
      continue;
    }
    const auto r = requests.find(key);
    if (r == requests.end())
      throw recorder::BagError(
          fmt::format("{}: joint {}'s {} took parameter change {} into effect at tick {}, but "
                      "bolter/parameter_change holds no such request (the recording is incomplete)",
                      bag.file().string(), joint, to_string(target), id, tick));
    EffectiveChange c{target, joint, tick, r->second};
    c.request.at_tick(tick);
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::tie(a.tick, a.target, a.joint) < std::tie(b.tick, b.target, b.joint);
  });
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].tick == out[i - 1].tick && out[i].target == out[i - 1].target &&
        out[i].joint == out[i - 1].joint)
      throw recorder::BagError(
          fmt::format("{}: two parameter changes of joint {}'s {} took "
                      "effect at tick {}",
                      bag.file().string(), out[i].joint, to_string(out[i].target), out[i].tick));
  return out;
}

std::map<std::uint64_t, msg::ParameterChange> recorded_changes(const Recording& bag, int joint) {
  std::map<std::uint64_t, msg::ParameterChange> out;
  for (const auto& c : effective_changes(bag))
    if (c.target == ChangeTarget::kController && c.joint == joint) out.emplace(c.tick, c.request);
  return out;
}

std::vector<std::string> compare_changes(const std::vector<EffectiveChange>& expected,
                                         const std::vector<EffectiveChange>& actual) {
  std::map<Key, const EffectiveChange*> replayed;
  for (const auto& c : actual) replayed.emplace(Key{c.target, c.joint, c.request.request_id()}, &c);
  std::vector<std::string> out;
  for (const auto& c : expected) {
    const auto it = replayed.find(Key{c.target, c.joint, c.request.request_id()});
    if (it == replayed.end()) {
      out.push_back(fmt::format("{}: in effect from tick {} in the recording, never in the replay",
                                describe(c), c.tick));
      continue;
    }
    if (it->second->tick != c.tick)
      out.push_back(
          fmt::format("{}: in effect from tick {} in the recording, from tick {} in the "
                      "replay",
                      describe(c), c.tick, it->second->tick));
    replayed.erase(it);
  }
  for (const auto& [key, c] : replayed)
    out.push_back(
        fmt::format("{}: in effect from tick {} in the replay only", describe(*c), c->tick));
  return out;
}

}  // namespace bolter::bag
