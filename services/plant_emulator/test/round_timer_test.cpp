#include "bolter/plant_emulator/round_timer.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace pe = bolter::plant_emulator;

namespace {
constexpr std::int64_t kUs = 1000;  // ns
// Publishes tick k at t0 and delivers the six commands at t0 + lat_us[j] (in joint order).
void round(pe::RoundTimer& t, std::uint64_t k, std::int64_t t0, std::int64_t last_us) {
  t.begin(k, t0);
  for (int j = 1; j <= 5; ++j) t.on_command(j, k, t0 + (last_us / 2) * kUs);
  t.on_command(6, k, t0 + last_us * kUs);
}
}  // namespace

TEST(RoundTimer, TimesARoundUntilTheSixthCommandAtOneMicrosecondResolution) {
  pe::RoundTimer t;
  // 100 rounds: 98 of 200 us, one of 900 us, one of 5000 us (the last command decides).
  for (std::uint64_t k = 0; k < 100; ++k) {
    const std::int64_t lat = k == 40 ? 900 : (k == 70 ? 5000 : 200);
    round(t, k, static_cast<std::int64_t>(k) * 1000 * kUs, lat);
  }
  t.finish();
  const auto s = t.summary();
  EXPECT_EQ(s.timed, 100u);
  EXPECT_EQ(s.incomplete, 0u);
  // Nearest rank: p50 is the 50th smallest (200 us), p99 the 99th (900 us). A value v falls in
  // bucket floor(v / 1 us) and is reported as its upper edge: v + 1 us.
  EXPECT_DOUBLE_EQ(s.p50_us, 201.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 901.0);
  EXPECT_DOUBLE_EQ(s.max_us, 5000.0);  // the maximum is exact
}

TEST(RoundTimer, TimesLateCommandsAndCountsRoundsThatNeverComplete) {
  pe::RoundTimer t;
  constexpr std::int64_t kPeriod = 1000 * kUs;
  t.begin(0, 0);
  for (int j = 1; j <= 6; ++j) t.on_command(j, 0, 300 * kUs);
  t.begin(1, kPeriod);
  for (int j = 1; j <= 5; ++j) t.on_command(j, 1, kPeriod + 100 * kUs);
  t.begin(2, 2 * kPeriod);  // joint 6's command for tick 1 arrives during tick 2: 1.5 ms late
  t.on_command(6, 1, 2 * kPeriod + 500 * kUs);
  for (int j = 1; j <= 5; ++j) t.on_command(j, 2, 2 * kPeriod + 100 * kUs);  // joint 6 never
  t.on_command(3, 2, 2 * kPeriod + 200 * kUs);  // a duplicate does not complete the round
  t.finish();
  const auto s = t.summary();
  EXPECT_EQ(s.timed, 2u);
  EXPECT_EQ(s.incomplete, 1u);
  EXPECT_DOUBLE_EQ(s.max_us, 1500.0);
}

TEST(RoundTimer, IgnoresWarmUpTicksAndCommandsOlderThanTheRing) {
  constexpr std::uint64_t kFirst = 10;
  pe::RoundTimer t(kFirst);
  for (std::uint64_t k = 0; k < kFirst; ++k) round(t, k, 0, 50'000);  // 50 ms: must not count
  t.begin(kFirst, 0);                                                 // never answered in time
  for (std::uint64_t k = kFirst + 1; k <= kFirst + pe::RoundTimer::kRing; ++k) round(t, k, 0, 100);
  // Tick kFirst's slot was reused by kFirst + kRing: its commands now are ignored.
  for (int j = 1; j <= 6; ++j) t.on_command(j, kFirst, 1000 * kUs);
  t.finish();
  const auto s = t.summary();
  EXPECT_EQ(s.timed, pe::RoundTimer::kRing);
  EXPECT_EQ(s.incomplete, 1u);
  EXPECT_DOUBLE_EQ(s.max_us, 100.0);
}

TEST(RoundTimer, ValuesBeyondTheHistogramGoToTheOverflowBucketWithTheExactMaximum) {
  pe::RoundTimer t;
  round(t, 0, 0, 250'000);  // 250 ms, past the 100 ms histogram
  t.finish();
  const auto s = t.summary();
  EXPECT_DOUBLE_EQ(s.p50_us, 250'000.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 250'000.0);
}

TEST(RoundTimer, TimesEveryRoundOnceWhenCommandsComeFromAnotherThread) {
  // The pacing thread begins rounds while the listener thread answers them, at most kRing - 1
  // rounds behind (the slack a real plant has: 64 ms at 1 kHz). Every round is timed once.
  constexpr std::uint64_t kRounds = 5000;
  constexpr std::int64_t kAnswerNs = 5000;  // every round completes 5 us after its publish
  pe::RoundTimer t;
  std::atomic<std::uint64_t> published{0}, answered{0};
  std::thread listener([&] {
    for (std::uint64_t k = 0; k < kRounds; ++k) {
      while (published.load(std::memory_order_acquire) <= k) std::this_thread::yield();
      for (int j = 1; j <= 6; ++j)
        t.on_command(j, k, static_cast<std::int64_t>(k) * 1'000'000 + kAnswerNs);
      answered.store(k + 1, std::memory_order_release);
    }
  });
  for (std::uint64_t k = 0; k < kRounds; ++k) {
    while (answered.load(std::memory_order_acquire) + pe::RoundTimer::kRing <= k)
      std::this_thread::yield();
    t.begin(k, static_cast<std::int64_t>(k) * 1'000'000);
    published.store(k + 1, std::memory_order_release);
  }
  listener.join();
  t.finish();
  const auto s = t.summary();
  EXPECT_EQ(s.timed, kRounds);
  EXPECT_EQ(s.incomplete, 0u);
  EXPECT_DOUBLE_EQ(s.max_us, 5.0);
}
