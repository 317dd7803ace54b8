// The Tustin second-order-section realisation against its continuous prototype.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/fractional/oustaloup.hpp"
#include "bolter/fractional/sos_filter.hpp"

namespace bf = bolter::fractional;
using cd = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTs = 1e-3;  // the controllers' default 1 kHz

bf::RealZpk oustaloup(double alpha, int order, double wb, double wh,
                      bf::OustaloupVariant v = bf::OustaloupVariant::kClassic) {
  bf::OustaloupSpec s;
  s.alpha = alpha;
  s.order = order;
  s.omega_low = wb;
  s.omega_high = wh;
  s.variant = v;
  return bf::design_oustaloup(s);
}

}  // namespace

TEST(SosFilter, DiscreteResponseIsContinuousResponseAtWarpedFrequency) {
  // s = c (1 - e^{-j w T}) / (1 + e^{-j w T}) = j c tan(w T / 2), so the Tustin image satisfies
  // H_d(e^{j w T}) = H_c(j c tan(w T/2)) exactly; only rounding separates the two sides.
  const bf::RealZpk g = oustaloup(0.308, 7, 0.1, 1000.0, bf::OustaloupVariant::kRefined);
  for (double prewarp : {0.0, 100.0, 900.0}) {
    const bf::SosFilter f = bf::SosFilter::tustin(g, kTs, prewarp);
    const double c = prewarp > 0.0 ? prewarp / std::tan(0.5 * prewarp * kTs) : 2.0 / kTs;
    for (double w = 0.01; w < 0.95 * kPi / kTs; w *= 1.3) {
      const cd hd = f.response(w);
      const cd hc = g.evaluate(cd(0.0, c * std::tan(0.5 * w * kTs)));
      EXPECT_LE(std::abs(hd / hc - 1.0), 1e-9) << "prewarp=" << prewarp << " w=" << w;
    }
  }
}

TEST(SosFilter, PrewarpedFilterIsExactAtThePrewarpFrequency) {
  const bf::RealZpk g = oustaloup(0.5, 5, 0.1, 1000.0);
  for (double wp : {10.0, 300.0, 2000.0}) {
    const bf::SosFilter f = bf::SosFilter::tustin(g, kTs, wp);
    EXPECT_LE(std::abs(f.response(wp) / g.evaluate(cd(0.0, wp)) - 1.0), 1e-10) << wp;
  }
}

TEST(SosFilter, DiscreteTracksContinuousBelowATenthOfNyquist) {
  // H_d(w) = H_c(w (1 + eps)), eps = (2/(wT)) tan(wT/2) - 1 ~ (wT)^2/12. For interleaved real
  // zeros/poles |d ln H / d ln w| <= |Re| + |Im| <= 1 + 1 (each part of sum_k [jw/(jw+z_k) -
  // jw/(jw+p_k)] is a difference of a monotone resp. unimodal function of the corner, whose total
  // variation is 1), hence |ln(H_d / H_c)| <= 2 ln(1 + eps).
  for (double alpha : {0.308, 0.9, -0.5}) {
    const bf::RealZpk g = oustaloup(alpha, 9, 0.1, 1000.0);
    const bf::SosFilter f = bf::SosFilter::tustin(g, kTs);
    for (double w = 0.01; w <= 0.1 * kPi / kTs; w *= 1.2) {
      const double eps = 2.0 / (w * kTs) * std::tan(0.5 * w * kTs) - 1.0;
      const cd ratio = f.response(w) / g.evaluate(cd(0.0, w));
      EXPECT_LE(std::abs(std::log(ratio)), 2.0 * std::log1p(eps) + 1e-12) << w;
    }
  }
}

