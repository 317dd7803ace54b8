#include "bolter/plant/nonlinear_cylinder.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bolter/plant/linearization.hpp"

namespace bolter::plant {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void check(bool ok, const char* field, const std::string& rule, double v) {
  if (!ok) {
    throw std::invalid_argument(std::string("nonlinear cylinder: ") + field + " must be " + rule +
                                ", got " + num(v));
  }
}

bool pos(double v) { return std::isfinite(v) && v > 0.0; }
bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

// Regularised signed square root: dp / sqrt(|dp| + p_tr).
inline double phi(double dp, double ptr) noexcept { return dp / std::sqrt(std::abs(dp) + ptr); }

}  // namespace

void validate(const NonlinearCylinderParams& p) {
  check(pos(p.stroke_m), "stroke_m", "finite and > 0", p.stroke_m);
  check(pos(p.area_a_m2), "area_a_m2", "finite and > 0", p.area_a_m2);
  check(pos(p.area_b_m2), "area_b_m2", "finite and > 0", p.area_b_m2);
  check(pos(p.dead_volume_a_m3), "dead_volume_a_m3", "finite and > 0", p.dead_volume_a_m3);
  check(pos(p.dead_volume_b_m3), "dead_volume_b_m3", "finite and > 0", p.dead_volume_b_m3);
  check(pos(p.bulk_modulus_pa), "bulk_modulus_pa", "finite and > 0", p.bulk_modulus_pa);
  check(pos(p.density_kg_m3), "density_kg_m3", "finite and > 0", p.density_kg_m3);
  check(pos(p.mass_kg), "mass_kg", "finite and > 0", p.mass_kg);
  check(nonneg(p.viscous_friction_n_s_m), "viscous_friction_n_s_m", "finite and >= 0",
        p.viscous_friction_n_s_m);
  check(std::isfinite(p.external_force_n), "external_force_n", "finite", p.external_force_n);
  if (p.spool == SpoolModel::kFirstOrder) {
    check(pos(p.spool_time_constant_s), "spool_time_constant_s", "finite and > 0",
          p.spool_time_constant_s);
  }
  if (p.spool == SpoolModel::kSecondOrder) {
    check(pos(p.spool_natural_freq_rad_s), "spool_natural_freq_rad_s", "finite and > 0",
          p.spool_natural_freq_rad_s);
    check(pos(p.spool_damping), "spool_damping", "finite and > 0", p.spool_damping);
  }
  check(pos(p.spool_max_m), "spool_max_m", "finite and > 0", p.spool_max_m);
  check(pos(p.area_gradient_m), "area_gradient_m", "finite and > 0", p.area_gradient_m);
  check(pos(p.discharge_coefficient) && p.discharge_coefficient <= 1.0, "discharge_coefficient",
        "in (0, 1]", p.discharge_coefficient);
  check(nonneg(p.deadband) && p.deadband < 1.0, "deadband", "in [0, 1)", p.deadband);
  check(nonneg(p.leakage_m3_s_pa), "leakage_m3_s_pa", "finite and >= 0", p.leakage_m3_s_pa);
  check(nonneg(p.cross_port_leakage_m3_s_pa), "cross_port_leakage_m3_s_pa", "finite and >= 0",
        p.cross_port_leakage_m3_s_pa);
  check(pos(p.transition_pressure_pa), "transition_pressure_pa", "finite and > 0",
        p.transition_pressure_pa);
  check(nonneg(p.tank_pressure_pa), "tank_pressure_pa", "finite and >= 0", p.tank_pressure_pa);
  check(std::isfinite(p.supply_pressure_pa) && p.supply_pressure_pa > p.tank_pressure_pa,
        "supply_pressure_pa", "finite and > tank_pressure_pa", p.supply_pressure_pa);
  if (p.end_stop == EndStopModel::kStiffContact) {
    check(pos(p.contact_stiffness_n_m), "contact_stiffness_n_m", "finite and > 0",
          p.contact_stiffness_n_m);
    check(nonneg(p.contact_damping_n_s_m), "contact_damping_n_s_m", "finite and >= 0",
          p.contact_damping_n_s_m);
  }
  check(p.substeps >= 1 && p.substeps <= 100000, "substeps", "in [1, 100000]", p.substeps);
  check(std::isfinite(p.initial_position_m) && p.initial_position_m >= 0.0 &&
            p.initial_position_m <= p.stroke_m,
        "initial_position_m", "in [0, stroke_m]", p.initial_position_m);
}

