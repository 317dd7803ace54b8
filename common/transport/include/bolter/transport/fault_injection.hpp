// Fault injection for the fault tests (tests/faults): drop a share of the samples a process
// receives, as a lossy network would, on both vendors alike.
//
//   BOLTER_FAULT_DROP="TOPIC=FRACTION[,TOPIC=FRACTION...]"
//
// Every Participant created while it is set drops FRACTION (0..1) of the samples its
// listener-delivered readers (ReaderOptions::on_sample) of TOPIC receive, before the service
// sees them; a TOPIC ending in '*' matches every topic with that prefix (bolter/joint_state*:
// the keyed topic and the per-joint ones). Polled readers (take(), recorders) are not affected.
// The choice is deterministic: a hash of the topic and the reader's arrival count. A participant
// with rules prints them on stderr, so that a log never hides that faults were injected.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::transport {

struct DropRule {
  std::string topic;    // exact name, or a prefix when `prefix`
  bool prefix = false;  // written as TOPIC*
  double fraction = 0;  // share of the samples dropped, 0..1
};

// Parses the BOLTER_FAULT_DROP syntax; throws Error naming the bad entry. Empty: no rules.
std::vector<DropRule> parse_drop_rules(std::string_view spec);

// The fraction of the first rule that matches `topic`, if any.
std::optional<double> drop_fraction(const std::vector<DropRule>& rules, std::string_view topic);

// Decides per sample; safe to call from several middleware threads at once.
class DropFilter {
 public:
  DropFilter(double fraction, std::uint64_t seed) noexcept;
  bool drop() noexcept;
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  double fraction_;
  std::uint64_t seed_;
  std::atomic<std::uint64_t> arrivals_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace bolter::transport
