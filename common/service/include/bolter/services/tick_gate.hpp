#pragma once
// The tick contract of the loop (services/README.md, timing contract), in one place: every stage
// that answers per-tick samples (the joint controller, the shaper, the planner adapter) judges
// each sample's tick against the last tick it answered:
//   kFirst   nothing answered yet: answer it;
//   kNext    a later tick: answer it (gap() ticks were skipped in between; 0 in lockstep);
//   kRepeat  the tick just answered, sent again (the emulator's re-send round): publish the
//            same answer again, compute nothing;
//   kOlder   an earlier tick, reordered or late: ignore it.
// Header-only and allocation-free: it sits on the hot path.
#include <cstdint>
#include <optional>

namespace bolter::services {

enum class TickArrival { kFirst, kNext, kRepeat, kOlder };

class TickGate {
 public:
  TickArrival classify(std::uint64_t tick) const noexcept {
    if (!last_) return TickArrival::kFirst;
    if (tick == *last_) return TickArrival::kRepeat;
    return tick < *last_ ? TickArrival::kOlder : TickArrival::kNext;
  }
  // Ticks skipped between the last answered tick and `tick` (0 unless kNext).
  std::uint64_t gap(std::uint64_t tick) const noexcept {
    return last_ && tick > *last_ ? tick - *last_ - 1 : 0;
  }
  // `tick` was answered (computed and published).
  void answered(std::uint64_t tick) noexcept { last_ = tick; }
  const std::optional<std::uint64_t>& last() const noexcept { return last_; }

 private:
  std::optional<std::uint64_t> last_;
};

}  // namespace bolter::services
