// The sampled shaper: DC gain, first moment, and residual vibration at the design mode checked
// from its actual output (a unit step pushed through update(), differenced back into impulses)
// against the interpolation bound derived in the header.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "bolter/shaping/sampled_shaper.hpp"

namespace bolter::shaping {
namespace {

constexpr double kTs = 1e-3;              // control period, s (1 kHz)
constexpr double kPaperOmega = 345.8105;  // eq. 28's mode, rad/s
constexpr double kPaperZeta = 0.0176;

// Pushes a unit step through the shaper and returns the output increments: the impulse train
// the loop really sees (staircase reference).
std::vector<Impulse> impulses_from_output(SampledShaper& s, std::size_t n) {
  std::vector<Impulse> out;
  double prev = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double y = s.update(1.0);
    if (y - prev != 0.0) out.push_back({static_cast<double>(k) * s.ts_s(), y - prev});
    prev = y;
  }
  return out;
}

// V written out directly (not the library's residual_vibration).
double residual_direct(const std::vector<Impulse>& imps, double w, double z) {
  const std::complex<double> q(z * w, w * std::sqrt(1.0 - z * z));
  std::complex<double> r;
  for (const auto& i : imps) r += i.amplitude * std::exp(q * (i.time_s - imps.back().time_s));
  return std::abs(r);
}

TEST(SampledShaper, StepSettlesToExactlyOneAfterTheShaperDuration) {
  const Shaper zvd = design_shaper(ShaperType::kZvd, kPaperOmega, kPaperZeta);
  SampledShaper s(zvd, kTs);
  double y = 0.0;
  const auto n = static_cast<std::size_t>(std::ceil(zvd.duration_s() / kTs)) + 2;
  for (std::size_t k = 0; k < n; ++k) y = s.update(1.0);
  EXPECT_NEAR(y, 1.0, 1e-15);
}

TEST(SampledShaper, SplittingKeepsSumAndFirstMomentOfTheImpulses) {
  for (auto type : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kEi, ShaperType::kEi3Hump}) {
    const Shaper sh = design_shaper(type, kPaperOmega, kPaperZeta);
    SampledShaper s(sh, kTs);
    const auto eff = impulses_from_output(s, 100);
    double sum = 0.0;
    double moment = 0.0;
    for (const auto& i : eff) {
      sum += i.amplitude;
      moment += i.amplitude * i.time_s;
    }
    double moment_design = 0.0;
    for (const auto& i : sh.impulses) moment_design += i.amplitude * i.time_s;
    EXPECT_NEAR(sum, 1.0, 1e-14) << to_string(type);
    EXPECT_NEAR(moment, moment_design, 1e-15) << to_string(type);
  }
}

TEST(SampledShaper, ResidualAtTheDesignModeStaysWithinTheInterpolationBound) {
  // Paper mode at 1 kHz: w Ts = 0.35, the impulses fall 0.09 and 0.17 samples off the grid.
  for (auto type : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kZvdd, ShaperType::kMzv,
                    ShaperType::kEi, ShaperType::kEi2Hump, ShaperType::kEi3Hump}) {
    const Shaper sh = design_shaper(type, kPaperOmega, kPaperZeta);
    SampledShaper s(sh, kTs);
    const double v_sampled = residual_direct(impulses_from_output(s, 200), kPaperOmega, kPaperZeta);
    const double v_design = residual_vibration(sh, 1.0);
    const double bound = SampledShaper::residual_bound(sh, kTs);
    EXPECT_LE(v_sampled, v_design + bound) << to_string(type);
    // The bound is a real constraint here, not a vacuous one: (w Ts)^2 / 8 per impulse.
    EXPECT_LT(bound, 0.02) << to_string(type);
  }
}

TEST(SampledShaper, SplittingBeatsRoundingTheImpulseTimes) {
  // At w = 100 rad/s, 1 kHz: rounding moves the zeros by a first-order timing error (up to
  // Ts/2, i.e. w Ts / 2 = 0.05 rad of phase), splitting leaves a second-order one
  // (<= (w Ts)^2 / 8 = 1.25e-3 per impulse). (At the paper's 345.8 rad/s the ZVD/ZVDD times
  // happen to round in proportion, a pure frequency shift that a ZVD hardly feels; so this
  // comparison uses a mode without that coincidence.)
  constexpr double kW = 100.0;
  for (auto type : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kZvdd, ShaperType::kMzv,
                    ShaperType::kEi2Hump}) {
    const Shaper sh = design_shaper(type, kW, kPaperZeta);
    std::vector<Impulse> rounded = sh.impulses;
    for (auto& i : rounded) i.time_s = std::round(i.time_s / kTs) * kTs;
    SampledShaper s(sh, kTs);
    const double v_split = residual_direct(impulses_from_output(s, 200), kW, kPaperZeta);
    const double v_round = residual_direct(rounded, kW, kPaperZeta);
    EXPECT_LT(10.0 * v_split, v_round) << to_string(type);
  }
}

TEST(SampledShaper, ImpulsesOnTheGridAreReproducedExactly) {
  // w chosen so T_d / 2 = 10 Ts exactly (zeta = 0): no splitting, V = 0.
  const double w = std::numbers::pi / (10.0 * kTs);
  const Shaper zvd = design_shaper(ShaperType::kZvd, w, 0.0);
  SampledShaper s(zvd, kTs);
  ASSERT_EQ(s.taps().size(), 3u);
  EXPECT_EQ(s.taps()[1].delay_samples, 10u);
  EXPECT_EQ(s.taps()[2].delay_samples, 20u);
  EXPECT_LT(residual_direct(impulses_from_output(s, 50), w, 0.0), 1e-12);
}

TEST(SampledShaper, ResetHoldsAConstantSetpoint) {
  SampledShaper s(design_shaper(ShaperType::kEi, kPaperOmega, kPaperZeta), kTs);
  s.reset(0.42);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(s.update(0.42), 0.42, 1e-15);
}

TEST(SampledShaper, RejectsBadSampleTimes) {
  const Shaper zv = design_shaper(ShaperType::kZv, kPaperOmega, kPaperZeta);
  EXPECT_THROW(SampledShaper(zv, 0.0), std::invalid_argument);
  EXPECT_THROW(SampledShaper(zv, std::nan("")), std::invalid_argument);
  EXPECT_THROW(SampledShaper(Shaper{}, kTs), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::shaping
