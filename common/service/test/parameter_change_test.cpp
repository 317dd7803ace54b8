// Judging a change of a running joint's law: accepted or refused with the reason, against the
// joint's design model. Expected values from closed forms: the Routh-Hurwitz bound of a PD loop on
// eq. 1 and the tuner's own three conditions evaluated on G(jw) C(jw) directly.
#include "bolter/services/parameter_change.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace bolter::services {
namespace {

// eq. 1 with round numbers, and an FO-PD law with mu = 1 (an ideal PD: a polynomial loop).
JointSetup joint(double kp, double kd, double mu = 1.0) {
  JointSetup s;
  s.id = 3;
  s.name = "boom_extend";
  s.design_plant.velocity_gain = 2.0;  // Kv
  s.design_plant.omega_h = 40.0;       // wh
  s.design_plant.zeta_h = 0.2;
  s.controller.gains.type = controller::ControllerType::kFoPd;
  s.controller.gains.kp = kp;
  s.controller.gains.kd = kd;
  s.controller.gains.mu = mu;
  s.controller.output_min = -1.0;
  s.controller.output_max = 1.0;
  return s;
}

// Characteristic polynomial of 1 + kp (1 + kd s) Kv / (s (s^2/wh^2 + 2 zeta s / wh + 1)):
//   s^3/wh^2 + (2 zeta/wh) s^2 + (1 + kp Kv kd) s + kp Kv = 0.
// Routh: stable iff (2 zeta/wh)(1 + kp Kv kd) > kp Kv / wh^2, i.e. for kd < 1/(2 zeta wh)
//   kp < (2 zeta / wh) / (Kv (1/wh^2 - 2 zeta kd / wh)).
double routh_kp_limit(double kv, double wh, double zeta, double kd) {
  return (2.0 * zeta / wh) / (kv * (1.0 / (wh * wh) - 2.0 * zeta * kd / wh));
}

ChangeRequest set(std::optional<double> kp, std::optional<double> kd = std::nullopt,
                  std::optional<double> mu = std::nullopt) {
  ChangeRequest r;
  r.kind = ChangeKind::kSetGains;
  r.kp = kp;
  r.kd = kd;
  r.mu = mu;
  return r;
}

TEST(ParameterChange, GainsInsideTheRouthBoundAreAcceptedAndJustOutsideRefusedAsUnstable) {
  const double kd = 0.005;
  const double limit = routh_kp_limit(2.0, 40.0, 0.2, kd);  // 8.70
  ASSERT_GT(limit, 0.0);
  const auto current = joint(0.1 * limit, kd);
  const auto inside = evaluate_change(current, set(0.9 * limit, kd));
  EXPECT_TRUE(inside.accepted) << inside.reason;
  EXPECT_DOUBLE_EQ(inside.params.gains.kp, 0.9 * limit);
  EXPECT_DOUBLE_EQ(inside.params.gains.kd, kd);
  const auto outside = evaluate_change(current, set(1.1 * limit, kd));
  EXPECT_FALSE(outside.accepted);
  EXPECT_NE(outside.reason.find("unstable"), std::string::npos) << outside.reason;
  EXPECT_NE(outside.reason.find("right half plane"), std::string::npos) << outside.reason;
}

TEST(ParameterChange, GainsNotGivenKeepTheValuesInEffect) {
  const auto current = joint(0.5, 0.01, 0.7);
  const auto d = evaluate_change(current, set(0.6));
  ASSERT_TRUE(d.accepted) << d.reason;
  EXPECT_EQ(d.params.gains.kp, 0.6);
  EXPECT_EQ(d.params.gains.kd, 0.01);
  EXPECT_EQ(d.params.gains.mu, 0.7);
  EXPECT_EQ(d.params.output_max, 1.0);  // the rest of the law is the joint's
  EXPECT_NE(d.summary.find("kp=0.6"), std::string::npos) << d.summary;
}

TEST(ParameterChange, BadValuesAreRefusedNamingTheParameter) {
  const auto current = joint(0.5, 0.01, 0.7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    ChangeRequest request;
    const char* expect;
  };
  const Case cases[] = {
      {set(nan), "kp must be a finite number"},
      {set(std::nullopt, inf), "kd must be a finite number"},
      {set(-0.5), "kp must be > 0"},
      {set(std::nullopt, -0.1), "kd must be >= 0"},
      {set(std::nullopt, std::nullopt, 2.5), "gains.mu must be in (0, 2)"},
      {set(std::nullopt), "no gain given"},
  };
  for (const auto& c : cases) {
    const auto d = evaluate_change(current, c.request);
    EXPECT_FALSE(d.accepted) << c.expect;
    EXPECT_NE(d.reason.find(c.expect), std::string::npos) << d.reason;
  }
}

TEST(ParameterChange, ATuneMeetsTheSpecOnTheJointsModel) {
  const auto current = joint(0.5, 0.01, 0.7);
  ChangeRequest r;
  r.kind = ChangeKind::kTune;
  // At 30 rad/s the plant's phase is -90 - atan(2 zeta r / (1 - r^2)) = -124.4 deg (r = 0.75):
  // 70 deg of margin needs 14.4 deg of lead.
  r.wcg_rad_s = 30.0;
  r.phase_margin_deg = 70.0;
  const auto d = evaluate_change(current, r);
  ASSERT_TRUE(d.accepted) << d.reason;
  // Section 3's conditions, evaluated here on G(jw) C(jw): |L(j wcg)| = 1, arg L = -180 + pm.
  const auto& g = d.params.gains;
  const auto L = [&](double w) {
    const std::complex<double> s(0.0, w);
    const auto wh = 40.0;
    const auto G = 2.0 / (s * (s * s / (wh * wh) + (2.0 * 0.2 / wh) * s + 1.0));
    return G * g.kp * (1.0 + g.kd * std::pow(s, std::complex<double>(g.mu, 0.0)));
  };
  EXPECT_NEAR(std::abs(L(30.0)), 1.0, 1e-6);
  EXPECT_NEAR(std::arg(L(30.0)) * 180.0 / std::numbers::pi, -180.0 + 70.0, 1e-4);
  // Flat phase at the crossover (the third condition).
  const double h = 1e-4;
  EXPECT_NEAR((std::arg(L(30.0 + h)) - std::arg(L(30.0 - h))) / (2 * h), 0.0, 1e-5);
  EXPECT_NE(d.summary.find("tuned for wcg 30 rad/s"), std::string::npos) << d.summary;
}

TEST(ParameterChange, AnInvalidOrInfeasibleTuneIsRefusedNamingTheSpec) {
  const auto current = joint(0.5, 0.01, 0.7);
  ChangeRequest r;
  r.kind = ChangeKind::kTune;
  r.wcg_rad_s = -1.0;
  r.phase_margin_deg = 60.0;
  auto d = evaluate_change(current, r);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("tuning (wcg -1 rad/s"), std::string::npos) << d.reason;
  r.wcg_rad_s = 30.0;
  r.phase_margin_deg = 200.0;
  d = evaluate_change(current, r);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("phase margin 200"), std::string::npos) << d.reason;
}

