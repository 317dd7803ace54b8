// Jerk-limited profiles: durations against hand-derived closed forms in each regime, limits,
// continuity (the closed form checked against its own numerical integral), stops.
#include "bolter/planner/profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bolter::planner {
namespace {

constexpr double kTol = 1e-12;

// Limits used by the regime tests: V = 1 m/s, A = 2 m/s^2, J = 8 m/s^3, so the jerk phase
// Tj = A/J = 0.25 s and A is reached before V (V J = 8 >= A^2 = 4).
constexpr ProfileLimits kLimits{1.0, 2.0, 8.0};

// Samples the profile finely and checks the limits and that position, velocity and acceleration
// are the integrals of velocity, acceleration and jerk (trapezoid rule, so the tolerance scales
// with dt^2).
void expect_consistent(const JerkProfile& p, const ProfileLimits& lim) {
  const int n = 20000;
  const double dt = p.duration() / n;
  ProfileState prev = p.at(0.0);
  for (int k = 1; k <= n; ++k) {
    const ProfileState s = p.at(k * dt);
    EXPECT_LE(std::abs(s.velocity), lim.velocity * (1 + 1e-12)) << "t=" << k * dt;
    EXPECT_LE(std::abs(s.acceleration), lim.acceleration * (1 + 1e-12)) << "t=" << k * dt;
    EXPECT_LE(std::abs(s.acceleration - prev.acceleration), lim.jerk * dt * (1 + 1e-9));
    // x' = v and v' = a, checked by the trapezoid rule: error <= dt^3/12 max|x'''|.
    EXPECT_NEAR(s.position - prev.position, 0.5 * dt * (s.velocity + prev.velocity),
                dt * dt * dt * lim.jerk + 1e-15);
    EXPECT_NEAR(s.velocity - prev.velocity, 0.5 * dt * (s.acceleration + prev.acceleration),
                dt * dt * lim.jerk + 1e-15);
    prev = s;
  }
}

TEST(RestToRest, LongMoveCruisesAtTheVelocityLimit) {
  // Ta = V/A + Tj = 0.5 + 0.25 = 0.75 s covers V Ta = 0.75 m (accelerating and braking), so
  // 10 m cruise for Tv = 10/V - Ta = 9.25 s: T = 2 Ta + Tv = 10.75 s.
  const JerkProfile p = JerkProfile::rest_to_rest(10.0, kLimits);
  EXPECT_NEAR(p.duration(), 10.75, kTol);
  EXPECT_NEAR(p.peak_velocity(), 1.0, kTol);
  EXPECT_NEAR(p.peak_acceleration(), 2.0, kTol);
  EXPECT_NEAR(JerkProfile::minimum_duration(10.0, kLimits), 10.75, kTol);
  expect_consistent(p, kLimits);
}

TEST(RestToRest, MediumMoveReachesTheAccelerationLimitButNotTheVelocity) {
  // No cruise; with A reached, vp (vp/A + A/J) = L = 1 gives vp^2/2 + vp/4 - 1 = 0,
  // vp = -1/4 + sqrt(1/16 + 2) = 1.186140661634507 m/s < V, Ta = vp/2 + 1/4, T = 2 Ta.
  const double vp = -0.25 + std::sqrt(0.0625 + 2.0);
  const JerkProfile p = JerkProfile::rest_to_rest(1.0, {10.0, 2.0, 8.0});
  EXPECT_NEAR(p.duration(), 2.0 * (vp / 2.0 + 0.25), kTol);
  EXPECT_NEAR(p.peak_velocity(), vp, 1e-12);
  EXPECT_NEAR(p.peak_acceleration(), 2.0, kTol);
  expect_consistent(p, {10.0, 2.0, 8.0});
}

TEST(RestToRest, ShortMoveHasATriangularAcceleration) {
  // L = 0.1 m < 2 A^3/J^2 = 0.25 m: four jerk phases of Tj with L = 2 J Tj^3, so
  // Tj = cbrt(0.1 / 16) and T = 4 Tj; the peak acceleration J Tj stays below A.
  const double tj = std::cbrt(0.1 / 16.0);
  const JerkProfile p = JerkProfile::rest_to_rest(0.1, {10.0, 2.0, 8.0});
  EXPECT_NEAR(p.duration(), 4.0 * tj, kTol);
  EXPECT_NEAR(p.peak_acceleration(), 8.0 * tj, kTol);
  EXPECT_LT(p.peak_acceleration(), 2.0);
  // Second derivation of the peak velocity: vp = J Tj^2 (area of one triangle of a).
  EXPECT_NEAR(p.peak_velocity(), 8.0 * tj * tj, kTol);
  expect_consistent(p, {10.0, 2.0, 8.0});
}

TEST(RestToRest, VelocityLimitedBeforeTheAccelerationLimit) {
  // V J = 0.5 * 8 = 4 < A^2 = 16: the acceleration peaks at sqrt(V J) = 2 < A = 4.
  const ProfileLimits lim{0.5, 4.0, 8.0};
  const JerkProfile p = JerkProfile::rest_to_rest(5.0, lim);
  EXPECT_NEAR(p.peak_velocity(), 0.5, kTol);
  EXPECT_NEAR(p.peak_acceleration(), 2.0, kTol);
  // Tj = sqrt(V/J) = 0.25, Ta = 0.5, cruise 5/0.5 - 0.5 = 9.5: T = 10.5 s.
  EXPECT_NEAR(p.duration(), 10.5, kTol);
  expect_consistent(p, lim);
}

TEST(RestToRest, StartsAndEndsExactlyAtRest) {
  for (double distance : {1e-6, 0.1, 1.0, 10.0}) {
    const JerkProfile p = JerkProfile::rest_to_rest(distance, kLimits);
    const ProfileState s0 = p.at(0.0);
    const ProfileState s1 = p.at(p.duration());
    EXPECT_EQ(s0.position, 0.0);
    EXPECT_EQ(s0.velocity, 0.0);
    EXPECT_EQ(s0.acceleration, 0.0);
    EXPECT_EQ(s1.position, distance);
    EXPECT_EQ(s1.velocity, 0.0);
    EXPECT_EQ(s1.acceleration, 0.0);
    // Just before the end the closed form is already there to rounding.
    const ProfileState near_end = p.at(p.duration() * (1 - 1e-9));
    EXPECT_NEAR(near_end.position, distance, 1e-9 * distance + 1e-15);
  }
}

TEST(RestToRest, TimeScalingStretchesToTheRequestedDuration) {
  // Stretching by r = 2 divides v by 2, a by 4 and j by 8.
  const JerkProfile fast = JerkProfile::rest_to_rest(1.0, kLimits);
  const JerkProfile slow = JerkProfile::rest_to_rest(1.0, kLimits, 2.0 * fast.duration());
  EXPECT_NEAR(slow.duration(), 2.0 * fast.duration(), kTol);
  EXPECT_NEAR(slow.peak_velocity(), fast.peak_velocity() / 2.0, kTol);
  EXPECT_NEAR(slow.peak_acceleration(), fast.peak_acceleration() / 4.0, kTol);
  EXPECT_NEAR(slow.peak_jerk(), fast.peak_jerk() / 8.0, kTol);
  EXPECT_NEAR(slow.at(slow.duration() / 2).position, 0.5, kTol);  // symmetric profile
  // A requested duration below the minimum does not speed it up.
  const JerkProfile same = JerkProfile::rest_to_rest(1.0, kLimits, 0.1);
  EXPECT_NEAR(same.duration(), fast.duration(), kTol);
}

TEST(RestToRest, ZeroDistanceIsADwell) {
  const JerkProfile p = JerkProfile::rest_to_rest(0.0, kLimits, 0.5);
  EXPECT_DOUBLE_EQ(p.duration(), 0.5);
  EXPECT_EQ(p.at(0.25).position, 0.0);
  EXPECT_EQ(JerkProfile::rest_to_rest(0.0, kLimits).duration(), 0.0);
}

TEST(RestToRest, RandomDistancesAndLimitsStayWithinLimits) {
  std::mt19937_64 rng(20240607);
  std::uniform_real_distribution<double> log_u(-3.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const ProfileLimits lim{std::pow(10.0, log_u(rng)), std::pow(10.0, log_u(rng)),
                            std::pow(10.0, log_u(rng) + 1)};
    const double distance = std::pow(10.0, log_u(rng));
    const JerkProfile p = JerkProfile::rest_to_rest(distance, lim);
    EXPECT_LE(p.peak_velocity(), lim.velocity * (1 + 1e-12));
    EXPECT_LE(p.peak_acceleration(), lim.acceleration * (1 + 1e-12));
    EXPECT_LE(p.peak_jerk(), lim.jerk * (1 + 1e-12));
    EXPECT_NEAR(p.at(p.duration() * (1 - 1e-12)).position, distance, 1e-9 * distance);
    EXPECT_NEAR(JerkProfile::minimum_duration(distance, lim), p.duration(), 1e-12 * p.duration());
  }
}

TEST(StopFrom, CruiseStopsWithTheTrapezoidalDeceleration) {
  // From v0 = 1 with Ad = 2, J = 8: ramp 0.25 s, hold t2 = (1 + (0 - 8)/16)/2 = 0.25 s, ramp
  // 0.25 s; T = 0.75 s, and the symmetric braking covers v0 T / 2 = 0.375 m.
  const JerkProfile p = JerkProfile::stop_from({0.0, 1.0, 0.0}, 2.0, 8.0);
  EXPECT_NEAR(p.duration(), 0.75, kTol);
  EXPECT_NEAR(p.final_state().position, 0.375, kTol);
  EXPECT_NEAR(p.peak_acceleration(), 2.0, kTol);
  EXPECT_EQ(p.final_state().velocity, 0.0);
  expect_consistent(p, {1.0, 2.0, 8.0});
}

TEST(StopFrom, SlowStateStopsWithoutReachingTheDecelerationLimit) {
  // v0 = 0.1: t2 = (0.1 - 0.5)/2 < 0, so a_min = -sqrt(J v0) = -sqrt(0.8), T = 2 sqrt(0.8)/8.
  const JerkProfile p = JerkProfile::stop_from({0.0, 0.1, 0.0}, 2.0, 8.0);
  EXPECT_NEAR(p.peak_acceleration(), std::sqrt(0.8), kTol);
  EXPECT_NEAR(p.duration(), 2.0 * std::sqrt(0.8) / 8.0, kTol);
  expect_consistent(p, {1.0, 2.0, 8.0});
}

TEST(StopFrom, AtRestIsEmpty) {
  const JerkProfile p = JerkProfile::stop_from({0.3, 0.0, 0.0}, 2.0, 8.0);
  EXPECT_EQ(p.duration(), 0.0);
  EXPECT_EQ(p.final_state().position, 0.3);
}

TEST(StopFrom, AStopAnywhereInAMoveEndsAtRestBeforeTheMovesEnd) {
  // With the stop deceleration >= the move's acceleration and the same jerk, the stop never
  // travels past the planned end (so a stop near a limit never crosses it).
  for (const double distance : {0.05, 0.5, 5.0}) {
    const JerkProfile move = JerkProfile::rest_to_rest(distance, kLimits);
    for (int k = 0; k <= 400; ++k) {
      const double t = move.duration() * k / 400.0;
      const ProfileState s = move.at(t);
      const JerkProfile stop = JerkProfile::stop_from(s, kLimits.acceleration, kLimits.jerk);
      EXPECT_LE(stop.final_state().position, distance * (1 + 1e-12)) << distance << " t=" << t;
      EXPECT_GE(stop.final_state().position, s.position - 1e-15);
      EXPECT_LE(stop.peak_acceleration(), kLimits.acceleration * (1 + 1e-12));
      EXPECT_LE(stop.peak_jerk(), kLimits.jerk);
      // Continuous hand-over: the stop starts in the move's state.
      EXPECT_EQ(stop.at(0.0).position, s.position);
      EXPECT_EQ(stop.at(0.0).velocity, s.velocity);
      EXPECT_EQ(stop.at(0.0).acceleration, s.acceleration);
      // Velocity never reverses during the stop.
      for (int m = 0; m <= 50; ++m) {
        EXPECT_GE(stop.at(stop.duration() * m / 50.0).velocity, -1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace bolter::planner
