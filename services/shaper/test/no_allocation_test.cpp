// The shaper's update path (ShaperChannel with a ZVD SampledShaper) must not allocate.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "bolter/shaper_service/shaper_core.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Not inlinable: GCC would otherwise pair the inlined free() with operator new and warn
// (-Wmismatched-new-delete) although they are the replacement pair.
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(ShaperUpdatePath, DoesNotAllocate) {
  constexpr double kTs = 1e-3;
  const auto zvd = bolter::shaping::design_shaper(bolter::shaping::ShaperType::kZvd, 20.0, 0.2);
  bolter::shaper_service::ShaperChannel ch(bolter::shaping::SampledShaper(zvd, kTs));
  {  // The counter works: a direct call cannot be elided.
    g_counting = true;
    void* probe = ::operator new(sizeof(double));
    g_counting = false;
    ::operator delete(probe);
    ASSERT_EQ(g_allocations.exchange(0), 1);
  }
  g_counting = true;
  double last = 0.0;
  for (std::uint64_t k = 1; k <= 2000; ++k) {
    ch.on_setpoint(k, k < 10 ? 0.1 : 0.2);
    ch.on_setpoint(k, k < 10 ? 0.1 : 0.2);  // a repeat
    last = ch.last()->position;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_NEAR(last, 0.2, 1e-12);  // the shaped step settles at the setpoint (unit DC gain)
}
