// Gravity along the rods (gravity.hpp): virtual work against finite differences of the forward
// kinematics, the vertical swing axis, and poses of the hand geometry computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "bolter/kinematics/gravity.hpp"
#include "test_geometry.hpp"

namespace bk = bolter::kinematics;

namespace {

constexpr double kMass = 100.0;  // kg at the bit
constexpr double kG = bk::kStandardGravityM_S2;
// A rod at sqrt(0.52) - 0.5 m closes the hand geometry's triangle at gamma = 60 deg (the joint
// 30 deg below its reference); at 0.5 m it is the 3-4-5 right triangle.
const double kS60 = std::sqrt(0.52) - 0.5;

bk::Extensions random_rods(const bk::Boom& boom, std::mt19937& rng) {
  bk::Extensions s{};
  for (int i = 0; i < bk::kJointCount; ++i) {
    const bk::RodLimits& l = boom.limits()[i];
    s[i] = std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
  }
  return s;
}

}  // namespace

// Virtual work: for a small rod motion ds, the work of the rod forces F . ds equals the work of
// gravity on the mass, -m g dz, with dz the bit's height change from forward() at s +- ds/2
// (central difference: error O(|ds|^3), here below 1e-9 of the work for |ds| = 1e-5 m).
TEST(GravityRodForces, VirtualWorkEqualsTheWeightTimesTheBitsDrop) {
  std::mt19937 rng(11);
  for (const bk::Boom& boom : {bk::test::hand_boom(), bk::test::shipped_boom()}) {
    for (int n = 0; n < 200; ++n) {
      const bk::Extensions s = random_rods(boom, rng);
      bk::Extensions ds{}, up = s, down = s;
      double norm = 0.0;
      for (double& v : ds) {
        v = std::normal_distribution<double>()(rng);
        norm += v * v;
      }
      for (int i = 0; i < bk::kJointCount; ++i) {
        ds[i] *= 1e-5 / std::sqrt(norm);
        up[i] += 0.5 * ds[i];
        down[i] -= 0.5 * ds[i];
      }
      const double dz = boom.forward(up).position_m.z() - boom.forward(down).position_m.z();
      const bk::Extensions f = bk::gravity_rod_forces(boom, s, kMass);
      double work = 0.0;
      for (int i = 0; i < bk::kJointCount; ++i) work += f[i] * ds[i];
      EXPECT_NEAR(work, -kMass * kG * dz, 1e-9 * kMass * kG * 1e-5) << "sample " << n;
    }
  }
}

// The swing joint turns the boom about the vertical axis (geometry.hpp: Rz), which moves the bit
// horizontally only: no work against gravity, so no force, at every pose.
TEST(GravityRodForces, SwingJointWithAVerticalAxisCarriesNoWeight) {
  std::mt19937 rng(5);
  for (const bk::Boom& boom : {bk::test::hand_boom(), bk::test::shipped_boom()}) {
    for (int n = 0; n < 100; ++n) {
      const bk::Extensions f = bk::gravity_rod_forces(boom, random_rods(boom, rng), kMass);
      EXPECT_NEAR(f[bk::kBoomSwing], 0.0, 1e-9 * kMass * kG);
    }
  }
}

