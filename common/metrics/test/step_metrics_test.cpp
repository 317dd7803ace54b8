// Step metrics on analytic signals whose figures have closed forms or are found here by
// bisection on the analytic function itself (not on the samples the library sees), and on
// short hand-made records whose figures are worked out in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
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
  const StepMetrics m = step_metrics(r.t, r.y, {.target = 1.0, .start = 0.0});
  ASSERT_TRUE(m.rise_time_s && m.settling_time_2pct_s && m.settling_time_5pct_s);
  // Linear interpolation between samples: error <= dt^2 / 8 * |y''| / |y'| = dt^2 / (8 tau).
  constexpr double kTol = kDt * kDt / (8.0 * kTau) * 2.0;
  EXPECT_NEAR(*m.rise_time_s, kTau * std::log(9.0), kTol);
  EXPECT_NEAR(*m.settling_time_2pct_s, kTau * std::log(50.0), kTol);
  EXPECT_NEAR(*m.settling_time_5pct_s, kTau * std::log(20.0), kTol);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  // The record ends at t = 20 tau: target - y = e^{-20}.
  EXPECT_NEAR(m.steady_state_error, std::exp(-20.0), 1e-15);
  // Any band by the same rule: 10 % -> tau ln 10.
  const auto t10pct = settling_time(r.t, r.y, {.target = 1.0, .start = 0.0}, 0.10);
  ASSERT_TRUE(t10pct);
  EXPECT_NEAR(*t10pct, kTau * std::log(10.0), kTol);
}

TEST(StepMetrics, UnderdampedSecondOrderHasTheClosedFormOvershootAndSettlesInsideItsEnvelope) {
  // y = 1 - e^{-s t} (cos wd t + z / r sin wd t) = 1 - e^{-s t} sin(wd t + phi) / r with
  // s = z w, r = sqrt(1 - z^2), wd = w r, phi = acos z. y' = 0 where sin wd t = 0: the extrema
  // are at t_k = k pi / wd with |y(t_k) - 1| = e^{-s t_k} (sin(k pi + phi) = +-r), so the first
  // peak is 1 + exp(-z pi / r) at pi / wd.
  constexpr double kW = 10.0;
  constexpr double kZ = 0.3;
  const double root = std::sqrt(1.0 - kZ * kZ);
  const double wd = kW * root;
  const double sigma = kZ * kW;
  const double phi = std::acos(kZ);
  auto f = [&](double t) {
    return 1.0 - std::exp(-sigma * t) * (std::cos(wd * t) + kZ / root * std::sin(wd * t));
  };
  const auto r = sample(f, 3.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.target = 1.0, .start = 0.0});
  const double overshoot = 100.0 * std::exp(-kZ * pi / root);  // 37.23 % for z = 0.3
  // The peak is a sample: within dt/2 of pi / wd, and y differs from the true peak by at most
  // |y''| (dt/2)^2 / 2 with |y''| <= w^2 (1 + overshoot).
  EXPECT_NEAR(m.peak_time_s, pi / wd, 0.5 * kDt);
  EXPECT_NEAR(m.overshoot_pct, overshoot, 100.0 * kW * kW * 2.0 * 0.125 * kDt * kDt);
  EXPECT_NEAR(m.peak, 1.0 + overshoot / 100.0, kW * kW * 2.0 * 0.125 * kDt * kDt);
  ASSERT_TRUE(m.rise_time_s && m.settling_time_2pct_s && m.settling_time_5pct_s);
  EXPECT_NEAR(*m.rise_time_s, first_time_at(f, 0.9) - first_time_at(f, 0.1), 1e-6);
  // 2 % settling from the envelope: |y - 1| <= e^{-s t} / r, which is 0.02 at
  // T = ln(1 / (0.02 r)) / s = 1.3197 s, so the last exit is before T. The extrema reach
  // e^{-s t_k}: the last one above 0.02 is k* = floor(ln 50 wd / (s pi)) = floor(3.96) = 3, so
  // the last exit lies after t_3 = 3 pi / wd = 0.988 s and before y next crosses 1, at
  // wd t + phi = 4 pi: t = 1.185 s. Exactly: the last root of |f - 1| = 0.02, by bisection.
  const int k_last = static_cast<int>(std::floor(std::log(50.0) * wd / (sigma * pi)));
  ASSERT_EQ(k_last, 3);
  EXPECT_LT(*m.settling_time_2pct_s, std::log(1.0 / (0.02 * root)) / sigma);
  EXPECT_GT(*m.settling_time_2pct_s, k_last * pi / wd);
  EXPECT_LT(*m.settling_time_2pct_s, ((k_last + 1) * pi - phi) / wd);
  EXPECT_NEAR(*m.settling_time_2pct_s, last_exit(f, 0.02, 3.0), 1e-6);
  EXPECT_NEAR(*m.settling_time_5pct_s, last_exit(f, 0.05, 3.0), 1e-6);
  // The settling time is the LAST exit: after a peak, not the first entry into the band.
  EXPECT_GT(*m.settling_time_5pct_s, first_time_at(f, 0.95) + 0.1);
}

