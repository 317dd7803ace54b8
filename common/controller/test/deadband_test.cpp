// Dead-band compensation c_k = J sat(e_k / e_w) (discrete_controller.hpp): its shape, its
// validation, and bumpless switching on a running loop.
#include <gtest/gtest.h>

#include <cmath>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;

namespace {

constexpr double kJump = 0.05;
constexpr double kWindow = 2e-4;

// A P law (pd with Kd = 0) from rest: u = Kp e + c(e) by hand.
bc::ControllerParams p_law(double jump, bc::ControllerType type = bc::ControllerType::kPd) {
  bc::ControllerParams p;
  p.gains.type = type;
  p.gains.kp = 50.0;
  p.gains.kd = 0.0;
  p.gains.ki = type == bc::ControllerType::kPid ? 2.0 : 0.0;
  p.output_min = -1.0;
  p.output_max = 1.0;
  p.deadband_jump = jump;
  p.deadband_window_m = kWindow;
  return p;
}

double output_after_reset(const bc::ControllerParams& p, double e) {
  bc::DiscreteController c;
  EXPECT_TRUE(c.configure(p).ok());
  c.reset();
  return c.update(e, 0.0);
}

}  // namespace

// Outside the window the full jump with the error's sign; inside a linear ramp through zero:
// u = 50 e + 0.05 clamp(e / 2e-4, -1, 1), computed by hand at each point.
TEST(DeadbandCompensation, AddsTheJumpOutsideTheWindowAndRampsInside) {
  const bc::ControllerParams p = p_law(kJump);
  EXPECT_NEAR(output_after_reset(p, 1e-3), 50.0 * 1e-3 + 0.05, 1e-15);
  EXPECT_NEAR(output_after_reset(p, -1e-3), -50.0 * 1e-3 - 0.05, 1e-15);
  EXPECT_NEAR(output_after_reset(p, 1e-4), 50.0 * 1e-4 + 0.05 * 0.5, 1e-15);
  EXPECT_NEAR(output_after_reset(p, -5e-5), -50.0 * 5e-5 - 0.05 * 0.25, 1e-15);
  EXPECT_EQ(output_after_reset(p, 0.0), 0.0);
  // Off (J = 0): the plain law.
  EXPECT_NEAR(output_after_reset(p_law(0.0), 1e-3), 50.0 * 1e-3, 1e-15);
}

// Continuity at zero error: errors of +-1 nm give commands (Kp + J/e_w) * 2e-9 = 1.1e-6 apart,
// where a sign-switched jump would give 2 J = 0.1.
TEST(DeadbandCompensation, CommandIsContinuousThroughZeroError) {
  const bc::ControllerParams p = p_law(kJump);
  const double du = output_after_reset(p, 1e-9) - output_after_reset(p, -1e-9);
  EXPECT_NEAR(du, (50.0 + kJump / kWindow) * 2e-9, 1e-15);
}

TEST(DeadbandCompensation, RefusesAJumpOrWindowOutOfRange) {
  bc::ControllerParams p = p_law(-0.01);
  EXPECT_NE(bc::validate(p).find("deadband_jump"), std::string::npos);
  p = p_law(1.0);  // the whole output range
  EXPECT_NE(bc::validate(p).find("deadband_jump must be below output_max"), std::string::npos);
  p = p_law(kJump);
  p.deadband_window_m = 0.0;
  EXPECT_NE(bc::validate(p).find("deadband_window_m"), std::string::npos);
  p.deadband_window_m = std::nan("");
  EXPECT_NE(bc::validate(p).find("deadband_window_m"), std::string::npos);
}

// Switching it on or off while running: the transfer sample outputs what the old law would have
// (the jump goes into the bias of a law without integral, into I with one), so the command does
// not move; later samples then follow the new law (PD: the bias decays; PID: I keeps it).
TEST(DeadbandCompensation, SwitchingOnAndOffWhileRunningIsBumpless) {
  for (const auto type : {bc::ControllerType::kPd, bc::ControllerType::kPid}) {
    bc::DiscreteController running;
    ASSERT_TRUE(running.configure(p_law(0.0, type)).ok());
    running.activate(0.0, 0.0);
    constexpr double kE = 1e-3;  // outside the window: the full jump is 0.05
    for (const double jump : {kJump, 0.0}) {
      for (int k = 0; k < 20; ++k) running.update(kE, 0.0);
      bc::DiscreteController old_law = running;  // what the law in effect would do next
      ASSERT_TRUE(running.configure(p_law(jump, type)).ok());
      const double expected = old_law.update(kE, 0.0);
      EXPECT_NEAR(running.update(kE, 0.0), expected, 1e-12) << bc::type_name(type) << " " << jump;
    }
  }
  // Not a vacuous check: without the transfer the switch-on would move the command by J.
  bc::DiscreteController cold;
  ASSERT_TRUE(cold.configure(p_law(kJump)).ok());
  cold.reset();
  EXPECT_NEAR(cold.update(1e-3, 0.0) - output_after_reset(p_law(0.0), 1e-3), kJump, 1e-15);
}
