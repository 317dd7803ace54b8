#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "bolter/metrics/tracking.hpp"

namespace bolter::metrics {
namespace {

TEST(TrackingError, SinusoidalErrorOverWholePeriodsHasRmsOneOverSqrtTwo) {
  // e = A sin(2 pi k / N) + b over N samples of one period: mean b; mean of sin^2 over a whole
  // period of N > 2 equally spaced samples is exactly 1/2, so rms^2 = A^2/2 + b^2; max |e| = A + b
  // (reached at k = N/4 for N divisible by 4).
  constexpr int kN = 400;
  constexpr double kA = 0.3;
  constexpr double kB = 0.01;
  std::vector<double> ref(kN);
  std::vector<double> act(kN);
  for (int k = 0; k < kN; ++k) {
    ref[k] = 2.0;
    act[k] = 2.0 - (kA * std::sin(2.0 * std::numbers::pi * k / kN) + kB);
  }
  const TrackingStats s = tracking_error(ref, act);
  EXPECT_EQ(s.samples, static_cast<std::size_t>(kN));
  EXPECT_NEAR(s.mean, kB, 1e-14);
  EXPECT_NEAR(s.rms, std::sqrt(kA * kA / 2.0 + kB * kB), 1e-14);
  EXPECT_NEAR(s.max_abs, kA + kB, 1e-14);
}

TEST(TrackingError, RejectsEmptyMismatchedAndNonFinite) {
  EXPECT_THROW(tracking_error(std::vector<double>{}, std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(tracking_error(std::vector<double>{1.0}, std::vector<double>{1.0, 2.0}),
               std::invalid_argument);
  EXPECT_THROW(tracking_error(std::vector<double>{1.0}, std::vector<double>{std::nan("")}),
               std::invalid_argument);
}

}  // namespace
}  // namespace bolter::metrics
