// The dominant oscillatory mode from the exact characteristic roots, cross-checked against a
// fit of the step response's oscillation: period from successive extrema of y'(t), damping
// from the logarithmic decrement of the extrema amplitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/step_response.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;

struct FittedMode {
  double omega_n = 0.0;
  double zeta = 0.0;
};

// Fit over [t0, t1]: y' = dy/dt by central differences on a fine grid; extrema of y' by
// parabolic refinement. Half-amplitudes a_k = (|max_k| + |min_k|) / 2 of successive extrema
// cancel a slowly varying offset to first order. With n half-periods between the first and
// last extremum: T_d / 2 = span / n, delta (per period) = 2 ln(a_first / a_last) / (n - 1)
// over the paired amplitudes, zeta = delta / sqrt(4 pi^2 + delta^2), wn = 2 pi / (T_d
// sqrt(1 - zeta^2)).
FittedMode fit_oscillation(const LinearPlant& p, const ControllerGains& g, double t0, double t1,
                           double dt) {
  std::vector<double> t;
  for (double x = t0; x <= t1; x += dt) t.push_back(x);
  const auto y = closed_loop_step_at(p, g, t);
  std::vector<double> d(y.size(), 0.0);
  for (std::size_t k = 1; k + 1 < y.size(); ++k) d[k] = (y[k + 1] - y[k - 1]) / (2.0 * dt);
  std::vector<double> times;
  std::vector<double> values;
  for (std::size_t k = 2; k + 2 < d.size(); ++k) {
    const bool is_max = d[k] > d[k - 1] && d[k] >= d[k + 1];
    const bool is_min = d[k] < d[k - 1] && d[k] <= d[k + 1];
    if (!is_max && !is_min) continue;
    const double a = 0.5 * (d[k - 1] - 2.0 * d[k] + d[k + 1]);
    const double b = 0.5 * (d[k + 1] - d[k - 1]);
    const double off = -b / (2.0 * a);
    times.push_back(t[k] + off * dt);
    values.push_back(d[k] + b * off + a * off * off);
  }
  EXPECT_GE(times.size(), 8u);
  std::vector<double> amp;
  for (std::size_t k = 0; k + 1 < values.size(); ++k) {
    amp.push_back(0.5 * (std::abs(values[k]) + std::abs(values[k + 1])));
  }
  const auto n = static_cast<double>(times.size() - 1);
  const double half_period = (times.back() - times.front()) / n;
  const double delta =
      2.0 * std::log(amp.front() / amp.back()) / static_cast<double>(amp.size() - 1);
  FittedMode f;
  f.zeta = delta / std::sqrt(4.0 * pi * pi + delta * delta);
  f.omega_n = pi / (half_period * std::sqrt(1.0 - f.zeta * f.zeta));
  return f;
}

TEST(DominantMode, IntegerPdLoopModeMatchesTheStepResponseOscillation) {
  const auto pl = test::paper_plant();
  const auto mode = dominant_oscillatory_mode(pl, test::paper_pd());
  ASSERT_TRUE(mode);
  const FittedMode fit = fit_oscillation(pl, test::paper_pd(), 0.02, 0.2, 2e-5);
  // Only the real pole at -5.3 disturbs the fit (its slow offset cancels in the paired
  // amplitudes); observed agreement ~3e-8 in wn and 2e-7 in zeta.
  EXPECT_NEAR(fit.omega_n, mode->omega_n_rad_s, 1e-6 * mode->omega_n_rad_s);
  EXPECT_NEAR(fit.zeta, mode->zeta, 1e-4 * mode->zeta);
}

TEST(DominantMode, FractionalLoopModeMatchesTheStepResponseOscillation) {
  // mu = 0.5 loop with a lightly damped pair near -1.27 +- 20.2j; the branch-cut part of the
  // response is not oscillatory and is small after the first cycles.
  const auto pl = test::paper_plant();
  const auto g = test::fopd(0.3, 0.01, 0.5);
  const auto mode = dominant_oscillatory_mode(pl, g);
  ASSERT_TRUE(mode);
  const FittedMode fit = fit_oscillation(pl, g, 0.5, 2.5, 2e-4);
  // The algebraic branch-cut tail bends the extrema slightly: observed 7e-6 in wn, 1e-4 in
  // zeta.
  EXPECT_NEAR(fit.omega_n, mode->omega_n_rad_s, 1e-4 * mode->omega_n_rad_s);
  EXPECT_NEAR(fit.zeta, mode->zeta, 2e-3 * mode->zeta);
}

TEST(DominantMode, ModesAreSortedLeastDampedFirstWithResidues) {
  const auto modes = oscillatory_modes(test::paper_plant(), test::fopd(0.78, 0.004, 1.75));
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_LT(modes[0].zeta, modes[1].zeta);
  for (const auto& m : modes) {
    EXPECT_GT(m.root.imag(), 0.0);
    EXPECT_NEAR(m.omega_n_rad_s, std::abs(m.root), 1e-12 * m.omega_n_rad_s);
    EXPECT_GT(m.step_residue, 0.0);
  }
}

TEST(DominantMode, AutoShaperIsDesignedOnTheIdentifiedMode) {
  const auto pl = test::paper_plant();
  const auto mode = dominant_oscillatory_mode(pl, test::paper_pd());
  ASSERT_TRUE(mode);
  const auto s = design_shaper_for_loop(pl, test::paper_pd(), shaping::ShaperType::kZvd);
  EXPECT_DOUBLE_EQ(s.omega_rad_s, mode->omega_n_rad_s);
  EXPECT_DOUBLE_EQ(s.zeta, mode->zeta);
  EXPECT_LT(shaping::residual_vibration(s, 1.0), 1e-12);
}

TEST(DominantMode, UnstableLoopHasNoShapingMode) {
  EXPECT_THROW(dominant_oscillatory_mode(test::paper_plant(), test::paper_fopd()),
               std::invalid_argument);
  EXPECT_THROW(
      design_shaper_for_loop(test::paper_plant(), test::paper_fopd(), shaping::ShaperType::kZvd),
      std::invalid_argument);
}

}  // namespace
}  // namespace bolter::analysis
