// Step metrics on analytic signals whose figures have closed forms or are found here by
// bisection on the analytic function itself (not on the samples the library sees).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bolter/metrics/step_metrics.hpp"

namespace bolter::metrics {
namespace {

using std::numbers::pi;

constexpr double kDt = 1e-4;  // sample step of the synthetic records, s

struct Record {
  std::vector<double> t;
  std::vector<double> y;
};

Record sample(const std::function<double(double)>& f, double duration) {
  Record r;
  const int n = static_cast<int>(std::round(duration / kDt));
  for (int k = 0; k <= n; ++k) {
    r.t.push_back(k * kDt);
    r.y.push_back(f(k * kDt));
  }
  return r;
}

// First t with f(t) >= level (f increasing there), by scanning then bisecting the analytic f.
double first_time_at(const std::function<double(double)>& f, double level) {
  double t = 0.0;
  constexpr double kH = 1e-5;
  while (f(t + kH) < level) t += kH;
  double lo = t;
  double hi = t + kH;
  for (int i = 0; i < 80; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(m) < level ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

// Last instant with |f - 1| = band, scanning backwards from t_end then bisecting.
double last_exit(const std::function<double(double)>& f, double band, double t_end) {
  double t = t_end;
  constexpr double kH = 1e-5;
  while (std::abs(f(t - kH) - 1.0) <= band) t -= kH;
  double lo = t - kH;  // outside
  double hi = t;       // inside
  for (int i = 0; i < 80; ++i) {
    const double m = 0.5 * (lo + hi);
    (std::abs(f(m) - 1.0) > band ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

TEST(StepMetrics, FirstOrderLagHasTheLogFormulaTimesAndNoOvershoot) {
  // y = 1 - e^{-t/tau}: y = a at t = -tau ln(1 - a), so t10 = tau ln(10/9), t90 = tau ln 10,
  // rise = tau ln 9; |y - 1| = b at t = tau ln(1/b): 2 % -> tau ln 50, 5 % -> tau ln 20.
  constexpr double kTau = 0.05;
  const auto r = sample([&](double t) { return 1.0 - std::exp(-t / kTau); }, 1.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.setpoint = 1.0, .final_value = 1.0});
  ASSERT_TRUE(m.rise_time_s && m.settling_time_2pct_s && m.settling_time_5pct_s);
  // Linear interpolation between samples: error <= dt^2 / 8 * |y''| / |y'| = dt^2 / (8 tau).
  constexpr double kTol = kDt * kDt / (8.0 * kTau) * 2.0;
  EXPECT_NEAR(*m.rise_time_s, kTau * std::log(9.0), kTol);
  EXPECT_NEAR(*m.settling_time_2pct_s, kTau * std::log(50.0), kTol);
  EXPECT_NEAR(*m.settling_time_5pct_s, kTau * std::log(20.0), kTol);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-15);
}

TEST(StepMetrics, UnderdampedSecondOrderMatchesItsClosedForms) {
  // y = 1 - e^{-z w t} (cos wd t + z / sqrt(1 - z^2) sin wd t): the first extremum of y' = 0 is
  // at wd t = pi, where y = 1 + exp(-z pi / sqrt(1 - z^2)).
  constexpr double kW = 10.0;
  constexpr double kZ = 0.3;
  const double root = std::sqrt(1.0 - kZ * kZ);
  const double wd = kW * root;
  auto f = [&](double t) {
    return 1.0 - std::exp(-kZ * kW * t) * (std::cos(wd * t) + kZ / root * std::sin(wd * t));
  };
  const auto r = sample(f, 3.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.setpoint = 1.0, .final_value = 1.0});
  const double overshoot = 100.0 * std::exp(-kZ * pi / root);
  // The peak is a sample: within dt/2 of pi / wd, and y differs from the true peak by at most
  // |y''| (dt/2)^2 / 2 with |y''| <= w^2 (1 + overshoot).
  EXPECT_NEAR(m.peak_time_s, pi / wd, 0.5 * kDt);
  EXPECT_NEAR(m.overshoot_pct, overshoot, 100.0 * kW * kW * 2.0 * 0.125 * kDt * kDt);
  EXPECT_NEAR(m.peak, 1.0 + overshoot / 100.0, kW * kW * 2.0 * 0.125 * kDt * kDt);
  ASSERT_TRUE(m.rise_time_s && m.settling_time_2pct_s && m.settling_time_5pct_s);
  EXPECT_NEAR(*m.rise_time_s, first_time_at(f, 0.9) - first_time_at(f, 0.1), 1e-6);
  EXPECT_NEAR(*m.settling_time_2pct_s, last_exit(f, 0.02, 3.0), 1e-6);
  EXPECT_NEAR(*m.settling_time_5pct_s, last_exit(f, 0.05, 3.0), 1e-6);
  // The settling time is the LAST exit: after a peak, not the first entry into the band.
  EXPECT_GT(*m.settling_time_5pct_s, first_time_at(f, 0.95) + 0.1);
}

TEST(StepMetrics, OvershootIsRelativeToTheFinalValueAndSteadyStateErrorToTheSetpoint) {
  // A loop settling at 0.8 for a setpoint of 1 with peak 1.0: overshoot (1.0 - 0.8) / 0.8 = 25 %.
  Record r;
  for (int k = 0; k <= 10; ++k) r.t.push_back(0.1 * k);
  r.y = {0.0, 0.5, 1.0, 0.9, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8};
  const StepMetrics m = step_metrics(r.t, r.y, {.setpoint = 1.0, .final_value = std::nullopt});
  EXPECT_DOUBLE_EQ(m.final_value, 0.8);
  EXPECT_NEAR(m.overshoot_pct, 25.0, 1e-12);
  EXPECT_NEAR(m.steady_state_error, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(m.peak_time_s, 0.2);
  // 2 % band is |y - 0.8| <= 0.016: last outside sample is y = 0.9 at 0.3 s, re-entry when
  // the line from 0.9 to 0.8 reaches 0.816: 0.3 + 0.1 * 0.084 / 0.1 = 0.384 s.
  ASSERT_TRUE(m.settling_time_2pct_s);
  EXPECT_NEAR(*m.settling_time_2pct_s, 0.384, 1e-12);
}

TEST(StepMetrics, NegativeStepsGiveTheSameTimesAsPositiveOnes) {
  constexpr double kTau = 0.05;
  const auto up = sample([&](double t) { return 1.0 - std::exp(-t / kTau); }, 1.0);
  const auto down = sample([&](double t) { return -(1.0 - std::exp(-t / kTau)); }, 1.0);
  const StepMetrics mu = step_metrics(up.t, up.y);
  const StepMetrics md =
      step_metrics(down.t, down.y, {.setpoint = -1.0, .final_value = std::nullopt});
  EXPECT_DOUBLE_EQ(*md.rise_time_s, *mu.rise_time_s);
  EXPECT_DOUBLE_EQ(*md.settling_time_2pct_s, *mu.settling_time_2pct_s);
}

TEST(StepMetrics, ARecordEndingOutsideTheBandHasNoSettlingTime) {
  // Undamped oscillation never settles.
  const auto r = sample([](double t) { return 1.0 - std::cos(20.0 * t); }, 1.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.setpoint = 1.0, .final_value = 1.0});
  EXPECT_FALSE(m.settling_time_2pct_s.has_value());
  EXPECT_FALSE(m.settling_time_5pct_s.has_value());
}

TEST(StepMetrics, RejectsMalformedRecords) {
  const std::vector<double> t = {0.0, 0.1, 0.2};
  const std::vector<double> y = {0.0, 0.5, 1.0};
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(step_metrics(std::vector<double>{0.0}, std::vector<double>{1.0}),
               std::invalid_argument);
  EXPECT_THROW(step_metrics(std::vector<double>{0.0, 0.2, 0.1}, y), std::invalid_argument);
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, std::nan(""), 1.0}), std::invalid_argument);
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, 0.5, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::metrics