// A pid joint is retuned by tune_pid (its integral's corner at the default w_cg / 10): the
// accepted gains meet the spec (tune_pid's own tests check it on the exact loop), and Ki changes
// with the crossover: Ki = w_cg / 10 = 0.8 1/s. At 8 rad/s this design plant's phase is
// -90 - atan2(2 zeta x, 1 - x^2) = -94.76 deg (x = 0.2), and the pid's phase constraint is
// Kd w = tan(lead) + Ki / w: an 80 deg margin needs lead -5.24 deg, tan = -0.092, so Kd w = 0.008
// > 0 (accepted); a 60 deg margin needs -25.24 deg, tan = -0.471, so Kd w < 0: refused with the
// tuner's reason.
TEST(ParameterChange, APidJointIsRetunedWithItsIntegral) {
  auto current = joint(0.5, 0.01, 0.7);
  current.controller.gains.type = controller::ControllerType::kPid;
  current.controller.gains.mu = 1.0;
  current.controller.gains.ki = 1.0;
  ChangeRequest r;
  r.kind = ChangeKind::kTune;
  r.wcg_rad_s = 8.0;
  r.phase_margin_deg = 80.0;
  auto d = evaluate_change(current, r);
  ASSERT_TRUE(d.accepted) << d.reason;
  EXPECT_NEAR(d.params.gains.ki, 0.8, 1e-12);
  r.phase_margin_deg = 60.0;
  d = evaluate_change(current, r);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("the plant needs no lead"), std::string::npos) << d.reason;
}

