// The nonlinear cylinder's small-signal behaviour against the linear models.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/linearization.hpp"

namespace bp = bolter::plant;

namespace {

// Finite differences with relative steps 1e-7 on smooth terms: truncation ~1e-14, rounding
// ~1e-16/1e-7 = 1e-9 relative; 1e-6 leaves margin.
constexpr double kFd = 1e-6;

void expect_same_plant(const bp::LinearPlant& a, const bp::LinearPlant& b, double rel) {
  EXPECT_NEAR(a.velocity_gain, b.velocity_gain, rel * b.velocity_gain);
  EXPECT_NEAR(a.omega_h, b.omega_h, rel * b.omega_h);
  EXPECT_NEAR(a.zeta_h, b.zeta_h, rel * b.zeta_h);
}

}  // namespace

TEST(Linearization, PaperEquivalentCylinderLinearisesToEq1) {
  // The paper preset's nonlinear stand-in, differentiated numerically at its rest point, gives
  // eq. 1's Kv = 45.1, omega_h = 20.9, zeta = 0.418 (the `paper` LinearPlant).
  const bp::NonlinearCylinderParams p = bp::paper_equivalent_cylinder();
  const bp::NonlinearCylinder c(p);
  const auto rest = bp::find_rest_point(c, 0.5 * p.stroke_m);
  ASSERT_TRUE(rest.has_value());
  EXPECT_EQ(rest->spool, 0.0);  // symmetric, unloaded: the null point is the rest point
  const bp::SmallSignalModel m = bp::linearize_numerically(c, *rest);
  expect_same_plant(m.plant, bp::paper_plant(), kFd);
  EXPECT_LT(m.position_coupling, 1e-9);
}

TEST(Linearization, SymmetricClosedFormsEqualTheHandDerivedMatrixModel) {
  // Two derivations of the same linear model: the Merritt-style closed forms and the eigen/DC
  // analysis of the 3x3 equations, for a range of friction and leakage.
  bp::NonlinearCylinderParams p = bp::paper_equivalent_cylinder();
  for (double friction : {0.0, 1e4, 5e4}) {
    for (double leak : {1e-13, 1e-11}) {
      p.viscous_friction_n_s_m = friction;
      p.leakage_m3_s_pa = leak;
      p.cross_port_leakage_m3_s_pa = 0.5 * leak;
      expect_same_plant(bp::linearize_analytically(p, 0.5 * p.stroke_m).plant,
                        bp::symmetric_closed_form(p), 1e-10);
    }
  }
}

TEST(Linearization, NumericAndAnalyticAgreeForTheSingleRodCylinderAlongTheStroke) {
  // Table 1's asymmetric cylinder with the load that makes the null point a rest point.
  bp::NonlinearCylinderParams p = bp::table1_cylinder();
  p.external_force_n = bp::null_balancing_force(p);
  const bp::NonlinearCylinder c(p);
  for (double x : {0.1, 0.3, 0.55, 0.9}) {
    const bp::SmallSignalModel num = bp::linearize_numerically(c, bp::null_operating_point(p, x));
    const bp::SmallSignalModel ana = bp::linearize_analytically(p, x);
    expect_same_plant(num.plant, ana.plant, kFd);
    EXPECT_LT(num.position_coupling, 1e-9);
    // Lossless single-rod natural frequency: omega^2 = (beta/m)(A_a^2/V_a + A_b^2/V_b); friction
    // and leakage shift it by O(zeta^2) at most (here zeta <= 0.4: 16 %).
    const double va = p.dead_volume_a_m3 + p.area_a_m2 * x;
    const double vb = p.dead_volume_b_m3 + p.area_b_m2 * (p.stroke_m - x);
    const double w0 = std::sqrt(p.bulk_modulus_pa / p.mass_kg *
                                (p.area_a_m2 * p.area_a_m2 / va + p.area_b_m2 * p.area_b_m2 / vb));
    EXPECT_NEAR(num.plant.omega_h, w0, 0.16 * w0) << x;
  }
  // DC velocity gain: solving the steady state of the linear equations by hand,
  //   Kv = k_q (A_a + A_b) / (A_a^2 + A_b^2 + 2 G B)   (no cross-port leakage),
  // the effective area of a single-rod cylinder on a symmetric valve at null is
  // (A_a^2 + A_b^2)/(A_a + A_b), between the annulus and the cap.
  const double dpe = 0.5 * p.supply_pressure_pa;
  const double kq = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 / p.density_kg_m3) *
                    dpe / std::sqrt(dpe + p.transition_pressure_pa);
  const double kv = kq * (p.area_a_m2 + p.area_b_m2) /
                    (p.area_a_m2 * p.area_a_m2 + p.area_b_m2 * p.area_b_m2 +
                     2.0 * p.leakage_m3_s_pa * p.viscous_friction_n_s_m);
  EXPECT_NEAR(bp::linearize_analytically(p, 0.55).plant.velocity_gain, kv, 1e-10 * kv);
}

