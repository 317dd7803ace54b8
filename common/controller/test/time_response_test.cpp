// Open-loop time responses of the integer laws against hand-derived sequences, output limits and
// anti-windup.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;

namespace {

constexpr double kTs = 1e-3;

bc::DiscreteController make(const bc::ControllerParams& p) {
  bc::DiscreteController c;
  EXPECT_TRUE(c.configure(p).ok());
  c.reset();  // from rest: e_{-1} = 0, all states zero
  return c;
}

}  // namespace

TEST(ControllerTimeResponse, UnfilteredBackwardEulerPdStep) {
  // e_k = 1 for k >= 0, e_{-1} = 0:  D_k = (e_k - e_{k-1})/T  ->  u_0 = Kp (1 + Kd/T), u_k = Kp.
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPd;
  p.gains.kp = 32.0;
  p.gains.kd = 0.189;
  auto c = make(p);
  EXPECT_NEAR(c.update(1.0, 0.0), 32.0 * (1.0 + 0.189 / kTs), 1e-9);
  for (int k = 1; k < 10; ++k) EXPECT_NEAR(c.update(1.0, 0.0), 32.0, 1e-12);
}

TEST(ControllerTimeResponse, FilteredBackwardEulerPdStepDecaysGeometrically) {
  // D_k = a D_{k-1} + (e_k - e_{k-1})/(Tf + T), a = Tf/(Tf + T):  D_k = a^k / (Tf + T),
  // u_k = Kp (1 + Kd a^k / (Tf + T)) -- the sampled continuous Kp(1 + Kd/Tf e^{-t/Tf}) with
  // e^{-T/Tf} replaced by 1/(1 + T/Tf).
  constexpr double kKp = 5.0, kKd = 0.1, kTf = 0.004;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPd;
  p.gains.kp = kKp;
  p.gains.kd = kKd;
  p.gains.derivative_filter_s = kTf;
  auto c = make(p);
  const double a = kTf / (kTf + kTs);
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(c.update(2.0, 1.0), kKp * (1.0 + kKd * std::pow(a, k) / (kTf + kTs)), 1e-9) << k;
  }
}

TEST(ControllerTimeResponse, TustinFilteredPdStepAlternatesAtTheBilinearPole) {
  // D_k = a D_{k-1} + b (e_k - e_{k-1}), a = (Tf c - 1)/(Tf c + 1), b = c/(1 + Tf c), c = 2/T:
  // D_k = b a^k.  With Tf = T/4 the pole a = -1/3 is negative: the output alternates in sign.
  constexpr double kKp = 2.0, kKd = 0.01, kTf = kTs / 4.0;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPd;
  p.gains.kp = kKp;
  p.gains.kd = kKd;
  p.gains.derivative_filter_s = kTf;
  p.derivative = bc::DerivativeDiscretization::kTustin;
  auto c = make(p);
  const double cc = 2.0 / kTs;
  const double a = (kTf * cc - 1.0) / (kTf * cc + 1.0);
  const double b = cc / (1.0 + kTf * cc);
  EXPECT_NEAR(a, -1.0 / 3.0, 1e-15);
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR(c.update(1.0, 0.0), kKp * (1.0 + kKd * b * std::pow(a, k)), 1e-9) << k;
  }
}

TEST(ControllerTimeResponse, PidStepRampsWithTheTrapezoidalIntegral) {
  // I_k = I_{k-1} + Kp Ki T/2 (e_k + e_{k-1}) with e_{-1} = 0, e_k = 1: I_k = Kp Ki T (k + 1/2).
  // Unfiltered backward-Euler derivative: Kp Kd / T at k = 0 only.
  constexpr double kKp = 4.0, kKi = 10.0, kKd = 0.02;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = kKp;
  p.gains.ki = kKi;
  p.gains.kd = kKd;
  auto c = make(p);
  for (int k = 0; k < 100; ++k) {
    const double expected = kKp + kKp * kKi * kTs * (k + 0.5) + (k == 0 ? kKp * kKd / kTs : 0.0);
    EXPECT_NEAR(c.update(1.0, 0.0), expected, 1e-9) << k;
  }
}

