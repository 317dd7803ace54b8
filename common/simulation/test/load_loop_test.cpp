// The sampled position loop (discrete controller -> ZOH eq. 1 with its load path) held against a
// constant load force: the steady-state error of P / PD control from the final-value theorem, and
// its removal by the integral of PID.
#include <gtest/gtest.h>

#include <cmath>

#include "bolter/analysis/tuning.hpp"
#include "bolter/controller/discrete_controller.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/load.hpp"

namespace bc = bolter::controller;
namespace bp = bolter::plant;

namespace {

constexpr double kTs = 1e-3;
constexpr double kMass = 2000.0;  // moving mass m_t, kg
constexpr double kRef = 0.4;      // m

// The loop in the order of the timing contract (joint_loop.hpp): y_k, u_k = C(r, y_k), plant
// advanced with u_k and the load force of tick k held. Returns the error r - y after `ticks`.
struct Loop {
  bp::DiscreteLinearPlant plant;
  bc::DiscreteController c;
  double u = 0.0;
  Loop(const bc::ControllerGains& g, double ts) : plant(bp::paper_plant(), ts) {
    const auto path = bp::linear_load_path(bp::paper_plant(), kMass);
    plant.set_load_path(path.compliance_m_s_n, path.lead_s);
    plant.reset(kRef);
    bc::ControllerParams p;
    p.gains = g;
    p.sample_time_s = ts;
    p.output_min = -1.0;
    p.output_max = 1.0;
    EXPECT_TRUE(c.configure(p).ok());
    c.activate(kRef, 0.0);
  }
  double run(int ticks, const bp::LoadSpec& load, int& k) {
    for (int i = 0; i < ticks; ++i, ++k) {
      u = c.update(kRef, plant.position());
      plant.step(u, load.force_at(k * kTs));
    }
    return kRef - plant.position();
  }
};

bc::ControllerGains gains(bc::ControllerType type, double kp, double kd, double ki) {
  bc::ControllerGains g;
  g.type = type;
  g.kp = kp;
  g.kd = kd;
  g.ki = ki;
  return g;
}

}  // namespace

// Final value theorem. Plant (load.hpp, F the parameter-file force, positive extends):
//   X = G U + G_F F,  G = Kv / (s D),  G_F = c (1 + T s) / (s D),  D(0) = 1,  c = K_ce/A^2
// Controller u = Kp (e + Kd s e) in plant input units (the code's Kp multiplies the whole law:
// discrete_controller.hpp), so C(0) = Kp. With R = r/s held and F(s) = F/s:
//   E = R - X = R / (1 + C G) - G_F F / (s (1 + C G))
//   e_ss = lim_{s->0} s E = 0 - lim G_F F / (1 + C G) = - (c / s) F / (Kp Kv / s) = - c F/(Kp Kv)
// (the same holds for the discrete loop: at rest x' = 0 needs Kv u + c F = 0 and the derivative
// of a constant error is zero, so u_ss = Kp e_ss). c = 2 zeta_h / (omega_h m_t) (load.hpp):
// paper plant, m_t = 2000 kg: c = 2.0e-5 m/s/N; F = 1500 N, Kp = 0.2: e_ss = -3.33 mm.
TEST(LoadedLoop, ProportionalControlSettlesOffTheReferenceByTheClosedFormError) {
  const bp::LinearPlant p = bp::paper_plant();
  const double f = 1500.0, kp = 0.2;
  const double c = 2.0 * p.zeta_h / (p.omega_h * kMass);
  const double expected = -c * f / (kp * p.velocity_gain);
  EXPECT_NEAR(bp::p_control_steady_error(f, kp, p, kMass), expected, 1e-15);
  // P (pd with Kd = 0) and PD (Kd = 0.02 s): the same e_ss. The loop (Kp Kv = 9 1/s, below the
  // limit 2 zeta wh = 17.5 of P control on eq. 1) settles within 8 s to far below 1e-6.
  for (const double kd : {0.0, 0.02}) {
    Loop loop(gains(bc::ControllerType::kPd, kp, kd, 0.0), kTs);
    int k = 0;
    const double e = loop.run(8000, bp::LoadSpec{f, 0.0, 0.0, 0.0}, k);
    EXPECT_NEAR(e, expected, 1e-6 * std::abs(expected)) << "kd = " << kd;
    EXPECT_NEAR(loop.u, kp * expected, 1e-6 * std::abs(kp * expected));
  }
  // A step of the load mid-run (1500 N at 0, +2500 N at 3 s): the error follows the total force.
  Loop loop(gains(bc::ControllerType::kPd, kp, 0.02, 0.0), kTs);
  int k = 0;
  const bp::LoadSpec step{f, 3.0, 2500.0, 0.0};
  EXPECT_NEAR(loop.run(2900, step, k), expected, 1e-5 * std::abs(expected));
  EXPECT_NEAR(loop.run(8000, step, k), -c * (f + 2500.0) / (kp * p.velocity_gain),
              1e-6 * std::abs(expected));
}

