#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace bolter::transport {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };

// The QoS of one endpoint, vendor-neutral. Both backends set every one of these policies
// explicitly on every writer and reader (never the vendors' defaults, which differ).
struct QosProfile {
  std::string name{};
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  std::int32_t depth = 1;  // keep-last depth, per instance (per key); unused for keep-all
  // Maximum period between samples of one instance. On a writer it is a promise, on a reader a
  // demand; a writer matches a reader only if its deadline <= the reader's. nullopt = infinite.
  std::optional<std::chrono::nanoseconds> deadline{};

  // Copies with one policy changed, e.g. qos_profile("control").with_deadline(5ms).
  QosProfile with_deadline(std::optional<std::chrono::nanoseconds> period) const;
  QosProfile with_depth(std::int32_t keep_last_depth) const;
  QosProfile with_reliability(Reliability r) const;
  QosProfile with_durability(Durability d) const;

  bool operator==(const QosProfile&) const = default;
};

// The named profiles (all topics in the catalogue use one of these):
//
//  "control"  best-effort, volatile, keep-last 1, deadline 3 ms.
//             Periodic streams where only the newest sample matters (setpoints, references,
//             valve commands, joint states). A lost sample is superseded by the next one, so
//             retransmission would only add latency. The 3 ms deadline is three 1 kHz periods:
//             a reader's deadline-missed counter then flags a stalled stream per joint.
//  "command"  reliable, transient-local, keep-last 1 (per instance).
//             State that a late joiner must see immediately and whose newest value per key is
//             all that counts (emergency stop, shaper configuration per joint).
//  "goal"     reliable, transient-local, keep-last 8.
//             Operator goals and their status: nothing may be lost, and a late-joining planner
//             or console receives the recent history (up to 8 samples, oldest first); it acts on
//             the newest one (highest header.seq / goal_id). Run control (bolter/run_command,
//             bolter/run_state) too: a plant emulator that starts late still receives the start,
//             and a command sent right after another is not overwritten in the writer's history.
//  "status"   reliable, volatile, keep-last 8.
//             Periodic status and health (controller status, heartbeats, arm state) that should
//             arrive, but where stale history is useless to a newcomer.
//  "event"    reliable, transient-local, keep-last 256.
//             Run/event markers for recordings: deep history so a burst is not dropped and a
//             recorder that joins a little late still receives the run_start marker. (Deep
//             keep-last rather than keep-all, so a stuck reader can never block the writer.)
const QosProfile& qos_profile(std::string_view name);  // throws Error naming an unknown profile
std::span<const QosProfile> qos_profiles();

// Throws Error if the profile is not usable (depth < 1 for keep-last, deadline <= 0).
void validate(const QosProfile& profile);

}  // namespace bolter::transport
