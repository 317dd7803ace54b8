// Tuning results re-checked on the EXACT loop L(jw) = C(jw) G(jw) from the contract headers:
// phase by complex arg, magnitude by abs, phase slope by a central difference of arg L -
// none of it uses the tuner's analytic phase formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;
using test::Cx;

using test::exact_l;
using test::log_slope_fd;

struct Spec {
  double w;
  double pm_deg;
};

// Specs on the paper plant (wh = 20.9 rad/s) below, near and above the hydraulic resonance.
const std::vector<Spec> kSpecs = {{10.0, 80.0}, {15.0, 60.0}, {20.0, 30.0},
                                  {20.0, 45.0}, {20.0, 60.0}, {30.0, 45.0},
                                  {40.0, 30.0}, {40.0, 60.0}, {60.0, 45.0}};

TEST(TuneFopd, MeetsAllThreeConstraintsOnTheExactLoop) {
  const auto p = test::paper_plant();
  for (const auto& s : kSpecs) {
    SCOPED_TRACE("w=" + std::to_string(s.w) + " pm=" + std::to_string(s.pm_deg));
    const TuningResult t = tune_fopd(p, s.w, s.pm_deg);
    ASSERT_TRUE(t.feasible) << t.reason;
    EXPECT_EQ(t.gains.type, ControllerType::kFoPd);
    EXPECT_GT(t.gains.mu, 0.0);
    EXPECT_LT(t.gains.mu, 2.0);
    EXPECT_GT(t.gains.kd, 0.0);
    const Cx l = exact_l(p, t.gains, s.w);
    EXPECT_NEAR(std::abs(l), 1.0, 1e-6);
    // arg L = -pi + pm  <=>  L / |L| = exp(j(-pi + pm)); compare as an angle difference.
    EXPECT_NEAR(std::arg(l * std::exp(Cx(0.0, pi - s.pm_deg * pi / 180.0))), 0.0, 1e-6);
    EXPECT_NEAR(log_slope_fd(p, t.gains, s.w), 0.0, 1e-6);
    // The reported achieved figures agree with the spec.
    EXPECT_NEAR(t.gain_crossover_rad_s, s.w, 1e-6 * s.w);
    EXPECT_NEAR(t.phase_margin_deg, s.pm_deg, 1e-6);
    EXPECT_NEAR(t.phase_slope_rad_per_rad_s * s.w, 0.0, 1e-6);
    EXPECT_TRUE(t.closed_loop_stable);
    EXPECT_TRUE(analyze_stability(p, t.gains).stable);
  }
}

TEST(TuneFopd, EveryReportedCandidateSolvesTheConstraints) {
  const auto p = test::paper_plant();
  for (const auto& s : kSpecs) {
    for (const auto& c : tune_fopd(p, s.w, s.pm_deg).candidates) {
      const auto g = test::fopd(c.kp, c.kd, c.mu);
      EXPECT_NEAR(std::abs(exact_l(p, g, s.w)), 1.0, 1e-6);
      EXPECT_NEAR(log_slope_fd(p, g, s.w), 0.0, 1e-6);
    }
  }
}

TEST(TuneFopd, WorksOnOtherPlantsToo) {
  // A lightly damped plant (wh = 60, zeta = 0.1): the phase falls steeply through the resonance.
  // Specs near and above wh (below it the plant has more margin than asked).
  const LinearPlant p{2.0, 60.0, 0.1};
  for (const Spec s : {Spec{55.0, 60.0}, Spec{60.0, 45.0}, Spec{90.0, 45.0}}) {
    const TuningResult t = tune_fopd(p, s.w, s.pm_deg);
    ASSERT_TRUE(t.feasible) << t.reason;
    EXPECT_NEAR(std::abs(exact_l(p, t.gains, s.w)), 1.0, 1e-6);
    EXPECT_NEAR(log_slope_fd(p, t.gains, s.w), 0.0, 1e-6);
    EXPECT_NEAR(t.phase_margin_deg, s.pm_deg, 1e-6);
  }
}