NonlinearCylinder::NonlinearCylinder(const NonlinearCylinderParams& params) : p_(params) {
  validate(p_);
  orifice_k_ = p_.discharge_coefficient * p_.area_gradient_m * std::sqrt(2.0 / p_.density_kg_m3);
  inv_mass_ = 1.0 / p_.mass_kg;
  inv_spool_max_ = 1.0 / p_.spool_max_m;
  opening_scale_ = p_.spool_max_m / (1.0 - p_.deadband);
  reset();
}

void NonlinearCylinder::reset() {
  const double null_pressure = 0.5 * (p_.supply_pressure_pa + p_.tank_pressure_pa);
  state_ = {};
  state_.position = p_.initial_position_m;
  state_.pressure_a = null_pressure;
  state_.pressure_b = null_pressure;
  if (const auto rest = find_rest_point(*this, p_.initial_position_m)) {
    state_.spool = rest->spool;
    state_.pressure_a = rest->pressure_a_pa;
    state_.pressure_b = rest->pressure_b_pa;
  }
}

double NonlinearCylinder::opening_m(double spool) const noexcept {
  const double mag = std::max(std::abs(spool) - p_.deadband, 0.0) * opening_scale_;
  return std::copysign(mag, spool);
}

std::array<double, 2> NonlinearCylinder::chamber_flows(double opening, double pa,
                                                       double pb) const noexcept {
  const double ps = p_.supply_pressure_pa;
  const double pt = p_.tank_pressure_pa;
  const double ptr = p_.transition_pressure_pa;
  double qa = 0.0, qb = 0.0;
  if (opening > 0.0) {  // P->A, B->T
    const double k = orifice_k_ * opening;
    qa = k * phi(ps - pa, ptr);
    qb = -k * phi(pb - pt, ptr);
  } else if (opening < 0.0) {  // P->B, A->T
    const double k = -orifice_k_ * opening;
    qa = -k * phi(pa - pt, ptr);
    qb = k * phi(ps - pb, ptr);
  }
  const double g = p_.leakage_m3_s_pa;
  const double cross = p_.cross_port_leakage_m3_s_pa * (pa - pb);
  qa += g * (ps - pa) - g * (pa - pt) - cross;
  qb += g * (ps - pb) - g * (pb - pt) + cross;
  return {qa, qb};
}