TEST(Linearization, DerivedLinearPlantEqualsTheLinearisationOfTheSameCylinder) {
  // From one set of physical numbers (area, stroke, mass, beta, k_q from the orifice equation
  // at the valve drop p_s - p_t, zeta), derive_linear() gives a LinearPlant; the nonlinear
  // cylinder built to those numbers (friction for zeta, line volume for V_t) linearises to it.
  bp::HydraulicCylinderParams hp;
  hp.stroke_m = 0.8;
  hp.area = bp::PistonArea::kExplicit;
  hp.area_m2 = 2.5e-3;
  hp.total_volume_m3 = 4e-3;
  hp.bulk_modulus_pa = 1.2e9;
  hp.mass_kg = 800.0;
  hp.discharge_coefficient = 0.65;
  hp.area_gradient_m = 0.01;
  hp.valve_pressure_drop_pa = 14e6;
  hp.density_kg_m3 = 870.0;
  hp.damping_ratio = 0.2;
  const bp::LinearDerivation d = bp::derive_linear(hp);
  bp::SymmetricCylinderDesign design;
  design.area_m2 = hp.area_m2;
  design.stroke_m = hp.stroke_m;
  design.mass_kg = hp.mass_kg;
  design.bulk_modulus_pa = hp.bulk_modulus_pa;
  design.density_kg_m3 = hp.density_kg_m3;
  design.supply_pressure_pa = hp.valve_pressure_drop_pa;
  design.discharge_coefficient = hp.discharge_coefficient;
  const bp::NonlinearCylinderParams p = bp::symmetric_cylinder_matching(d.plant, design);
  const bp::NonlinearCylinder c(p);
  const bp::SmallSignalModel m = bp::linearize_numerically(c, bp::null_operating_point(p, 0.4));
  expect_same_plant(m.plant, d.plant, kFd);
  // ... and the construction is physical: nearly the given V_t and area gradient (they differ by
  // the friction term B K_ce / A^2 and the orifice regularisation only).
  EXPECT_NEAR(p.dead_volume_a_m3 + p.dead_volume_b_m3 + hp.area_m2 * hp.stroke_m,
              *hp.total_volume_m3, 1e-3 * *hp.total_volume_m3);
  EXPECT_NEAR(p.area_gradient_m, hp.area_gradient_m, 1e-2 * hp.area_gradient_m);
}

TEST(Linearization, SimulatedSmallSignalFrequencyResponseMatchesEq1) {
  // Drive the paper-equivalent cylinder's spool with a 1 um sine (0.1 % of travel) and project
  // the velocity on the input over whole periods after the transient (e^{-zeta wh t} =
  // e^{-8.7 t}, 3 s -> 1e-11). Expected V/U = j w G(j w) of the `paper` LinearPlant. The
  // nonlinearity at this amplitude: load pressure swings ~ m w v / A ~ 1 kPa against 8 MPa across
  // each orifice -> ~1e-4 relative; RK4 at 0.1 ms: (w h)^4 ~ 1e-11. Tolerance 1e-3.
  bp::NonlinearCylinderParams p = bp::paper_equivalent_cylinder();
  p.substeps = 1;
  constexpr double kAmp = 1e-6, kH = 1e-4;
  const bp::LinearPlant lin = bp::paper_plant();
  for (double w : {5.0, 20.9, 60.0}) {
    bp::NonlinearCylinder c(p);
    const double period = 2.0 * std::numbers::pi / w;
    const int per_period = static_cast<int>(std::lround(period / kH));
    const double wq = 2.0 * std::numbers::pi / (per_period * kH);  // exactly periodic on the grid
    const int settle = static_cast<int>(3.0 / kH), cycles = 10;
    double si = 0.0, co = 0.0;
    for (int k = 0; k < settle + cycles * per_period; ++k) {
      const double t_mid = (k + 0.5) * kH;  // the input is held over [k h, (k+1) h)
      c.step(kAmp * std::sin(wq * t_mid), kH);
      if (k >= settle) {
        const double t = (k + 1) * kH;
        si += c.state().velocity * std::sin(wq * t);
        co += c.state().velocity * std::cos(wq * t);
      }
    }
    const double n = cycles * per_period;
    const std::complex<double> measured(2.0 * si / n / kAmp, 2.0 * co / n / kAmp);
    const std::complex<double> s(0.0, wq);
    const std::complex<double> expected = s * lin.evaluate(s);
    EXPECT_LE(std::abs(measured / expected - 1.0), 1e-3) << "w=" << w;
  }
}

TEST(Linearization, Table1PresetHasTable1DampingAtMidStroke) {
  const bp::NonlinearCylinderParams p = bp::table1_cylinder();
  EXPECT_NEAR(bp::linearize_analytically(p, 0.5 * p.stroke_m).plant.zeta_h, 0.4, 1e-9);
  // Without a load the rest point needs a small spool offset to balance A_a p_a = A_b p_b; it is
  // still a rest point the numeric linearisation can use.
  const bp::NonlinearCylinder c(p);
  const auto rest = bp::find_rest_point(c, 0.5 * p.stroke_m);
  ASSERT_TRUE(rest.has_value());
  EXPECT_NEAR(p.area_a_m2 * rest->pressure_a_pa, p.area_b_m2 * rest->pressure_b_pa, 1e-6);
  const bp::CylinderState d = c.derivatives(c.state(), rest->spool * p.spool_max_m);
  EXPECT_NEAR(d.pressure_a, 0.0, 1e-3);
  EXPECT_NEAR(d.pressure_b, 0.0, 1e-3);
  EXPECT_NEAR(d.velocity, 0.0, 1e-9);
}
