// The tuners with an integral term (fopid, pid) re-checked on the EXACT loop
// L(jw) = C(jw) G(jw) from the contract headers (complex arg and abs, a central difference for
// the phase slope), against the closed form of the integer pid's phase constraint, and against
// tune_fopd (law-of-sines closed form) in the limit of a vanishing integral.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/analysis/tuning.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;
using test::Cx;

using test::exact_l;
using test::log_slope_fd;

// arg L + pi - pm as an angle difference (0 when the phase margin is met).
double margin_error(const Cx& l, double pm_deg) {
  return std::arg(l * std::exp(Cx(0.0, pi - pm_deg * pi / 180.0)));
}

struct Spec {
  double w;
  double pm_deg;
  double ratio;
  double lambda;
};

// The paper plant (wh = 20.9 rad/s): crossovers below and at the resonance, integral corners a
// decade and a half-decade below, integer and fractional integral orders.
const std::vector<Spec> kSpecs = {{15.0, 60.0, 10.0, 1.0},
                                  {20.0, 45.0, 10.0, 1.0},
                                  {20.0, 45.0, 5.0, 0.8},
                                  {20.0, 60.0, 10.0, 1.2},
                                  {30.0, 45.0, 10.0, 0.9}};

TEST(TuneFopid, MeetsTheThreeConstraintsAndTheIntegralCornerOnTheExactLoop) {
  const auto p = test::paper_plant();
  for (const auto& s : kSpecs) {
    SCOPED_TRACE("w=" + std::to_string(s.w) + " pm=" + std::to_string(s.pm_deg) +
                 " ratio=" + std::to_string(s.ratio) + " lambda=" + std::to_string(s.lambda));
    const TuningResult t = tune_fopid(p, s.w, s.pm_deg, {s.ratio, s.lambda});
    ASSERT_TRUE(t.feasible) << t.reason;
    EXPECT_EQ(t.gains.type, ControllerType::kFoPid);
    EXPECT_EQ(t.gains.lambda, s.lambda);
    // The integral's corner: |Ki (j w_i)^-lambda| = 1 at w_i = w / ratio.
    const double wi = s.w / s.ratio;
    EXPECT_NEAR(t.gains.ki * std::pow(wi, -s.lambda), 1.0, 1e-12);
    const Cx l = exact_l(p, t.gains, s.w);
    EXPECT_NEAR(std::abs(l), 1.0, 1e-6);
    EXPECT_NEAR(margin_error(l, s.pm_deg), 0.0, 1e-6);
    EXPECT_NEAR(log_slope_fd(p, t.gains, s.w), 0.0, 1e-6);
    EXPECT_TRUE(t.closed_loop_stable);
    EXPECT_NEAR(t.phase_margin_deg, s.pm_deg, 1e-6);
  }
}

// With the corner far below the crossover the integral vanishes at w_cg (|Ki (jw)^-1| = 1e-9),
// so the solution tends to tune_fopd's, which solves its constraints by the law of sines.
TEST(TuneFopid, TendsToTheFopdTuningAsTheIntegralCornerRecedes) {
  const auto p = test::paper_plant();
  const TuningResult fo = tune_fopd(p, 20.0, 45.0);
  const TuningResult fi = tune_fopid(p, 20.0, 45.0, {1e9, 1.0});
  ASSERT_TRUE(fo.feasible && fi.feasible);
  EXPECT_NEAR(fi.gains.kp, fo.gains.kp, 1e-6 * fo.gains.kp);
  EXPECT_NEAR(fi.gains.kd, fo.gains.kd, 1e-6 * fo.gains.kd);
  EXPECT_NEAR(fi.gains.mu, fo.gains.mu, 1e-6);
}

