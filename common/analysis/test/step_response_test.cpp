// The continuous step response two independent ways: Talbot inversion with the closed-loop
// poles subtracted, and the Bromwich integral on a vertical line (adaptive Gauss-Kronrod on
// T(s) from the contract headers only). Integer loops are also checked against partial
// fractions from Eigen's polynomial roots, fractional ones against a fine-step GL simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/step_response.hpp"
#include "bolter/analysis/tuning.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using test::Cx;

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

StepOptions bromwich() {
  StepOptions o;
  o.method = InversionMethod::kBromwich;
  return o;
}

// Partial fractions of the PD loop, written out here: Q = s^3/wh^2 + (2 zeta/wh) s^2 +
// (1 + k Kd) s + k, N = k (1 + Kd s), k = Kv Kp; y(t) = 1 + sum_p N(p) / (p Q'(p)) e^{pt}.
struct PdPartialFractions {
  std::vector<Cx> poles;
  std::vector<Cx> residues;
};

PdPartialFractions pd_partial_fractions(const LinearPlant& pl, double kp, double kd) {
  const double k = pl.velocity_gain * kp;
  const double a3 = 1.0 / (pl.omega_h * pl.omega_h);
  const double a2 = 2.0 * pl.zeta_h / pl.omega_h;
  PdPartialFractions pf;
  for (const Cx& p : test::polynomial_roots({k, 1.0 + k * kd, a2, a3})) {
    const Cx dq = 3.0 * a3 * p * p + 2.0 * a2 * p + (1.0 + k * kd);
    pf.poles.push_back(p);
    pf.residues.push_back(k * (1.0 + kd * p) / (p * dq));
  }
  return pf;
}

TEST(StepResponse, IntegerPdEqualsItsPartialFractionsAndTheBromwichIntegral) {
  const auto pl = test::paper_plant();
  const auto pf = pd_partial_fractions(pl, 32.0, 0.189);
  const StepResponse talbot = closed_loop_step(pl, test::paper_pd(), 0.3, 5e-4);
  const StepResponse brom = closed_loop_step(pl, test::paper_pd(), 0.3, 5e-4, bromwich());
  std::vector<double> expected;
  for (double t : talbot.time_s) {
    Cx y = t > 0.0 ? 1.0 : 0.0;
    if (t > 0.0) {
      for (std::size_t i = 0; i < pf.poles.size(); ++i)
        y += pf.residues[i] * std::exp(pf.poles[i] * t);
    }
    expected.push_back(y.real());
  }
  EXPECT_TRUE(talbot.stable);
  EXPECT_DOUBLE_EQ(talbot.final_value, 1.0);
  EXPECT_LT(max_abs_diff(talbot.output, expected), 1e-9);
  // Quadrature tolerance 1e-9 per point (x e^{ct} <= e): agreement to 1e-7 is expected.
  EXPECT_LT(max_abs_diff(brom.output, expected), 1e-7);
}

TEST(StepResponse, FractionalLoopsAgreeBetweenTalbotAndBromwich) {
  // A flat-phase tuned FO-PD (mu irrational, ~1.73) and a lightly damped mu = 0.5 loop whose
  // branch-cut (non-exponential) part is large. Talbot M = 32 on the pole-free remainder is
  // limited by rounding, ~1e-16 e^{0.4 M} = 4e-11; the trapezoid's aliases are ~1e-11 and its
  // tail below 1e-10: 1e-8 leaves a wide margin (observed ~3e-11).
  const auto pl = test::paper_plant();
  const TuningResult t = tune_fopd(pl, 20.0, 45.0);
  ASSERT_TRUE(t.feasible);
  for (const auto& g : {t.gains, test::fopd(0.3, 0.01, 0.5)}) {
    const StepResponse a = closed_loop_step(pl, g, 1.5, 0.01);
    const StepResponse b = closed_loop_step(pl, g, 1.5, 0.01, bromwich());
    EXPECT_TRUE(a.stable);
    EXPECT_LT(max_abs_diff(a.output, b.output), 1e-8) << "mu=" << g.mu;
  }
}

TEST(StepResponse, FineStepTimeSimulationConvergesToTheFractionalResponseAtFirstOrder) {
  // GL + RK4 (held input) is first-order accurate in h: its distance to the exact response
  // must halve when h halves (observed 5.4e-4 at h = 4e-5, 2.7e-4 at 2e-5), which only happens
  // if both converge to the same function.
  const auto pl = test::paper_plant();
  const TuningResult t = tune_fopd(pl, 20.0, 45.0);
  ASSERT_TRUE(t.feasible);
  constexpr double kDuration = 0.3;
  double error[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    const double h = i == 0 ? 4e-5 : 2e-5;
    const auto n = static_cast<std::size_t>(std::llround(kDuration / h));
    const auto sim = test::simulate_fopd_step(pl, t.gains.kp, t.gains.kd, t.gains.mu, h, n);
    std::vector<double> times;
    std::vector<double> sim_at;
    for (std::size_t k = 0; k <= n; k += n / 100) {
      times.push_back(static_cast<double>(k) * h);
      sim_at.push_back(sim[k]);
    }
    error[i] = max_abs_diff(closed_loop_step_at(pl, t.gains, times), sim_at);
  }
  EXPECT_LT(error[1], 5e-4);
  EXPECT_NEAR(error[0] / error[1], 2.0, 0.2);
}