TEST(StepMetrics, ADownwardStepHasTheSameFiguresAsTheMirroredUpwardOne) {
  // From 0.3 down to -0.1 (S = -0.4) along a first-order lag: the closed forms of the upward
  // test, and steady-state error target - y = -0.1 - (-0.1 + 0.4 e^{-20}) = -0.4 e^{-20}.
  constexpr double kTau = 0.05;
  const auto r = sample([&](double t) { return 0.3 - 0.4 * (1.0 - std::exp(-t / kTau)); }, 1.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.target = -0.1, .start = 0.3});
  ASSERT_TRUE(m.rise_time_s && m.settling_time_2pct_s);
  constexpr double kTol = kDt * kDt / (8.0 * kTau) * 2.0;
  EXPECT_NEAR(*m.rise_time_s, kTau * std::log(9.0), kTol);
  EXPECT_NEAR(*m.settling_time_2pct_s, kTau * std::log(50.0), kTol);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  EXPECT_NEAR(m.steady_state_error, -0.4 * std::exp(-20.0), 1e-15);
  // Past the target downwards is overshoot: 1 -> 0 through -0.1 is 10 % of the step. Band
  // |y| <= 0.02: the last sample outside is -0.1 at 0.2 s, the line to 0.0 at 0.3 s meets
  // -0.02 at 0.2 + 0.1 * 0.08 / 0.1 = 0.28 s.
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const StepMetrics d = step_metrics(t, std::vector<double>{1.0, 0.2, -0.1, 0.0},
                                     {.target = 0.0, .start = std::nullopt});
  EXPECT_NEAR(d.overshoot_pct, 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.peak, -0.1);
  ASSERT_TRUE(d.settling_time_2pct_s);
  EXPECT_NEAR(*d.settling_time_2pct_s, 0.28, 1e-12);
}

