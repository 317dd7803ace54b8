// The nonlinear cylinder against physical invariants and hand-derived steady states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/linearization.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bp = bolter::plant;

namespace {

constexpr double kTick = 1e-3;  // the control period the emulator steps with

// A lossless symmetric cylinder with an ideal spool: the cleanest case for closed forms.
bp::NonlinearCylinderParams lossless_symmetric() {
  bp::NonlinearCylinderParams p;
  p.area_a_m2 = 3.4e-3;
  p.area_b_m2 = 3.4e-3;
  p.spool = bp::SpoolModel::kIdeal;
  p.leakage_m3_s_pa = 0.0;
  p.viscous_friction_n_s_m = 0.0;
  p.initial_position_m = 0.5;
  return p;
}

double volume_a(const bp::NonlinearCylinderParams& p, const bp::CylinderState& s) {
  return p.dead_volume_a_m3 + p.area_a_m2 * s.position;
}
double volume_b(const bp::NonlinearCylinderParams& p, const bp::CylinderState& s) {
  return p.dead_volume_b_m3 + p.area_b_m2 * (p.stroke_m - s.position);
}

}  // namespace

TEST(NonlinearCylinder, ClosedValveConservesOilMassInEachChamber) {
  // No flow in or out: dp = -beta dV / V, so V exp(p / beta) is constant in each chamber while
  // the trapped oil springs the mass to and fro. Start with an unbalanced pressure.
  bp::NonlinearCylinderParams p = lossless_symmetric();
  p.substeps = 10;
  bp::NonlinearCylinder c(p);
  bp::CylinderState s = c.state();
  s.pressure_a += 2e6;
  c.set_state(s);
  const double inv_a = volume_a(p, s) * std::exp(s.pressure_a / p.bulk_modulus_pa);
  const double inv_b = volume_b(p, s) * std::exp(s.pressure_b / p.bulk_modulus_pa);
  double max_speed = 0.0;
  for (int k = 0; k < 2000; ++k) {
    c.step(0.0, kTick);
    const bp::CylinderState& t = c.state();
    max_speed = std::max(max_speed, std::abs(t.velocity));
    EXPECT_NEAR(volume_a(p, t) * std::exp(t.pressure_a / p.bulk_modulus_pa), inv_a, 1e-9 * inv_a);
    EXPECT_NEAR(volume_b(p, t) * std::exp(t.pressure_b / p.bulk_modulus_pa), inv_b, 1e-9 * inv_b);
  }
  EXPECT_GT(max_speed, 1e-3);  // it did oscillate
}

TEST(NonlinearCylinder, SymmetricSteadyVelocityIsOrificeFlowOverArea) {
  // Equal areas, no load, no friction, no leakage: Q_A = A v = -Q_B needs phi(p_s - p_a) =
  // phi(p_b - p_t), i.e. p_a + p_b = p_s + p_t, and no force needs p_a = p_b: each edge drops
  // (p_s - p_t)/2 and v = Cd w x_e sqrt(2/rho) phi((p_s - p_t)/2) / A.
  // (1) that state is an equilibrium of the model's equations (all derivatives but x' vanish);
  // (2) it attracts: from rest the simulation converges to it (the orifice damping is weak at a
  //     small opening, so the check after 3 s is loose).
  bp::NonlinearCylinderParams p = lossless_symmetric();
  p.initial_position_m = 0.1;
  bp::NonlinearCylinder c(p);
  constexpr double kOpening = 2e-4;
  const double dpe = 0.5 * (p.supply_pressure_pa - p.tank_pressure_pa);
  const double phi = dpe / std::sqrt(dpe + p.transition_pressure_pa);
  const double v = p.discharge_coefficient * p.area_gradient_m * kOpening *
                   std::sqrt(2.0 / p.density_kg_m3) * phi / p.area_a_m2;
  bp::CylinderState steady = c.state();
  steady.spool = kOpening / p.spool_max_m;
  steady.velocity = v;
  steady.pressure_a = steady.pressure_b = p.tank_pressure_pa + dpe;
  const bp::CylinderState d = c.derivatives(steady, kOpening);
  EXPECT_NEAR(d.velocity, 0.0, 1e-12);
  EXPECT_NEAR(d.pressure_a, 0.0, 1e-6);  // Pa/s, against beta A v / V ~ 4e7 Pa/s per term
  EXPECT_NEAR(d.pressure_b, 0.0, 1e-6);
  for (int k = 0; k < 3000; ++k) c.step(kOpening, kTick);
  EXPECT_NEAR(c.state().velocity, v, 1e-4 * v);
}