TEST(TuneFopd, MuRestrictedToAtMostOneCannotFlattenThePaperPlantAt20RadS) {
  // At w = 20: the plant phase falls at w dtheta/dw = 2 zeta x (1 + x^2) / ((1-x^2)^2 +
  // 4 zeta^2 x^2) = 2.37 (x = 20/20.9), but a PD^mu with mu <= 1 returns at most
  // mu sin(phi) sin(mu pi/2 - phi) / sin(mu pi/2) <= sin(2 phi) / 2 <= 0.5.
  FopdTuningOptions o;
  o.mu_max = 1.0;
  const TuningResult t = tune_fopd(test::paper_plant(), 20.0, 45.0, o);
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("flat"), std::string::npos) << t.reason;
}

TEST(TuneFopd, TooMuchLeadIsInfeasibleWithReasonAndFeasibleRange) {
  // w = 40 (x = 1.914, zeta = 0.418): theta_p = atan2(2 zeta x, 1 - x^2) = 149.0 deg, so
  // pm = 80 needs lead 80 - 90 + 149.0 = 139.0 deg > mu_max * 90 = 90 deg for mu_max = 1.
  FopdTuningOptions o;
  o.mu_max = 1.0;
  const auto p = test::paper_plant();
  const TuningResult t = tune_fopd(p, 40.0, 80.0, o);
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("exceeds"), std::string::npos) << t.reason;
  EXPECT_NEAR(
      t.required_lead_deg,
      80.0 - 90.0 +
          std::atan2(2.0 * p.zeta_h * 40.0 / p.omega_h, 1.0 - std::pow(40.0 / p.omega_h, 2)) *
              180.0 / pi,
      1e-9);
}

TEST(TuneFopd, PlantWithEnoughPhaseAlreadyIsInfeasibleAndTheFeasibleMarginsAreReported) {
  // At w = 10 the plant alone has pm = 90 - theta_p = 62.6 deg: asking 30 needs negative lead.
  const auto p = test::paper_plant();
  const TuningResult t = tune_fopd(p, 10.0, 30.0);
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("already"), std::string::npos) << t.reason;
  ASSERT_FALSE(t.feasible_phase_margins_deg.empty());
  // Feasible margins start just above the plant's own 62.6 deg (1-degree scan grid).
  const double own =
      90.0 - std::atan2(2.0 * p.zeta_h * 10.0 / p.omega_h, 1.0 - std::pow(10.0 / p.omega_h, 2)) *
                 180.0 / pi;
  EXPECT_GT(t.feasible_phase_margins_deg.front().lo, own);
  EXPECT_LT(t.feasible_phase_margins_deg.front().lo, own + 1.0 + 1e-9);
  // Every scanned margin in the reported range really tunes.
  for (double pm = t.feasible_phase_margins_deg.front().lo;
       pm <= t.feasible_phase_margins_deg.front().hi; pm += 29.0) {
    EXPECT_TRUE(tune_fopd(p, 10.0, pm).feasible) << pm;
  }
  ASSERT_FALSE(t.feasible_crossovers_rad_s.empty());
  const double w_ok =
      std::sqrt(t.feasible_crossovers_rad_s.front().lo * t.feasible_crossovers_rad_s.front().hi);
  EXPECT_TRUE(tune_fopd(p, w_ok, 30.0).feasible);
}