// Inlined into the integrators: a call per evaluation (and the 48-byte result through memory)
// costs as much as the arithmetic.
[[gnu::always_inline]] inline CylinderState NonlinearCylinder::rhs(
    const CylinderState& s, double command_m) const noexcept {
  CylinderState d{};
  const double c = std::clamp(command_m * inv_spool_max_, -1.0, 1.0);
  switch (p_.spool) {
    case SpoolModel::kIdeal:
      break;  // the spool is set to the command between substeps
    case SpoolModel::kFirstOrder:
      d.spool = (c - s.spool) / p_.spool_time_constant_s;
      break;
    case SpoolModel::kSecondOrder: {
      const double w = p_.spool_natural_freq_rad_s;
      d.spool = s.spool_rate;
      d.spool_rate = w * w * (c - s.spool) - 2.0 * p_.spool_damping * w * s.spool_rate;
      break;
    }
  }
  const double ps = p_.supply_pressure_pa, pt = p_.tank_pressure_pa;
  const double pa = s.pressure_a, pb = s.pressure_b;
  // Orifices: the two open edges' pressure drops d1 (at A) and d2 (at B), as in chamber_flows().
  const double xe = opening_m(s.spool);
  const double d1 = xe >= 0.0 ? ps - pa : pa - pt;
  const double d2 = xe >= 0.0 ? pb - pt : ps - pb;
  const double r1 = std::sqrt(std::abs(d1) + p_.transition_pressure_pa);
  const double r2 = std::sqrt(std::abs(d2) + p_.transition_pressure_pa);
  // Volumes are kept positive even if a stiff stop is overrun (they never are with sane data).
  const double va =
      std::max(p_.dead_volume_a_m3 + p_.area_a_m2 * s.position, 0.01 * p_.dead_volume_a_m3);
  const double vb = std::max(p_.dead_volume_b_m3 + p_.area_b_m2 * (p_.stroke_m - s.position),
                             0.01 * p_.dead_volume_b_m3);
  // One division for phi(d1) = d1/r1, phi(d2) = d2/r2, 1/va and 1/vb (the RHS is evaluated
  // 4 x substeps x 6 times per tick; sqrt and division dominate its cost).
  const double inv = 1.0 / (r1 * r2 * va * vb);
  const double inv_r1r2 = inv * va * vb;
  const double kx = orifice_k_ * xe;  // signed: flows reverse with the opening
  const double g = p_.leakage_m3_s_pa;
  const double cross = p_.cross_port_leakage_m3_s_pa * (pa - pb);
  const double qa = kx * d1 * r2 * inv_r1r2 + g * (ps - pa) - g * (pa - pt) - cross;
  const double qb = -kx * d2 * r1 * inv_r1r2 + g * (ps - pb) - g * (pb - pt) + cross;
  const double inv_vab = inv * r1 * r2;
  d.pressure_a = p_.bulk_modulus_pa * (qa - p_.area_a_m2 * s.velocity) * vb * inv_vab;
  d.pressure_b = p_.bulk_modulus_pa * (qb + p_.area_b_m2 * s.velocity) * va * inv_vab;
  double force = p_.area_a_m2 * pa - p_.area_b_m2 * pb - p_.viscous_friction_n_s_m * s.velocity +
                 p_.external_force_n;
  if (p_.end_stop == EndStopModel::kStiffContact) {
    if (s.position > p_.stroke_m) {
      force += std::min(0.0, -p_.contact_stiffness_n_m * (s.position - p_.stroke_m) -
                                 p_.contact_damping_n_s_m * s.velocity);
    } else if (s.position < 0.0) {
      force += std::max(
          0.0, -p_.contact_stiffness_n_m * s.position - p_.contact_damping_n_s_m * s.velocity);
    }
  }
  d.position = s.velocity;
  d.velocity = force * inv_mass_;
  return d;
}

CylinderState NonlinearCylinder::derivatives(const CylinderState& s,
                                             double command_m) const noexcept {
  return rhs(s, command_m);
}

namespace {

inline CylinderState axpy(const CylinderState& x, double h, const CylinderState& d) noexcept {
  return {x.spool + h * d.spool,           x.spool_rate + h * d.spool_rate,
          x.position + h * d.position,     x.velocity + h * d.velocity,
          x.pressure_a + h * d.pressure_a, x.pressure_b + h * d.pressure_b};
}

}  // namespace

inline void NonlinearCylinder::begin_substep(double command_m) noexcept {
  if (p_.spool == SpoolModel::kIdeal) {
    state_.spool = std::clamp(command_m * inv_spool_max_, -1.0, 1.0);
    state_.spool_rate = 0.0;
  }
}

inline void NonlinearCylinder::finish_substep(const CylinderState& k1, const CylinderState& k2,
                                              const CylinderState& k3, const CylinderState& k4,
                                              double h) noexcept {
  const double w = h / 6.0;
  state_.spool += w * (k1.spool + 2.0 * (k2.spool + k3.spool) + k4.spool);
  state_.spool_rate += w * (k1.spool_rate + 2.0 * (k2.spool_rate + k3.spool_rate) + k4.spool_rate);
  state_.position += w * (k1.position + 2.0 * (k2.position + k3.position) + k4.position);
  state_.velocity += w * (k1.velocity + 2.0 * (k2.velocity + k3.velocity) + k4.velocity);
  state_.pressure_a += w * (k1.pressure_a + 2.0 * (k2.pressure_a + k3.pressure_a) + k4.pressure_a);
  state_.pressure_b += w * (k1.pressure_b + 2.0 * (k2.pressure_b + k3.pressure_b) + k4.pressure_b);
  apply_constraints();
}

