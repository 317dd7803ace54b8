// Shaper designs checked against their defining constraints and against independent
// computations: the residual vibration formula against the shaped step response of the mode
// itself (closed-form second-order response, superposed), and the undamped insensitivity
// widths against their closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/shaping/shaper.hpp"

namespace bolter::shaping {
namespace {

using std::numbers::pi;

constexpr double kPaperOmega = 345.8105;  // the mode the paper's eq. 28 designs for, rad/s
constexpr double kPaperZeta = 0.0176;
constexpr double kOmega = 20.9;  // the paper plant's hydraulic frequency, rad/s
constexpr double kV = 0.05;      // EI tolerance

const std::vector<ShaperType> kAllTypes = {
    ShaperType::kZv, ShaperType::kZvd,     ShaperType::kZvdd,   ShaperType::kMzv,
    ShaperType::kEi, ShaperType::kEi2Hump, ShaperType::kEi3Hump};
// The three-hump EI exists (positive impulses) up to zeta ~ 0.26, the two-hump to ~ 0.44.
const std::vector<double> kZetas = {0.0, kPaperZeta, 0.1, 0.2};

double damped_period(double w, double z) { return 2.0 * pi / (w * std::sqrt(1.0 - z * z)); }

// Unit-step response of w^2 / (s^2 + 2 z w s + w^2) (closed form), 0 for t < 0.
double mode_step(double t, double w, double z) {
  if (t < 0.0) return 0.0;
  const double r = std::sqrt(1.0 - z * z);
  const double wd = w * r;
  return 1.0 - std::exp(-z * w * t) * (std::cos(wd * t) + z / r * std::sin(wd * t));
}

// Amplitude of the oscillation left by the shaped step after the last impulse t_N, relative to
// an unshaped step applied at t_N, at the same instants: both deviations are e^{-z w t} times a
// sinusoid of the damped frequency, so multiplying by e^{z w t} and taking the max over one
// period gives their amplitudes. This is what V(w, z) claims to be, without the V formula.
double simulated_residual(const Shaper& s, double w, double z) {
  const double t0 = s.duration_s();
  const double td = damped_period(w, z);
  constexpr int kSamples = 20000;
  double shaped = 0.0;
  double plain = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double t = t0 + td * k / kSamples;
    double y = 0.0;
    for (const auto& imp : s.impulses) y += imp.amplitude * mode_step(t - imp.time_s, w, z);
    const double scale = std::exp(z * w * t);
    shaped = std::max(shaped, std::abs(y - 1.0) * scale);
    plain = std::max(plain, std::abs(mode_step(t - t0, w, z) - 1.0) * scale);
  }
  return shaped / plain;
}

TEST(ShaperDesign, EveryTypeHasUnitDcGainPositiveAmplitudesAndSortedTimes) {
  for (auto type : kAllTypes) {
    for (double z : kZetas) {
      const Shaper s = design_shaper(type, kOmega, z);
      SCOPED_TRACE(std::string(to_string(type)) + " zeta=" + std::to_string(z));
      EXPECT_NEAR(s.dc_gain(), 1.0, 1e-12);
      EXPECT_DOUBLE_EQ(s.impulses.front().time_s, 0.0);
      for (std::size_t i = 0; i < s.impulses.size(); ++i) {
        EXPECT_GT(s.impulses[i].amplitude, 0.0);
        if (i > 0) {
          EXPECT_GT(s.impulses[i].time_s, s.impulses[i - 1].time_s);
        }
      }
    }
  }
}

TEST(ShaperDesign, ZeroVibrationFamilyCancelsTheDesignModeExactly) {
  for (auto type : {ShaperType::kZv, ShaperType::kZvd, ShaperType::kZvdd, ShaperType::kMzv}) {
    for (double z : kZetas) {
      const Shaper s = design_shaper(type, kPaperOmega, z);
      SCOPED_TRACE(std::string(to_string(type)) + " zeta=" + std::to_string(z));
      EXPECT_LT(residual_vibration(s, 1.0), 1e-12);
      // Independent: the superposed closed-form step responses leave no oscillation.
      EXPECT_LT(simulated_residual(s, kPaperOmega, z), 1e-9);
    }
  }
}

TEST(ShaperDesign, DurationsAreTheStandardFractionsOfTheDampedPeriod) {
  // ZV T_d/2, ZVD T_d, ZVDD 3T_d/2, MZV 3T_d/4 (impulse spacing 3T_d/8).
  const double z = kPaperZeta;
  const double td = damped_period(kPaperOmega, z);
  EXPECT_NEAR(design_shaper(ShaperType::kZv, kPaperOmega, z).duration_s(), 0.5 * td, 1e-15);
  EXPECT_NEAR(design_shaper(ShaperType::kZvd, kPaperOmega, z).duration_s(), td, 1e-15);
  EXPECT_NEAR(design_shaper(ShaperType::kZvdd, kPaperOmega, z).duration_s(), 1.5 * td, 1e-15);
  EXPECT_NEAR(design_shaper(ShaperType::kMzv, kPaperOmega, z).duration_s(), 0.75 * td, 1e-15);
}

TEST(ShaperDesign, ZvdMatchesTheClosedFormOfEq27WithTheDampedHalfPeriod) {
  // A = [1, 2K, K^2] / (1 + K)^2, K = exp(-z pi / sqrt(1 - z^2)), t = 0, T_d/2, T_d.
  const double z = kPaperZeta;
  const double k = std::exp(-z * pi / std::sqrt(1.0 - z * z));
  const double d = (1.0 + k) * (1.0 + k);
  const Shaper s = design_shaper(ShaperType::kZvd, kPaperOmega, z);
  ASSERT_EQ(s.impulses.size(), 3u);
  EXPECT_NEAR(s.impulses[0].amplitude, 1.0 / d, 1e-15);
  EXPECT_NEAR(s.impulses[1].amplitude, 2.0 * k / d, 1e-15);
  EXPECT_NEAR(s.impulses[2].amplitude, k * k / d, 1e-15);
  EXPECT_NEAR(s.impulses[1].time_s, 0.5 * damped_period(kPaperOmega, z), 1e-15);
}

TEST(ShaperDesign, ResidualFormulaAgreesWithSuperposedModeResponseOffDesign) {
  // Off the design frequency V is not zero; formula and simulation must still agree.
  for (auto type : kAllTypes) {
    const Shaper s = design_shaper(type, kOmega, 0.1);
    for (double ratio : {0.7, 0.93, 1.2}) {
      SCOPED_TRACE(std::string(to_string(type)) + " ratio=" + std::to_string(ratio));
      const double v = residual_vibration(s, ratio);
      EXPECT_NEAR(simulated_residual(s, ratio * kOmega, 0.1), v, 1e-6 + 1e-6 * v);
    }
  }
}

TEST(ShaperDesign, DerivativeShapersAreFlatAtTheDesignMode) {
  // ZV: V ~ c h; ZVD: V ~ c h^2 (zero derivative); ZVDD: V ~ c h^3. The ratio
  // V(1 + h) / V(1 + h/2) tends to 2, 4, 8 respectively as h -> 0.
  const double h = 1e-3;
  const std::vector<std::pair<ShaperType, double>> cases = {
      {ShaperType::kZv, 2.0}, {ShaperType::kZvd, 4.0}, {ShaperType::kZvdd, 8.0}};
  for (const auto& [type, expected] : cases) {
    const Shaper s = design_shaper(type, kOmega, 0.1);
    EXPECT_NEAR(residual_vibration(s, 1.0 + h) / residual_vibration(s, 1.0 + 0.5 * h), expected,
                0.01 * expected)
        << to_string(type);
  }
}

// Dense scan of V over a ratio interval: max and min.
std::pair<double, double> scan_minmax(const Shaper& s, double lo, double hi) {
  double vmax = 0.0;
  double vmin = 1e9;
  constexpr int kN = 200000;
  for (int i = 0; i <= kN; ++i) {
    const double v = residual_vibration(s, lo + (hi - lo) * i / kN);
    vmax = std::max(vmax, v);
    vmin = std::min(vmin, v);
  }
  return {vmin, vmax};
}

// The local maxima of V inside the insensitive band around ratio 1 (the band ends where V first
// exceeds the tolerance walking outwards), found by a dense scan with step 1e-5.
std::vector<double> humps_in_band(const Shaper& s, double v_tol) {
  constexpr double kStep = 1e-5;
  const double lim = v_tol * (1.0 + 1e-6);
  double lo = 1.0;
  while (lo > 0.05 && residual_vibration(s, lo - kStep) <= lim) lo -= kStep;
  double hi = 1.0;
  while (hi < 3.0 && residual_vibration(s, hi + kStep) <= lim) hi += kStep;
  std::vector<double> maxima;
  double prev2 = residual_vibration(s, lo);
  double prev = residual_vibration(s, lo + kStep);
  for (double r = lo + 2 * kStep; r <= hi; r += kStep) {
    const double v = residual_vibration(s, r);
    if (prev > prev2 && prev >= v) maxima.push_back(prev);
    prev2 = prev;
    prev = v;
  }
  return maxima;
}

TEST(ShaperDesign, EiHasVtolAtTheDesignModeAsALocalMaximumAndZerosEitherSide) {
  for (double z : kZetas) {
    SCOPED_TRACE("zeta=" + std::to_string(z));
    const Shaper s = design_shaper(ShaperType::kEi, kOmega, z, kV);
    EXPECT_NEAR(residual_vibration(s, 1.0), kV, 1e-12);
    // One hump in the band, at height V (it is the maximum there)...
    const auto humps = humps_in_band(s, kV);
    ASSERT_EQ(humps.size(), 1u);
    EXPECT_NEAR(humps[0], kV, 1e-9);
    // ...and V reaches zero on each side (a scan step of 1e-5 bounds the sampled minimum).
    EXPECT_LT(scan_minmax(s, 0.6, 0.999).first, 1e-4);
    EXPECT_LT(scan_minmax(s, 1.001, 1.5).first, 1e-4);
  }
}

TEST(ShaperDesign, DampedEiAmplitudesAgreeWithSinghosesCurveFits) {
  // Singhose's published least-squares fits for the damped EI (V <= 0.15, zeta <= 0.3):
  //   A1 = 0.24968 + 0.24961 V + 0.80008 z + 1.23328 V z + 0.49599 z^2 + 3.17316 V z^2
  //   A3 = 0.25149 + 0.21474 V - 0.83249 z + 1.41498 V z + 0.85181 z^2 - 4.90094 V z^2
  // They are fits, good to about 1e-3, so that is the tolerance.
  for (double z : {0.02, 0.05, 0.1, 0.2}) {
    const Shaper s = design_shaper(ShaperType::kEi, kOmega, z, kV);
    const double a1 = 0.24968 + 0.24961 * kV + 0.80008 * z + 1.23328 * kV * z + 0.49599 * z * z +
                      3.17316 * kV * z * z;
    const double a3 = 0.25149 + 0.21474 * kV - 0.83249 * z + 1.41498 * kV * z + 0.85181 * z * z -
                      4.90094 * kV * z * z;
    EXPECT_NEAR(s.impulses[0].amplitude, a1, 2e-3) << "zeta=" << z;
    EXPECT_NEAR(s.impulses[2].amplitude, a3, 2e-3) << "zeta=" << z;
  }
}

TEST(ShaperDesign, TwoHumpEiCancelsTheDesignModeWithTwoHumpsOfHeightVtol) {
  for (double z : kZetas) {
    SCOPED_TRACE("zeta=" + std::to_string(z));
    const Shaper s = design_shaper(ShaperType::kEi2Hump, kOmega, z, kV);
    EXPECT_LT(residual_vibration(s, 1.0), 1e-12);
    const auto humps = humps_in_band(s, kV);
    ASSERT_EQ(humps.size(), 2u);
    for (double h : humps) EXPECT_NEAR(h, kV, 1e-8);
  }
}

TEST(ShaperDesign, ThreeHumpEiHasThreeHumpsOfHeightVtol) {
  for (double z : kZetas) {
    SCOPED_TRACE("zeta=" + std::to_string(z));
    const Shaper s = design_shaper(ShaperType::kEi3Hump, kOmega, z, kV);
    EXPECT_NEAR(residual_vibration(s, 1.0), kV, 1e-12);
    const auto humps = humps_in_band(s, kV);
    ASSERT_EQ(humps.size(), 3u);
    for (double h : humps) EXPECT_NEAR(h, kV, 1e-8);
  }
}

TEST(ShaperDesign, UndampedInsensitivityWidthsMatchTheirClosedForms) {
  // Undamped, x = r pi:  ZV  V = |cos(x/2)|          -> width 2 - (4/pi) acos(V)
  //                      ZVD V = cos^2(x/2)           -> width 2 - (4/pi) acos(sqrt V)
  //                      EI  V = |(1-V)/2 + (1+V)/2 cos x|, band edge where it equals +V:
  //                          cos x = (3V - 1)/(1 + V)  -> width 2 - (2/pi) acos((3V-1)/(1+V))
  const double zv = 2.0 - 4.0 / pi * std::acos(kV);
  const double zvd = 2.0 - 4.0 / pi * std::acos(std::sqrt(kV));
  const double ei = 2.0 - 2.0 / pi * std::acos((3.0 * kV - 1.0) / (1.0 + kV));
  EXPECT_NEAR(insensitivity(design_shaper(ShaperType::kZv, kOmega, 0.0), kV), zv, 1e-9);
  EXPECT_NEAR(insensitivity(design_shaper(ShaperType::kZvd, kOmega, 0.0), kV), zvd, 1e-9);
  EXPECT_NEAR(insensitivity(design_shaper(ShaperType::kEi, kOmega, 0.0, kV), kV), ei, 1e-9);
}

TEST(ShaperDesign, MoreHumpsBuyMoreInsensitivityAtTheCostOfDuration) {
  const double z = kPaperZeta;
  const Shaper ei = design_shaper(ShaperType::kEi, kOmega, z);
  const Shaper ei2 = design_shaper(ShaperType::kEi2Hump, kOmega, z);
  const Shaper ei3 = design_shaper(ShaperType::kEi3Hump, kOmega, z);
  const Shaper zvd = design_shaper(ShaperType::kZvd, kOmega, z);
  EXPECT_LT(insensitivity(zvd, kV), insensitivity(ei, kV));
  EXPECT_LT(insensitivity(ei, kV), insensitivity(ei2, kV));
  EXPECT_LT(insensitivity(ei2, kV), insensitivity(ei3, kV));
  EXPECT_LT(ei.duration_s(), ei2.duration_s());
  EXPECT_LT(ei2.duration_s(), ei3.duration_s());
}

TEST(ShaperDesign, SensitivityCurveSamplesTheResidualOnAnEvenGrid) {
  const Shaper s = design_shaper(ShaperType::kZvd, kOmega, 0.05);
  const auto curve = sensitivity_curve(s, 0.5, 1.5, 11);
  ASSERT_EQ(curve.size(), 11u);
  EXPECT_DOUBLE_EQ(curve.front().frequency_ratio, 0.5);
  EXPECT_DOUBLE_EQ(curve.back().frequency_ratio, 1.5);
  EXPECT_NEAR(curve[5].frequency_ratio, 1.0, 1e-15);
  EXPECT_LT(curve[5].residual, 1e-12);
  EXPECT_DOUBLE_EQ(curve[2].residual, residual_vibration(s, curve[2].frequency_ratio));
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ShaperDesign, RejectsBadModesAndTolerancesNamingTheProblem) {
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kZvd, std::nan(""), 0.1); }).find("omega"),
            std::string::npos);
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kZvd, -3.0, 0.1); }).find("omega"),
            std::string::npos);
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kZvd, 10.0, 1.0); }).find("zeta"),
            std::string::npos);
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kZv, 10.0, -0.1); }).find("zeta"),
            std::string::npos);
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kEi, 10.0, 0.1, 0.0); }).find("tolerance"),
            std::string::npos);
  EXPECT_NE(error_of([] { design_shaper(ShaperType::kEi, 10.0, std::nan(""), 0.05); }).find("zeta"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_shaper_type("zvdx"); }).find("zvdx"), std::string::npos);
}

TEST(ShaperNames, RoundTripThroughTheirSpecNames) {
  for (auto type : kAllTypes) EXPECT_EQ(parse_shaper_type(to_string(type)), type);
  EXPECT_EQ(parse_shaper_type("ZVD"), ShaperType::kZvd);
}

}  // namespace
}  // namespace bolter::shaping
