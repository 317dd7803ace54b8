// The reference feed-forward (controller/feed_forward.hpp) in the sampled loop the services run:
// ramp tracking error with and without it, and its bumpless switch-on mid-move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bolter/shaping/shaper.hpp"
#include "bolter/simulation/joint_loop.hpp"
#include "loop_test_support.hpp"

namespace bolter::simulation {
namespace {

using controller::ControllerGains;
using controller::ControllerType;
using controller::FeedForwardParams;

using test_support::paper_plant;
using test_support::test_fopd;
using test_support::test_pd;

constexpr double kTs = 1e-3;

JointLoopConfig config(const ControllerGains& gains, const FeedForwardParams& ff = {}) {
  JointLoopConfig c;
  c.plant = paper_plant();
  c.controller.gains = gains;
  c.controller.sample_time_s = kTs;
  c.ts_s = kTs;
  c.feedforward = ff;
  return c;
}

FeedForwardParams velocity_ff(std::uint64_t ramp_ticks) {
  const auto p = paper_plant();
  auto ff = FeedForwardParams::for_plant(p.velocity_gain, p.omega_h, p.zeta_h,
                                         controller::FeedForwardMode::kVelocity, 0.0, kTs);
  ff.ramp_ticks = ramp_ticks;
  return ff;
}

// Ramp of velocity v from rest at 0 (tick 0: hold, tick 1: the planner's hold at 0, then
// sp = v i Ts with velocity v); the tracking error ref - y at the last of `ticks` ramp ticks.
double ramp_error(JointLoop& loop, double v, std::uint64_t ticks) {
  loop.tick(0.0);
  loop.tick(0.0, 0.0, 0.0);
  double e = 0.0;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    const auto s = loop.tick(v * static_cast<double>(i) * kTs, v, 0.0);
    e = s.reference - s.position;
  }
  return e;
}

// Final-value theorem on the sampled loop. The ramp r_k = v k Ts has R(z) = v Ts z / (z - 1)^2;
// the ZOH plant P_d(z) = (1 - 1/z) Z{P(s)/s} has the pole of eq. 1's integrator at z = 1 with
// P_d(z) ~ Kv Ts / (z - 1) there (the Kv / s^2 term of P(s)/s). So
//   e_ss = lim_{z->1} (z - 1) R(z) / (1 + C_d(z) P_d(z)) = v Ts / (C_d(1) Kv Ts) = v / (C_d(1) Kv).
// For a PD, C_d(1) = Kp: its derivative (backward Euler (1 - 1/z) / ((Ts + Tf) - Tf/z)) is 0 at
// z = 1, as Kd s is at s = 0 in the continuous law, so e_ss = v / (Kp Kv).
// With 0.25 m/s: 0.25 / (0.3 * 45.1) = 18.48 mm.
TEST(JointLoopFeedForward, PdRampErrorWithoutFeedForwardIsVOverKpKv) {
  const double v = 0.25;
  JointLoop loop(config(test_pd()));
  const double expected = v / (test_pd().kp * paper_plant().velocity_gain);
  // 10 s: the PD loop's slowest root is faster than 5 rad/s (its error terms are below e^-50).
  EXPECT_NEAR(ramp_error(loop, v, 10000), expected, 1e-9);
}

// For an FO-PD the ideal Kp Kd s^mu vanishes at s -> 0 as well, so its error constant is Kp Kv
// too; the Oustaloup realisation is band-limited below omega_low, where its gain stays at a
// small finite D(1) instead of 0, so the sampled law's constant is C_d(1) = Kp (1 + Kd D(1)),
// the law's own frequency response at w = 0 (DiscreteController::frequency_response), which is
// within Kd omega_low^mu-ish of Kp.
TEST(JointLoopFeedForward, FoPdRampErrorWithoutFeedForwardUsesTheLawsDcGain) {
  const double v = 0.25;
  JointLoop loop(config(test_fopd()));
  const double cd1 = loop.controller().frequency_response(0.0).real();
  // The s^mu term adds at most 1 % to Kp at DC here (Kd = 0.006, omega_low = 0.1 rad/s).
  EXPECT_NEAR(cd1, test_fopd().kp, 0.01 * test_fopd().kp);
  const double expected = v / (cd1 * paper_plant().velocity_gain);
  // 60 s: the Oustaloup pairs near omega_low = 0.1 rad/s leave slow closed-loop modes of small
  // residue; their share after 60 s is what the 0.1 % tolerance allows.
  EXPECT_NEAR(ramp_error(loop, v, 60000), expected, 1e-3 * expected);
}

// With u_ff = v / Kv the error is E = S (R - P_d U_ff), S = 1 / (1 + C_d P_d). The constant
// command v / Kv drives eq. 1 at exactly v in steady state (ZOH of a constant is exact), so
// R - P_d U_ff tends to a constant c (the plant's lag 2 zh / wh times v, plus the start-up
// offset), and a constant through S gives S(1) c = 0 because P_d has its pole at z = 1: the
// steady ramp error is 0. What is left after 10 s is the loop's transient (below e^-50 of the
// 18 mm, as above) and rounding: the bound 1 um is 5e-5 of the error without feed-forward, far
// above both and far below anything a lag would leave.
TEST(JointLoopFeedForward, PdRampErrorWithVelocityFeedForwardVanishes) {
  const double v = 0.25;
  JointLoop with(config(test_pd(), velocity_ff(50)));
  EXPECT_LT(std::fabs(ramp_error(with, v, 10000)), 1e-6);
  // The other sign and speed.
  JointLoop back(config(test_pd(), velocity_ff(50)));
  EXPECT_LT(std::fabs(ramp_error(back, -0.1, 10000)), 1e-6);
}

// Through a ZVD shaper: the shaped ramp is the ramp delayed by the shaper's mean delay, with the
// shaped velocity v once the impulse train has passed (its amplitudes sum to 1), so the same
// argument applies to the error against the shaped reference, which is what the controller
// sees. Were the shaped velocity not the derivative of the shaped position (say the unshaped
// v fed forward during the shaper's 0.2 s), the transient would differ, not the steady state;
// the bound is the same 1 um.
TEST(JointLoopFeedForward, PdRampErrorThroughAZvdShaperVanishes) {
  auto c = config(test_pd(), velocity_ff(50));
  c.shaper = shaping::design_shaper(shaping::ShaperType::kZvd, 15.0, 0.3, 0.05);
  JointLoop with(c);
  EXPECT_LT(std::fabs(ramp_error(with, 0.25, 10000)), 1e-6);
  c.feedforward = {};
  JointLoop without(c);
  const double expected = 0.25 / (test_pd().kp * paper_plant().velocity_gain);
  EXPECT_NEAR(ramp_error(without, 0.25, 10000), expected, 1e-9);
}

// The same argument holds for any law with C_d(1) finite: S(1) = 0 comes from the plant.
TEST(JointLoopFeedForward, FoPdRampErrorWithVelocityFeedForwardVanishes) {
  const double v = 0.25;
  JointLoop without(config(test_fopd()));
  JointLoop with(config(test_fopd(), velocity_ff(50)));
  const double e0 = ramp_error(without, v, 60000);
  const double e1 = ramp_error(with, v, 60000);
  // The slow Oustaloup modes decay the same way in both runs (same poles), so the residue they
  // leave with feed-forward is at most the 0.1 % share allowed above of the error without it.
  EXPECT_LT(std::fabs(e1), 1e-3 * std::fabs(e0));
}

// Switched on mid-move with a ramp of N ticks: up to the switching tick both runs are the same
// loop, so at that tick the command differs only by the feed-forward's first increment,
// (1/N) v_ref / Kv, and the tick-to-tick change of the command is at most that of the loop
// without it plus |v_ref| / (Kv N). During the ramp the feed-forward moves by exactly
// v / (Kv N) per tick (constant shaped velocity).
TEST(JointLoopFeedForward, SwitchedOnMidMoveIsBumpless) {
  const double v = 0.25;
  const std::uint64_t n = 50;
  const std::uint64_t on_tick = 3000;
  auto ff = velocity_ff(n);
  ff.mode = controller::FeedForwardMode::kNone;
  JointLoop off(config(test_pd(), ff));
  JointLoop on(config(test_pd(), ff));
  on.set_feedforward_mode(controller::FeedForwardMode::kVelocity, on_tick);
  off.tick(0.0);
  on.tick(0.0);
  TickSample a_prev{}, b_prev{};
  const double step = v / paper_plant().velocity_gain / static_cast<double>(n);
  for (std::uint64_t k = 1; k < on_tick + 2 * n; ++k) {
    const double sp = k == 1 ? 0.0 : v * static_cast<double>(k - 2) * kTs;
    const double vel = k == 1 ? 0.0 : v;
    const auto a = off.tick(sp, vel, 0.0);
    const auto b = on.tick(sp, vel, 0.0);
    if (k < on_tick) {
      ASSERT_EQ(a.command, b.command) << "tick " << k;
      EXPECT_EQ(b.feedforward, 0.0);
    } else if (k == on_tick) {
      EXPECT_NEAR(b.command - a.command, step, 1e-15);
      const double jump = std::fabs(b.command - b_prev.command);
      EXPECT_LE(jump, std::fabs(a.command - a_prev.command) + step + 1e-15);
    } else if (k < on_tick + n - 1) {
      EXPECT_NEAR(b.feedforward - b_prev.feedforward, step, 1e-12) << "tick " << k;
    } else if (k > on_tick + n) {
      // Ramped in: the whole 1/Kv.
      EXPECT_NEAR(b.feedforward, v / paper_plant().velocity_gain, 1e-12);
    }
    a_prev = a;
    b_prev = b;
  }
}

// Without a ramp the same switch is a jump of the whole v / Kv (the bound above is not idle).
TEST(JointLoopFeedForward, SwitchedOnWithoutRampJumpsByTheWholeFeedForward) {
  const double v = 0.25;
  auto ff = velocity_ff(0);
  ff.mode = controller::FeedForwardMode::kNone;
  JointLoop off(config(test_pd(), ff));
  JointLoop on(config(test_pd(), ff));
  on.set_feedforward_mode(controller::FeedForwardMode::kVelocity, 2000);
  off.tick(0.0);
  on.tick(0.0);
  for (std::uint64_t k = 1; k <= 2000; ++k) {
    const double sp = k == 1 ? 0.0 : v * static_cast<double>(k - 2) * kTs;
    const auto a = off.tick(sp, k == 1 ? 0.0 : v, 0.0);
    const auto b = on.tick(sp, k == 1 ? 0.0 : v, 0.0);
    if (k == 2000) {
      EXPECT_NEAR(b.command - a.command, v / paper_plant().velocity_gain, 1e-15);
    }
  }
}

// Off: a loop given velocities, with feed-forward gains configured but not on (mode none), computes
// what the position-only loop computes, bit for bit (the gains are 1/Kv: were the mode
// ignored, the commands would differ by 0.2/Kv after the ramp).
TEST(JointLoopFeedForward, OffByDefaultChangesNothing) {
  auto off = controller::FeedForwardParams::for_plant(
      paper_plant().velocity_gain, 20.9, 0.418, controller::FeedForwardMode::kVelocity, 0.0, kTs);
  off.mode = controller::FeedForwardMode::kNone;
  JointLoop a(config(test_fopd()));
  JointLoop b(config(test_fopd(), off));
  a.tick(0.0);
  b.tick(0.0);
  for (std::uint64_t k = 1; k < 2000; ++k) {
    const double sp = 0.2 * static_cast<double>(k) * kTs;
    EXPECT_EQ(a.tick(sp).command, b.tick(sp, 0.2, 0.0).command);
  }
}

// A running loop switched between modes (the controller service's CHANGE_FEEDFORWARD reaches the
// same DiscreteLaw::before_update through its FeedForwardHandover) under a reference of constant
// acceleration a from rest: sp = a t^2 / 2, velocity a t, acceleration a, t = i Ts.
//
// Closed forms of the sampled loop (derived here, the continuous ones in feed_forward.hpp). The
// velocity term is held over each sample: u_ff(t) = a t_k / Kv on [t_k, t_k + Ts), the ramp
// a t / Kv minus a sawtooth of mean a Ts / (2 Kv) (its zero-mean part, of period Ts, gives the
// same value at every sample instant once settled: a constant). Through eq. 1,
// x = Kv / (s D(s)) u with D(0) = 1, D'(0) = 2 zh / wh, the ramp gives a t^2/2 - (2 zh/wh) a t
// + const and the mean -a Ts t / 2 + const, so at the samples R - P u_ff = (2 zh/wh + Ts/2) a t
// + const: a ramp of that slope, which the loop follows with the error slope / (C_d(1) Kv)
// (PdRampErrorWithoutFeedForwardIsVOverKpKv; constants vanish through S, S(1) = 0). The
// acceleration term adds the constant 2 zh a / (wh Kv), whose response is (2 zh/wh) a t + const:
//   velocity:      e_ss = (2 zh/wh + Ts/2) a / (Kp Kv)
//   acceleration:  e_ss = (Ts/2) a / (Kp Kv)
// Paper plant (2 zh/wh = 0.04 s, Kv = 45.1), Kp = 0.3, Ts = 1 ms, a = 0.01 m/s^2:
// 29.93 um and 0.3695 um. The PD loop's transient decays below e^-50 within 10 s (above).
namespace {
constexpr double kAcc = 0.01;  // m/s^2
double accel_error(double two_zeta_over_wh, double ts) {
  return (two_zeta_over_wh + ts / 2.0) * kAcc / (test_pd().kp * paper_plant().velocity_gain);
}
// Ticks 0 (hold) and 1 (the planner's hold at 0), then i = 0, 1, ... of the accelerating ramp.
TickSample accel_tick(JointLoop& loop, std::uint64_t k) {
  if (k == 0) return loop.tick(0.0);
  if (k == 1) return loop.tick(0.0, 0.0, 0.0);
  const double t = static_cast<double>(k - 2) * kTs;
  return loop.tick(0.5 * kAcc * t * t, kAcc * t, kAcc);
}
}  // namespace

// Velocity -> acceleration at tick T with a ramp of N ticks: up to T both loops are the same;
// at T only the acceleration term's weight moves, by 1/N, so the command differs by exactly one
// increment of it, g_a a / N (g_a = 2 zh / (wh Kv)), and by that more on each tick of the ramp;
// afterwards the whole g_a a. Ten seconds on, each tracks with its closed-form error.
TEST(JointLoopFeedForward, SwitchedToAccelerationMidMoveMovesOneIncrementAndTracksItsClosedForm) {
  const std::uint64_t n = 50, on_tick = 3000, end = on_tick + 10000;
  auto ff = velocity_ff(n);                              // mode velocity; both gains (for_plant)
  const double ga = 0.04 / paper_plant().velocity_gain;  // 2 zh / (wh Kv)
  ASSERT_NEAR(ff.acceleration_gain, ga, 1e-15);
  JointLoop vel(config(test_pd(), ff));
  JointLoop acc(config(test_pd(), ff));
  acc.set_feedforward_mode(controller::FeedForwardMode::kAcceleration, on_tick);
  const double step = ga * kAcc / static_cast<double>(n);
  TickSample a{}, b{};
  for (std::uint64_t k = 0; k <= end; ++k) {
    const auto a_prev = a, b_prev = b;
    a = accel_tick(vel, k);
    b = accel_tick(acc, k);
    if (k < on_tick) {
      ASSERT_EQ(a.command, b.command) << "tick " << k;
    } else if (k == on_tick) {
      EXPECT_NEAR(b.command - a.command, step, 1e-15);
      EXPECT_LE(std::fabs(b.command - b_prev.command),
                std::fabs(a.command - a_prev.command) + step + 1e-15);
    } else if (k < on_tick + n) {
      EXPECT_NEAR((b.feedforward - a.feedforward) - (b_prev.feedforward - a_prev.feedforward), step,
                  1e-15)
          << "tick " << k;
    } else {
      ASSERT_NEAR(b.feedforward - a.feedforward, ga * kAcc, 1e-15) << "tick " << k;
    }
  }
  EXPECT_NEAR(a.reference - a.position, accel_error(0.04, kTs), 1e-12);
  EXPECT_NEAR(b.reference - b.position, accel_error(0.0, kTs), 1e-12);
}

// Off again (velocity -> none) mid-ramp: at T the command drops by one velocity increment,
// v_T / (Kv N), and the loop returns to the ramp error without feed-forward, v / (Kp Kv)
// (PdRampErrorWithoutFeedForwardIsVOverKpKv), where it had tracked with none (PdRampError...
// Vanishes). Then on once more straight to acceleration: on a ramp (a = 0) the acceleration term
// adds nothing, so the error returns to 0.
TEST(JointLoopFeedForward, SwitchedOffMidMoveRampsOutToTheFeedbackOnlyError) {
  const double v = 0.25;
  const std::uint64_t n = 50, off_tick = 3000, on_tick = 13000, end = 23000;
  JointLoop on(config(test_pd(), velocity_ff(n)));
  JointLoop off(config(test_pd(), velocity_ff(n)));
  off.set_feedforward_mode(controller::FeedForwardMode::kNone, off_tick);
  on.tick(0.0);
  off.tick(0.0);
  const double increment = v / paper_plant().velocity_gain / static_cast<double>(n);
  double e_off = 0.0;
  for (std::uint64_t k = 1; k <= end; ++k) {
    if (k == on_tick + 1) off.set_feedforward_mode(controller::FeedForwardMode::kAcceleration, k);
    const double sp = k == 1 ? 0.0 : v * static_cast<double>(k - 2) * kTs;
    const double vel = k == 1 ? 0.0 : v;
    const auto a = on.tick(sp, vel, 0.0);
    const auto b = off.tick(sp, vel, 0.0);
    if (k < off_tick) {
      ASSERT_EQ(a.command, b.command) << "tick " << k;
    }
    if (k == off_tick) {
      EXPECT_NEAR(b.command - a.command, -increment, 1e-15);
    }
    if (k == on_tick) e_off = b.reference - b.position;
    if (k == end) {
      EXPECT_LT(std::fabs(a.reference - a.position), 1e-6);
      EXPECT_LT(std::fabs(b.reference - b.position), 1e-6);
    }
  }
  EXPECT_NEAR(e_off, v / (test_pd().kp * paper_plant().velocity_gain), 1e-9);
}

}  // namespace
}  // namespace bolter::simulation
