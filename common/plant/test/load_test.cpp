// External load on both plant models: eq. 1's load path, the loaded rest point of the nonlinear
// cylinder, its creep with the valve closed, the payload's omega_h and the loaded linearisation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/linearization.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bp = bolter::plant;

namespace {
constexpr double kTs = 1e-3;
constexpr double kMass = 2000.0;  // m_t of the linear model, kg
}  // namespace

TEST(LinearLoad, ConstantForceWithValveClosedDriftsAlongTheAsymptoteOfTheLoadPath) {
  // X/F = c (1 + T s) / (s (s^2/wh^2 + 2 z s/wh + 1)) for a step F at t = 0. Its position
  // asymptote (partial fractions at the double pole s = 0):
  //   x(t) -> c F (t + T - 2 z / wh)
  // the transient decays as exp(-z wh t): at 3 s exp(-26), far below the tolerance.
  // The force acts on the bare mass at first (load.hpp: high-frequency limit -1/(m s^2)), so
  // after one sample v ~ F Ts / m.
  const bp::LinearPlant p = bp::paper_plant();
  const auto path = bp::linear_load_path(p, kMass);
  EXPECT_NEAR(path.compliance_m_s_n, 2.0 * 0.418 / (20.9 * kMass), 1e-3 * path.compliance_m_s_n);
  EXPECT_NEAR(path.lead_s, 1.0 / (2.0 * 0.418 * 20.9), 1e-3 * path.lead_s);
  bp::DiscreteLinearPlant d(p, kTs);
  d.set_load_path(path.compliance_m_s_n, path.lead_s);
  const double f = 1500.0;
  d.step(0.0, f);
  EXPECT_NEAR(d.velocity(), f * kTs / kMass, 0.02 * f * kTs / kMass);
  for (int k = 1; k < 3000; ++k) d.step(0.0, f);
  const double t = 3.0, z = p.zeta_h, wh = p.omega_h;
  const double expected = path.compliance_m_s_n * f * (t + path.lead_s - 2.0 * z / wh);
  EXPECT_NEAR(d.position(), expected, 1e-9 + 1e-9 * std::abs(expected));
  EXPECT_NEAR(d.velocity(), path.compliance_m_s_n * f, 1e-9);
}