// PID: C(s) = Kp (1 + Ki/s) (Kd = 0) has C(0) = inf, so e_ss = 0 and u_ss = -c F / Kv (the valve
// opening that cancels the load's velocity). How fast: the closed loop's characteristic
// polynomial  P(s) = s^2 D(s) + Kp Kv (s + Ki),  D(s) = s^2/wh^2 + 2 zeta s/wh + 1,
// has a slow real root sigma near -Ki (Newton from 0 below); the error decays as exp(sigma t)
// once the faster P-like modes (|Re| >= ~4 1/s) have died out. So: the ratio of the error at two
// late times equals exp(sigma dt) (2 %: the discrete loop's pole is exp(sigma Ts) to O(Ts)), and
// after 20 / |sigma| s the error is below exp(-20) ~ 2e-9 times its amplitude, bounded here by
// 1e-6 of the P-control error (amplitude at most 500 times e_ss(P)).
// The controller has anti-windup (ControllerParams::anti_windup, clamping by default); the output
// stays far inside its limits here (|u| ~ 7e-4), so it does not act.
TEST(LoadedLoop, IntegralActionRemovesTheLoadErrorAtTheSlowClosedLoopRate) {
  const bp::LinearPlant p = bp::paper_plant();
  const double f = 1500.0, kp = 0.2, ki = 1.0;
  const double c = 2.0 * p.zeta_h / (p.omega_h * kMass);
  const double e_p = c * f / (kp * p.velocity_gain);
  const double wh = p.omega_h, z = p.zeta_h, k = kp * p.velocity_gain;
  const auto poly = [&](double s) {
    return s * s * (s * s / (wh * wh) + 2.0 * z * s / wh + 1.0) + k * (s + ki);
  };
  const auto dpoly = [&](double s) {
    return 4.0 * s * s * s / (wh * wh) + 6.0 * z * s * s / wh + 2.0 * s + k;
  };
  double sigma = 0.0;
  for (int i = 0; i < 50; ++i) sigma -= poly(sigma) / dpoly(sigma);
  ASSERT_LT(std::abs(poly(sigma)), 1e-9);
  ASSERT_LT(sigma, 0.0);
  Loop loop(gains(bc::ControllerType::kPid, kp, 0.0, ki), kTs);
  int tick = 0;
  const bp::LoadSpec load{f, 0.0, 0.0, 0.0};
  const double e1 = loop.run(8000, load, tick);
  const double e2 = loop.run(2000, load, tick);
  EXPECT_NEAR(e2 / e1, std::exp(sigma * 2.0), 0.02 * std::exp(sigma * 2.0));
  const int rest = static_cast<int>(std::ceil(20.0 / -sigma / kTs));
  const double e_end = loop.run(rest, load, tick);
  EXPECT_LT(std::abs(e_end), 1e-6 * e_p);
  EXPECT_NEAR(loop.u, -c * f / p.velocity_gain, 1e-6 * c * f / p.velocity_gain);
}

// The laws tuned with an integral (analysis::tune_fopid, tune_pid: section 3's constraints and the
// integral's corner a decade below w_cg) have C(0) = inf, so by the final-value theorem above
// e_ss = 0 under the constant force, where the fopd tuned to the same (w_cg, pm) settles near
// -c F / (Kp Kv): its discrete s^mu has a small DC gain D0 (the approximation band's low edge),
// so u_ss = Kp (1 + Kd D0) e_ss and the error is that divided by (1 + Kd D0), still more than
// half of it. At rest only the integrator can hold the valve at u_ss = -c F / Kv. The slow mode
// is set by Ki (w_i = 2 and 1 rad/s); after 40 s (40 or more time constants 1/w_i) the error is
// bounded here by 1e-4 of the fopd's.
TEST(LoadedLoop, LawsTunedWithAnIntegralLeaveNoErrorWhereTheFopdTunedAlikeDoesNot) {
  namespace ba = bolter::analysis;
  const bp::LinearPlant p = bp::paper_plant();
  const double f = 1500.0, w = 20.0, pm = 45.0;
  const double c = 2.0 * p.zeta_h / (p.omega_h * kMass);
  const ba::TuningResult fo = ba::tune_fopd(p, w, pm);
  ASSERT_TRUE(fo.feasible) << fo.reason;
  const double e_fopd = -c * f / (fo.gains.kp * p.velocity_gain);
  {
    Loop loop(fo.gains, kTs);
    int k = 0;
    const double e = loop.run(10000, bp::LoadSpec{f, 0.0, 0.0, 0.0}, k);
    EXPECT_LT(e, 0.5 * e_fopd);  // both negative: at least half the closed-form error remains
  }
  for (const auto& t : {ba::tune_fopid(p, w, pm, {10.0, 1.0}), ba::tune_pid(p, 10.0, 70.0, {})}) {
    ASSERT_TRUE(t.feasible) << t.reason;
    Loop loop(t.gains, kTs);
    int k = 0;
    const bp::LoadSpec load{f, 0.0, 0.0, 0.0};
    const double e_40 = loop.run(40000, load, k);
    EXPECT_LT(std::abs(e_40), 1e-4 * std::abs(e_fopd))
        << bolter::controller::type_name(t.gains.type);
    EXPECT_NEAR(loop.u, -c * f / p.velocity_gain, 1e-3 * c * f / p.velocity_gain);
  }
}
