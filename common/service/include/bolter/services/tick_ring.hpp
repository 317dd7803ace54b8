#pragma once
// Values (trivially copyable T) keyed by tick in a fixed ring (no allocation): slot tick % N holds
// the newest value for a tick in that residue class. Enough for the few ticks a reference can run
// ahead of its state.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace bolter::services {

template <std::size_t N, typename T = double>
class TickRing {
 public:
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();

  void put(std::uint64_t tick, const T& value) noexcept { slots_[tick % N] = {tick, value}; }

  std::optional<T> get(std::uint64_t tick) const noexcept {
    const auto& s = slots_[tick % N];
    if (s.tick == tick) return s.value;
    return std::nullopt;
  }

  // The value with the largest tick <= `tick`, and that tick.
  struct Found {
    std::uint64_t tick;
    T value;
  };
  std::optional<Found> latest_at_or_before(std::uint64_t tick) const noexcept {
    std::optional<Found> best;
    for (const auto& s : slots_)
      if (s.tick != kEmpty && s.tick <= tick && (!best || s.tick > best->tick))
        best = Found{s.tick, s.value};
    return best;
  }

  void clear() noexcept { slots_.fill({}); }

 private:
  struct Slot {
    std::uint64_t tick = kEmpty;
    T value{};
  };
  std::array<Slot, N> slots_{};
};

}  // namespace bolter::services
