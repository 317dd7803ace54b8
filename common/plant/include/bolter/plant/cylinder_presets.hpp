#pragma once
// Parameter sets for the nonlinear cylinder (README.md lists every number and why).
#include <string>
#include <string_view>

#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "bolter/plant/table1.hpp"

namespace bolter::plant {

// Physical data of a symmetric cylinder; symmetric_cylinder_matching() fills in the rest.
struct SymmetricCylinderDesign {
  double area_m2 = 3434e-6;
  double stroke_m = table1::kStrokeM;
  double mass_kg = table1::kLoadMassKg;
  double bulk_modulus_pa = table1::kBulkModulusPa;
  double density_kg_m3 = table1::kOilDensityKgM3;
  double supply_pressure_pa = 16e6;
  double tank_pressure_pa = 0.0;
  double discharge_coefficient = 0.62;
  double leakage_m3_s_pa = 1e-13;  // per port; with it the rest pressures are defined
  double spool_max_m = 1e-3;
};

// A symmetric cylinder whose null-point linearisation at mid-stroke is exactly `target`:
// solves the closed forms (linearization.hpp) for the friction B (a quadratic), the total volume
// V_t (-> equal dead volumes V_t/2 - A L/2) and the area gradient w (from k_q = Kv A a0).
// Throws std::invalid_argument if the target is unreachable (leakage alone over-damps it, or
// omega_h needs V_t < A L).
NonlinearCylinderParams symmetric_cylinder_matching(const LinearPlant& target,
                                                    const SymmetricCylinderDesign& design);

// The viscous friction that gives damping ratio `zeta` at the null point at `position_m`
// (bisection on the analytic linearisation, which is monotone in B). Throws if unreachable.
NonlinearCylinderParams with_damping_ratio(NonlinearCylinderParams p, double zeta,
                                           double position_m);

// `paper`: eq. 1 exactly (paper_plant(): Kv 45.1, omega_h 20.9, zeta 0.418) as a symmetric
//   cylinder with A = 3434e-6 m^2, ideal spool. It needs V_t = 37.8 L, ten times the cylinder.
// `table1`: Table 1's single-rod cylinder (cap 80 mm, rod 45 mm, stroke 1.1 m, 2000 kg,
//   700 MPa, w = 18 mm, Cd 0.62), 16 MPa supply, 1 mm spool travel, 40 Hz spool, 0.5 L line
//   volumes, friction chosen for Table 1's zeta_h = 0.4 at mid-stroke, no external load.
NonlinearCylinderParams paper_equivalent_cylinder();
NonlinearCylinderParams table1_cylinder();
NonlinearCylinderParams cylinder_preset(std::string_view name);  // "paper" | "table1"

}  // namespace bolter::plant
