// Oustaloup approximations against the exact operator and against the band-limited continuum
// limit derived in ../README.md. Bounds used here (L = ln(omega_h/omega_b)/(2N+1), the log
// spacing of the zero/pole pairs):
//   * Continuum limit: T(s) = omega_h^alpha ((s + omega_b)/(s + omega_h))^alpha.
//   * Deviation of the classic filter from T (Euler-Maclaurin on the pair sum, leading term):
//       log-magnitude: |alpha| (1 - alpha^2) L^2 / 24 * |rho_m'(u_h) - rho_m'(u_b)|,
//                      rho_m'(u) = sech^2(ln(omega) - u) / 2
//       phase:         |alpha| (1 - alpha^2) L^2 / 24 * |rho_p'(u_h) - rho_p'(u_b)|,
//                      rho_p'(u) = sech(x) tanh(x) / 2, x = ln(omega) - u
//     We allow twice the leading term (the next term is O(L^4), below 10 % for L < 1) plus the
//     Poisson-summation ripple of an infinite pair chain:
//       phase ripple      |sin(pi alpha)| sech(pi^2 / L)
//       magnitude ripple  2 pi |sin(pi alpha)| / (L sinh(pi^2 / L)).
//   * Refined filter: the two edge factors are [1/1] Pade approximants of (1 + x)^alpha whose
//     remainder is alpha (1 - alpha^2)/12 |x|^3 for |x| <= 1, x = omega/omega_h resp.
//     omega_b/omega; we allow 1.2 times that (the series alternates, the next term is smaller).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/fractional/exact.hpp"
#include "bolter/fractional/oustaloup.hpp"

namespace bf = bolter::fractional;
using cd = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRoundoff = 1e-10;

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> w;
  for (int i = 0; i <= n; ++i) w.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / n));
  return w;
}

struct Bound {
  double log_magnitude;
  double phase;
};

// Deviation bound of the classic Oustaloup filter from its continuum limit at omega.
Bound classic_vs_continuum_bound(double alpha, int order, double wb, double wh, double omega) {
  const double a = std::abs(alpha);
  const double spacing = std::log(wh / wb) / (2.0 * order + 1.0);
  const double em = a * (1.0 - alpha * alpha) * spacing * spacing / 24.0;
  const auto rho_m = [](double x) { return 0.5 / (std::cosh(x) * std::cosh(x)); };
  const auto rho_p = [](double x) { return 0.5 * std::tanh(x) / std::cosh(x); };
  const double xb = std::log(omega / wb);
  const double xh = std::log(omega / wh);
  const double q = kPi * kPi / spacing;
  const double s = std::abs(std::sin(kPi * alpha));
  return {2.0 * em * std::abs(rho_m(xh) - rho_m(xb)) + 2.0 * kPi * s / (spacing * std::sinh(q)),
          2.0 * em * std::abs(rho_p(xh) - rho_p(xb)) + s / std::cosh(q)};
}

cd continuum(double alpha, double wb, double wh, double omega) {
  const cd s(0.0, omega);
  return std::pow(wh, alpha) * bf::fractional_power((s + wb) / (s + wh), alpha);
}

bf::OustaloupSpec spec(double alpha, int order, double wb, double wh,
                       bf::OustaloupVariant v = bf::OustaloupVariant::kClassic) {
  bf::OustaloupSpec s;
  s.alpha = alpha;
  s.order = order;
  s.omega_low = wb;
  s.omega_high = wh;
  s.variant = v;
  return s;
}

}  // namespace

TEST(Oustaloup, ClassicFollowsBandLimitedContinuumWithinDerivedBound) {
  for (double alpha : {-0.6, 0.308, 0.5, 0.9}) {
    for (int order : {2, 5, 9, 12}) {
      for (auto [wb, wh] : {std::pair{0.1, 1000.0}, std::pair{1.0, 3000.0}}) {
        const bf::RealZpk g = bf::design_oustaloup(spec(alpha, order, wb, wh));
        for (double w : log_grid(wb, wh, 200)) {
          const cd ratio = g.evaluate(cd(0.0, w)) / continuum(alpha, wb, wh, w);
          const Bound b = classic_vs_continuum_bound(alpha, order, wb, wh, w);
          EXPECT_LE(std::abs(std::log(std::abs(ratio))), b.log_magnitude + kRoundoff)
              << "alpha=" << alpha << " N=" << order << " w=" << w;
          EXPECT_LE(std::abs(std::arg(ratio)), b.phase + kRoundoff)
              << "alpha=" << alpha << " N=" << order << " w=" << w;
        }
      }
    }
  }
}

TEST(Oustaloup, ClassicPhaseDeficitAgainstExactOperatorIsTheBandEdgeTerm) {
  // arg T(j w) - alpha pi/2 = -alpha (atan(wb/w) + atan(w/wh)): inside [10 wb, wh/10] that is at
  // most alpha (atan(0.1) + atan(0.1)) = 0.199 alpha rad, i.e. the classic filter alone can't be
  // trusted to better than ~11 alpha degrees at a decade from the band edges.
  const double alpha = 0.308;
  const double wb = 0.1, wh = 1000.0;
  const bf::RealZpk g = bf::design_oustaloup(spec(alpha, 7, wb, wh));
  for (double w : log_grid(10.0 * wb, wh / 10.0, 100)) {
    const double err = std::arg(g.evaluate(cd(0.0, w)) / bf::exact_response(w, alpha));
    const double deficit = -alpha * (std::atan(wb / w) + std::atan(w / wh));
    EXPECT_NEAR(err, deficit, classic_vs_continuum_bound(alpha, 7, wb, wh, w).phase + kRoundoff);
    EXPECT_LE(std::abs(err), 2.0 * alpha * std::atan(0.1) + 1e-3);
  }
}

