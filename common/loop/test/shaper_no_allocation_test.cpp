// The shaper's update path (ShaperChannel with a ZVD SampledShaper) must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <atomic>

#include "bolter/loop/shaper_channel.hpp"

// operator new counts while g_counting is set (bolter_allocation_counter).
using bolter::testing::g_allocations;
using bolter::testing::g_counting;

TEST(ShaperUpdatePath, DoesNotAllocate) {
  constexpr double kTs = 1e-3;
  const auto zvd = bolter::shaping::design_shaper(bolter::shaping::ShaperType::kZvd, 20.0, 0.2);
  bolter::loop::ShaperChannel ch(bolter::shaping::SampledShaper(zvd, kTs));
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
