// configure() rejects bad parameters with a message naming the field, and keeps the old design.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;

namespace {

bc::ControllerParams good_fopid() {
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kFoPid;
  p.gains.kp = 10.0;
  p.gains.ki = 1.0;
  p.gains.kd = 0.1;
  p.gains.mu = 0.5;
  p.gains.lambda = 0.8;
  p.output_min = -1.0;
  p.output_max = 1.0;
  return p;
}

void expect_rejected(const std::function<void(bc::ControllerParams&)>& mutate,
                     const std::string& field) {
  bc::ControllerParams p = good_fopid();
  mutate(p);
  bc::DiscreteController c;
  const bc::ConfigureResult r = c.configure(p);
  EXPECT_FALSE(r.ok()) << "accepted a bad " << field;
  EXPECT_NE(r.error.find(field), std::string::npos) << r.error;
  EXPECT_FALSE(c.configured());
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST(ControllerParams, AcceptsAGoodParameterSet) {
  bc::DiscreteController c;
  const bc::ConfigureResult r = c.configure(good_fopid());
  EXPECT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(c.configured());
}

TEST(ControllerParams, RejectsNonFiniteGains) {
  expect_rejected([](auto& p) { p.gains.kp = kNan; }, "gains.kp");
  expect_rejected([](auto& p) { p.gains.kp = kInf; }, "gains.kp");
  expect_rejected([](auto& p) { p.gains.kd = kNan; }, "gains.kd");
  expect_rejected([](auto& p) { p.gains.ki = -kInf; }, "gains.ki");
}

TEST(ControllerParams, RejectsFractionalOrdersOutsideZeroTwo) {
  for (double bad : {0.0, 2.0, -0.3, 2.5, kNan}) {
    expect_rejected([bad](auto& p) { p.gains.mu = bad; }, "gains.mu");
    expect_rejected([bad](auto& p) { p.gains.lambda = bad; }, "gains.lambda");
  }
}

TEST(ControllerParams, RejectsBadSampleTimeAndLimits) {
  expect_rejected([](auto& p) { p.sample_time_s = 0.0; }, "sample_time_s");
  expect_rejected([](auto& p) { p.sample_time_s = -1e-3; }, "sample_time_s");
  expect_rejected([](auto& p) { p.sample_time_s = kNan; }, "sample_time_s");
  expect_rejected([](auto& p) { p.output_min = 1.0; }, "output_min < output_max");
  expect_rejected([](auto& p) { p.output_max = kNan; }, "output_min < output_max");
}

TEST(ControllerParams, RejectsBadAntiWindupAndTransferSettings) {
  expect_rejected(
      [](auto& p) {
        p.anti_windup = bc::AntiWindup::kBackCalculation;
        p.tracking_time_s = 0.0;
      },
      "tracking_time_s");
  expect_rejected([](auto& p) { p.bumpless_decay_s = -1.0; }, "bumpless_decay_s");
}

TEST(ControllerParams, RejectsBadApproximations) {
  expect_rejected([](auto& p) { p.approximation.omega_high = 4000.0; }, "Nyquist");
  expect_rejected([](auto& p) { p.approximation.omega_low = 0.0; }, "approximation.omega_low");
  expect_rejected([](auto& p) { p.approximation.omega_high = 0.05; }, "approximation.omega_high");
  expect_rejected([](auto& p) { p.approximation.order = 0; }, "approximation.order");
  expect_rejected([](auto& p) { p.approximation.prewarp_rad_s = 1e4; },
                  "approximation.prewarp_rad_s");
  expect_rejected(
      [](auto& p) {
        p.approximation.method = bolter::fractional::Method::kGrunwaldLetnikov;
        p.approximation.gl_memory = 0;
      },
      "approximation.gl_memory");
}

TEST(ControllerParams, RejectsAnUnfilteredTustinDerivative) {
  expect_rejected(
      [](auto& p) {
        p.gains.type = bc::ControllerType::kPd;
        p.derivative = bc::DerivativeDiscretization::kTustin;
        p.gains.derivative_filter_s = 0.0;
      },
      "gains.derivative_filter_s");
  expect_rejected(
      [](auto& p) {
        p.gains.type = bc::ControllerType::kPid;
        p.gains.derivative_filter_s = -0.01;
      },
      "gains.derivative_filter_s");
}

TEST(ControllerParams, ARejectedReconfigurationKeepsTheRunningLaw) {
  bc::DiscreteController c;
  ASSERT_TRUE(c.configure(good_fopid()).ok());
  c.reset();
  bc::ControllerParams bad = good_fopid();
  bad.gains.mu = 3.0;
  EXPECT_FALSE(c.configure(bad).ok());
  EXPECT_EQ(c.params().gains.mu, 0.5);
  EXPECT_TRUE(std::isfinite(c.update(1.0, 0.0)));
}