TEST(NonlinearCylinder, AsymmetricSteadyExtensionMatchesTheFlowBalance) {
  // Single rod, no load: Q_A = k x sqrt(p_s - p_a) = A_a v, Q_B = k x sqrt(p_b) = A_b v,
  // A_a p_a = A_b p_b. With alpha = A_a/A_b: (p_s - p_a)/(alpha p_a) = alpha^2, so
  //   p_a = p_s / (1 + alpha^3),  p_b = alpha p_a,  v = k x sqrt(p_s alpha^3/(1 + alpha^3)) / A_a
  // (p_t = 0). A transition pressure of 1 Pa makes phi = sqrt to 1e-7 here.
  bp::NonlinearCylinderParams p = bp::table1_cylinder();
  p.spool = bp::SpoolModel::kIdeal;
  p.leakage_m3_s_pa = 0.0;
  p.viscous_friction_n_s_m = 0.0;
  p.transition_pressure_pa = 1.0;
  p.initial_position_m = 0.05;
  p.substeps = 20;
  bp::NonlinearCylinder c(p);
  constexpr double kOpening = 3e-4;
  const double alpha = p.area_a_m2 / p.area_b_m2;
  const double a3 = alpha * alpha * alpha;
  const double k = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 / p.density_kg_m3);
  const double v = k * kOpening * std::sqrt(p.supply_pressure_pa * a3 / (1.0 + a3)) / p.area_a_m2;
  bp::CylinderState steady = c.state();
  steady.spool = kOpening / p.spool_max_m;
  steady.velocity = v;
  steady.pressure_a = p.supply_pressure_pa / (1.0 + a3);
  steady.pressure_b = alpha * steady.pressure_a;
  const bp::CylinderState d = c.derivatives(steady, kOpening);
  // Relative to the size of the terms that cancel: beta A v / V ~ 3e8 Pa/s, A p / m ~ 10 m/s^2.
  EXPECT_NEAR(d.pressure_a, 0.0, 1e-6 * 3e8);
  EXPECT_NEAR(d.pressure_b, 0.0, 1e-6 * 3e8);
  EXPECT_NEAR(d.velocity, 0.0, 1e-9);
  for (int k2 = 0; k2 < 4000; ++k2) c.step(kOpening, kTick);
  EXPECT_NEAR(c.state().velocity, v, 1e-3 * v);
  EXPECT_NEAR(c.state().pressure_a, steady.pressure_a, 1e-3 * steady.pressure_a);
}

TEST(NonlinearCylinder, StartsAtRestAndStaysThereWithTheRestCommand) {
  // reset() puts the joint at its rest point; holding the spool there keeps it still.
  for (const auto& p : {bp::paper_equivalent_cylinder(), bp::table1_cylinder()}) {
    bp::NonlinearCylinder c(p);
    const double hold = c.state().spool * p.spool_max_m;
    const double x0 = c.position();
    for (int k = 0; k < 2000; ++k) c.step(hold, kTick);
    EXPECT_NEAR(c.position(), x0, 1e-9);
    EXPECT_NEAR(c.state().velocity, 0.0, 1e-9);
  }
}

