#include "bolter/loop/shaper_channel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <optional>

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

// ---------------------------------------------------------------- shaper changes
namespace {
// 0.25 now and 0.75 one tick ago.
sh::SampledShaper short_two_tap() {
  sh::Shaper s;
  s.type = sh::ShaperType::kZv;
  s.omega_rad_s = 2.0;
  s.impulses = {{0.0, 0.25}, {kTs, 0.75}};
  return sh::SampledShaper(s, kTs);
}
double ramp(std::uint64_t k) { return 0.01 * static_cast<double>(k); }
}  // namespace

TEST(ShaperChange, ANewShaperTakesOverAtItsTickWithTheOldReferenceThenDecaysToItsOwn) {
  // Old: (r[k] + r[k-2]) / 2; new: 0.25 r[k] + 0.75 r[k-1]; switched at tick 10 on a ramp, decay
  // 0.5 per tick. At 10 the reference is the old shaper's; after it the new shaper's output of
  // the same setpoints plus the difference at 10 times 0.5^(k-10).
  ss::ShaperChannel ch(two_tap());
  std::optional<sh::SampledShaper> next = short_two_tap();
  // Before tick 1 the history holds the first setpoint (a bumpless start).
  const auto r = [](long k) { return 0.01 * static_cast<double>(std::max(k, 1L)); };
  const auto old_at = [&](long k) { return 0.5 * r(k) + 0.5 * r(k - 2); };
  const auto new_at = [&](long k) { return 0.25 * r(k) + 0.75 * r(k - 1); };
  for (std::uint64_t k = 1; k <= 30; ++k) {
    if (k == 5) {
      ch.stage(next, 10, 0.5);
      EXPECT_FALSE(next.has_value()) << "the channel held no staged shaper before";
    }
    const auto s = ch.on_setpoint(k, ramp(k));
    ASSERT_TRUE(s);
    const auto t = static_cast<long>(k);
    if (k <= 10) {
      EXPECT_NEAR(s->position, old_at(t), 1e-15) << k;
    } else {
      const double b = old_at(10) - new_at(10);
      EXPECT_NEAR(s->position, new_at(t) + b * std::pow(0.5, static_cast<double>(k - 10)), 1e-15)
          << k;
    }
  }
  EXPECT_EQ(ch.switches(), 1u);
  EXPECT_EQ(ch.switched_at(), 10u);
  EXPECT_FALSE(ch.staged());
}

TEST(ShaperChange, ToPassThroughAndBackWithoutAStep) {
  ss::ShaperChannel ch(two_tap());
  std::optional<sh::SampledShaper> none;  // pass-through
  ch.on_setpoint(1, ramp(1));
  ch.on_setpoint(2, ramp(2));
  ch.stage(none, 3, 0.5);
  const auto at3 = ch.on_setpoint(3, ramp(3));
  EXPECT_NEAR(at3->position, 0.5 * ramp(3) + 0.5 * ramp(1), 1e-15);
  EXPECT_FALSE(ch.active());
  const double b = at3->position - ramp(3);
  const auto at4 = ch.on_setpoint(4, ramp(4));
  EXPECT_NEAR(at4->position, ramp(4) + 0.5 * b, 1e-15);
  // Back to a shaper: it has no history from a pass-through, so it starts held at the setpoint
  // of the switching tick (its output there is that setpoint: no step).
  std::optional<sh::SampledShaper> again = two_tap();
  ch.stage(again, 0, 0.5);  // the next tick
  const auto at5 = ch.on_setpoint(5, ramp(5));
  EXPECT_NEAR(at5->position, ramp(5) + 0.25 * b, 1e-15);
  EXPECT_TRUE(ch.active());
  const auto at6 = ch.on_setpoint(6, ramp(6));
  // History held at r[5]: (r[6] + r[5]) / 2, and the bias of tick 5 (0.25 b) halved.
  EXPECT_NEAR(at6->position, 0.5 * ramp(6) + 0.5 * ramp(5) + 0.125 * b, 1e-15);
  EXPECT_EQ(ch.switches(), 2u);
}

