#pragma once
// Shared fixtures for the analysis tests: the paper's plant and controllers, an independent
// fine-step time simulation of the loop, and polynomial roots by Eigen's companion-matrix solver.
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/Polynomials>
#include <vector>

#include "bolter/controller/gains.hpp"
#include "bolter/plant/linear_plant.hpp"

namespace bolter::analysis::test {

using Cx = std::complex<double>;

// Eq. 1 exactly as printed: 45.1 / (s (s^2 / 436.81 + 0.04 s + 1)) -> wh = 20.9, zeta = 0.418.
inline plant::LinearPlant paper_plant() {
  return plant::LinearPlant::from_coefficients(45.1, 1.0 / 436.81, 0.04);
}

inline controller::ControllerGains fopd(double kp, double kd, double mu) {
  controller::ControllerGains g;
  g.type = controller::ControllerType::kFoPd;
  g.kp = kp;
  g.kd = kd;
  g.mu = mu;
  return g;
}

inline controller::ControllerGains pd(double kp, double kd, double tf = 0.0) {
  controller::ControllerGains g;
  g.type = controller::ControllerType::kPd;
  g.kp = kp;
  g.kd = kd;
  g.mu = 1.0;
  g.derivative_filter_s = tf;
  return g;
}

// The paper's eq. 21 controller and the integer PD with the same numbers (eq. 25).
inline controller::ControllerGains paper_fopd() { return fopd(32.0, 0.189, 0.308); }
inline controller::ControllerGains paper_pd() { return pd(32.0, 0.189); }

// The exact loop L(jw) = C(jw) G(jw) from the contract headers.
inline Cx exact_l(const plant::LinearPlant& p, const controller::ControllerGains& g, double w) {
  return g.evaluate(Cx(0.0, w)) * p.evaluate(Cx(0.0, w));
}

// w d(arg L)/dw, central difference with relative step 1e-5: truncation (1e-5)^2 / 6 times
// w^3 arg''', below 1e-7 even through a zeta = 0.1 resonance; rounding ~ 1e-16 / 1e-5;
// arg of the ratio so no branch jump.
inline double log_slope_fd(const plant::LinearPlant& p, const controller::ControllerGains& g,
                           double w) {
  const double h = 1e-5 * w;
  return w * std::arg(exact_l(p, g, w + h) / exact_l(p, g, w - h)) / (2.0 * h);
}

// Roots of sum_k c[k] x^k (c[k] for k = 0..n), by Eigen's companion-matrix eigenvalues, each
// polished by a few Newton steps on the polynomial.
inline std::vector<Cx> polynomial_roots(const std::vector<double>& c) {
  Eigen::VectorXd coeffs(static_cast<Eigen::Index>(c.size()));
  for (std::size_t k = 0; k < c.size(); ++k) coeffs(static_cast<Eigen::Index>(k)) = c[k];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  solver.compute(coeffs);
  std::vector<Cx> out;
  for (const auto& r : solver.roots()) {
    Cx x = r;
    for (int it = 0; it < 5; ++it) {
      Cx p = 0.0;
      Cx d = 0.0;
      for (std::size_t k = c.size(); k-- > 0;) {
        d = d * x + p;
        p = p * x + c[k];
      }
      if (std::abs(d) == 0.0) break;
      x -= p / d;
    }
    out.push_back(x);
  }
  return out;
}

// Fine-step simulation of the unity-feedback loop for a unit step, independent of the
// frequency-domain code: plant x' = v, v'' = wh^2 (Kv u - v) - 2 zeta wh v' by RK4 with u held
// over the step; controller u_n = Kp (e_n + Kd D^mu e_n) with the Grunwald-Letnikov sum over
// the full history, D^mu e_n = h^-mu sum_j w_j e_{n-j}, w_0 = 1, w_j = w_{j-1} (1 - (mu+1)/j).
// First order in h. Returns y at t = k h, k = 0..n.
inline std::vector<double> simulate_fopd_step(const plant::LinearPlant& p, double kp, double kd,
                                              double mu, double h, std::size_t n) {
  std::vector<double> w = {1.0};
  w.reserve(n + 1);
  for (std::size_t j = 1; j <= n; ++j) {
    w.push_back(w.back() * (1.0 - (mu + 1.0) / static_cast<double>(j)));
  }
  const double hmu = std::pow(h, -mu);
  std::vector<double> e;
  e.reserve(n + 1);
  std::vector<double> y;
  y.reserve(n + 1);
  double x[3] = {0.0, 0.0, 0.0};  // position, velocity, acceleration
  const double wh = p.omega_h;
  auto deriv = [&](const double* s, double u, double* d) {
    d[0] = s[1];
    d[1] = s[2];
    d[2] = wh * wh * (p.velocity_gain * u - s[1]) - 2.0 * p.zeta_h * wh * s[2];
  };
  for (std::size_t k = 0; k <= n; ++k) {
    y.push_back(x[0]);
    if (k == n) break;
    e.push_back(1.0 - x[0]);
    double frac = 0.0;
    for (std::size_t j = 0; j <= k; ++j) frac += w[j] * e[k - j];
    const double u = kp * (e[k] + kd * hmu * frac);
    double k1[3];
    double k2[3];
    double k3[3];
    double k4[3];
    double t[3];
    deriv(x, u, k1);
    for (int i = 0; i < 3; ++i) t[i] = x[i] + 0.5 * h * k1[i];
    deriv(t, u, k2);
    for (int i = 0; i < 3; ++i) t[i] = x[i] + 0.5 * h * k2[i];
    deriv(t, u, k3);
    for (int i = 0; i < 3; ++i) t[i] = x[i] + h * k3[i];
    deriv(t, u, k4);
    for (int i = 0; i < 3; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return y;
}

}  // namespace bolter::analysis::test
