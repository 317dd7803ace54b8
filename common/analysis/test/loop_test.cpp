// The characteristic function Q and numerator N against the contract headers' exact C(s) G(s).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "bolter/analysis/frequency_response.hpp"
#include "bolter/analysis/loop.hpp"
#include "test_support.hpp"

namespace bolter::analysis {
namespace {

using test::Cx;

std::vector<ControllerGains> all_laws() {
  ControllerGains pid = test::pd(2.0, 0.05, 0.002);
  pid.type = ControllerType::kPid;
  pid.ki = 3.0;
  ControllerGains fopid = test::fopd(2.0, 0.05, 0.7);
  fopid.type = ControllerType::kFoPid;
  fopid.ki = 3.0;
  fopid.lambda = 0.6;
  return {test::fopd(2.0, 0.05, 0.7), test::pd(2.0, 0.05), test::pd(2.0, 0.05, 0.002), pid, fopid};
}

TEST(CharacteristicFunction, NOverQEqualsTheClosedLoopOfTheContractHeaders) {
  // T = L / (1 + L) with L = C G from evaluate(); Q and N are built separately from the law's
  // algebra, so agreement at points all over the cut plane checks the clearing of poles.
  const auto p = test::paper_plant();
  const std::vector<Cx> points = {
      {1.0, 2.0}, {-3.0, 40.0}, {0.1, -0.2}, {-50.0, 5.0}, {300.0, 0.0}};
  for (const auto& g : all_laws()) {
    const auto q = characteristic_function(p, g);
    const auto n = closed_loop_numerator(p, g);
    for (const auto& s : points) {
      const Cx l = g.evaluate(s) * p.evaluate(s);
      const Cx t = l / (1.0 + l);
      EXPECT_LT(std::abs(n.evaluate(s) / q.evaluate(s) - t), 1e-12 * std::max(1.0, std::abs(t)))
          << "type " << static_cast<int>(g.type) << " s=" << s;
    }
  }
}

TEST(CharacteristicFunction, DerivativeMatchesACentralDifference) {
  const auto q = characteristic_function(test::paper_plant(), test::fopd(2.0, 0.05, 0.7));
  const Cx s(-4.0, 30.0);
  const double h = 1e-5 * std::abs(s);
  const Cx fd = (q.evaluate(s + h) - q.evaluate(s - h)) / (2.0 * h);
  EXPECT_LT(std::abs(q.derivative(s) - fd), 1e-7 * std::abs(fd));
}

TEST(CharacteristicFunction, PolarEvaluationAgreesWithThePrincipalBranchInsideTheCutPlane) {
  const auto q = characteristic_function(test::paper_plant(), test::fopd(2.0, 0.05, 0.7));
  for (double th : {-3.0, -1.0, 0.0, 2.0, 3.1}) {
    EXPECT_LT(std::abs(q.evaluate_polar(7.0, th) - q.evaluate(std::polar(7.0, th))),
              1e-12 * std::abs(q.evaluate(std::polar(7.0, th))));
  }
}

TEST(CharacteristicFunction, NoZerosBeyondTheRootRadiusBound) {
  // Beyond R the top term exceeds twice the others' sum: |Q| >= |top| / 2 > 0 everywhere there.
  const auto q = characteristic_function(test::paper_plant(), test::paper_fopd());
  const double r = q.root_radius_bound();
  for (double th = -3.1; th < 3.1; th += 0.1) {
    const double top = std::abs(q.terms().back().coefficient) * std::pow(r, q.max_exponent());
    EXPECT_GT(std::abs(q.evaluate(std::polar(r, th))), 0.49 * top);
  }
}

TEST(FrequencyResponse, PhaseIsUnwrappedContinuouslyPastMinus180) {
  // P-only loop Kp Kv / (jw (1 - x^2 + j 2 zeta x)): phase -90 - atan2(2 zeta x, 1 - x^2) falls
  // from -90 to -270 without jumps, through -180 at w = wh.
  const auto p = test::paper_plant();
  const auto resp = open_loop_response(p, test::pd(0.1, 0.0), log_space(0.1, 2000.0, 400));
  EXPECT_NEAR(resp.front().phase_deg, -90.0, 1.0);
  EXPECT_NEAR(resp.back().phase_deg, -270.0, 1.0);
  for (std::size_t i = 1; i < resp.size(); ++i) {
    EXPECT_LT(std::abs(resp[i].phase_deg - resp[i - 1].phase_deg), 5.0);
  }
  const auto at_wh = open_loop_response(p, test::pd(0.1, 0.0), {1.0, p.omega_h});
  EXPECT_NEAR(at_wh[1].phase_deg, -180.0, 1e-9);
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LoopValidation, RejectsBadPlantsAndGainsNamingTheField) {
  auto p = test::paper_plant();
  const auto g = test::paper_fopd();
  auto bad = p;
  bad.velocity_gain = std::nan("");
  EXPECT_NE(error_of([&] { characteristic_function(bad, g); }).find("Kv"), std::string::npos);
  bad = p;
  bad.omega_h = -1.0;
  EXPECT_NE(error_of([&] { characteristic_function(bad, g); }).find("wh"), std::string::npos);
  bad = p;
  bad.zeta_h = 0.0;
  EXPECT_NE(error_of([&] { characteristic_function(bad, g); }).find("zeta"), std::string::npos);
  for (double mu : {0.0, 2.0, -0.5, std::nan("")}) {
    EXPECT_NE(error_of([&] { characteristic_function(p, test::fopd(1.0, 0.1, mu)); }).find("mu"),
              std::string::npos);
  }
  EXPECT_NE(error_of([&] { characteristic_function(p, test::fopd(-1.0, 0.1, 0.5)); }).find("kp"),
            std::string::npos);
  EXPECT_NE(error_of([&] { characteristic_function(p, test::pd(1.0, 0.1, -0.01)); }).find("Tf"),
            std::string::npos);
}

}  // namespace
}  // namespace bolter::analysis
