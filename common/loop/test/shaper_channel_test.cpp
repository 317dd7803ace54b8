#include "bolter/loop/shaper_channel.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>

namespace ss = bolter::loop;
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

// A tick far ahead (a rogue or corrupted tick number) costs at most the longest delay's worth of
// held samples: after that the history holds only the last setpoint, whatever the gap. The call
// runs on its own thread with a generous limit: a loop over 2^40 ticks would take hours.
TEST(ShaperChannel, AHugeGapCostsAtMostTheLongestDelay) {
  ss::ShaperChannel ch(two_tap());
  ch.on_setpoint(1, 0.0);
  ch.on_setpoint(2, 1.0);
  constexpr std::uint64_t kFar = std::uint64_t{1} << 40;
  auto far = std::async(std::launch::async, [&ch] { return ch.on_setpoint(kFar, 0.4); });
  if (far.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    std::fprintf(stderr, "FAIL: on_setpoint over a 2^40-tick gap did not return within 10 s\n");
    std::_Exit(1);  // the thread cannot be stopped
  }
  const auto d = far.get();
  ASSERT_TRUE(d.has_value());
  // r[k] = 0.4, r[k-2] = 1.0 (the setpoint held over the gap).
  EXPECT_DOUBLE_EQ(d->position, 0.5 * 0.4 + 0.5 * 1.0);
  EXPECT_EQ(d->tick, kFar);
  EXPECT_EQ(ch.counters().gap_ticks, kFar - 3);  // every skipped tick is still counted
  // The next tick follows on as usual: r[k-2] is now the held 1.0 of the gap's last tick.
  EXPECT_DOUBLE_EQ(ch.on_setpoint(kFar + 1, 0.4)->position, 0.5 * 0.4 + 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(ch.on_setpoint(kFar + 2, 0.4)->position, 0.4);
}
