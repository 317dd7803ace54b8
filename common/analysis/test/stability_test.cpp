// Stability verdicts, roots and margins, each against an independent method:
// - rational mu = p/q: with w = s^(1/q) the characteristic function is a polynomial in w;
//   the principal branch maps the cut plane |arg s| < pi onto the sector |arg w| < pi/q, and
//   s^(p/q) = w^p there, so principal-sheet poles are the polynomial's roots with
//   |arg w| < pi/q and right-half-plane poles those with |arg w| < pi/(2q) (Eigen's companion
//   solver, coefficients written out here from the plant and gains, not from the library);
// - integer PD: Routh-Hurwitz on the cubic;
// - P-only: the phase crosses -180 deg exactly at wh, giving the gain margin in closed form;
// - time simulation (Grunwald-Letnikov + RK4) converging or diverging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;
using test::Cx;

struct Rational {
  int p;
  int q;
};

// Q(w^q) for C = Kp (1 + Kd s^(p/q)) on G = Kv / (s (s^2/wh^2 + 2 zeta s / wh + 1)):
//   w^(3q)/wh^2 + (2 zeta/wh) w^(2q) + w^q + Kv Kp + Kv Kp Kd w^p.
std::vector<double> fopd_polynomial_in_w(const LinearPlant& pl, double kp, double kd, Rational mu) {
  std::vector<double> c(static_cast<std::size_t>(3 * mu.q + 1), 0.0);
  c[static_cast<std::size_t>(3 * mu.q)] += 1.0 / (pl.omega_h * pl.omega_h);
  c[static_cast<std::size_t>(2 * mu.q)] += 2.0 * pl.zeta_h / pl.omega_h;
  c[static_cast<std::size_t>(mu.q)] += 1.0;
  c[0] += pl.velocity_gain * kp;
  c[static_cast<std::size_t>(mu.p)] += pl.velocity_gain * kp * kd;
  return c;
}

struct SheetRoots {
  std::vector<Cx> principal;  // s = w^q for |arg w| < pi/q
  int rhp = 0;
};

SheetRoots roots_via_w(const LinearPlant& pl, double kp, double kd, Rational mu) {
  SheetRoots r;
  for (const Cx& w : test::polynomial_roots(fopd_polynomial_in_w(pl, kp, kd, mu))) {
    const double a = std::abs(std::arg(w));
    if (a < pi / mu.q) r.principal.push_back(std::pow(w, mu.q));
    if (a < pi / (2.0 * mu.q)) ++r.rhp;
  }
  return r;
}

struct Case {
  double kp;
  double kd;
  Rational mu;
};

// Stable and unstable loops on the paper plant, mu from 0.3 (a degree-30 polynomial) to 1.75.
const std::vector<Case> kCases = {
    {32.0, 0.189, {1, 2}}, {32.0, 0.189, {3, 10}}, {0.78, 0.004, {7, 4}}, {1.6, 0.0147, {5, 4}},
    {0.5, 0.02, {3, 2}},   {5.0, 0.3, {1, 2}},     {0.3, 0.01, {1, 2}},   {3.0, 0.05, {9, 10}}};

TEST(Stability, RhpCountMatchesThePolynomialInTheQthRootOfS) {
  const auto pl = test::paper_plant();
  for (const auto& c : kCases) {
    const double mu = static_cast<double>(c.mu.p) / c.mu.q;
    SCOPED_TRACE("kp=" + std::to_string(c.kp) + " kd=" + std::to_string(c.kd) +
                 " mu=" + std::to_string(mu));
    const auto expected = roots_via_w(pl, c.kp, c.kd, c.mu);
    const auto q = characteristic_function(pl, test::fopd(c.kp, c.kd, mu));
    EXPECT_EQ(count_rhp_zeros(q).zeros, expected.rhp);
    EXPECT_EQ(count_principal_sheet_zeros(q).zeros, static_cast<int>(expected.principal.size()));
    const StabilityReport rep = analyze_stability(pl, test::fopd(c.kp, c.kd, mu));
    EXPECT_EQ(rep.stable, expected.rhp == 0);
    // Every principal-sheet root located, at the polynomial's position.
    ASSERT_EQ(rep.roots.size(), expected.principal.size());
    for (const Cx& s : expected.principal) {
      double best = 1e300;
      for (const Cx& r : rep.roots) best = std::min(best, std::abs(r - s));
      EXPECT_LT(best, 1e-7 * std::abs(s)) << "root " << s;
    }
  }
}