TEST(ControllerTimeResponse, OutputIsClampedAndSaturationReported) {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPd;
  p.gains.kp = 10.0;
  p.output_min = -0.5;
  p.output_max = 0.5;
  auto c = make(p);
  EXPECT_EQ(c.update(1.0, 0.0), 0.5);
  EXPECT_TRUE(c.status().saturated_high);
  EXPECT_DOUBLE_EQ(c.status().unsaturated_output, 10.0);
  EXPECT_EQ(c.update(-1.0, 0.0), -0.5);
  EXPECT_TRUE(c.status().saturated_low);
  EXPECT_NEAR(c.update(0.01, 0.0), 0.1, 1e-12);
  EXPECT_FALSE(c.status().saturated());
  EXPECT_EQ(c.status().saturated_samples, 2u);
}

TEST(ControllerTimeResponse, NonFiniteInputsHoldTheLastOutput) {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = 1.0;
  p.gains.ki = 1.0;
  auto c = make(p);
  const double u = c.update(1.0, 0.0);
  EXPECT_EQ(c.update(std::nan(""), 0.0), u);
  EXPECT_TRUE(c.status().input_invalid);
  EXPECT_EQ(c.update(1.0, std::numeric_limits<double>::infinity()), u);
  const double next = c.update(1.0, 0.0);
  EXPECT_FALSE(c.status().input_invalid);
  EXPECT_NEAR(next - u, 1.0 * 1.0 * kTs, 1e-12);  // one trapezoid step of e = 1
}

TEST(ControllerTimeResponse, ClampingStopsTheIntegratorAtTheLimit) {
  // PI, constant e: an increment Kp Ki T e is refused when it would take v = Kp e + I above
  // u_max, so I stays below u_max - Kp e and the output settles within one increment under the
  // limit. Without anti-windup I_k = Kp Ki T e (k + 1/2) grows without bound.
  constexpr double kKp = 1.0, kKi = 10.0, kE = 0.5, kUmax = 1.0;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = kKp;
  p.gains.ki = kKi;
  p.output_min = -kUmax;
  p.output_max = kUmax;
  p.anti_windup = bc::AntiWindup::kClamping;
  auto c = make(p);
  p.anti_windup = bc::AntiWindup::kNone;
  auto free = make(p);
  const double bound = kUmax - kKp * kE;
  const double increment = kKp * kKi * kTs * kE;
  for (int k = 0; k < 5000; ++k) {
    EXPECT_LE(c.update(kE, 0.0), kUmax);
    (void)free.update(kE, 0.0);
    EXPECT_LE(c.integrator(), bound) << k;
  }
  EXPECT_NEAR(c.last_output(), kUmax, increment);
  EXPECT_GT(free.integrator(), 20.0 * bound);  // 5000 steps * 5e-3 = 25
  // Recovery: the error reverses, and the clamped controller leaves saturation at once while the
  // wound-up one stays saturated for I / (Kp Ki T e) ~ 5000 samples.
  EXPECT_LT(c.update(-kE, 0.0), kUmax);
  EXPECT_EQ(free.update(-kE, 0.0), kUmax);
}

TEST(ControllerTimeResponse, BackCalculationSettlesAtTheTrackingEquilibrium) {
  // I += Kp Ki T e + (T/Tt)(u - v). Saturated at u_max with constant e, the increments balance
  // when v - u_max = Tt Kp Ki e, i.e. I* = u_max + Tt Kp Ki e - Kp e (a geometric approach with
  // ratio 1 - T/Tt, so it never overshoots).
  constexpr double kKp = 1.0, kKi = 10.0, kE = 0.5, kUmax = 1.0, kTt = 0.05;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = kKp;
  p.gains.ki = kKi;
  p.output_min = -kUmax;
  p.output_max = kUmax;
  p.anti_windup = bc::AntiWindup::kBackCalculation;
  p.tracking_time_s = kTt;
  auto c = make(p);
  const double equilibrium = kUmax + kTt * kKp * kKi * kE - kKp * kE;
  for (int k = 0; k < 3000; ++k) {
    (void)c.update(kE, 0.0);
    EXPECT_LE(c.integrator(), equilibrium + 1e-9) << k;
  }
  EXPECT_NEAR(c.integrator(), equilibrium, 1e-9);
}
