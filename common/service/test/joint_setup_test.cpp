// joint_setup: a parameter file that omits controller.approximation gives the controller the
// fractional approximation common/controller declares as its default (one declaration, used by
// the configuration, the services and bolter-analyze alike).
#include "bolter/services/joint_setup.hpp"

#include <gtest/gtest.h>

#include <string>

#include "bolter/config/params.hpp"

namespace bolter::services {
namespace {

constexpr const char* kFileWithoutApproximation = R"(
defaults:
  controller:
    type: fopd
    gains: {kp: 0.2, kd: 0.1, mu: 0.5}
  shaper: {type: none}
  limits:
    position_min_m: 0.0
    position_max_m: 1.0
    velocity_max_m_s: 0.2
    acceleration_max_m_s2: 1.0
    stop_deceleration_m_s2: 2.0
)";

TEST(JointSetup, AnOmittedApproximationIsTheControllerLibrarysDefault) {
  const auto params = config::parse_params(kFileWithoutApproximation, "joints.yaml");
  const auto setup = joint_setup(params.joint(1), WithShaper::kNo);
  const controller::FractionalApproximation want{};
  const auto& got = setup.controller.approximation;
  EXPECT_EQ(got.method, want.method);
  EXPECT_EQ(got.order, want.order);
  EXPECT_DOUBLE_EQ(got.omega_low, want.omega_low);
  EXPECT_DOUBLE_EQ(got.omega_high, want.omega_high);
  EXPECT_DOUBLE_EQ(got.prewarp_rad_s, want.prewarp_rad_s);
  EXPECT_DOUBLE_EQ(got.integer_pole_factor, want.integer_pole_factor);
  EXPECT_EQ(got.gl_memory, want.gl_memory);
}

// The feed-forward is off unless the file asks for it, and its gains are the inverse of the
// design model's eq. 1 (controller/feed_forward.hpp): 1/Kv per m/s, and 2 zh / (wh Kv) per
// m/s^2 for "acceleration". The paper's eq. 1 (the default preset) is Kv / (s (s^2 / 436.81 +
// 0.04 s + 1)): Kv = 45.1, 1/wh^2 = 1/436.81, 2 zh / wh = 0.04 s, so 1/Kv = 0.022173 and
// 2 zh / (wh Kv) = 0.04 / 45.1 = 8.869e-4; the ramp 0.02 s at Ts = 1 ms is 20 ticks.
TEST(JointSetup, FeedForwardIsTheInverseOfTheDesignModelAndOffByDefault) {
  const auto off = config::parse_params(kFileWithoutApproximation, "joints.yaml");
  EXPECT_FALSE(joint_setup(off.joint(1), WithShaper::kNo).feedforward.enabled());
  EXPECT_FALSE(loop_config(joint_setup(off.joint(1), WithShaper::kNo), 0.0).feedforward.enabled());

  std::string text = kFileWithoutApproximation;
  text +=
      "joints:\n  2: {controller: {feedforward: velocity}}\n"
      "  3: {controller: {feedforward: acceleration, feedforward_ramp_s: 0.02}}\n";
  const auto on = config::parse_params(text, "joints.yaml");
  const auto v = joint_setup(on.joint(2), WithShaper::kNo).feedforward;
  EXPECT_TRUE(v.enabled());
  EXPECT_NEAR(v.velocity_gain, 1.0 / 45.1, 1e-12);
  // Both gains always (a running controller may switch the mode); the mode says which act.
  EXPECT_EQ(v.mode, controller::FeedForwardMode::kVelocity);
  EXPECT_NEAR(v.acceleration_gain, 0.04 / 45.1, 1e-12);
  EXPECT_EQ(v.ramp_ticks, 50u);  // the schema's default 0.05 s
  const auto a = joint_setup(on.joint(3), WithShaper::kNo).feedforward;
  EXPECT_EQ(a.mode, controller::FeedForwardMode::kAcceleration);
  EXPECT_NEAR(a.acceleration_gain, 0.04 / 45.1, 1e-12);
  EXPECT_EQ(a.ramp_ticks, 20u);
  EXPECT_EQ(loop_config(joint_setup(on.joint(3), WithShaper::kNo), 0.0).feedforward.ramp_ticks,
            20u);

  try {
    config::parse_params(text + "  4: {controller: {feedforward: jerk}}\n", "joints.yaml");
    ADD_FAILURE() << "an unknown feed-forward mode was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("feedforward"), std::string::npos) << e.what();
  }
}

// plant.valve_overlap is the emulated cylinder's dead band and nothing else: the same cylinder
// (friction for Table 1's damping ratio, chosen beyond the dead band) with deadband set.
TEST(JointSetup, TheValveOverlapIsTheCylindersDeadBand) {
  std::string text = kFileWithoutApproximation;
  text +=
      "  plant: {model: nonlinear, preset: table1}\n"
      "joints:\n  2: {plant: {valve_overlap: 0.05}}\n";
  const auto params = config::parse_params(text, "joints.yaml");
  const auto plain = joint_setup(params.joint(1), WithShaper::kNo).cylinder;
  const auto overlapped = joint_setup(params.joint(2), WithShaper::kNo).cylinder;
  ASSERT_TRUE(plain && overlapped);
  EXPECT_EQ(plain->deadband, 0.0);
  EXPECT_EQ(overlapped->deadband, 0.05);
  EXPECT_EQ(overlapped->viscous_friction_n_s_m, plain->viscous_friction_n_s_m);
  EXPECT_EQ(overlapped->area_gradient_m, plain->area_gradient_m);
}

}  // namespace
}  // namespace bolter::services
