// The ZOH discretisation against the analytic step response and a fine RK4 integration.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bp = bolter::plant;

namespace {

constexpr double kTs = 1e-3;

// x(t) for a unit step of G = Kv w^2 / (s^2 (s^2 + 2 z w s + w^2)) (as X(s)); partial fractions
//   X = Kv [1/s^2 - (2z/w)/s + ((2z/w)(s + z w) + (2z^2 - 1)) / ((s + z w)^2 + wd^2)]
//   x(t) = Kv [t - 2z/w + e^{-z w t} ((2z/w) cos(wd t) + (2z^2 - 1)/wd sin(wd t))],
// wd = w sqrt(1 - z^2) (checked: x(0) = 0, x'(0) = x''(0) = 0).
double analytic_step(const bp::LinearPlant& p, double t) {
  const double w = p.omega_h, z = p.zeta_h, wd = w * std::sqrt(1.0 - z * z);
  return p.velocity_gain * (t - 2.0 * z / w +
                            std::exp(-z * w * t) * ((2.0 * z / w) * std::cos(wd * t) +
                                                    (2.0 * z * z - 1.0) / wd * std::sin(wd * t)));
}

std::array<double, 3> rhs(const bp::LinearPlant& p, const std::array<double, 3>& z, double u) {
  const double w = p.omega_h;
  return {z[1], z[2], w * w * (p.velocity_gain * u - z[1]) - 2.0 * p.zeta_h * w * z[2]};
}

}  // namespace

TEST(DiscreteLinearPlant, StepResponseEqualsTheAnalyticSolutionAtTheSamples) {
  // A ZOH step is an exact step, so the samples equal x(kT) up to rounding.
  for (const bp::LinearPlant& p : {bp::paper_plant(), bp::table1_plant()}) {
    bp::DiscreteLinearPlant d(p, kTs);
    for (int k = 1; k <= 3000; ++k) {
      const double x = d.step(1.0);
      EXPECT_NEAR(x, analytic_step(p, k * kTs), 1e-10 * p.velocity_gain * (1.0 + k * kTs)) << k;
    }
    EXPECT_NEAR(d.velocity(), p.velocity_gain, 1e-6 * p.velocity_gain);  // ramp slope Kv
  }
}

TEST(DiscreteLinearPlant, MatchesFineRk4ForAPiecewiseConstantInput) {
  // RK4 with 200 substeps per sample: local error ~ (w h)^5 / 120, w h = 66 * 5e-6 -> 1e-23 per
  // substep; the comparison is limited by rounding.
  const bp::LinearPlant p = bp::table1_plant();
  bp::DiscreteLinearPlant d(p, kTs);
  std::array<double, 3> z{0.0, 0.0, 0.0};
  constexpr int kSub = 200;
  const double h = kTs / kSub;
  for (int k = 0; k < 2000; ++k) {
    const double u = std::sin(0.01 * k) + (k % 300 < 150 ? 0.5 : -0.5);
    for (int i = 0; i < kSub; ++i) {
      const auto k1 = rhs(p, z, u);
      std::array<double, 3> t{};
      for (int j = 0; j < 3; ++j) t[j] = z[j] + 0.5 * h * k1[j];
      const auto k2 = rhs(p, t, u);
      for (int j = 0; j < 3; ++j) t[j] = z[j] + 0.5 * h * k2[j];
      const auto k3 = rhs(p, t, u);
      for (int j = 0; j < 3; ++j) t[j] = z[j] + h * k3[j];
      const auto k4 = rhs(p, t, u);
      for (int j = 0; j < 3; ++j) z[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    }
    d.step(u);
    EXPECT_NEAR(d.position(), z[0], 1e-9 * (1.0 + std::abs(z[0]))) << k;
    EXPECT_NEAR(d.velocity(), z[1], 1e-8 * (1.0 + std::abs(z[1]))) << k;
  }
}

TEST(DiscreteLinearPlant, TwoStepsEqualOneStepOfTwiceTheSampleTime) {
  // exp(M 2T) = exp(M T)^2 with u held: an independent check of the matrix exponential.
  const bp::LinearPlant p = bp::paper_plant();
  bp::DiscreteLinearPlant one(p, kTs), two(p, 2.0 * kTs);
  for (int k = 0; k < 500; ++k) {
    const double u = std::cos(0.05 * k);
    one.step(u);
    one.step(u);
    two.step(u);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(one.state()[j], two.state()[j], 1e-10 * (1.0 + std::abs(two.state()[j])));
    }
  }
}

TEST(DiscreteLinearPlant, RejectsBadInput) {
  EXPECT_THROW(bp::DiscreteLinearPlant(bp::paper_plant(), 0.0), std::invalid_argument);
  EXPECT_THROW(bp::DiscreteLinearPlant(bp::paper_plant(), std::nan("")), std::invalid_argument);
  bp::LinearPlant bad = bp::paper_plant();
  bad.zeta_h = -0.1;
  try {
    bp::DiscreteLinearPlant d(bad, kTs);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zeta_h"), std::string::npos);
  }
}