TEST(Stability, OpenLoopNyquistCountAgreesWithTheClearedCharacteristicFunction) {
  // 1 + L has the plant's pole at 0 (excluded by the indentation) and no RHP poles, so its
  // winding must equal the zero count of Q.
  const auto pl = test::paper_plant();
  for (const auto& c : kCases) {
    const auto g = test::fopd(c.kp, c.kd, static_cast<double>(c.mu.p) / c.mu.q);
    EXPECT_EQ(count_rhp_zeros_open_loop(pl, g).zeros,
              count_rhp_zeros(characteristic_function(pl, g)).zeros);
  }
  ControllerGains fopid = test::fopd(1.0, 0.02, 1.2);
  fopid.type = ControllerType::kFoPid;
  fopid.ki = 2.0;
  fopid.lambda = 0.5;
  EXPECT_EQ(count_rhp_zeros_open_loop(pl, fopid).zeros,
            count_rhp_zeros(characteristic_function(pl, fopid)).zeros);
}

TEST(Stability, FopidVerdictMatchesItsPolynomialInTheSquareRootOfS) {
  // lambda = 1/2, mu = 3/2: Q = s^(3.5)/wh^2 + (2 zeta/wh) s^(2.5) + s^(1.5)
  //   + Kv Kp (s^0.5 + Ki + Kd s^2); with w = s^(1/2) exponents double.
  const auto pl = test::paper_plant();
  for (double kp : {0.2, 1.0, 6.0}) {
    ControllerGains g = test::fopd(kp, 0.02, 1.5);
    g.type = ControllerType::kFoPid;
    g.ki = 2.0;
    g.lambda = 0.5;
    const double k = pl.velocity_gain * kp;
    std::vector<double> c(8, 0.0);
    c[7] = 1.0 / (pl.omega_h * pl.omega_h);
    c[5] = 2.0 * pl.zeta_h / pl.omega_h;
    c[3] = 1.0;
    c[1] = k;
    c[0] = k * g.ki;
    c[4] = k * g.kd;
    int rhp = 0;
    for (const Cx& w : test::polynomial_roots(c)) rhp += std::abs(std::arg(w)) < pi / 4 ? 1 : 0;
    EXPECT_EQ(analyze_stability(pl, g).rhp_root_count, rhp) << "kp=" << kp;
  }
}

TEST(Stability, IntegerPdVerdictMatchesRouthHurwitz) {
  // Q = s^3/wh^2 + (2 zeta/wh) s^2 + (1 + Kv Kp Kd) s + Kv Kp: stable iff a2 a1 > a3 a0.
  const auto pl = test::paper_plant();
  const double a3 = 1.0 / (pl.omega_h * pl.omega_h);
  const double a2 = 2.0 * pl.zeta_h / pl.omega_h;
  for (double kp : {0.1, 1.0, 32.0}) {
    for (double kd : {0.0, 0.001, 0.003, 0.01, 0.03, 0.1, 0.189}) {
      const double a1 = 1.0 + pl.velocity_gain * kp * kd;
      const double a0 = pl.velocity_gain * kp;
      const double margin = a2 * a1 - a3 * a0;
      if (std::abs(margin) < 1e-3 * a3 * a0) continue;  // too close to the boundary to judge
      EXPECT_EQ(analyze_stability(pl, test::pd(kp, kd)).stable, margin > 0.0)
          << "kp=" << kp << " kd=" << kd;
    }
  }
}

TEST(Stability, PaperPdRootsAreTheCubicsRoots) {
  const auto pl = test::paper_plant();
  const double k = pl.velocity_gain * 32.0;
  const auto expected = test::polynomial_roots(
      {k, 1.0 + k * 0.189, 2.0 * pl.zeta_h / pl.omega_h, 1.0 / (pl.omega_h * pl.omega_h)});
  const StabilityReport rep = analyze_stability(pl, test::paper_pd());
  EXPECT_TRUE(rep.stable);
  ASSERT_EQ(rep.roots.size(), 3u);
  for (const Cx& s : expected) {
    double best = 1e300;
    for (const Cx& r : rep.roots) best = std::min(best, std::abs(r - s));
    EXPECT_LT(best, 1e-8 * std::abs(s));
  }
}

