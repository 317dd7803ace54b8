#pragma once
// Small-signal models of the nonlinear cylinder (README.md "Linearisation" has the derivation).
//
// At a rest point (v = 0, flows zero, forces balanced) the position only enters through the
// chamber volumes, multiplied by (Q - A v) = 0, so the linear model has the states
// (v, p_a, p_b), input the spool opening x_e (m; equal to the command for deadband 0 in steady
// state) and output v; the position is its integral. From it:
//   Kv = DC velocity gain (m/s per m of opening), omega_h = |lambda|, zeta = -Re(lambda)/|lambda|
//   of the oscillatory eigenvalue pair.
#include <array>
#include <complex>
#include <optional>

#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bolter::plant {

struct OperatingPoint {
  double position_m = 0.0;
  double spool = 0.0;  // normalised
  double pressure_a_pa = 0.0;
  double pressure_b_pa = 0.0;
};

// Rest point at `position_m` (Newton on spool, p_a, p_b); nullopt if none is found (e.g. the
// spool would have to sit in the deadband, or beyond full travel).
std::optional<OperatingPoint> find_rest_point(const NonlinearCylinder& cyl, double position_m);

// Centred spool, p_a = p_b = (p_s + p_t)/2. A rest point when the external force equals
// null_balancing_force(): -(A_a - A_b)(p_s + p_t)/2 (zero for equal areas).
OperatingPoint null_operating_point(const NonlinearCylinderParams& p, double position_m);
double null_balancing_force(const NonlinearCylinderParams& p);

struct SmallSignalModel {
  std::array<double, 9> a{};  // d(v, p_a, p_b)/dt = a (v, p_a, p_b) + b x_e, row-major
  std::array<double, 3> b{};
  double position_coupling = 0.0;  // |d(state')/dx| relative to the other columns; 0 at rest
  LinearPlant plant;               // Kv, omega_h, zeta as above
  std::complex<double> velocity_response(double omega) const;  // V / X_e (j omega)
  std::complex<double> position_response(double omega) const;  // X / X_e (j omega)
};

// Central finite differences of NonlinearCylinder::derivatives() at `op` (v = 0).
SmallSignalModel linearize_numerically(const NonlinearCylinder& cyl, const OperatingPoint& op);
// The hand-derived linear equations at the null point (README), no differentiation of the code.
SmallSignalModel linearize_analytically(const NonlinearCylinderParams& p, double position_m);
// Closed forms for a symmetric cylinder (A_a = A_b, equal chamber volumes at mid-stroke) at the
// null point at mid-stroke:  k_q = Cd w sqrt(2/rho) phi((p_s - p_t)/2), K_ce = G + C_ip,
//   a2 = V_t m / (4 beta A^2), a1 = K_ce m / A^2 + B V_t / (4 beta A^2), a0 = 1 + B K_ce / A^2,
//   Kv = k_q / (A a0), omega_h = sqrt(a0 / a2), zeta = a1 / (2 sqrt(a0 a2)).
// Throws std::invalid_argument if the cylinder is not symmetric.
LinearPlant symmetric_closed_form(const NonlinearCylinderParams& p);

}  // namespace bolter::plant