// The reference pose of the hand geometry (forward_test.cpp: lift 30 deg, feed vertical, boom
// 2.4 m, bit at (0.5 + 1.2 sqrt 3, 0, 3.0)), W = m g = 980.665 N, by hand:
//  * feed (prismatic along the vertical feed): -W (gravity pulls the feed in);
//  * extend (prismatic along the boom at 30 deg): -W sin 30 = -W/2;
//  * lift: rotating the rigid rest of the chain about the lift axis through (0.5, 0, 1) lifts
//    the bit at the rate of its horizontal distance, 2.4 cos 30 = 1.2 sqrt 3 m per rad; the
//    3-4-5 triangle's lever arm is h = a b sin 90 / L = 0.6 * 0.8 / 1.0 = 0.48 m, dq/ds = 1/h:
//    F = -W 1.2 sqrt 3 / 0.48 = -4.330 W;
//  * tilt and feed swing: their axes pass through the boom tip, straight below the bit (feed
//    vertical), so turning them moves the bit horizontally: 0.
TEST(GravityRodForces, ReferencePoseOfTheHandGeometryByHand) {
  const bk::Boom boom = bk::test::hand_boom();
  const double w = kMass * kG;
  const bk::Extensions f = bk::gravity_rod_forces(boom, {0.5, 0.5, 0.4, 0.5, 0.5, 0.3}, kMass);
  EXPECT_NEAR(f[bk::kDrillFeed], -w, 1e-9);
  EXPECT_NEAR(f[bk::kBoomExtend], -w / 2, 1e-9);
  EXPECT_NEAR(f[bk::kBoomLift], -w * 1.2 * std::sqrt(3.0) / 0.48, 1e-8);
  EXPECT_NEAR(f[bk::kBoomSwing], 0.0, 1e-9);
  EXPECT_NEAR(f[bk::kDrillTilt], 0.0, 1e-9);
  EXPECT_NEAR(f[bk::kDrillSwing], 0.0, 1e-9);
}

// Boom horizontal (lift rod at gamma = 60 deg), feed pitched 30 deg forward (forward_test.cpp:
// direction (1/2, 0, sqrt 3/2), bit (3.3, 0, 1 + 0.4 sqrt 3), tip (2.9, 0, 1)):
//  * feed: -W sqrt 3 / 2; extend: 0 (horizontal boom);
//  * lift: horizontal distance of the bit from the lift axis 3.3 - 0.5 = 2.8 m, lever arm at
//    gamma = 60 deg h = 0.48 sin 60 / sqrt 0.52: F = -W 2.8 / h;
//  * tilt (positive pitches the feed forward about +y through the tip): the bit sits
//    0.8 * 1/2 = 0.4 m ahead of the tip, so tilting forward lowers it by 0.4 m per rad; at the
//    tilt's 3-4-5 triangle dq/ds = 1/0.48: F = +W 0.4 / 0.48 (gravity extends the tilt rod,
//    pitching the feed further forward);
//  * feed swing: about the boom axis (horizontal x through the tip), the bit 0.4 m ahead along
//    that axis and 0.4 sqrt 3 above it: turning moves it sideways only at first order: 0.
TEST(GravityRodForces, PitchedFeedOnAHorizontalBoomByHand) {
  const bk::Boom boom = bk::test::hand_boom();
  const double w = kMass * kG;
  const bk::Extensions f = bk::gravity_rod_forces(boom, {kS60, 0.5, 0.4, 0.5, 0.5, 0.3}, kMass);
  const double h60 = 0.48 * std::sqrt(3.0) / 2 / std::sqrt(0.52);
  EXPECT_NEAR(f[bk::kDrillFeed], -w * std::sqrt(3.0) / 2, 1e-9);
  EXPECT_NEAR(f[bk::kBoomExtend], 0.0, 1e-9);
  EXPECT_NEAR(f[bk::kBoomLift], -w * 2.8 / h60, 1e-8);
  EXPECT_NEAR(f[bk::kDrillTilt], w * 0.4 / 0.48, 1e-9);
  EXPECT_NEAR(f[bk::kDrillSwing], 0.0, 1e-9);
}

TEST(GravityRodForces, ScalesWithTheMassAndRefusesABadOne) {
  const bk::Boom boom = bk::test::hand_boom();
  const bk::Extensions s{0.3, 0.2, 0.6, 0.7, 0.1, 0.05};
  const bk::Extensions a = bk::gravity_rod_forces(boom, s, 10.0);
  const bk::Extensions b = bk::gravity_rod_forces(boom, s, 30.0);
  for (int i = 0; i < bk::kJointCount; ++i) EXPECT_NEAR(b[i], 3.0 * a[i], 1e-9 * std::abs(b[i]));
  for (const double v : bk::gravity_rod_forces(boom, s, 0.0)) EXPECT_EQ(v, 0.0);
  EXPECT_THROW(bk::gravity_rod_forces(boom, s, -1.0), std::invalid_argument);
  EXPECT_THROW(bk::gravity_rod_forces(boom, s, std::nan("")), std::invalid_argument);
}
