#include "bolter/plant/linearization.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bolter::plant {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

inline double phi(double dp, double ptr) { return dp / std::sqrt(std::abs(dp) + ptr); }

// Kv, omega_h, zeta of the model (v, p_a, p_b) -> v. The matrix mixes m/s and Pa (entries from
// 1e-6 to 1e10), which would cost eigenvalues ~1e-8 of their accuracy; a diagonal similarity
// D A D^-1 with D = diag(1, d_a, d_b), d = sqrt(|a_0j / a_j0|), balances the couplings first.
LinearPlant plant_of(const Mat3& a, const Vec3& b) {
  Vec3 d(1.0, 1.0, 1.0);
  for (int j = 1; j < 3; ++j) {
    if (a(0, j) != 0.0 && a(j, 0) != 0.0) d(j) = std::sqrt(std::abs(a(0, j) / a(j, 0)));
  }
  const Mat3 ab = d.asDiagonal() * a * d.cwiseInverse().asDiagonal();
  const Vec3 bb = d.cwiseProduct(b);
  LinearPlant out;
  out.velocity_gain = -(ab.fullPivLu().solve(bb))(0);  // v_ss = -e1' A^-1 b (d_0 = 1)
  const Eigen::EigenSolver<Mat3> es(ab);
  double best_imag = 0.0;
  for (int i = 0; i < 3; ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    if (l.imag() > best_imag) {
      best_imag = l.imag();
      out.omega_h = std::abs(l);
      out.zeta_h = -l.real() / std::abs(l);
    }
  }
  if (best_imag == 0.0) {
    throw std::runtime_error("linearisation: no oscillatory eigenvalue pair (overdamped)");
  }
  return out;
}

SmallSignalModel finish(const Mat3& a, const Vec3& b, double coupling) {
  SmallSignalModel m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m.a[3 * i + j] = a(i, j);
    m.b[i] = b(i);
  }
  m.position_coupling = coupling;
  m.plant = plant_of(a, b);
  return m;
}

CylinderState state_at(const OperatingPoint& op) {
  CylinderState s;
  s.spool = op.spool;
  s.position = op.position_m;
  s.pressure_a = op.pressure_a_pa;
  s.pressure_b = op.pressure_b_pa;
  return s;
}

Vec3 rhs3(const NonlinearCylinder& c, const CylinderState& s) {
  const CylinderState d = c.derivatives(s, 0.0);
  return {d.velocity, d.pressure_a, d.pressure_b};
}

}  // namespace

std::complex<double> SmallSignalModel::velocity_response(double omega) const {
  Eigen::Matrix3cd m;
  Eigen::Vector3cd bb;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = -a[3 * i + j];
    m(i, i) += std::complex<double>(0.0, omega);
    bb(i) = b[i];
  }
  return m.partialPivLu().solve(bb)(0);
}

std::complex<double> SmallSignalModel::position_response(double omega) const {
  return velocity_response(omega) / std::complex<double>(0.0, omega);
}

double null_balancing_force(const NonlinearCylinderParams& p) {
  return -(p.area_a_m2 - p.area_b_m2) * 0.5 * (p.supply_pressure_pa + p.tank_pressure_pa);
}

OperatingPoint null_operating_point(const NonlinearCylinderParams& p, double position_m) {
  const double pm = 0.5 * (p.supply_pressure_pa + p.tank_pressure_pa);
  return {position_m, 0.0, pm, pm};
}

std::optional<OperatingPoint> find_rest_point(const NonlinearCylinder& cyl, double position_m) {
  const NonlinearCylinderParams& p = cyl.params();
  const double pref = p.supply_pressure_pa - p.tank_pressure_pa;
  const double qref = p.discharge_coefficient * p.area_gradient_m * p.spool_max_m *
                      std::sqrt(2.0 * pref / p.density_kg_m3);
  // Unknowns y = (s, p_a / pref, p_b / pref); residuals scaled to O(1).
  const auto residual = [&](const Vec3& y) {
    const auto q = cyl.chamber_flows(cyl.opening_m(y(0)), y(1) * pref, y(2) * pref);
    const double force = p.area_a_m2 * y(1) * pref - p.area_b_m2 * y(2) * pref + p.external_force_n;
    return Vec3(q[0] / qref, q[1] / qref, force / (p.area_a_m2 * pref));
  };
  const double pm = 0.5 * (p.supply_pressure_pa + p.tank_pressure_pa) / pref;
  Vec3 y(0.0, pm, pm);
  for (int it = 0; it < 60; ++it) {
    const Vec3 r = residual(y);
    if (r.cwiseAbs().maxCoeff() < 1e-14) break;
    Mat3 j;
    for (int k = 0; k < 3; ++k) {
      const double h = k == 0 ? 1e-7 : 1e-7;
      Vec3 yp = y, ym = y;
      yp(k) += h;
      ym(k) -= h;
      j.col(k) = (residual(yp) - residual(ym)) / (2.0 * h);
    }
    const Eigen::FullPivLU<Mat3> lu(j);
    if (!lu.isInvertible()) return std::nullopt;
    const Vec3 dy = lu.solve(r);
    y -= dy;
    if (!y.allFinite()) return std::nullopt;
    if (dy.cwiseAbs().maxCoeff() < 1e-15) break;
  }
  if (residual(y).cwiseAbs().maxCoeff() > 1e-9 || std::abs(y(0)) > 1.0 || y(1) < 0.0 ||
      y(2) < 0.0) {
    return std::nullopt;
  }
  return OperatingPoint{position_m, y(0), y(1) * pref, y(2) * pref};
}