TEST(SosFilter, AllPolesAreInsideTheUnitCircleForEveryOrderAndBandUsed) {
  // Tustin maps p > 0 to (c - p)/(c + p) in (-1, 1). Checked two ways: the roots, and the Jury
  // conditions |a2| < 1, |a1| < 1 + a2 on the coefficients.
  for (double alpha : {-0.9, -0.3, 0.1, 0.308, 0.5, 0.95, 1.2, 1.9}) {
    for (int order = 1; order <= bf::kMaxOustaloupOrder; ++order) {
      for (auto variant : {bf::OustaloupVariant::kClassic, bf::OustaloupVariant::kRefined}) {
        for (auto [wb, wh] : {std::pair{0.01, 1000.0}, std::pair{0.1, 3000.0}}) {
          const bf::SosFilter f =
              bf::SosFilter::tustin(oustaloup(alpha, order, wb, wh, variant), kTs);
          for (const cd& p : f.poles()) EXPECT_LT(std::abs(p), 1.0);
          for (std::size_t i = 0; i < f.size(); ++i) {
            const bf::Biquad& b = f.section(i);
            EXPECT_LT(std::abs(b.a2), 1.0);
            EXPECT_LT(std::abs(b.a1), 1.0 + b.a2);
          }
        }
      }
    }
  }
}

TEST(SosFilter, SteadyStateInitialisationHoldsTheDcOutput) {
  // Tustin maps s = 0 to z = 1, so the discrete DC gain equals the continuous one. Tolerance: the
  // lowest refined pole is 0.065 rad/s = 3e-5 c, so 1 + a1 + a2 of its section cancels to ~6e-5
  // and rounding is amplified ~2e4 times (1e-16 -> ~2e-12 per section).
  const bf::RealZpk g = oustaloup(0.308, 7, 0.1, 1000.0, bf::OustaloupVariant::kRefined);
  bf::SosFilter f = bf::SosFilter::tustin(g, kTs);
  EXPECT_NEAR(f.dc_gain(), g.evaluate(0.0).real(), 1e-10 * std::abs(g.evaluate(0.0).real()));
  constexpr double kInput = 2.5;
  f.set_steady_state(kInput);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_NEAR(f.step(kInput), f.dc_gain() * kInput, 1e-12 * kInput);
  }
}

TEST(SosFilter, SimulatedSineResponseMatchesEvaluatedResponse) {
  // The difference equations (step) against the coefficient evaluation (response): drive a
  // sine, wait 60 s for the slowest pole (> wb = 1 rad/s, so its transient is below e^-60), then
  // project the output on sin/cos over whole periods.
  const bf::RealZpk g = oustaloup(0.5, 5, 1.0, 1000.0);
  bf::SosFilter f = bf::SosFilter::tustin(g, kTs);
  constexpr double kW = 20.0;
  const int period = static_cast<int>(std::lround(2.0 * kPi / kW / kTs));
  const double w = 2.0 * kPi / (period * kTs);  // exactly periodic on the grid
  const int settle = 60000, cycles = 20;
  double si = 0.0, co = 0.0;
  for (int k = 0; k < settle + cycles * period; ++k) {
    const double t = k * kTs;
    const double y = f.step(std::sin(w * t));
    if (k >= settle) {
      si += y * std::sin(w * t);
      co += y * std::cos(w * t);
    }
  }
  const double n = cycles * period;
  const cd measured(2.0 * si / n, 2.0 * co / n);
  EXPECT_LE(std::abs(measured / f.response(w) - 1.0), 1e-6);
}

TEST(SosFilter, RejectsBadArgumentsNamingThem) {
  const bf::RealZpk g = oustaloup(0.5, 3, 0.1, 100.0);
  const auto expect_error = [](auto&& fn, const std::string& what) {
    try {
      fn();
      ADD_FAILURE() << "accepted a bad " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error([&] { (void)bf::SosFilter::tustin(g, 0.0); }, "sample_time_s");
  expect_error([&] { (void)bf::SosFilter::tustin(g, std::nan("")); }, "sample_time_s");
  expect_error([&] { (void)bf::SosFilter::tustin(g, kTs, kPi / kTs); }, "prewarp_rad_s");
  bf::RealZpk unstable = g;
  unstable.poles[0] = -1.0;
  expect_error([&] { (void)bf::SosFilter::tustin(unstable, kTs); }, "poles");
  bf::RealZpk mismatched = g;
  mismatched.zeros.pop_back();
  expect_error([&] { (void)bf::SosFilter::tustin(mismatched, kTs); }, "zeros");
}