void NonlinearCylinder::apply_constraints() noexcept {
  if (state_.spool > 1.0 || state_.spool < -1.0) {
    state_.spool = std::clamp(state_.spool, -1.0, 1.0);
    state_.spool_rate = 0.0;
  }
  if (p_.end_stop == EndStopModel::kClamp) {
    if (state_.position > p_.stroke_m) {
      state_.position = p_.stroke_m;
      state_.velocity = std::min(state_.velocity, 0.0);
    } else if (state_.position < 0.0) {
      state_.position = 0.0;
      state_.velocity = std::max(state_.velocity, 0.0);
    }
  }
  state_.pressure_a = std::max(state_.pressure_a, 0.0);
  state_.pressure_b = std::max(state_.pressure_b, 0.0);
  // A joint at rest has velocity and spool rate decaying towards zero: below 1e-200 they become
  // zero instead of subnormal numbers (whose arithmetic is several times slower).
  const auto flush = [](double& v) {
    if (std::abs(v) < 1e-200) v = 0.0;
  };
  flush(state_.velocity);
  flush(state_.spool_rate);
  flush(state_.spool);
}

double NonlinearCylinder::step(double command_m, double dt_s) noexcept {
  const double h = dt_s / p_.substeps;
  for (int i = 0; i < p_.substeps; ++i) {
    begin_substep(command_m);
    const CylinderState k1 = rhs(state_, command_m);
    const CylinderState k2 = rhs(axpy(state_, 0.5 * h, k1), command_m);
    const CylinderState k3 = rhs(axpy(state_, 0.5 * h, k2), command_m);
    const CylinderState k4 = rhs(axpy(state_, h, k3), command_m);
    finish_substep(k1, k2, k3, k4, h);
  }
  return state_.position;
}

SixJointPlant::SixJointPlant(const std::array<NonlinearCylinderParams, kJoints>& p)
    : joints_{NonlinearCylinder(p[0]), NonlinearCylinder(p[1]), NonlinearCylinder(p[2]),
              NonlinearCylinder(p[3]), NonlinearCylinder(p[4]), NonlinearCylinder(p[5])} {
  for (std::size_t i = 0; i < kJoints; ++i) positions_[i] = joints_[i].position();
}

const std::array<double, SixJointPlant::kJoints>& SixJointPlant::step(
    const std::array<double, kJoints>& commands_m, double dt_s) noexcept {
  const int substeps = joints_[0].p_.substeps;
  bool same = true;
  for (const auto& j : joints_) same = same && j.p_.substeps == substeps;
  if (!same) {
    for (std::size_t i = 0; i < kJoints; ++i) positions_[i] = joints_[i].step(commands_m[i], dt_s);
    return positions_;
  }
  // Stage by stage across the joints: the same operations per joint as NonlinearCylinder::step.
  const double h = dt_s / substeps;
  std::array<CylinderState, kJoints> k1, k2, k3, k4;
  for (int s = 0; s < substeps; ++s) {
    for (std::size_t i = 0; i < kJoints; ++i) joints_[i].begin_substep(commands_m[i]);
    for (std::size_t i = 0; i < kJoints; ++i) {
      k1[i] = joints_[i].rhs(joints_[i].state_, commands_m[i]);
    }
    for (std::size_t i = 0; i < kJoints; ++i) {
      k2[i] = joints_[i].rhs(axpy(joints_[i].state_, 0.5 * h, k1[i]), commands_m[i]);
    }
    for (std::size_t i = 0; i < kJoints; ++i) {
      k3[i] = joints_[i].rhs(axpy(joints_[i].state_, 0.5 * h, k2[i]), commands_m[i]);
    }
    for (std::size_t i = 0; i < kJoints; ++i) {
      k4[i] = joints_[i].rhs(axpy(joints_[i].state_, h, k3[i]), commands_m[i]);
    }
    for (std::size_t i = 0; i < kJoints; ++i)
      joints_[i].finish_substep(k1[i], k2[i], k3[i], k4[i], h);
  }
  for (std::size_t i = 0; i < kJoints; ++i) positions_[i] = joints_[i].state_.position;
  return positions_;
}

void SixJointPlant::reset() {
  for (std::size_t i = 0; i < kJoints; ++i) {
    joints_[i].reset();
    positions_[i] = joints_[i].position();
  }
}

}  // namespace bolter::plant