// The mass at the bit of CHANGE_LOAD: NaN keeps it; a value must be inside gravity.bit_mass_kg's
// schema range [0, 1e5) kg.
TEST(LoadChangeDecision, ABitMassIsKeptWhenNaNAndRefusedOutOfRange) {
  EXPECT_FALSE(evaluate_load_change(0.0).bit_mass_kg.has_value());
  const auto d = evaluate_load_change(0.0, std::nan(""), 40.0);
  ASSERT_TRUE(d.accepted) << d.reason;
  EXPECT_EQ(d.bit_mass_kg, 40.0);
  EXPECT_FALSE(d.payload_kg.has_value());
  EXPECT_EQ(d.summary, "force 0 N, bit mass 40 kg");
  for (const double bad : {-1.0, 1e5, std::numeric_limits<double>::infinity()}) {
    const auto r = evaluate_load_change(0.0, std::nan(""), bad);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.reason.find("bit_mass_kg must be in [0, 100000) kg"), std::string::npos)
        << r.reason;
  }
}

// The payload of CHANGE_LOAD: NaN keeps the one in effect; a value must be inside
// plant.load.payload_mass_kg's schema range [0, 1e6) kg.
TEST(LoadChangeDecision, APayloadIsKeptWhenNaNAndRefusedOutOfRange) {
  EXPECT_FALSE(evaluate_load_change(100.0).payload_kg.has_value());
  const auto d = evaluate_load_change(100.0, 300.0);
  ASSERT_TRUE(d.accepted);
  EXPECT_EQ(d.payload_kg, 300.0);
  EXPECT_EQ(d.summary, "force 100 N, payload 300 kg");
  EXPECT_TRUE(evaluate_load_change(0.0, 0.0).accepted);
  for (const double bad : {-1.0, 1e6, std::numeric_limits<double>::infinity()}) {
    const auto r = evaluate_load_change(0.0, bad);
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.reason.find("payload_mass_kg must be"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find(fmt::format("got {}", bad)), std::string::npos) << r.reason;
  }
}

}  // namespace
}  // namespace bolter::services