TEST(NonlinearCylinder, CommandSaturatesAtFullSpoolTravel) {
  const bp::NonlinearCylinderParams p = bp::table1_cylinder();
  bp::NonlinearCylinder full(p), beyond(p);
  for (int k = 0; k < 300; ++k) {
    full.step(p.spool_max_m, kTick);
    beyond.step(5.0 * p.spool_max_m, kTick);
  }
  EXPECT_EQ(full.position(), beyond.position());
  EXPECT_LE(std::abs(beyond.state().spool), 1.0);
}

TEST(NonlinearCylinder, DeadbandBlocksSmallCommands) {
  // Inside the deadband the orifices are shut: with no leakage or load nothing moves; beyond it
  // the opening is (|s| - db)/(1 - db) of full travel.
  bp::NonlinearCylinderParams p = lossless_symmetric();
  p.deadband = 0.1;
  bp::NonlinearCylinder c(p);
  const double x0 = c.position();
  for (int k = 0; k < 500; ++k) c.step(0.09 * p.spool_max_m, kTick);
  EXPECT_EQ(c.position(), x0);
  EXPECT_NEAR(c.opening_m(0.55), 0.5 * p.spool_max_m, 1e-15);
  EXPECT_NEAR(c.opening_m(-1.0), -p.spool_max_m, 1e-15);
}

TEST(NonlinearCylinder, ClampedEndStopHoldsTheStrokeAndPressuresStayWithinSupply) {
  // Fully open towards the end: x reaches L and stays; the cap chamber fills to (almost) p_s,
  // the rod chamber drains; no pressure leaves [0, p_s] (flows only come from P or go to T).
  const bp::NonlinearCylinderParams p = bp::table1_cylinder();
  bp::NonlinearCylinder c(p);
  for (int k = 0; k < 8000; ++k) {
    c.step(p.spool_max_m, kTick);
    const auto& s = c.state();
    ASSERT_LE(s.position, p.stroke_m);
    ASSERT_GE(s.position, 0.0);
    ASSERT_LE(s.pressure_a, p.supply_pressure_pa * (1.0 + 1e-9));
    ASSERT_LE(s.pressure_b, p.supply_pressure_pa * (1.0 + 1e-9));
  }
  EXPECT_EQ(c.position(), p.stroke_m);
  EXPECT_EQ(c.state().velocity, 0.0);
  EXPECT_GT(c.state().pressure_a, 0.99 * p.supply_pressure_pa);
}

TEST(NonlinearCylinder, StiffEndStopPenetrationIsBoundedByEnergyAndForce) {
  // Penalty stop k: static penetration <= F_max / k with F_max = A_a p_s; arriving at v the
  // kinetic energy adds at most v sqrt(m/k) (1/2 m v^2 = 1/2 k d^2).
  bp::NonlinearCylinderParams p = bp::table1_cylinder();
  p.end_stop = bp::EndStopModel::kStiffContact;
  p.substeps = 20;
  bp::NonlinearCylinder c(p);
  double vmax = 0.0, penetration = 0.0;
  for (int k = 0; k < 8000; ++k) {
    c.step(p.spool_max_m, kTick);
    vmax = std::max(vmax, c.state().velocity);
    penetration = std::max(penetration, c.position() - p.stroke_m);
  }
  const double bound = p.area_a_m2 * p.supply_pressure_pa / p.contact_stiffness_n_m +
                       vmax * std::sqrt(p.mass_kg / p.contact_stiffness_n_m);
  EXPECT_GT(penetration, 0.0);
  EXPECT_LE(penetration, bound);
}

TEST(NonlinearCylinder, FirstOrderSpoolFollowsTheExponential) {
  // s(t) = 1 - e^{-t/tau} for a full command from rest (RK4 error ~ (h/tau)^4 / 120 ~ 1e-7).
  bp::NonlinearCylinderParams p = bp::table1_cylinder();
  p.spool = bp::SpoolModel::kFirstOrder;
  p.spool_time_constant_s = 0.005;
  bp::NonlinearCylinder c(p);
  bp::CylinderState s = c.state();
  s.spool = 0.0;
  c.set_state(s);
  for (int k = 1; k <= 20; ++k) {
    c.step(p.spool_max_m, kTick);
    EXPECT_NEAR(c.state().spool, 1.0 - std::exp(-k * kTick / p.spool_time_constant_s), 1e-6);
  }
}

