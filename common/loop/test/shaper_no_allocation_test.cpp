// The shaper's update path (ShaperChannel with a ZVD SampledShaper) must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <atomic>

#include "bolter/loop/shaper_channel.hpp"

TEST(ShaperUpdatePath, DoesNotAllocate) {
  constexpr double kTs = 1e-3;
  const auto zvd = bolter::shaping::design_shaper(bolter::shaping::ShaperType::kZvd, 20.0, 0.2);
  bolter::loop::ShaperChannel ch(bolter::shaping::SampledShaper(zvd, kTs));
  ASSERT_TRUE(bolter::testing::counter_counts());
  double last = 0.0;
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (std::uint64_t k = 1; k <= 2000; ++k) {
                ch.on_setpoint(k, k < 10 ? 0.1 : 0.2);
                ch.on_setpoint(k, k < 10 ? 0.1 : 0.2);  // a repeat
                last = ch.last()->position;
              }
            }),
            0);
  EXPECT_NEAR(last, 0.2, 1e-12);  // the shaped step settles at the setpoint (unit DC gain)
}