TEST(ShaperChange, ALongerShaperTakesTheOldestKnownSetpointForOlderSamples) {
  // Old: r[k] only (one tap, history of 1); new: (r[k] + r[k-2]) / 2 needs r[k-2].
  sh::Shaper one;
  one.type = sh::ShaperType::kZv;
  one.omega_rad_s = 1.0;
  one.impulses = {{0.0, 1.0}};
  ss::ShaperChannel ch(sh::SampledShaper(one, kTs));
  std::optional<sh::SampledShaper> next = two_tap();
  ch.on_setpoint(1, 1.0);
  ch.stage(next, 2, 0.0);  // decay 0: the bias lasts the switching tick only
  EXPECT_NEAR(ch.on_setpoint(2, 2.0)->position, 2.0, 1e-15);
  // The new history: r[2] = 2 and, older than the old one remembered, r[2] again.
  EXPECT_NEAR(ch.on_setpoint(3, 3.0)->position, 0.5 * 3.0 + 0.5 * 2.0, 1e-15);
}

// The shaper is linear and time-invariant, so S(p)_k - S(p)_{k-1} = S(p_k - p_{k-1}): when the
// setpoint's position advances by Ts v_k each tick, the shaped position advances by Ts times the
// shaped velocity (same taps), exactly up to rounding. Checked on a ZVD whose impulses fall
// between samples (split taps).
TEST(ShaperChannel, ShapedVelocityIsTheDerivativeOfTheShapedPosition) {
  const auto zvd = sh::design_shaper(sh::ShaperType::kZvd, 17.3, 0.21, 0.05);
  ss::ShaperChannel ch(sh::SampledShaper(zvd, kTs));
  double p = 0.4, prev_shaped = 0.0;
  double max_mismatch = 0.0, max_velocity = 0.0;
  for (std::uint64_t k = 1; k < 2000; ++k) {
    // A planner-like profile: accelerate, cruise, decelerate, rest (piecewise in velocity).
    const double t = static_cast<double>(k) * kTs;
    const double v = t < 0.3   ? t / 0.3 * 0.25
                     : t < 0.9 ? 0.25
                     : t < 1.2 ? (1.2 - t) / 0.3 * 0.25
                               : 0.0;
    const double a = t < 0.3 ? 0.25 / 0.3 : t < 0.9 ? 0.0 : t < 1.2 ? -0.25 / 0.3 : 0.0;
    if (k > 1) p += kTs * v;
    const auto s = ch.on_setpoint(k, p, k > 1 ? v : 0.0, a);
    ASSERT_TRUE(s.has_value());
    if (k > 1)
      max_mismatch =
          std::max(max_mismatch, std::fabs(s->position - prev_shaped - kTs * s->velocity));
    max_velocity = std::max(max_velocity, std::fabs(s->velocity));
    prev_shaped = s->position;
  }
  // Rounding of sums of a few terms of size p ~ 0.5 m: a few ulps of 0.5 (1e-16 each).
  EXPECT_LT(max_mismatch, 1e-14);
  // The shaped velocity's amplitudes sum to 1: it reaches the cruise velocity.
  EXPECT_NEAR(max_velocity, 0.25, 1e-12);
}

// The acceleration goes through the same taps: the shaped acceleration of a velocity ramp that
// starts at tick 2 with slope a is a times the running sum of the tap weights (the shaper's
// step response), so it reaches a once every tap has seen the ramp.
TEST(ShaperChannel, ShapedAccelerationFollowsTheTapWeights) {
  ss::ShaperChannel ch(two_tap());
  ch.on_setpoint(1, 0.0, 0.0, 0.0);
  const auto a2 = ch.on_setpoint(2, 0.0, 0.0, 2.0);
  const auto a3 = ch.on_setpoint(3, 0.0, 0.0, 2.0);
  const auto a4 = ch.on_setpoint(4, 0.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(a2->acceleration, 0.5 * 2.0);  // only the tap at delay 0 has seen it
  EXPECT_DOUBLE_EQ(a3->acceleration, 0.5 * 2.0);
  EXPECT_DOUBLE_EQ(a4->acceleration, 2.0);  // the tap at delay 2 too
}