TEST(Margins, ProportionalLoopGainMarginHasItsClosedForm) {
  // L = Kv Kp / (jw (1 - x^2 + j 2 zeta x)) is real negative exactly at x = 1, where
  // |L| = Kv Kp / (2 zeta wh): GM = -20 log10(Kv Kp / (2 zeta wh)).
  // The gain crossover solves (Kv Kp)^2 = w^2 ((1 - x^2)^2 + 4 zeta^2 x^2), a cubic in w^2.
  const auto pl = test::paper_plant();
  const double kp = 0.2;
  const double k = pl.velocity_gain * kp;
  const Margins m = stability_margins(pl, test::pd(kp, 0.0));
  ASSERT_TRUE(m.gain_margin_db && m.phase_crossover_rad_s);
  EXPECT_NEAR(*m.phase_crossover_rad_s, pl.omega_h, 1e-9 * pl.omega_h);
  EXPECT_NEAR(*m.gain_margin_db, -20.0 * std::log10(k / (2.0 * pl.zeta_h * pl.omega_h)), 1e-9);
  // With W = w^2 and a = 1/wh^2: W (1 - a W)^2 + 4 zeta^2 a W^2 - k^2 = 0, i.e.
  // a^2 W^3 + (4 zeta^2 a - 2 a) W^2 + W - k^2 = 0.
  const double a = 1.0 / (pl.omega_h * pl.omega_h);
  double w_cross = 0.0;
  for (const Cx& r :
       test::polynomial_roots({-k * k, 1.0, 4.0 * pl.zeta_h * pl.zeta_h * a - 2.0 * a, a * a})) {
    if (std::abs(r.imag()) < 1e-9 && r.real() > 0.0) w_cross = std::sqrt(r.real());
  }
  ASSERT_EQ(m.gain_crossovers_rad_s.size(), 1u);
  EXPECT_NEAR(m.gain_crossovers_rad_s[0], w_cross, 1e-9 * w_cross);
  // Phase margin there: 180 - 90 - atan2(2 zeta x, 1 - x^2).
  const double x = w_cross / pl.omega_h;
  const double pm = 90.0 - std::atan2(2.0 * pl.zeta_h * x, 1.0 - x * x) * 180.0 / pi;
  EXPECT_NEAR(*m.phase_margin_deg, pm, 1e-7);
}

TEST(Margins, EveryReportedCrossoverIsOneOnTheExactLoop) {
  const auto pl = test::paper_plant();
  for (const auto& g : {test::paper_fopd(), test::paper_pd(), test::fopd(0.78, 0.004, 1.75)}) {
    const Margins m = stability_margins(pl, g);
    ASSERT_FALSE(m.gain_crossovers_rad_s.empty());
    for (std::size_t i = 0; i < m.gain_crossovers_rad_s.size(); ++i) {
      const double w = m.gain_crossovers_rad_s[i];
      const Cx l = g.evaluate(Cx(0.0, w)) * pl.evaluate(Cx(0.0, w));
      EXPECT_NEAR(std::abs(l), 1.0, 1e-10);
      EXPECT_NEAR(m.phase_margins_deg[i], std::remainder(180.0 + std::arg(l) * 180.0 / pi, 360.0),
                  1e-9);
    }
    for (double w : m.phase_crossovers_rad_s) {
      const Cx l = g.evaluate(Cx(0.0, w)) * pl.evaluate(Cx(0.0, w));
      EXPECT_LT(std::abs(l.imag()), 1e-10 * std::abs(l));
      EXPECT_LT(l.real(), 0.0);
    }
  }
}

TEST(Stability, VerdictsAgreeWithTimeSimulation) {
  // The paper's FO-PD (eq. 21) on the paper plant: the analysis finds a RHP pair; the simulated
  // step must grow without bound. A flat-phase tuned FO-PD is stable: the simulated step settles.
  const auto pl = test::paper_plant();
  constexpr double kH = 1e-4;
  const StabilityReport paper = analyze_stability(pl, test::paper_fopd());
  EXPECT_FALSE(paper.stable);
  EXPECT_EQ(paper.rhp_root_count, 2);
  const auto y_bad = test::simulate_fopd_step(pl, 32.0, 0.189, 0.308, kH, 3000);
  double peak = 0.0;
  for (double v : y_bad) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 1e3);

  const TuningResult t = tune_fopd(pl, 20.0, 45.0);
  ASSERT_TRUE(t.feasible);
  EXPECT_TRUE(analyze_stability(pl, t.gains).stable);
  const auto y_ok = test::simulate_fopd_step(pl, t.gains.kp, t.gains.kd, t.gains.mu, kH, 15000);
  double tail = 0.0;  // largest deviation from 1 over the last 0.2 s
  for (std::size_t k = y_ok.size() - 2000; k < y_ok.size(); ++k) {
    tail = std::max(tail, std::abs(y_ok[k] - 1.0));
  }
  EXPECT_LT(tail, 0.02);
}

TEST(Stability, RhpRootsOfThePaperFopdAreReportedAsAConjugatePair) {
  const StabilityReport r = analyze_stability(test::paper_plant(), test::paper_fopd());
  ASSERT_EQ(r.rhp_roots.size(), 2u);
  EXPECT_NEAR(r.rhp_roots[0].real(), r.rhp_roots[1].real(), 1e-9);
  EXPECT_NEAR(r.rhp_roots[0].imag(), -r.rhp_roots[1].imag(), 1e-9);
  ASSERT_TRUE(r.dominant_root);
  EXPECT_GT(r.dominant_root->real(), 0.0);
  EXPECT_GT(r.dominant_root->imag(), 0.0);
}

}  // namespace
}  // namespace bolter::analysis