namespace bolter::services {
namespace {

TEST(ShaperChangeDecision, AnExplicitModeGivesTheClosedFormShaper) {
  const auto current = joint(0.5, 0.01, 0.7);
  const auto d = evaluate_shaper_change(current, {"zv", false, 20.0, 0.1});
  ASSERT_TRUE(d.accepted) << d.reason;
  ASSERT_TRUE(d.shaper);
  // ZV: K = exp(-zeta pi / sqrt(1 - zeta^2)), amplitudes 1/(1+K), K/(1+K), the second impulse
  // half a damped period later.
  const double wd = 20.0 * std::sqrt(1.0 - 0.01);
  const double K = std::exp(-0.1 * std::numbers::pi / std::sqrt(1.0 - 0.01));
  ASSERT_EQ(d.shaper->impulses.size(), 2u);
  EXPECT_NEAR(d.shaper->impulses[0].amplitude, 1.0 / (1.0 + K), 1e-12);
  EXPECT_NEAR(d.shaper->impulses[1].amplitude, K / (1.0 + K), 1e-12);
  EXPECT_NEAR(d.shaper->impulses[0].time_s, 0.0, 1e-15);
  EXPECT_NEAR(d.shaper->impulses[1].time_s, std::numbers::pi / wd, 1e-12);
}

TEST(ShaperChangeDecision, NoneIsPassThroughAndAutoDesignsOnTheLoop) {
  const auto current = joint(0.5, 0.01, 0.7);
  auto d = evaluate_shaper_change(current, {"none", false, 0.0, 0.0});
  EXPECT_TRUE(d.accepted) << d.reason;
  EXPECT_FALSE(d.shaper.has_value());
  d = evaluate_shaper_change(current, {"zvd", true, 0.0, 0.0});
  ASSERT_TRUE(d.accepted) << d.reason;
  ASSERT_TRUE(d.shaper);
  EXPECT_EQ(d.shaper->impulses.size(), 3u);  // ZVD: three impulses
  EXPECT_NE(d.summary.find("auto"), std::string::npos) << d.summary;
}

TEST(ShaperChangeDecision, BadShaperRequestsAreRefusedNamingTheProblem) {
  const auto current = joint(0.5, 0.01, 0.7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(evaluate_shaper_change(current, {"zzz", true, 0, 0})
                .reason.find("unknown shaper type 'zzz' (known: none, zv, zvd"),
            std::string::npos);
  EXPECT_NE(evaluate_shaper_change(current, {"zv", false, nan, 0.1}).reason.find("omega must be"),
            std::string::npos);
  EXPECT_NE(evaluate_shaper_change(current, {"zv", false, 20.0, 1.0}).reason.find("zeta must be"),
            std::string::npos);
  // auto on an unstable loop: no closed-loop mode to design on.
  const auto unstable = joint(1.1 * routh_kp_limit(2.0, 40.0, 0.2, 0.005), 0.005);
  const auto d = evaluate_shaper_change(unstable, {"zvd", true, 0, 0});
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.reason.find("shaper zvd auto: "), std::string::npos) << d.reason;
}

// CHANGE_FEEDFORWARD: the schema's modes, with the joint's own gains (1/Kv = 0.5 here, Kv = 2).
TEST(FeedForwardChangeDecision, TheSchemasModesAreAcceptedOthersRefusedNamingThem) {
  auto current = joint(0.5, 0.01, 0.7);
  current.feedforward = controller::FeedForwardParams::for_plant(
      2.0, 40.0, 0.2, controller::FeedForwardMode::kNone, 0.05, 1e-3);
  for (const auto m : {controller::FeedForwardMode::kNone, controller::FeedForwardMode::kVelocity,
                       controller::FeedForwardMode::kAcceleration}) {
    const auto d = evaluate_feedforward_change(current, std::string(controller::mode_name(m)));
    ASSERT_TRUE(d.accepted) << d.reason;
    EXPECT_EQ(d.mode, m);
  }
  EXPECT_NE(evaluate_feedforward_change(current, "velocity").summary.find("1/Kv=0.5"),
            std::string::npos);
  for (const std::string bad : {"jerk", "", "Velocity"})
    EXPECT_EQ(
        evaluate_feedforward_change(current, bad).reason,
        fmt::format("unknown feed-forward mode '{}' (known: none, velocity, acceleration)", bad));
}

// CHANGE_LOAD: finite and inside plant.load.force_n's schema range, the open (-1e7, 1e7) N.
TEST(LoadChangeDecision, NonFiniteOrOutOfRangeForcesAreRefusedNamingTheValue) {
  EXPECT_TRUE(evaluate_load_change(-5000.0).accepted);
  EXPECT_EQ(evaluate_load_change(-5000.0).force_n, -5000.0);
  EXPECT_TRUE(evaluate_load_change(9.99e6).accepted);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(evaluate_load_change(std::nan("")).reason, "force_n must be a finite number, got nan");
  EXPECT_EQ(evaluate_load_change(-inf).reason, "force_n must be a finite number, got -inf");
  for (const double out : {1e7, -1e7, 2e7}) {
    const auto d = evaluate_load_change(out);
    EXPECT_FALSE(d.accepted);
    EXPECT_NE(d.reason.find("force_n must be"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find(fmt::format("got {}", out)), std::string::npos) << d.reason;
  }
}

}  // namespace
}  // namespace bolter::services
