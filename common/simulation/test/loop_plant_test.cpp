// The loop's plant (common/plant's exact ZOH discretization) against the closed-form response of
// eq. 1 to a constant input (for a held constant input, the zero-order-hold discretization is exact
// at the sample instants).
#include "bolter/plant/discrete_linear_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace bolter::simulation {
namespace {

// Eq. 1 as printed ("paper" preset): Kv = 45.1, wh^2 = 436.81, 2 zeta / wh = 0.04.
plant::LinearPlant paper_plant() {
  return plant::LinearPlant::from_coefficients(45.1, 1.0 / 436.81, 0.04);
}

// y(t) for u held from rest, from G(s) u / s = Kv u wh^2 / (s^2 (s^2 + 2 z wh s + wh^2)):
// partial fractions give Kv u [1/s^2 - (2z/wh)/s + ((2z/wh) s + 4z^2 - 1) / (s^2 + 2 z wh s +
// wh^2)], so y = Kv u [t - 2z/wh + e^{-z wh t} ((2z/wh) cos(wd t) + (2z^2 - 1)/wd sin(wd t))], wd =
// wh sqrt(1 - z^2). (y(0) = 0, dy/dt(0) = 0 check the constants.)
double held_input_response(const plant::LinearPlant& p, double u, double t) {
  const double z = p.zeta_h;
  const double wh = p.omega_h;
  const double wd = wh * std::sqrt(1.0 - z * z);
  return p.velocity_gain * u *
         (t - 2.0 * z / wh +
          std::exp(-z * wh * t) *
              (2.0 * z / wh * std::cos(wd * t) + (2.0 * z * z - 1.0) / wd * std::sin(wd * t)));
}

TEST(LoopPlant, HeldInputMatchesClosedFormAtSampleInstants) {
  constexpr double kTs = 1e-3;
  constexpr double kU = 0.01;
  constexpr int kTicks = 2000;
  const auto p = paper_plant();
  plant::DiscreteLinearPlant zoh(p, kTs);
  zoh.reset(0.0);
  double worst = 0.0;
  for (int k = 1; k <= kTicks; ++k) {
    zoh.step(kU);
    worst = std::max(worst, std::fabs(zoh.position() - held_input_response(p, kU, k * kTs)));
  }
  // y reaches Kv u t ~ 0.9 m at t = 2 s; double-precision matrix exponential and 2000 products
  // of a 3x3 matrix lose a few ulps per step: 1e-12 m is ample and far below any loop effect.
  EXPECT_LT(worst, 1e-12);
}

TEST(LoopPlant, ZeroInputStaysAtRest) {
  plant::DiscreteLinearPlant zoh(paper_plant(), 1e-3);
  constexpr double kY0 = 0.37;
  zoh.reset(kY0);
  for (int k = 0; k < 1000; ++k) zoh.step(0.0);
  // An integrator at rest with no input stays where it is: Ad's first column is (1, 0, 0) in
  // exact arithmetic, so only rounding of the matrix exponential can move it (a few ulps a step).
  EXPECT_NEAR(zoh.position(), kY0, 1e-12);
}

TEST(LoopPlant, RejectsInvalidParameters) {
  auto p = paper_plant();
  EXPECT_THROW(plant::DiscreteLinearPlant(p, 0.0), std::invalid_argument);
  EXPECT_THROW(plant::DiscreteLinearPlant(p, std::nan("")), std::invalid_argument);
  p.zeta_h = -0.1;
  EXPECT_THROW(plant::DiscreteLinearPlant(p, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::simulation
