// The sampled loop: its tick ordering (header of joint_loop.hpp), its invariants, and its
// convergence to the exact continuous response of common/analysis as Ts -> 0.
#include "bolter/simulation/joint_loop.hpp"
#include "loop_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/step_response.hpp"

namespace bolter::simulation {
namespace {

using controller::ControllerGains;
using controller::ControllerType;

using test_support::paper_plant;
using test_support::test_fopd;
using test_support::test_pd;

JointLoopConfig config(const ControllerGains& gains, double ts) {
  JointLoopConfig c;
  c.plant = paper_plant();
  c.controller.gains = gains;
  c.controller.sample_time_s = ts;
  c.ts_s = ts;
  return c;
}

struct ConvergencePoint {
  double ts = 0.0;
  double max_error = 0.0;
  double bound = 0.0;
};

// Max |y_sampled(t_i) - y_continuous(t_i)| over the first `duration` seconds of the step, and the
// first-order bound it should respect (derivation in the test below).
ConvergencePoint convergence_point(const ControllerGains& gains, double ts, double duration) {
  const auto n = static_cast<std::size_t>(std::llround(duration / ts)) + 1;
  const auto trace = simulate_step(config(gains, ts), 1.0, n);
  const auto yc = analysis::closed_loop_step_at(paper_plant(), gains, trace.time_s);
  ConvergencePoint p;
  p.ts = ts;
  double max_rate = 0.0;
  double variation = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p.max_error = std::max(p.max_error, std::fabs(trace.position[i] - yc[i]));
    if (i > 0) {
      max_rate = std::max(max_rate, std::fabs(yc[i] - yc[i - 1]) / ts);
      variation += std::fabs(yc[i] - yc[i - 1]);
    }
  }
  // A loop delay d perturbs T by dT = T (e^{-sd} - 1)/(1 + L e^{-sd}) ~ -s d T S, so the step
  // response moves by dy = -d S * (dy/dt): |dy| <= d ||S||_1 max|dy/dt| with the impulse-response
  // norm ||S||_1 <= 1 + ||h_T||_1 = 1 + total variation of the step response. The sampled loop's
  // effective delay is Ts/2 (ZOH) + Ts/2 (backward-difference or Tustin derivative), d = Ts; the
  // bound is doubled for the O(Ts^2) terms neglected.
  p.bound = 2.0 * ts * (1.0 + variation) * max_rate;
  std::printf("Ts = %.3g s: max error %.3e, bound %.3e\n", ts, p.max_error, p.bound);
  return p;
}

TEST(JointLoopConvergence, IntegerPdApproachesContinuousResponseLinearlyInTs) {
  const auto gains = test_pd();
  ASSERT_TRUE(analysis::analyze_stability(paper_plant(), gains).stable);
  constexpr double kDuration = 1.0;
  const ConvergencePoint coarse = convergence_point(gains, 1e-3, kDuration);
  const ConvergencePoint mid = convergence_point(gains, 2.5e-4, kDuration);
  const ConvergencePoint fine = convergence_point(gains, 1e-4, kDuration);
  EXPECT_LT(mid.max_error, coarse.max_error);
  EXPECT_LT(fine.max_error, mid.max_error);
  EXPECT_LT(coarse.max_error, coarse.bound);
  EXPECT_LT(mid.max_error, mid.bound);
  EXPECT_LT(fine.max_error, fine.bound);
  // First order: a 10x smaller Ts shrinks the error about 10x; at least 5x (a method of order
  // zero, e.g. a wrong tick ordering with a fixed offset, would not shrink at all).
  EXPECT_GT(coarse.max_error / fine.max_error, 5.0);
}

TEST(JointLoopConvergence, FractionalPdApproachesContinuousResponse) {
  const auto gains = test_fopd();
  ASSERT_TRUE(analysis::analyze_stability(paper_plant(), gains).stable);
  constexpr double kDuration = 1.0;
  const ConvergencePoint coarse = convergence_point(gains, 1e-3, kDuration);
  const ConvergencePoint mid = convergence_point(gains, 2.5e-4, kDuration);
  const ConvergencePoint fine = convergence_point(gains, 1e-4, kDuration);
  EXPECT_LT(mid.max_error, coarse.max_error);
  EXPECT_LT(fine.max_error, mid.max_error);
  // The Oustaloup band (0.1 .. 1000 rad/s) adds an error that does not shrink with Ts, so only
  // the sampling bound of the coarse step is asserted, plus 2 % of the step at the finest.
  EXPECT_LT(coarse.max_error, coarse.bound);
  EXPECT_LT(fine.max_error, 0.02);
}

TEST(JointLoop, ZeroStepStaysExactlyAtRest) {
  constexpr double kY0 = 0.25;
  auto cfg = config(test_fopd(), 1e-3);
  cfg.initial_position = kY0;
  const auto trace = simulate_step(cfg, 0.0, 2000);
  for (std::size_t i = 0; i < trace.position.size(); ++i) {
    // Exactly at rest but for the rounding of the plant's matrix exponential (a few ulps).
    ASSERT_NEAR(trace.position[i], kY0, 1e-12) << "tick " << i;
    ASSERT_NEAR(trace.command[i], 0.0, 1e-9) << "tick " << i;
  }
}

TEST(JointLoop, StableLoopSettlesOnTheSetpoint) {
  // The plant integrates, so a stable loop has T(0) = 1: the final value equals the setpoint.
  constexpr double kTs = 1e-3;
  constexpr double kStep = 0.4;
  constexpr double kY0 = -0.1;
  const auto gains = test_pd();
  const auto report = analysis::analyze_stability(paper_plant(), gains);
  ASSERT_TRUE(report.stable);
  ASSERT_TRUE(report.dominant_root.has_value());
  // Long enough for the slowest root to decay below 1e-9 of the step: t = 21 / |Re p|.
  const double duration = 21.0 / -report.dominant_root->real();
  auto cfg = config(gains, kTs);
  cfg.initial_position = kY0;
  const auto n = static_cast<std::size_t>(duration / kTs);
  const auto trace = simulate_step(cfg, kStep, n);
  EXPECT_NEAR(trace.position.back(), kY0 + kStep, 1e-8);
  EXPECT_NEAR(trace.command.back(), 0.0, 1e-8);
}

TEST(JointLoop, CommandUsesTheMeasurementOfTheSameTick) {
  // A pure proportional law (kd = 0): u_k = Kp (ref_k - y_k) with y_k measured at tick k,
  // no one-tick delay between measurement and command.
  ControllerGains p;
  p.type = ControllerType::kPd;
  p.kp = 0.2;
  p.kd = 0.0;
  JointLoop loop(config(p, 1e-3));
  loop.tick(0.0);
  loop.tick(0.0);
  for (int k = 2; k < 300; ++k) {
    const auto s = loop.tick(1.0);
    ASSERT_DOUBLE_EQ(s.command, p.kp * (s.reference - s.position)) << "tick " << k;
  }
}

TEST(JointLoop, TickZeroHoldsTheInitialPosition) {
  constexpr double kY0 = 0.1;
  auto cfg = config(test_pd(), 1e-3);
  cfg.initial_position = kY0;
  JointLoop loop(cfg);
  const auto s0 = loop.tick(5.0);  // ignored: no reference exists at tick 0
  EXPECT_EQ(s0.reference, kY0);
  EXPECT_EQ(s0.command, 0.0);
  EXPECT_NEAR(s0.next_position, kY0, 1e-15);
  const auto s1 = loop.tick(5.0);  // tick 1 uses sp_1
  EXPECT_EQ(s1.reference, 5.0);
  EXPECT_GT(s1.command, 0.0);
  EXPECT_EQ(loop.tick_index(), 2u);
}

TEST(JointLoop, ShaperHistoryStartsFromTheFirstSetpoint) {
  constexpr double kTs = 1e-3;
  const auto shaper = shaping::design_shaper(shaping::ShaperType::kZvd, 20.0, 0.1);
  auto cfg = config(test_pd(), kTs);
  cfg.shaper = shaper;
  JointLoop loop(cfg);
  // The shaper service's rule, written out independently: reset to sp_1, then one update per
  // tick from tick 1 on.
  shaping::SampledShaper expected(shaper, kTs);
  constexpr double kSp1 = 0.5;
  constexpr double kSp = 1.5;
  loop.tick(0.0);
  expected.reset(kSp1);
  EXPECT_EQ(loop.tick(kSp1).reference, expected.update(kSp1));
  for (int k = 2; k < 400; ++k) ASSERT_EQ(loop.tick(kSp).reference, expected.update(kSp)) << k;
}

TEST(JointLoop, ShapedStepReachesTheSetpointAndKeepsUnitDcGain) {
  constexpr double kTs = 1e-3;
  auto cfg = config(test_pd(), kTs);
  cfg.shaper = shaping::design_shaper(shaping::ShaperType::kZvd, 20.0, 0.1);
  const auto trace = simulate_step(cfg, 1.0, 5000);
  // Sum of amplitudes is 1, so after the shaper's duration the reference is the setpoint.
  EXPECT_NEAR(trace.reference.back(), 1.0, 1e-12);
  EXPECT_NEAR(trace.position.back(), 1.0, 1e-6);
  // The reference never overshoots: all ZVD amplitudes are positive.
  EXPECT_LE(*std::max_element(trace.reference.begin(), trace.reference.end()), 1.0 + 1e-12);
}

TEST(JointLoop, RestartReproducesTheRunBitForBit) {
  auto cfg = config(test_fopd(), 1e-3);
  JointLoop loop(cfg);
  std::vector<double> first;
  for (int k = 0; k < 500; ++k) first.push_back(loop.tick(1.0).command);
  loop.restart();
  for (int k = 0; k < 500; ++k)
    ASSERT_EQ(loop.tick(1.0).command, first[static_cast<std::size_t>(k)]);
}

TEST(SixJointLoop, EachJointEqualsItsOwnSingleLoop) {
  constexpr double kTs = 1e-3;
  std::array<JointLoopConfig, kJoints> cfgs;
  for (std::size_t j = 0; j < kJoints; ++j) {
    cfgs[j] = config(j % 2 ? test_pd() : test_fopd(), kTs);
    cfgs[j].initial_position = 0.1 * static_cast<double>(j);
    cfgs[j].plant.velocity_gain *= 1.0 + 0.05 * static_cast<double>(j);
  }
  SixJointLoop arm(cfgs);
  std::vector<JointLoop> single;
  for (const auto& c : cfgs) single.emplace_back(c);
  for (int k = 0; k < 800; ++k) {
    std::array<double, kJoints> sp{};
    for (std::size_t j = 0; j < kJoints; ++j)
      sp[j] = cfgs[j].initial_position + 0.2 * std::sin(0.01 * k + static_cast<double>(j));
    const auto out = arm.tick(sp);
    for (std::size_t j = 0; j < kJoints; ++j) {
      const auto s = single[j].tick(sp[j]);
      ASSERT_EQ(out[j].command, s.command);
      ASSERT_EQ(out[j].next_position, s.next_position);
    }
  }
}

TEST(JointLoop, RejectsInconsistentConfiguration) {
  auto cfg = config(test_pd(), 1e-3);
  cfg.controller.sample_time_s = 2e-3;
  EXPECT_THROW(JointLoop{cfg}, std::invalid_argument);
  auto bad = config(test_fopd(), 1e-3);
  bad.controller.gains.mu = 2.5;
  try {
    JointLoop loop(bad);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos) << e.what();
  }
  std::array<JointLoopConfig, kJoints> cfgs;
  cfgs.fill(config(test_pd(), 1e-3));
  cfgs[3].plant.omega_h = -1.0;
  try {
    SixJointLoop arm(cfgs);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bolter::simulation
