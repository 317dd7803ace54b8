// EI-family shapers as the solution of a square nonlinear system (design frequency 1 rad/s).
//
// With R(r) = sum_i A_i exp(q(r) (t_i - t_N)), q(r) = r (zeta + j sqrt(1 - zeta^2)) and
// V(r) = |R(r)| (r = frequency ratio), the constraints are:
//   EI      (3 impulses): sum A = 1; V(1) = Vtol, V'(1) = 0; R = 0 at two ratios r1 < 1 < r2
//   2-hump  (4 impulses): sum A = 1; R(1) = 0; R = 0 at r1 < 1 < r3; V = Vtol, V' = 0 at two
//                         hump ratios ra < 1 < rb
//   3-hump  (5 impulses): sum A = 1; V(1) = Vtol, V'(1) = 0; R = 0 at four ratios; V = Vtol,
//                         V' = 0 at two side-hump ratios
// Unknowns: the amplitudes, t_2..t_N and the auxiliary ratios, as many as equations. At
// zeta = 0 Singhose's closed forms solve them (start point); a continuation in zeta follows the
// solution to the requested damping with damped Newton steps.
#include "ei_design.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bolter::shaping::detail {
namespace {

using std::numbers::pi;
using Cplx = std::complex<double>;

struct Layout {
  int impulses = 0;
  int zeros = 0;  // free zero ratios
  int humps = 0;  // free hump ratios
  bool center_zero = false;
  int size() const { return 2 * impulses - 1 + zeros + humps; }
};

Layout layout_for(int humps) {
  switch (humps) {
    case 1:
      return {3, 2, 0, false};
    case 2:
      return {4, 2, 2, true};
    default:
      return {5, 4, 2, false};
  }
}

struct Eval {
  Cplx r;
  Cplx dr;  // dR/d(ratio)
};

Eval residual_at(const Eigen::VectorXd& x, const Layout& l, double zeta, double ratio) {
  const Cplx dir(zeta, std::sqrt(1.0 - zeta * zeta));
  const Cplx q = ratio * dir;
  const double t_last = x(2 * l.impulses - 2);
  Eval e{};
  for (int i = 0; i < l.impulses; ++i) {
    const double t = i == 0 ? 0.0 : x(l.impulses + i - 1);
    const Cplx term = x(i) * std::exp(q * (t - t_last));
    e.r += term;
    e.dr += term * (t - t_last) * dir;
  }
  return e;
}

Eigen::VectorXd equations(const Eigen::VectorXd& x, const Layout& l, double zeta, double v_tol) {
  Eigen::VectorXd f(l.size());
  int k = 0;
  f(k++) = x.head(l.impulses).sum() - 1.0;
  auto zero_at = [&](double ratio) {
    const Eval e = residual_at(x, l, zeta, ratio);
    f(k++) = e.r.real();
    f(k++) = e.r.imag();
  };
  auto hump_at = [&](double ratio) {
    const Eval e = residual_at(x, l, zeta, ratio);
    const double v = std::abs(e.r);
    f(k++) = v - v_tol;
    f(k++) = v > 0.0 ? (std::conj(e.r) * e.dr).real() / v : 0.0;
  };
  if (l.center_zero) {
    zero_at(1.0);
  } else {
    hump_at(1.0);
  }
  const int aux = 2 * l.impulses - 1;
  for (int j = 0; j < l.zeros; ++j) zero_at(x(aux + j));
  for (int j = 0; j < l.humps; ++j) hump_at(x(aux + l.zeros + j));
  return f;
}

// Singhose's undamped closed forms (impulses every half period, pi s at 1 rad/s) plus the
// zero / hump ratios they imply; ratios r map to the half-period phase x = r pi.
Eigen::VectorXd undamped_start(const Layout& l, double v) {
  Eigen::VectorXd x(l.size());
  const int n = l.impulses;
  for (int i = 1; i < n; ++i) x(n + i - 1) = pi * i;
  const int aux = 2 * n - 1;
  if (n == 3) {
    x(0) = (1.0 + v) / 4.0;
    x(1) = (1.0 - v) / 2.0;
    x(2) = x(0);
    const double x1 = std::acos(-(1.0 - v) / (1.0 + v));  // |(1-V)/2 + (1+V)/2 cos x| = 0
    x(aux) = x1 / pi;
    x(aux + 1) = 2.0 - x1 / pi;
  } else if (n == 4) {
    const double big_x = std::cbrt(v * v * (std::sqrt(1.0 - v * v) + 1.0));
    const double a1 = (3.0 * big_x * big_x + 2.0 * big_x + 3.0 * v * v) / (16.0 * big_x);
    const double a2 = 0.5 - a1;
    x(0) = a1;
    x(1) = a2;
    x(2) = a2;
    x(3) = a1;
    // V = |2 a1 cos 3y + 2 a2 cos y|, y = r pi / 2: zeros cos^2 y = (3a1 - a2) / (4 a1),
    // extremes cos^2 y = (3a1 - a2) / (12 a1).
    const double cz = std::sqrt((3.0 * a1 - a2) / (4.0 * a1));
    const double ch = std::sqrt((3.0 * a1 - a2) / (12.0 * a1));
    x(aux) = 2.0 * std::acos(cz) / pi;
    x(aux + 1) = 2.0 * std::acos(-cz) / pi;
    x(aux + 2) = 2.0 * std::acos(ch) / pi;
    x(aux + 3) = 2.0 * std::acos(-ch) / pi;
  } else {
    const double a1 = (1.0 + 3.0 * v + 2.0 * std::sqrt(2.0 * v * (v + 1.0))) / 16.0;
    const double a2 = (1.0 - v) / 4.0;
    const double a3 = 1.0 - 2.0 * (a1 + a2);
    x(0) = a1;
    x(1) = a2;
    x(2) = a3;
    x(3) = a2;
    x(4) = a1;
    // V = |a3 + 2 a2 c + 2 a1 (2c^2 - 1)|, c = cos(r pi): zeros of the quadratic in c,
    // side humps at c = -a2 / (4 a1).
    const double qa = 4.0 * a1;
    const double qb = 2.0 * a2;
    const double qc = a3 - 2.0 * a1;
    const double disc = std::sqrt(qb * qb - 4.0 * qa * qc);
    const double c1 = (-qb + disc) / (2.0 * qa);
    const double c2 = (-qb - disc) / (2.0 * qa);
    x(aux) = std::acos(c1) / pi;
    x(aux + 1) = std::acos(c2) / pi;
    x(aux + 2) = 2.0 - std::acos(c2) / pi;
    x(aux + 3) = 2.0 - std::acos(c1) / pi;
    const double ch = -a2 / (4.0 * a1);
    x(aux + 4) = std::acos(ch) / pi;
    x(aux + 5) = 2.0 - std::acos(ch) / pi;
  }
  return x;
}

bool newton(Eigen::VectorXd& x, const Layout& l, double zeta, double v_tol) {
  constexpr double kTol = 1e-14;
  Eigen::VectorXd f = equations(x, l, zeta, v_tol);
  for (int it = 0; it < 60; ++it) {
    const double norm = f.lpNorm<Eigen::Infinity>();
    if (norm < kTol) return true;
    Eigen::MatrixXd jac(l.size(), l.size());
    for (int j = 0; j < l.size(); ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(x(j)));
      Eigen::VectorXd xp = x;
      Eigen::VectorXd xm = x;
      xp(j) += h;
      xm(j) -= h;
      jac.col(j) = (equations(xp, l, zeta, v_tol) - equations(xm, l, zeta, v_tol)) / (2.0 * h);
    }
    const Eigen::VectorXd step = jac.fullPivLu().solve(-f);
    double lambda = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 30; ++ls) {
      const Eigen::VectorXd trial = x + lambda * step;
      const Eigen::VectorXd ft = equations(trial, l, zeta, v_tol);
      if (ft.allFinite() && ft.lpNorm<Eigen::Infinity>() < norm) {
        x = trial;
        f = ft;
        improved = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!improved) return norm < 1e-11;
  }
  return f.lpNorm<Eigen::Infinity>() < 1e-11;
}

}  // namespace

