#include "bolter/shaper_service/shaper_core.hpp"

#include <gtest/gtest.h>

namespace ss = bolter::shaper_service;
namespace sh = bolter::shaping;

namespace {
constexpr double kTs = 0.001;
// Two impulses 0.5 / 0.5 at 0 and 2 Ts: the shaped value is the mean of r[k] and r[k-2].
sh::SampledShaper two_tap() {
  sh::Shaper s;
  s.type = sh::ShaperType::kZv;
  s.omega_rad_s = 1.0;
  s.impulses = {{0.0, 0.5}, {2 * kTs, 0.5}};
  return sh::SampledShaper(s, kTs);
}
}  // namespace

TEST(ShaperChannel, FirstSetpointFillsTheHistoryForABumplessStart) {
  ss::ShaperChannel ch(two_tap());
  const auto a = ch.on_setpoint(1, 0.3);
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(a->position, 0.3);  // history held at 0.3, not 0
  const auto b = ch.on_setpoint(2, 0.5);
  EXPECT_DOUBLE_EQ(b->position, 0.5 * 0.5 + 0.5 * 0.3);
  EXPECT_DOUBLE_EQ(b->unshaped, 0.5);
}

TEST(ShaperChannel, RepeatedTickRepublishesAndOlderTicksAreIgnored) {
  ss::ShaperChannel ch(two_tap());
  ch.on_setpoint(1, 0.0);
  const auto first = ch.on_setpoint(2, 1.0);
  const auto again = ch.on_setpoint(2, 1.0);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(again->repeated);
  EXPECT_DOUBLE_EQ(again->position, first->position);
  EXPECT_FALSE(ch.on_setpoint(1, 5.0).has_value());
  // Had the repeat been shaped again, tick 3 would see r[1] = 1.0 instead of 0.0.
  const auto third = ch.on_setpoint(3, 1.0);
  EXPECT_DOUBLE_EQ(third->position, 0.5 * 1.0 + 0.5 * 0.0);
  EXPECT_EQ(ch.counters().shaped, 3u);
  EXPECT_EQ(ch.counters().repeated, 1u);
  EXPECT_EQ(ch.counters().stale, 1u);
}

TEST(ShaperChannel, GapsFeedTheLastSetpointAndPassThroughCopies) {
  ss::ShaperChannel ch(two_tap());
  ch.on_setpoint(1, 0.0);
  ch.on_setpoint(2, 1.0);
  // Tick 3 lost: tick 4 sees r[2] = 1.0 (held over the gap) in its 2-tick-old tap.
  const auto d = ch.on_setpoint(4, 1.0);
  EXPECT_DOUBLE_EQ(d->position, 1.0);
  EXPECT_EQ(ch.counters().gap_ticks, 1u);
  ss::ShaperChannel pass(std::nullopt);
  EXPECT_FALSE(pass.active());
  EXPECT_DOUBLE_EQ(pass.on_setpoint(1, 0.42)->position, 0.42);
}
