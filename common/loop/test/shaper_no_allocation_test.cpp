// The shaper's update path (ShaperChannel with a ZVD SampledShaper) must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <optional>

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

TEST(ShaperUpdatePath, StagingAndTakingOverAShaperDoNotAllocate) {
  constexpr double kTs = 1e-3;
  const auto zvd = bolter::shaping::design_shaper(bolter::shaping::ShaperType::kZvd, 20.0, 0.2);
  const auto zv = bolter::shaping::design_shaper(bolter::shaping::ShaperType::kZv, 12.0, 0.1);
  bolter::loop::ShaperChannel ch(bolter::shaping::SampledShaper(zvd, kTs));
  // Designed (allocated) before counting, as the service does on its main thread.
  std::optional<bolter::shaping::SampledShaper> next(bolter::shaping::SampledShaper(zv, kTs));
  std::optional<bolter::shaping::SampledShaper> none;
  double last = 0.0;
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (std::uint64_t k = 1; k <= 2000; ++k) {
                // Each stage() hands back what the channel held: `none` gets the zvd at 1000.
                if (k == 500) ch.stage(next, 0, 0.95);   // a shaper with a shorter memory
                if (k == 1000) ch.stage(none, 0, 0.95);  // pass-through
                if (k == 1500) ch.stage(none, 0, 0.95);  // the zvd back
                ch.on_setpoint(k, k < 700 ? 0.1 : 0.2);
                last = ch.last()->position;
              }
            }),
            0);
  EXPECT_EQ(ch.switches(), 3u);
  EXPECT_NEAR(last, 0.2, 1e-9);  // the transfer bias decayed, unit DC gain
}