TEST(StepMetrics, FiguresAreRelativeToTheTargetNotToWhereTheRecordEnds) {
  // A loop that stops at 0.97 for a target of 1, after a peak at 1.0: the peak does not pass
  // the target (overshoot 0), 0.97 is outside the 2 % band (|0.97 - 1| = 0.03 > 0.02) but
  // inside the 5 % band, whose last exit is where the line 0.9 (0.3 s) -> 0.97 (0.4 s) meets
  // 0.95: 0.3 + 0.1 * 0.05 / 0.07 s. Steady-state error 1 - 0.97 = 0.03.
  std::vector<double> t;
  for (int k = 0; k <= 10; ++k) t.push_back(0.1 * k);
  const std::vector<double> y = {0.0, 0.5, 1.0, 0.9, 0.97, 0.97, 0.97, 0.97, 0.97, 0.97, 0.97};
  const StepMetrics m = step_metrics(t, y, {.target = 1.0, .start = std::nullopt});
  EXPECT_DOUBLE_EQ(m.start, 0.0);
  EXPECT_DOUBLE_EQ(m.final_value, 0.97);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  EXPECT_DOUBLE_EQ(m.peak_time_s, 0.2);
  EXPECT_FALSE(m.settling_time_2pct_s.has_value());
  ASSERT_TRUE(m.settling_time_5pct_s);
  EXPECT_NEAR(*m.settling_time_5pct_s, 0.3 + 0.1 * 0.05 / 0.07, 1e-12);
  EXPECT_NEAR(m.steady_state_error, 0.03, 1e-15);
  // An explicit start sets the step size: from -1, S = 2, so peak 1.2 is 0.2 / 2 = 10 %.
  const std::vector<double> y2 = {0.0, 0.5, 1.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  EXPECT_NEAR(step_metrics(t, y2, {.target = 1.0, .start = -1.0}).overshoot_pct, 10.0, 1e-12);
  // Times run from the first sample, the instant of the step: shifting the record's clock
  // changes nothing.
  std::vector<double> late = t;
  for (auto& tk : late) tk += 5.0;
  const StepMetrics ml = step_metrics(late, y, {.target = 1.0, .start = std::nullopt});
  EXPECT_NEAR(ml.peak_time_s, 0.2, 1e-12);
  EXPECT_NEAR(*ml.settling_time_5pct_s, *m.settling_time_5pct_s, 1e-12);
}

TEST(StepMetrics, AResponseThatNeverSettlesHasNoSettlingTime) {
  // Undamped oscillation 1 - cos 20 t: |y - 1| = |cos 20 t| returns to 1 every pi/20 s, and the
  // record ends at t = 1 s with |cos 20| = 0.41, outside both bands.
  const auto r = sample([](double t) { return 1.0 - std::cos(20.0 * t); }, 1.0);
  const StepMetrics m = step_metrics(r.t, r.y, {.target = 1.0, .start = 0.0});
  EXPECT_FALSE(m.settling_time_2pct_s.has_value());
  EXPECT_FALSE(m.settling_time_5pct_s.has_value());
  EXPECT_NEAR(m.overshoot_pct, 100.0, 1e-6);  // peak 2 at t = pi / 20
  // A lag that stops at 80 % of the step never reaches 90 %: no rise time either.
  const auto slow = sample([](double t) { return 0.8 * (1.0 - std::exp(-t / 0.05)); }, 1.0);
  const StepMetrics ms = step_metrics(slow.t, slow.y, {.target = 1.0, .start = 0.0});
  EXPECT_FALSE(ms.rise_time_s.has_value());
  EXPECT_FALSE(ms.settling_time_2pct_s.has_value());
  EXPECT_NEAR(ms.steady_state_error, 0.2, 1e-8);
}

TEST(StepMetrics, AZeroStepIsRejectedNamingTheProblem) {
  // No step size to take fractions of: an error, not figures of 0/0.
  const std::vector<double> t = {0.0, 0.1, 0.2};
  const std::vector<double> y = {0.5, 0.5, 0.5};
  try {
    step_metrics(t, y, {.target = 0.5, .start = std::nullopt});
    ADD_FAILURE() << "a zero step was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zero step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, 0.5, 1.0}, {.target = 1.0, .start = 1.0}),
               std::invalid_argument);
  EXPECT_THROW(settling_time(t, y, {.target = 0.5, .start = std::nullopt}, 0.02),
               std::invalid_argument);
}

TEST(StepMetrics, RejectsMalformedRecords) {
  const std::vector<double> t = {0.0, 0.1, 0.2};
  const std::vector<double> y = {0.0, 0.5, 1.0};
  const StepReference unit{.target = 1.0, .start = std::nullopt};
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, 1.0}, unit), std::invalid_argument);
  EXPECT_THROW(step_metrics(std::vector<double>{0.0}, std::vector<double>{1.0}, unit),
               std::invalid_argument);
  EXPECT_THROW(step_metrics(std::vector<double>{0.0, 0.2, 0.1}, y, unit), std::invalid_argument);
  EXPECT_THROW(step_metrics(t, std::vector<double>{0.0, std::nan(""), 1.0}, unit),
               std::invalid_argument);
  EXPECT_THROW(step_metrics(t, y, {.target = std::nan(""), .start = std::nullopt}),
               std::invalid_argument);
  EXPECT_THROW(settling_time(t, y, unit, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::metrics