TEST(StepResponse, UnstableLoopGrowsTheSameWayByBothMethods) {
  // The paper's FO-PD on the paper plant has a RHP pair near 40.6 +- 92.5j: by 0.1 s the
  // response is ~e^4 times its initial size; compare relative to the largest value.
  const auto pl = test::paper_plant();
  const StepResponse a = closed_loop_step(pl, test::paper_fopd(), 0.1, 1e-3);
  const StepResponse b = closed_loop_step(pl, test::paper_fopd(), 0.1, 1e-3, bromwich());
  EXPECT_FALSE(a.stable);
  EXPECT_TRUE(std::isnan(a.final_value));
  double peak = 0.0;
  for (double v : a.output) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 5.0);
  EXPECT_LT(max_abs_diff(a.output, b.output), 1e-7 * peak);
}

TEST(StepResponse, ZvdOnTheExactModeLeavesOnlyTheNonOscillatoryPart) {
  // Shaped output = sum_i A_i y(t - t_i) = 1 + sum_p R_p I(p) e^{pt} for t >= t_N with
  // I(p) = sum_i A_i e^{-p t_i}; a ZVD on the oscillatory pair p has I(p) = 0, leaving the
  // real pole's term only. Expected value from the test's own partial fractions.
  const auto pl = test::paper_plant();
  const auto pf = pd_partial_fractions(pl, 32.0, 0.189);
  const auto mode = dominant_oscillatory_mode(pl, test::paper_pd());
  ASSERT_TRUE(mode);
  StepOptions o;
  o.shaper = shaping::design_shaper(shaping::ShaperType::kZvd, mode->omega_n_rad_s, mode->zeta);
  const StepResponse shaped = closed_loop_step(pl, test::paper_pd(), 0.3, 1e-3, o);
  const double t_n = o.shaper->duration_s();
  double worst = 0.0;
  for (std::size_t k = 0; k < shaped.time_s.size(); ++k) {
    const double t = shaped.time_s[k];
    if (t < t_n) continue;
    Cx y = 1.0;
    for (std::size_t i = 0; i < pf.poles.size(); ++i) {
      Cx shaper_at_p = 0.0;
      for (const auto& imp : o.shaper->impulses) {
        shaper_at_p += imp.amplitude * std::exp(-pf.poles[i] * imp.time_s);
      }
      y += pf.residues[i] * shaper_at_p * std::exp(pf.poles[i] * t);
    }
    worst = std::max(worst, std::abs(shaped.output[k] - y.real()));
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(StepResponse, ShapedFractionalResponseAgreesBetweenMethodsAndReachesOne) {
  const auto pl = test::paper_plant();
  const TuningResult t = tune_fopd(pl, 20.0, 45.0);
  ASSERT_TRUE(t.feasible);
  StepOptions o;
  o.shaper = design_shaper_for_loop(pl, t.gains, shaping::ShaperType::kEi);
  StepOptions ob = o;
  ob.method = InversionMethod::kBromwich;
  const StepResponse a = closed_loop_step(pl, t.gains, 2.0, 0.02, o);
  const StepResponse b = closed_loop_step(pl, t.gains, 2.0, 0.02, ob);
  EXPECT_LT(max_abs_diff(a.output, b.output), 1e-8);
  EXPECT_NEAR(a.output.back(), 1.0, 1e-2);
}

TEST(StepResponse, GridStartsAtZeroWithZeroOutputAndEndsAtTheDuration) {
  const StepResponse r = closed_loop_step(test::paper_plant(), test::paper_pd(), 0.05, 1e-3);
  ASSERT_EQ(r.time_s.size(), 51u);
  EXPECT_DOUBLE_EQ(r.time_s.front(), 0.0);
  EXPECT_NEAR(r.time_s.back(), 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(r.output.front(), 0.0);
}

TEST(StepResponse, RejectsBadDurationsAndSteps) {
  const auto pl = test::paper_plant();
  const auto g = test::paper_pd();
  EXPECT_THROW(closed_loop_step(pl, g, 0.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(closed_loop_step(pl, g, 1.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(closed_loop_step(pl, g, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(closed_loop_step(pl, test::fopd(1.0, 0.1, 2.5), 1.0, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::analysis