TEST(TunePd, MeetsCrossoverAndMarginButNotFlatness) {
  const auto p = test::paper_plant();
  for (double tf : {0.0, 0.002}) {
    // Leads 60 - 90 + 58.8 = 28.8, 45 - 90 + 84.2 = 39.2, 30 - 90 + 131.5 = 71.5 deg, within
    // 90 - atan(w Tf) >= 86.6 deg.
    for (const Spec s : {Spec{15.0, 60.0}, Spec{20.0, 45.0}, Spec{30.0, 30.0}}) {
      PdTuningOptions o;
      o.derivative_filter_s = tf;
      const TuningResult t = tune_pd(p, s.w, s.pm_deg, o);
      ASSERT_TRUE(t.feasible) << t.reason;
      EXPECT_EQ(t.gains.type, ControllerType::kPd);
      EXPECT_DOUBLE_EQ(t.gains.derivative_filter_s, tf);
      const Cx l = exact_l(p, t.gains, s.w);
      EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
      EXPECT_NEAR(std::arg(l * std::exp(Cx(0.0, pi - s.pm_deg * pi / 180.0))), 0.0, 1e-9);
      // The slope it reports is the exact loop's, and it is not flat.
      EXPECT_NEAR(t.phase_slope_rad_per_rad_s * s.w, log_slope_fd(p, t.gains, s.w), 1e-6);
      EXPECT_GT(std::abs(log_slope_fd(p, t.gains, s.w)), 0.1);
    }
  }
}

TEST(TunePd, LeadBeyondNinetyDegreesIsInfeasible) {
  // w = 40: theta_p = 149.0 deg, pm = 45 needs lead 45 - 90 + 149.0 = 104.0 deg > 90; margins
  // reachable there are (90 - theta_p, 180 - theta_p) = (-59.0, 31.0) deg, i.e. (0, 31.0).
  const auto p = test::paper_plant();
  const TuningResult t = tune_pd(p, 40.0, 45.0);
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("maximum"), std::string::npos);
  const double x = 40.0 / p.omega_h;
  const double theta_p = std::atan2(2.0 * p.zeta_h * x, 1.0 - x * x) * 180.0 / pi;
  ASSERT_EQ(t.feasible_phase_margins_deg.size(), 1u);
  EXPECT_NEAR(t.feasible_phase_margins_deg[0].lo, 0.0, 1e-12);
  EXPECT_NEAR(t.feasible_phase_margins_deg[0].hi, 180.0 - theta_p, 1e-9);
}

TEST(TuneFopd, FlatPhaseKeepsThePhaseMarginUnderGainChangeBetterThanPd) {
  // Scaling the loop gain by k moves the crossover; with a flat phase there the margin changes
  // only to second order. Compare +-20 % for FO-PD and PD tuned to the same spec.
  const auto p = test::paper_plant();
  const TuningResult fo = tune_fopd(p, 20.0, 45.0);
  const TuningResult in = tune_pd(p, 20.0, 45.0);
  ASSERT_TRUE(fo.feasible && in.feasible);
  for (double k : {0.8, 1.2}) {
    auto gf = fo.gains;
    auto gi = in.gains;
    gf.kp *= k;
    gi.kp *= k;
    const double dpm_fo = std::abs(*stability_margins(p, gf).phase_margin_deg - 45.0);
    const double dpm_pd = std::abs(*stability_margins(p, gi).phase_margin_deg - 45.0);
    EXPECT_LT(dpm_fo, 0.25 * dpm_pd) << "k=" << k;
  }
}

TEST(Tuning, RejectsInvalidSpecsWithClearErrors) {
  const auto p = test::paper_plant();
  EXPECT_THROW(tune_fopd(p, std::nan(""), 45.0), std::invalid_argument);
  EXPECT_THROW(tune_fopd(p, -5.0, 45.0), std::invalid_argument);
  EXPECT_THROW(tune_fopd(p, 20.0, 0.0), std::invalid_argument);
  EXPECT_THROW(tune_fopd(p, 20.0, 180.0), std::invalid_argument);
  EXPECT_THROW(tune_pd(p, 20.0, std::nan("")), std::invalid_argument);
  FopdTuningOptions o;
  o.mu_max = 2.5;
  EXPECT_THROW(tune_fopd(p, 20.0, 45.0, o), std::invalid_argument);
  // A zero crossover must throw, and the error must name the parameter.
  bool threw = false;
  try {
    tune_fopd(p, 0.0, 45.0);
  } catch (const std::invalid_argument& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("w_cg"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(threw) << "tune_fopd(p, 0.0, 45.0) returned instead of throwing";
}

}  // namespace
}  // namespace bolter::analysis
