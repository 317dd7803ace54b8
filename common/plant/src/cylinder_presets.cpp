#include "bolter/plant/cylinder_presets.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/linearization.hpp"

namespace bolter::plant {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

NonlinearCylinderParams symmetric_cylinder_matching(const LinearPlant& target,
                                                    const SymmetricCylinderDesign& d) {
  validate(target);
  const double a = d.area_m2, m = d.mass_kg, w = target.omega_h, z = target.zeta_h;
  const double c = d.leakage_m3_s_pa / (a * a);  // K_ce / A^2
  // From the closed forms with a0 = 1 + B c, a2 = a0 / w^2, a1 = 2 z a0 / w:
  //   c B^2 + (1 - 2 z m w c) B + (c m^2 w^2 - 2 z m w) = 0.
  const double qb = 1.0 - 2.0 * z * m * w * c;
  const double qc = c * m * m * w * w - 2.0 * z * m * w;
  if (!(qc < 0.0)) {
    throw std::invalid_argument(
        "symmetric_cylinder_matching: the leakage alone gives more than "
        "zeta_h = " +
        num(z) + "; lower leakage_m3_s_pa");
  }
  const double friction = -2.0 * qc / (qb + std::sqrt(qb * qb - 4.0 * c * qc));  // positive root
  const double a0 = 1.0 + friction * c;
  const double vt = 4.0 * d.bulk_modulus_pa * a * a * a0 / (m * w * w);
  const double dead = 0.5 * (vt - a * d.stroke_m);
  if (!(dead > 0.0)) {
    throw std::invalid_argument("symmetric_cylinder_matching: omega_h = " + num(w) +
                                " rad/s needs V_t = " + num(vt) +
                                " m^3, less than the swept volume A L");
  }
  NonlinearCylinderParams p;
  p.stroke_m = d.stroke_m;
  p.area_a_m2 = a;
  p.area_b_m2 = a;
  p.dead_volume_a_m3 = dead;
  p.dead_volume_b_m3 = dead;
  p.bulk_modulus_pa = d.bulk_modulus_pa;
  p.density_kg_m3 = d.density_kg_m3;
  p.mass_kg = m;
  p.viscous_friction_n_s_m = friction;
  p.external_force_n = 0.0;
  p.spool = SpoolModel::kIdeal;
  p.spool_max_m = d.spool_max_m;
  p.discharge_coefficient = d.discharge_coefficient;
  p.leakage_m3_s_pa = d.leakage_m3_s_pa;
  p.cross_port_leakage_m3_s_pa = 0.0;
  p.supply_pressure_pa = d.supply_pressure_pa;
  p.tank_pressure_pa = d.tank_pressure_pa;
  const double dpe = 0.5 * (d.supply_pressure_pa - d.tank_pressure_pa);
  const double phi = dpe / std::sqrt(dpe + p.transition_pressure_pa);
  const double kq = target.velocity_gain * a * a0;
  p.area_gradient_m = kq / (d.discharge_coefficient * std::sqrt(2.0 / d.density_kg_m3) * phi);
  p.initial_position_m = 0.5 * d.stroke_m;
  p.substeps = 4;
  validate(p);
  return p;
}

NonlinearCylinderParams with_damping_ratio(NonlinearCylinderParams p, double zeta,
                                           double position_m) {
  if (!(std::isfinite(zeta) && zeta > 0.0 && zeta < 1.0)) {
    throw std::invalid_argument("with_damping_ratio: zeta must be in (0, 1), got " + num(zeta));
  }
  const auto zeta_of = [&](double friction) {
    p.viscous_friction_n_s_m = friction;
    return linearize_analytically(p, position_m).plant.zeta_h;
  };
  double lo = 0.0, hi = 1.0;
  if (zeta_of(lo) > zeta) {
    throw std::invalid_argument("with_damping_ratio: leakage alone gives more than zeta = " +
                                num(zeta));
  }
  while (zeta_of(hi) < zeta) {
    hi *= 2.0;
    if (hi > 1e12) throw std::invalid_argument("with_damping_ratio: zeta unreachable");
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (zeta_of(mid) < zeta ? lo : hi) = mid;
  }
  p.viscous_friction_n_s_m = 0.5 * (lo + hi);
  return p;
}

NonlinearCylinderParams paper_equivalent_cylinder() {
  NonlinearCylinderParams p = symmetric_cylinder_matching(paper_plant(), SymmetricCylinderDesign{});
  // Slow (20.9 rad/s, 17 L chambers): one RK4 step per 1 ms tick is within 1e-11 m of 80.
  p.substeps = 1;
  return p;
}

NonlinearCylinderParams table1_cylinder() {
  const HydraulicCylinderParams t = table1_params();
  NonlinearCylinderParams p;
  p.stroke_m = t.stroke_m;
  p.area_a_m2 = std::numbers::pi / 4.0 * t.bore_m * t.bore_m;
  p.area_b_m2 = std::numbers::pi / 4.0 * (t.bore_m * t.bore_m - t.rod_m * t.rod_m);
  p.dead_volume_a_m3 = 5e-4;
  p.dead_volume_b_m3 = 5e-4;
  p.bulk_modulus_pa = t.bulk_modulus_pa;
  p.density_kg_m3 = t.density_kg_m3;
  p.mass_kg = t.mass_kg;
  p.external_force_n = 0.0;  // Table 1 / eq. 1: F = 0
  p.spool = SpoolModel::kSecondOrder;
  p.spool_natural_freq_rad_s = 2.0 * std::numbers::pi * 40.0;
  p.spool_damping = 0.7;
  p.spool_max_m = 1e-3;
  p.area_gradient_m = t.area_gradient_m;
  p.discharge_coefficient = t.discharge_coefficient;
  p.leakage_m3_s_pa = 1e-12;
  p.supply_pressure_pa = 16e6;
  p.tank_pressure_pa = 0.0;
  p.initial_position_m = 0.5 * t.stroke_m;
  // RK4 at 0.5 ms: the stiffest mode over the operating range (orifice near zero drop into a
  // 0.5 L end volume) has |lambda| ~ 2.4e3 1/s, so |lambda| h = 1.2, inside RK4's stability
  // interval (2.78); positions stay within 0.6 um of an 80-substep reference over full-travel
  // moves into the stops (README).
  p.substeps = 2;
  return with_damping_ratio(p, t.damping_ratio, 0.5 * t.stroke_m);
}

NonlinearCylinderParams cylinder_preset(std::string_view name) {
  if (name == "paper") return paper_equivalent_cylinder();
  if (name == "table1") return table1_cylinder();
  throw std::invalid_argument("unknown cylinder preset '" + std::string(name) +
                              "' (known: paper, table1)");
}

}  // namespace bolter::plant