std::vector<Impulse> design_ei_normalized(int humps, double zeta, double tolerance) {
  const Layout l = layout_for(humps);
  Eigen::VectorXd x = undamped_start(l, tolerance);
  const int steps = std::max(1, static_cast<int>(std::ceil(zeta / 0.01)));
  auto fail = [&](double at_zeta) {
    return std::runtime_error(
        "EI design (" + std::to_string(humps) + " hump(s), V = " + std::to_string(tolerance) +
        ") has no solution with positive, ordered impulses at zeta = " + std::to_string(at_zeta) +
        " (it exists up to zeta ~ 0.58 / 0.44 / 0.26 for 1 / 2 / 3 humps at "
        "V = 0.05; use ZVD or ZVDD for heavier damping)");
  };
  for (int s = 0; s <= steps; ++s) {
    const double z = zeta * static_cast<double>(s) / static_cast<double>(steps);
    if (!newton(x, l, z, tolerance)) throw fail(z);
  }
  std::vector<Impulse> out;
  double prev_t = -1.0;
  for (int i = 0; i < l.impulses; ++i) {
    const double t = i == 0 ? 0.0 : x(l.impulses + i - 1);
    if (!(x(i) > 0.0) || !(t > prev_t)) throw fail(zeta);
    out.push_back({t, x(i)});
    prev_t = t;
  }
  return out;
}

}  // namespace bolter::shaping::detail