SmallSignalModel linearize_numerically(const NonlinearCylinder& cyl, const OperatingPoint& op) {
  const NonlinearCylinderParams& p = cyl.params();
  const CylinderState s0 = state_at(op);
  Mat3 a;
  const double steps[3] = {1e-7, 1e-7 * p.supply_pressure_pa, 1e-7 * p.supply_pressure_pa};
  for (int k = 0; k < 3; ++k) {
    CylinderState sp = s0, sm = s0;
    double* fp[3] = {&sp.velocity, &sp.pressure_a, &sp.pressure_b};
    double* fm[3] = {&sm.velocity, &sm.pressure_a, &sm.pressure_b};
    *fp[k] += steps[k];
    *fm[k] -= steps[k];
    a.col(k) = (rhs3(cyl, sp) - rhs3(cyl, sm)) / (2.0 * steps[k]);
  }
  // Input: the opening x_e = x_v,max s / (1 - db) beyond the deadband.
  const double hs = 1e-7;
  CylinderState sp = s0, sm = s0;
  sp.spool += hs;
  sm.spool -= hs;
  const double dxe = cyl.opening_m(s0.spool + hs) - cyl.opening_m(s0.spool - hs);
  const Vec3 b = (rhs3(cyl, sp) - rhs3(cyl, sm)) / dxe;
  // Position column: zero at a rest point (volumes multiply Q - A v = 0).
  const double hx = 1e-7 * p.stroke_m;
  CylinderState xp = s0, xm = s0;
  xp.position += hx;
  xm.position -= hx;
  const Vec3 dx = (rhs3(cyl, xp) - rhs3(cyl, xm)) / (2.0 * hx);
  // Relative to what a position error of one stroke would do compared with one m/s of velocity.
  const double coupling =
      (dx.cwiseAbs().cwiseQuotient(a.col(0).cwiseAbs() + Vec3::Constant(1e-300))).maxCoeff() *
      p.stroke_m;
  return finish(a, b, coupling);
}

SmallSignalModel linearize_analytically(const NonlinearCylinderParams& p, double position_m) {
  // Null point: s = 0, p_a = p_b = p_m. Each metering edge then sees dp_e = (p_s - p_t)/2 for
  // either sign of the opening, so the flow is differentiable there with
  //   dQ_A/dx_e = k_q,  dQ_B/dx_e = -k_q,  k_q = Cd w sqrt(2/rho) phi(dp_e),
  // and the orifices' pressure derivatives vanish (zero area). Leakage: dQ_A/dp_a = -(2G + C),
  // dQ_A/dp_b = C, dQ_B/dp_b = -(2G + C), dQ_B/dp_a = C.
  const double dpe = 0.5 * (p.supply_pressure_pa - p.tank_pressure_pa);
  const double kq = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 / p.density_kg_m3) *
                    phi(dpe, p.transition_pressure_pa);
  const double g = p.leakage_m3_s_pa, c = p.cross_port_leakage_m3_s_pa;
  const double va = p.dead_volume_a_m3 + p.area_a_m2 * position_m;
  const double vb = p.dead_volume_b_m3 + p.area_b_m2 * (p.stroke_m - position_m);
  const double be = p.bulk_modulus_pa, m = p.mass_kg;
  Mat3 a;
  a << -p.viscous_friction_n_s_m / m, p.area_a_m2 / m, -p.area_b_m2 / m,  //
      -be * p.area_a_m2 / va, -be * (2.0 * g + c) / va, be * c / va,      //
      be * p.area_b_m2 / vb, be * c / vb, -be * (2.0 * g + c) / vb;
  const Vec3 b(0.0, be * kq / va, -be * kq / vb);
  return finish(a, b, 0.0);
}

LinearPlant symmetric_closed_form(const NonlinearCylinderParams& p) {
  const double area = p.area_a_m2;
  if (std::abs(p.area_a_m2 - p.area_b_m2) > 1e-12 * area ||
      std::abs(p.dead_volume_a_m3 - p.dead_volume_b_m3) > 1e-12 * p.dead_volume_a_m3) {
    throw std::invalid_argument(
        "symmetric_closed_form: needs area_a_m2 == area_b_m2 and equal dead volumes");
  }
  const double dpe = 0.5 * (p.supply_pressure_pa - p.tank_pressure_pa);
  const double kq = p.discharge_coefficient * p.area_gradient_m * std::sqrt(2.0 / p.density_kg_m3) *
                    phi(dpe, p.transition_pressure_pa);
  const double kce = p.leakage_m3_s_pa + p.cross_port_leakage_m3_s_pa;
  const double vt = p.dead_volume_a_m3 + p.dead_volume_b_m3 + area * p.stroke_m;
  const double a2sq = area * area;
  const double beta4 = 4.0 * p.bulk_modulus_pa * a2sq;
  const double a2 = vt * p.mass_kg / beta4;
  const double a1 = kce * p.mass_kg / a2sq + p.viscous_friction_n_s_m * vt / beta4;
  const double a0 = 1.0 + p.viscous_friction_n_s_m * kce / a2sq;
  LinearPlant out;
  out.velocity_gain = kq / (area * a0);
  out.omega_h = std::sqrt(a0 / a2);
  out.zeta_h = a1 / (2.0 * std::sqrt(a0 * a2));
  return out;
}

}  // namespace bolter::plant