TEST(NonlinearCylinder, DefaultSubstepsAreConvergedForTheEmulator) {
  // The presets' substeps against ten times as many, over a demanding command (full reversals
  // and a hold): positions agree to 1 um, which is below any sensor resolution of the joint.
  for (auto p : {bp::table1_cylinder(), bp::paper_equivalent_cylinder()}) {
    bp::NonlinearCylinderParams fine = p;
    fine.substeps = 10 * p.substeps;
    bp::NonlinearCylinder a(p), b(fine);
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double u = p.spool_max_m * (k < 1000 ? 0.5 : (k < 2000 ? -0.8 : 0.05));
      worst = std::max(worst, std::abs(a.step(u, kTick) - b.step(u, kTick)));
    }
    EXPECT_LT(worst, 1e-6);
  }
}

TEST(NonlinearCylinder, SixJointPlantStepsEachJointLikeAStandaloneOne) {
  // Determinism: the wrapper's joint i is bit-identical to a lone cylinder with the same data.
  std::array<bp::NonlinearCylinderParams, 6> params;
  for (std::size_t i = 0; i < 6; ++i) {
    params[i] = i % 2 ? bp::table1_cylinder() : bp::paper_equivalent_cylinder();
    params[i].mass_kg *= 1.0 + 0.1 * static_cast<double>(i);
  }
  bp::SixJointPlant plant(params);
  std::array<bp::NonlinearCylinder, 2> lone{bp::NonlinearCylinder(params[2]),
                                            bp::NonlinearCylinder(params[5])};
  for (int k = 0; k < 500; ++k) {
    std::array<double, 6> u{};
    for (std::size_t i = 0; i < 6; ++i) u[i] = 4e-4 * std::sin(0.01 * k + static_cast<double>(i));
    const auto& x = plant.step(u, kTick);
    EXPECT_EQ(x[2], lone[0].step(u[2], kTick));
    EXPECT_EQ(x[5], lone[1].step(u[5], kTick));
  }
}

TEST(NonlinearCylinder, RejectsBadParametersNamingThem) {
  const auto expect_rejected = [](const std::function<void(bp::NonlinearCylinderParams&)>& f,
                                  const std::string& field) {
    bp::NonlinearCylinderParams p = bp::table1_cylinder();
    f(p);
    try {
      bp::NonlinearCylinder c(p);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_rejected([&](auto& p) { p.mass_kg = nan; }, "mass_kg");
  expect_rejected([](auto& p) { p.area_b_m2 = 0.0; }, "area_b_m2");
  expect_rejected([](auto& p) { p.dead_volume_a_m3 = -1.0; }, "dead_volume_a_m3");
  expect_rejected([](auto& p) { p.bulk_modulus_pa = 0.0; }, "bulk_modulus_pa");
  expect_rejected([](auto& p) { p.viscous_friction_n_s_m = -1.0; }, "viscous_friction_n_s_m");
  expect_rejected([](auto& p) { p.deadband = 1.0; }, "deadband");
  expect_rejected([](auto& p) { p.supply_pressure_pa = 0.0; }, "supply_pressure_pa");
  expect_rejected([](auto& p) { p.spool_natural_freq_rad_s = 0.0; }, "spool_natural_freq_rad_s");
  expect_rejected([](auto& p) { p.substeps = 0; }, "substeps");
  expect_rejected([](auto& p) { p.initial_position_m = 2.0; }, "initial_position_m");
  expect_rejected([](auto& p) { p.discharge_coefficient = 0.0; }, "discharge_coefficient");
}
