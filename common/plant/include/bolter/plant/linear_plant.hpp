#pragma once
// The linear valve-controlled cylinder of the paper's eq. 1 (a position loop's open-loop plant):
//
//            Kv
//   G(s) = -------------------------------------,   Kv = k_q / A_p  (m/s per unit valve input)
//          s (s^2/wh^2 + (2 zeta/wh) s + 1)
//
// input: valve command u (the plant's input unit), output: rod position x_p (m).
// This header is the contract shared by the plant models, the analysis and the controllers;
// presets and the derivation from physical parameters live in hydraulic_params.hpp.
#include <cmath>
#include <complex>

namespace bolter::plant {

struct LinearPlant {
  double velocity_gain = 0.0;  // Kv, (m/s) per unit input
  double omega_h = 0.0;        // hydraulic natural frequency wh, rad/s
  double zeta_h = 0.0;         // hydraulic damping ratio, -

  // Build from the polynomial coefficients as eq. 1 prints them: K / (s (a2 s^2 + a1 s + 1)).
  static LinearPlant from_coefficients(double k, double a2, double a1) {
    LinearPlant p;
    p.velocity_gain = k;
    p.omega_h = 1.0 / std::sqrt(a2);
    p.zeta_h = 0.5 * a1 * p.omega_h;
    return p;
  }

  // Exact frequency / Laplace-domain value G(s).
  std::complex<double> evaluate(std::complex<double> s) const {
    const double wh = omega_h;
    return velocity_gain / (s * (s * s / (wh * wh) + (2.0 * zeta_h / wh) * s + 1.0));
  }
};

}  // namespace bolter::plant