TEST(Oustaloup, ClassicHasExactGainsAtDcCentreAndInfinity) {
  // DC: wh^alpha prod(z_k/p_k) = wh^alpha r^-alpha = wb^alpha. Infinity: wh^alpha. Centre
  // sqrt(wb wh): the pairs are symmetric in log frequency about it, so |G| = centre^alpha exactly.
  for (double alpha : {0.2, 0.5, -0.4}) {
    const double wb = 0.1, wh = 1000.0;
    const bf::RealZpk g = bf::design_oustaloup(spec(alpha, 5, wb, wh));
    EXPECT_NEAR(g.evaluate(0.0).real(), std::pow(wb, alpha), 1e-12 * std::pow(wb, alpha));
    EXPECT_NEAR(std::abs(g.evaluate(cd(0.0, 1e12))), std::pow(wh, alpha),
                1e-6 * std::pow(wh, alpha));
    const double wc = std::sqrt(wb * wh);
    EXPECT_NEAR(std::abs(g.evaluate(cd(0.0, wc))), std::pow(wc, alpha),
                1e-12 * std::pow(wc, alpha));
  }
}

TEST(Oustaloup, RefinedMatchesExactOperatorAcrossWholeBand) {
  for (double alpha : {-0.6, 0.308, 0.5, 0.8}) {
    for (int order : {3, 5, 9}) {
      const double wb = 0.1, wh = 1000.0;
      const bf::RealZpk g =
          bf::design_oustaloup(spec(alpha, order, wb, wh, bf::OustaloupVariant::kRefined));
      const double c3 = std::abs(alpha) * (1.0 - alpha * alpha) / 12.0;
      for (double w : log_grid(wb, wh, 200)) {
        const cd ratio = g.evaluate(cd(0.0, w)) / bf::exact_response(w, alpha);
        const Bound b = classic_vs_continuum_bound(alpha, order, wb, wh, w);
        const double pade = 1.2 * c3 * (std::pow(w / wh, 3) + std::pow(wb / w, 3));
        EXPECT_LE(std::abs(std::log(std::abs(ratio))), b.log_magnitude + pade + kRoundoff)
            << "alpha=" << alpha << " N=" << order << " w=" << w;
        EXPECT_LE(std::abs(std::arg(ratio)), b.phase + pade + kRoundoff)
            << "alpha=" << alpha << " N=" << order << " w=" << w;
      }
    }
  }
}

TEST(Oustaloup, RefinedIsTenTimesBetterThanClassicAtTheBandEdges) {
  const double alpha = 0.308, wb = 0.1, wh = 1000.0;
  const bf::RealZpk classic = bf::design_oustaloup(spec(alpha, 5, wb, wh));
  const bf::RealZpk refined =
      bf::design_oustaloup(spec(alpha, 5, wb, wh, bf::OustaloupVariant::kRefined));
  for (double w : {wb, wh}) {
    const double e_classic =
        std::abs(std::arg(classic.evaluate(cd(0.0, w)) / bf::exact_response(w, alpha)));
    const double e_refined =
        std::abs(std::arg(refined.evaluate(cd(0.0, w)) / bf::exact_response(w, alpha)));
    EXPECT_LT(10.0 * e_refined, e_classic) << "w=" << w;
  }
}

TEST(Oustaloup, OrdersAboveOneAreSTimesTheFractionalRemainder) {
  // s^alpha = s s^(alpha-1); the s factor is wu s/(s + wu), wu = 10 wh, whose own error is
  // phase atan(w/wu) and log-magnitude ln(1 + (w/wu)^2)/2 on top of the (alpha-1) bound.
  for (double alpha : {1.0, 1.3, 1.7}) {
    const double wb = 0.1, wh = 1000.0, wu = 10.0 * wh;
    const bf::RealZpk g = bf::design_oustaloup(spec(alpha, 7, wb, wh));
    for (double w : log_grid(wb, wh, 100)) {
      const cd ratio = g.evaluate(cd(0.0, w)) / (cd(0.0, w) * continuum(alpha - 1.0, wb, wh, w));
      const Bound b = classic_vs_continuum_bound(alpha - 1.0, 7, wb, wh, w);
      EXPECT_LE(std::abs(std::log(std::abs(ratio))),
                b.log_magnitude + 0.5 * std::log1p((w / wu) * (w / wu)) + kRoundoff);
      EXPECT_LE(std::abs(std::arg(ratio)), b.phase + std::atan(w / wu) + kRoundoff);
    }
  }
}

TEST(Oustaloup, RejectsBadSpecificationsNamingTheField) {
  const auto expect_error = [](bf::OustaloupSpec s, const std::string& field) {
    try {
      (void)bf::design_oustaloup(s);
      ADD_FAILURE() << "accepted a spec with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bf::OustaloupSpec s;
  s.alpha = std::nan("");
  expect_error(s, "alpha");
  s = {};
  s.alpha = 2.0;
  expect_error(s, "alpha");
  s = {};
  s.alpha = -1.0;
  expect_error(s, "alpha");
  s = {};
  s.omega_low = 0.0;
  expect_error(s, "omega_low");
  s = {};
  s.omega_high = s.omega_low;
  expect_error(s, "omega_high");
  s = {};
  s.order = 0;
  expect_error(s, "order");
  s = {};
  s.order = bf::kMaxOustaloupOrder + 1;
  expect_error(s, "order");
  s = {};
  s.integer_pole_factor = 1.0;
  expect_error(s, "integer_pole_factor");
}