TEST(LinearLoad, PayloadScalesOmegaAndZetaByTheMassRatio) {
  // omega_h ~ 1/sqrt(m_t), zeta_h ~ sqrt(m_t) (load.hpp), Kv unchanged.
  const bp::LinearPlant p = bp::paper_plant();
  const auto q = bp::with_payload(p, kMass, 1500.0);
  EXPECT_NEAR(q.omega_h, p.omega_h * std::sqrt(2000.0 / 3500.0), 1e-12);
  EXPECT_NEAR(q.zeta_h, p.zeta_h * std::sqrt(3500.0 / 2000.0), 1e-12);
  EXPECT_EQ(q.velocity_gain, p.velocity_gain);
  EXPECT_THROW(bp::with_payload(p, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(bp::validate(bp::LoadSpec{0.0, -1.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(CylinderLoad, RestPointUnderLoadBalancesTheForces) {
  // At a rest point v = 0 and v' = 0: A_a p_a - A_b p_b + F = 0 (B v = 0). Held there (the rest
  // spool as command) the piston stays put.
  for (const double f : {-20e3, -5e3, 0.0, 8e3}) {
    auto p = bp::with_load(bp::table1_cylinder(), bp::LoadSpec{f, 0.0, 0.0, 0.0});
    p.spool = bp::SpoolModel::kIdeal;
    bp::NonlinearCylinder c(p);
    const auto s = c.state();
    const double balance = p.area_a_m2 * s.pressure_a - p.area_b_m2 * s.pressure_b + f;
    EXPECT_NEAR(balance, 0.0, 1e-6 * p.area_a_m2 * p.supply_pressure_pa) << "F = " << f;
    const double x0 = c.position();
    const double hold = s.spool * p.spool_max_m;
    for (int k = 0; k < 2000; ++k) c.step(hold, kTs);
    EXPECT_NEAR(c.position(), x0, 1e-9) << "F = " << f;
    const auto e = c.state();
    EXPECT_NEAR(p.area_a_m2 * e.pressure_a - p.area_b_m2 * e.pressure_b + f, 0.0,
                1e-6 * p.area_a_m2 * p.supply_pressure_pa);
  }
}

TEST(CylinderLoad, ClosedValveCreepsAtTheLeakageVelocity) {
  // Valve centred (no orifice flow), leakage G from each chamber to P and to T, p_n = (p_s+p_t)/2:
  //   Q_A = 2 G (p_n - p_a) = A_a v,   Q_B = 2 G (p_n - p_b) = -A_b v      (steady creep, p' = 0)
  //   A_a p_a - A_b p_b - B v + F = 0                                      (v' = 0)
  // -> v = (F + (A_a - A_b) p_n) / (B + (A_a^2 + A_b^2) / (2 G)).
  // (For A_a = A_b: v = (K_ce/A^2) F / (1 + B K_ce/A^2) with K_ce = G, eq. 1's load path.)
  // G is raised to 1e-8 so that the chambers settle within the run (tau ~ V_a / (2 beta G) ~
  // 0.15 s at x = 0.3 m, V_a = 2e-3 m^3).
  auto p = bp::table1_cylinder();
  p.spool = bp::SpoolModel::kIdeal;
  p.leakage_m3_s_pa = 1e-8;
  const double pn = 0.5 * (p.supply_pressure_pa + p.tank_pressure_pa);
  const double f = -(p.area_a_m2 - p.area_b_m2) * pn + 400.0;  // 400 N beyond the null balance
  p.external_force_n = f;
  p.initial_position_m = 0.3;
  bp::NonlinearCylinder c(p);
  c.set_state({0.0, 0.0, 0.3, 0.0, pn, pn});
  for (int k = 0; k < 6000; ++k) c.step(0.0, kTs);
  const double v =
      (f + (p.area_a_m2 - p.area_b_m2) * pn) /
      (p.viscous_friction_n_s_m +
       (p.area_a_m2 * p.area_a_m2 + p.area_b_m2 * p.area_b_m2) / (2.0 * p.leakage_m3_s_pa));
  EXPECT_GT(v, 0.0);
  EXPECT_NEAR(c.state().velocity, v, 1e-3 * v);
}

TEST(CylinderLoad, PayloadLowersOmegaByTheSquareRootOfTheMassRatio) {
  // Symmetric cylinder at the null point: omega_h = sqrt(a0/a2), a2 = V_t m/(4 beta A^2),
  // a0 = 1 + B K_ce/A^2 independent of m (linearization.hpp), so omega_h(m0 + m) / omega_h(m0)
  // = sqrt(m0 / (m0 + m)) exactly; the numeric linearisation of the simulated cylinder agrees to
  // its differencing accuracy.
  const auto p0 = bp::paper_equivalent_cylinder();
  const double m0 = p0.mass_kg;
  for (const double m : {500.0, 2000.0, 6000.0}) {
    const auto p1 = bp::with_load(p0, bp::LoadSpec{0.0, 0.0, 0.0, m});
    const double ratio = std::sqrt(m0 / (m0 + m));
    const double w0 = bp::symmetric_closed_form(p0).omega_h;
    EXPECT_NEAR(bp::symmetric_closed_form(p1).omega_h / w0, ratio, 1e-12);
    const bp::NonlinearCylinder c0(p0), c1(p1);
    const auto r0 = bp::find_rest_point(c0, 0.5 * p0.stroke_m);
    const auto r1 = bp::find_rest_point(c1, 0.5 * p1.stroke_m);
    ASSERT_TRUE(r0 && r1);
    const double n0 = bp::linearize_numerically(c0, *r0).plant.omega_h;
    const double n1 = bp::linearize_numerically(c1, *r1).plant.omega_h;
    EXPECT_NEAR(n1 / n0, ratio, 1e-4);
  }
}

TEST(CylinderLoad, LoadLowersTheLinearisedGainAsTheSquareRootOfTheMarginToSupply) {
  // Symmetric cylinder at mid-stroke held against a load F: p_a - p_b = -F/A. To keep the rest
  // pressures off the null against the leakage the valve opens slightly on the side whose edges
  // see (p_s - |F|/A)/2 each (F > 0: A->T and P->B; F < 0: P->A and B->T), so the flow gain at
  // the loaded rest point is
  //   K_q(F) = Cd w sqrt(2/rho) phi((p_s - p_t - |F|/A) / 2),  Kv = K_q / (A a0)
  // (phi the regularised square root, nonlinear_cylinder.hpp), i.e. Kv(F)/Kv(0) ~ sqrt(1 -
  // |F|/(A p_s)): the classical K_q ~ sqrt(p_s - p_L). omega_h moves only through K_c (the open
  // edges' small pressure slope) in a0: it stays within 1 %.
  const auto p0 = bp::paper_equivalent_cylinder();
  const auto phi = [&](double dp) {
    return dp / std::sqrt(std::abs(dp) + p0.transition_pressure_pa);
  };
  const double span = p0.supply_pressure_pa - p0.tank_pressure_pa;
  const bp::NonlinearCylinder c0(p0);
  const auto m0 = bp::linearize_numerically(c0, *bp::find_rest_point(c0, 0.5 * p0.stroke_m)).plant;
  std::printf("load F (N)   Kv (1/s)   Kv/Kv0   expected   omega_h (rad/s)   zeta_h\n");
  std::printf("%10.0f %10.3f %8.4f %10.4f %17.3f %8.4f\n", 0.0, m0.velocity_gain, 1.0, 1.0,
              m0.omega_h, m0.zeta_h);
  for (const double f : {-27e3, -10e3, 10e3, 27e3}) {
    const auto p = bp::with_load(p0, bp::LoadSpec{f, 0.0, 0.0, 0.0});
    const bp::NonlinearCylinder c(p);
    const auto rest = bp::find_rest_point(c, 0.5 * p.stroke_m);
    ASSERT_TRUE(rest) << "F = " << f;
    const auto m = bp::linearize_numerically(c, *rest).plant;
    const double expected = phi(0.5 * (span - std::abs(f) / p.area_a_m2)) / phi(0.5 * span);
    std::printf("%10.0f %10.3f %8.4f %10.4f %17.3f %8.4f\n", f, m.velocity_gain,
                m.velocity_gain / m0.velocity_gain, expected, m.omega_h, m.zeta_h);
    EXPECT_NEAR(m.velocity_gain / m0.velocity_gain, expected, 0.01 * expected) << "F = " << f;
    EXPECT_NEAR(m.omega_h / m0.omega_h, 1.0, 0.01) << "F = " << f;
  }
}

TEST(LinearLoad, LoadPathEqualsTheHydraulicQuantitiesItStandsFor) {
  // A cylinder given by its physics (Merritt, ch. 5, no viscous friction): area A, total volume
  // V_t, bulk modulus b, leakage-pressure coefficient K_ce, moving mass m. Its eq. 1 mode:
  //   omega_h = sqrt(4 b A^2 / (V_t m)),  zeta_h = (K_ce / A) sqrt(b m / V_t).
  // The load path must then be K_ce / A^2 and V_t / (4 b K_ce), computed here from A, V_t, b
  // and K_ce directly (not from omega_h and zeta_h, as the code does).
  const double area = 0.005, vt = 0.002, beta = 7e8, kce = 2e-11, m = 2000.0;
  const double wh = std::sqrt(4.0 * beta * area * area / (vt * m));
  const double zh = kce / area * std::sqrt(beta * m / vt);
  const auto plant = bp::LinearPlant::from_coefficients(40.0, 1.0 / (wh * wh), 2.0 * zh / wh);
  const auto path = bp::linear_load_path(plant, m);
  EXPECT_NEAR(path.compliance_m_s_n, kce / (area * area), 1e-9 * kce / (area * area));
  EXPECT_NEAR(path.lead_s, vt / (4.0 * beta * kce), 1e-9 * vt / (4.0 * beta * kce));
}
