// The judgement of the paper's load claim (load_claim.hpp) on synthetic figures: each part flips
// exactly when its figure crosses the stated threshold, and the verdict follows the parts.
#include <gtest/gtest.h>

#include "bolter/simulation/load_claim.hpp"

namespace bs = bolter::simulation;

namespace {

// Figures that pass every part with a margin: a 50 mm move, band 2 % = 1 mm.
bs::LoadClaimFigures passing() {
  bs::LoadClaimFigures f;
  f.move_m = 0.05;
  f.composite_spread_pts = 0.1;
  f.pd_zvd_spread_pts = 2.0;
  f.fopd_spread_pts = 0.2;
  f.pd_spread_pts = 3.0;
  f.composite_all_settled = true;
  f.composite_nominal_settling_s = 2.0;
  f.composite_worst_settling_s = 2.2;
  f.composite_worst_final_error_m = 1e-6;
  f.composite_worst_load_error_m = 0.5e-3;
  f.pd_worst_load_error_m = 3e-3;
  f.integral_worst_load_error_m = 1e-9;
  return f;
}

}  // namespace

TEST(LoadClaim, HoldsWhenEveryPartHolds) {
  const auto v = bs::judge_load_claim(passing());
  EXPECT_TRUE(v.stable && v.fast && v.precise && v.insensitive && v.flat_phase) << v.why;
  EXPECT_EQ(v.verdict, "holds");
}

TEST(LoadClaim, AnErrorUnderLoadBeyondTheBandMakesItHoldOnlyInPart) {
  auto f = passing();
  f.composite_worst_load_error_m = 1.01e-3;  // just beyond 2 % of 50 mm
  auto v = bs::judge_load_claim(f);
  EXPECT_FALSE(v.precise);
  EXPECT_EQ(v.verdict, "holds in part");
  f.composite_worst_load_error_m = 0.99e-3;
  EXPECT_EQ(bs::judge_load_claim(f).verdict, "holds");
  // The final positioning error counts the same.
  f = passing();
  f.composite_worst_final_error_m = 1.5e-3;
  v = bs::judge_load_claim(f);
  EXPECT_FALSE(v.precise);
  EXPECT_EQ(v.verdict, "holds in part");
}

TEST(LoadClaim, SlowerSettlingUnderLoadFailsFast) {
  auto f = passing();
  f.composite_worst_settling_s = 2.51;  // > 1.25 x 2.0
  const auto v = bs::judge_load_claim(f);
  EXPECT_FALSE(v.fast);
  EXPECT_EQ(v.verdict, "holds in part");
  f.composite_worst_settling_s = 2.49;
  EXPECT_TRUE(bs::judge_load_claim(f).fast);
}

TEST(LoadClaim, AnUnsettledCaseRefutesIt) {
  auto f = passing();
  f.composite_all_settled = false;
  const auto v = bs::judge_load_claim(f);
  EXPECT_FALSE(v.stable);
  EXPECT_EQ(v.verdict, "does not hold");
}

// Insensitive: spread <= max(0.5 points, 0.5 x PD + ZVD's).
TEST(LoadClaim, OvershootThatMovesWithTheGainRefutesIt) {
  auto f = passing();
  f.pd_zvd_spread_pts = 2.0;
  f.composite_spread_pts = 1.01;  // > 0.5 x 2.0
  EXPECT_EQ(bs::judge_load_claim(f).verdict, "does not hold");
  f.composite_spread_pts = 0.99;
  EXPECT_EQ(bs::judge_load_claim(f).verdict, "holds");
  // Below the floor the spread is invisible, whatever PD's.
  f.pd_zvd_spread_pts = 0.1;
  f.composite_spread_pts = 0.45;
  EXPECT_TRUE(bs::judge_load_claim(f).insensitive);
  f.composite_spread_pts = 0.55;
  EXPECT_FALSE(bs::judge_load_claim(f).insensitive);
}

// Flat phase: without a shaper, FO-PD's spread < 0.5 x PD's, or both within the floor.
TEST(LoadClaim, NoAdvantageOfTheFlatPhaseWithoutAShaperMakesItHoldOnlyInPart) {
  auto f = passing();
  f.fopd_spread_pts = 1.6;
  f.pd_spread_pts = 3.0;  // 1.6 > 1.5
  auto v = bs::judge_load_claim(f);
  EXPECT_FALSE(v.flat_phase);
  EXPECT_EQ(v.verdict, "holds in part");
  f.fopd_spread_pts = 0.3;
  f.pd_spread_pts = 0.4;  // both within 0.5 points
  EXPECT_TRUE(bs::judge_load_claim(f).flat_phase);
}

TEST(LoadClaim, ThresholdsAreParameters) {
  auto f = passing();
  f.composite_worst_load_error_m = 1.5e-3;
  bs::LoadClaimThresholds t;
  t.band_fraction = 0.05;  // 2.5 mm
  EXPECT_EQ(bs::judge_load_claim(f, t).verdict, "holds");
  EXPECT_NE(bs::judge_load_claim(f, t).why.find("2.5 mm"), std::string::npos)
      << bs::judge_load_claim(f, t).why;
}