// Integer pid, Tf = 0: C(jw)/Kp = 1 + j (Kd w - Ki / w), so the phase constraint
// atan(Kd w - Ki/w) = phi gives Kd = (tan phi + Ki / w) / w, with phi = pm - 90 deg + theta_p,
// theta_p = atan2(2 zeta x, 1 - x^2); and |L| = 1 gives Kp = 1 / (sqrt(1 + tan^2 phi) |G(jw)|),
// |G(jw)| = Kv / (w sqrt((1 - x^2)^2 + (2 zeta x)^2)).
TEST(TunePid, MatchesTheClosedFormOfTheIntegerPhaseConstraint) {
  const auto p = test::paper_plant();
  // Crossovers where the required lead phi is in (0, 90 deg): 7, 31 and 64 deg.
  for (const double w : {10.0, 15.0, 20.0}) {
    const double pm = 70.0, ratio = 8.0;
    const double x = w / p.omega_h;
    const double theta = std::atan2(2.0 * p.zeta_h * x, 1.0 - x * x);
    const double phi = pm * pi / 180.0 - pi / 2 + theta;
    const double ki = w / ratio;
    const double kd = (std::tan(phi) + ki / w) / w;
    const double g = p.velocity_gain / (w * std::hypot(1.0 - x * x, 2.0 * p.zeta_h * x));
    const double kp = 1.0 / (std::sqrt(1.0 + std::tan(phi) * std::tan(phi)) * g);
    const TuningResult t = tune_pid(p, w, pm, {ratio, 1.0});
    ASSERT_TRUE(t.feasible) << t.reason;
    EXPECT_EQ(t.gains.type, ControllerType::kPid);
    EXPECT_NEAR(t.gains.ki, ki, 1e-14 * ki);
    EXPECT_NEAR(t.gains.kd, kd, 1e-12 * kd);
    EXPECT_NEAR(t.gains.kp, kp, 1e-12 * kp);
    const Cx l = exact_l(p, t.gains, w);
    EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
    EXPECT_NEAR(margin_error(l, pm), 0.0, 1e-9);
  }
}

TEST(TunePid, WithADerivativeFilterStillMeetsMarginAndCrossover) {
  const auto p = test::paper_plant();
  const TuningResult t = tune_pid(p, 20.0, 45.0, {10.0, 1.0}, {.derivative_filter_s = 0.005});
  ASSERT_TRUE(t.feasible) << t.reason;
  const Cx l = exact_l(p, t.gains, 20.0);
  EXPECT_NEAR(std::abs(l), 1.0, 1e-9);
  EXPECT_NEAR(margin_error(l, 45.0), 0.0, 1e-9);
}

TEST(TuneIntegral, RefusesABadIntegralSpecNamingIt) {
  const auto p = test::paper_plant();
  const auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] {
              tune_fopid(p, 20.0, 45.0, {1.0, 1.0});
            }).find("corner ratio"),
            std::string::npos);
  EXPECT_NE(message([&] {
              tune_fopid(p, 20.0, 45.0, {std::nan(""), 1.0});
            }).find("corner ratio"),
            std::string::npos);
  EXPECT_NE(message([&] {
              tune_fopid(p, 20.0, 45.0, {10.0, 2.0});
            }).find("lambda"),
            std::string::npos);
  EXPECT_NE(message([&] {
              tune_pid(p, 20.0, 45.0, {10.0, 0.5});
            }).find("use fopid"),
            std::string::npos);
  EXPECT_NE(message([&] {
              tune_pid(p, -1.0, 45.0, {10.0, 1.0});
            }).find("crossover"),
            std::string::npos);
}

// Too much lead for an integer pid: the plant's phase at 3 wh is near -270 deg, so a 60 deg margin
// needs about 150 deg of lead, more than the 90 deg a pid's derivative can give.
TEST(TuneIntegral, ReportsAnInfeasibleSpecWithTheReason) {
  const auto p = test::paper_plant();
  const TuningResult t = tune_pid(p, 3.0 * p.omega_h, 60.0, {10.0, 1.0});
  EXPECT_FALSE(t.feasible);
  EXPECT_NE(t.reason.find("too much lead"), std::string::npos) << t.reason;
}

}  // namespace
}  // namespace bolter::analysis
