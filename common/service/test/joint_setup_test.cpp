// joint_setup: a parameter file that omits controller.approximation gives the controller the
// fractional approximation common/controller declares as its default (one declaration, used by
// the configuration, the services and bolter-analyze alike).
#include "bolter/services/joint_setup.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace bolter::services
