#include "bolter/analysis/stability.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "bolter/analysis/frequency_response.hpp"
#include "numeric.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;

// Sum of |c_k| r^a_k: the size the terms of Q have at radius r, to judge "zero" relatively.
double term_scale(const FractionalPolynomial& q, double r) {
  double s = 0.0;
  for (const auto& t : q.terms()) s += std::abs(t.coefficient) * std::pow(r, t.exponent);
  return s;
}

// Radius inside which the constant term dominates: no zeros there (0 if Q(0) = 0).
double root_lower_bound(const FractionalPolynomial& q) {
  const auto& terms = q.terms();
  if (terms.empty() || terms.front().exponent != 0.0) return 0.0;
  const double c0 = std::abs(terms.front().coefficient);
  auto dominated = [&](double r) { return c0 > 2.0 * (term_scale(q, r) - c0); };
  double r = 1.0;
  while (!dominated(r) && r > 1e-300) r *= 0.5;
  while (dominated(2.0 * r) && r < 1e300) r *= 2.0;
  return r;
}

// Accumulates the continuous change of arg f along a parametrized path, refining where the
// argument turns by more than pi/8 per step, and the smallest relative |f| met on the way.
class ArgTracker {
 public:
  using Fn = std::function<std::pair<Complex, double>(double)>;  // value, relative scale

  void track(const Fn& f, double u0, double u1, int pieces) {
    auto a = f(u0);
    note(a);
    for (int i = 1; i <= pieces; ++i) {
      const double ub = u0 + (u1 - u0) * i / pieces;
      const double ua = u0 + (u1 - u0) * (i - 1) / pieces;
      auto b = f(ub);
      note(b);
      refine(f, ua, a.first, ub, b.first, 0);
      a = b;
    }
  }
  double total() const { return total_; }
  double min_relative() const { return min_rel_; }

 private:
  void note(const std::pair<Complex, double>& v) {
    min_rel_ = std::min(min_rel_, std::abs(v.first) / v.second);
  }
  void refine(const Fn& f, double ua, Complex fa, double ub, Complex fb, int depth) {
    const double um = 0.5 * (ua + ub);
    const auto m = f(um);
    note(m);
    const double d1 = std::arg(m.first / fa);
    const double d2 = std::arg(fb / m.first);
    if (depth < 48 && (std::abs(d1) > pi / 8 || std::abs(d2) > pi / 8)) {
      refine(f, ua, fa, um, m.first, depth + 1);
      refine(f, um, m.first, ub, fb, depth + 1);
      return;
    }
    total_ += d1 + d2;
  }
  double total_ = 0.0;
  double min_rel_ = std::numeric_limits<double>::infinity();
};

ZeroCount finish(const ArgTracker& t) {
  ZeroCount c;
  c.zeros = static_cast<int>(std::lround(t.total() / (2.0 * pi)));
  c.min_abs_on_contour = t.min_relative();
  c.zero_on_contour = t.min_relative() < 1e-10 || std::abs(t.total() / (2.0 * pi) - c.zeros) > 0.05;
  return c;
}

// Boundary of {Re s >= 0, eps < |s| < R}, counter-clockwise, for a function of s.
ZeroCount rhp_contour(const std::function<std::pair<Complex, double>(Complex)>& f, double eps,
                      double big_r) {
  ArgTracker t;
  const double le = std::log(eps);
  const double lr = std::log(big_r);
  const int pieces = 400;
  t.track([&](double u) { return f(Complex(0.0, std::exp(u))); }, lr, le, pieces);
  t.track([&](double th) { return f(std::polar(eps, th)); }, pi / 2, -pi / 2, 64);
  t.track([&](double u) { return f(Complex(0.0, -std::exp(u))); }, le, lr, pieces);
  t.track([&](double th) { return f(std::polar(big_r, th)); }, -pi / 2, pi / 2, 256);
  return finish(t);
}

Complex newton_polish(const FractionalPolynomial& q, Complex s, bool& ok) {
  ok = false;
  for (int it = 0; it < 100; ++it) {
    const Complex v = q.evaluate(s);
    const Complex d = q.derivative(s);
    if (d == Complex(0.0, 0.0) || !std::isfinite(std::abs(d))) return s;
    Complex step = v / d;
    // Damped: never let |Q| grow, never jump more than half the distance to the origin
    // (the branch point).
    const double lim = 0.5 * std::abs(s);
    if (std::abs(step) > lim) step *= lim / std::abs(step);
    Complex next = s - step;
    double lambda = 1.0;
    for (int h = 0; h < 30 && std::abs(q.evaluate(next)) > std::abs(v); ++h) {
      lambda *= 0.5;
      next = s - lambda * step;
    }
    s = next;
    if (std::abs(lambda * step) < 1e-14 * std::abs(s)) break;
  }
  ok = std::abs(q.evaluate(s)) < 1e-9 * term_scale(q, std::abs(s));
  return s;
}

void add_unique(std::vector<Complex>& roots, Complex r) {
  for (const auto& x : roots) {
    if (std::abs(x - r) < 1e-7 * std::max(1.0, std::abs(r))) return;
  }
  roots.push_back(r);
}

std::vector<Complex> roots_from_grid(const FractionalPolynomial& q, double r_lo, double r_hi,
                                     int nr, int nt) {
  const bool integer = q.integer_orders();
  // theta in [0, pi] (upper half; roots come in conjugate pairs since Q(conj s) = conj Q(s)).
  const double theta_max = integer ? pi : pi * (1.0 - 1e-9);
  std::vector<double> val(static_cast<std::size_t>(nr * nt));
  auto at = [&](int i, int j) -> double& { return val[static_cast<std::size_t>(i * nt + j)]; };
  auto radius = [&](int i) {
    return r_lo * std::pow(r_hi / r_lo, static_cast<double>(i) / (nr - 1));
  };
  auto angle = [&](int j) { return theta_max * j / (nt - 1); };
  for (int i = 0; i < nr; ++i) {
    const double r = radius(i);
    const double sc = term_scale(q, r);
    for (int j = 0; j < nt; ++j) at(i, j) = std::abs(q.evaluate_polar(r, angle(j))) / sc;
  }
  std::vector<Complex> roots;
  for (int i = 0; i < nr; ++i) {
    for (int j = 0; j < nt; ++j) {
      bool minimum = true;
      for (int di = -1; di <= 1 && minimum; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          if ((di || dj) && i + di >= 0 && i + di < nr && j + dj >= 0 && j + dj < nt &&
              at(i + di, j + dj) < at(i, j)) {
            minimum = false;
            break;
          }
        }
      }
      if (!minimum) continue;
      bool ok = false;
      Complex s = newton_polish(q, std::polar(radius(i), angle(j)), ok);
      if (!ok) continue;
      if (std::abs(s.imag()) < 1e-9 * std::abs(s)) {
        if (!integer && s.real() < 0.0) continue;  // on the cut: not on the open sheet
        s = Complex(s.real(), 0.0);
        s = newton_polish(q, s, ok);
        if (!ok) continue;
        s = Complex(s.real(), 0.0);
      }
      if (!integer && std::abs(std::arg(s)) >= pi * (1.0 - 1e-12)) continue;
      add_unique(roots, s.imag() < 0.0 ? std::conj(s) : s);
    }
  }
  std::vector<Complex> all;
  for (const auto& r : roots) {
    all.push_back(r);
    if (r.imag() != 0.0) all.push_back(std::conj(r));
  }
  return all;
}

}  // namespace

ZeroCount count_rhp_zeros(const FractionalPolynomial& q, double indentation_radius) {
  const double big_r = q.root_radius_bound();
  double eps = indentation_radius;
  if (eps <= 0.0) {
    const double lo = root_lower_bound(q);
    eps = lo > 0.0 ? 0.5 * lo : 1e-9 * big_r;
  }
  return rhp_contour(
      [&](Complex s) { return std::make_pair(q.evaluate(s), term_scale(q, std::abs(s))); }, eps,
      big_r);
}

ZeroCount count_principal_sheet_zeros(const FractionalPolynomial& q) {
  const double big_r = q.root_radius_bound();
  const double lo = root_lower_bound(q);
  const double eps = lo > 0.0 ? 0.5 * lo : 1e-9 * big_r;
  auto polar = [&](double r, double th) {
    return std::make_pair(q.evaluate_polar(r, th), term_scale(q, r));
  };
  ArgTracker t;
  t.track([&](double th) { return polar(big_r, th); }, -pi, pi, 512);
  if (!q.integer_orders()) {
    // Keyhole: upper lip inwards, small circle clockwise, lower lip outwards.
    const double le = std::log(eps);
    const double lr = std::log(big_r);
    t.track([&](double u) { return polar(std::exp(u), pi); }, lr, le, 400);
    t.track([&](double th) { return polar(eps, th); }, pi, -pi, 128);
    t.track([&](double u) { return polar(std::exp(u), -pi); }, le, lr, 400);
  }
  return finish(t);
}

ZeroCount count_rhp_zeros_open_loop(const LinearPlant& plant, const ControllerGains& gains) {
  const FractionalPolynomial q = characteristic_function(plant, gains);
  const double big_r = q.root_radius_bound();
  const double lo = root_lower_bound(q);
  const double eps = lo > 0.0 ? 0.5 * lo : 1e-9 * big_r;
  // L has no poles with Re s > 0 (plant poles at 0 and in the LHP for zeta_h > 0, the filter
  // pole at -1/Tf), so the winding of 1 + L is the RHP zero count.
  return rhp_contour(
      [&](Complex s) {
        const Complex l = open_loop(plant, gains, s);
        return std::make_pair(1.0 + l, 1.0 + std::abs(l));
      },
      eps, big_r);
}

std::vector<Complex> find_roots(const FractionalPolynomial& q) {
  const double big_r = q.root_radius_bound();
  const double lo = root_lower_bound(q);
  const double r_lo = lo > 0.0 ? 0.5 * lo : 1e-9 * big_r;
  const int expected = count_principal_sheet_zeros(q).zeros;
  std::vector<Complex> roots;
  int nr = 160;
  int nt = 181;
  for (int attempt = 0; attempt < 4; ++attempt) {
    roots = roots_from_grid(q, r_lo, big_r, nr, nt);
    if (static_cast<int>(roots.size()) >= expected) break;
    nr *= 2;
    nt = 2 * nt - 1;
  }
  std::sort(roots.begin(), roots.end(), [](Complex a, Complex b) {
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  return roots;
}

Margins stability_margins(const LinearPlant& plant, const ControllerGains& gains,
                          const MarginOptions& options) {
  validate(plant);
  validate(gains);
  const double w_lo =
      options.omega_min_rad_s > 0.0 ? options.omega_min_rad_s : 1e-4 * plant.omega_h;
  const double w_hi = options.omega_max_rad_s > 0.0 ? options.omega_max_rad_s : 1e4 * plant.omega_h;
  if (!(w_hi > w_lo) || options.grid_points < 2) {
    throw std::invalid_argument("stability_margins: need omega_min < omega_max, >= 2 points");
  }
  const auto grid = log_space(w_lo, w_hi, options.grid_points);
  auto l_at = [&](double w) { return open_loop(plant, gains, Complex(0.0, w)); };
  auto log_mag = [&](double u) { return std::log(std::abs(l_at(std::exp(u)))); };
  auto sin_arg = [&](double u) {
    const Complex l = l_at(std::exp(u));
    return l.imag() / std::abs(l);
  };
  Margins m;
  double prev_u = std::log(grid[0]);
  double prev_m = log_mag(prev_u);
  double prev_s = sin_arg(prev_u);
  for (std::size_t i = 1; i < grid.size(); ++i) {
    const double u = std::log(grid[i]);
    const double mg = log_mag(u);
    const double sa = sin_arg(u);
    if ((prev_m > 0.0) != (mg > 0.0)) {
      const double w = std::exp(detail::brent(log_mag, prev_u, u, prev_m, mg));
      m.gain_crossovers_rad_s.push_back(w);
      m.phase_margins_deg.push_back(detail::wrap_deg(180.0 + detail::rad2deg(std::arg(l_at(w)))));
    }
    if ((prev_s > 0.0) != (sa > 0.0)) {
      const double w = std::exp(detail::brent(sin_arg, prev_u, u, prev_s, sa));
      const Complex l = l_at(w);
      if (l.real() < 0.0) {  // crossing the negative real axis, not the positive one
        m.phase_crossovers_rad_s.push_back(w);
        m.gain_margins_db.push_back(-20.0 * std::log10(std::abs(l)));
      }
    }
    prev_u = u;
    prev_m = mg;
    prev_s = sa;
  }
  for (std::size_t i = 0; i < m.phase_margins_deg.size(); ++i) {
    if (!m.phase_margin_deg || m.phase_margins_deg[i] < *m.phase_margin_deg) {
      m.phase_margin_deg = m.phase_margins_deg[i];
      m.gain_crossover_rad_s = m.gain_crossovers_rad_s[i];
    }
  }
  for (std::size_t i = 0; i < m.gain_margins_db.size(); ++i) {
    if (!m.gain_margin_db || std::abs(m.gain_margins_db[i]) < std::abs(*m.gain_margin_db)) {
      m.gain_margin_db = m.gain_margins_db[i];
      m.phase_crossover_rad_s = m.phase_crossovers_rad_s[i];
    }
  }
  return m;
}

StabilityReport analyze_stability(const LinearPlant& plant, const ControllerGains& gains,
                                  const MarginOptions& margin_options) {
  const FractionalPolynomial q = characteristic_function(plant, gains);
  StabilityReport r;
  const ZeroCount rhp = count_rhp_zeros(q);
  const ZeroCount sheet = count_principal_sheet_zeros(q);
  r.rhp_root_count = rhp.zeros;
  r.principal_sheet_root_count = sheet.zeros;
  r.roots = find_roots(q);
  for (const auto& p : r.roots) {
    if (p.real() >= 0.0) r.rhp_roots.push_back(p);
    if (std::abs(p.real()) < 1e-9 * std::abs(p)) r.marginal = true;
  }
  r.marginal = r.marginal || rhp.zero_on_contour;
  r.stable = rhp.zeros == 0 && !r.marginal;
  for (const auto& p : r.roots) {  // rightmost, upper member of a pair
    if (!r.dominant_root || p.real() > r.dominant_root->real() + 1e-12 * std::abs(p)) {
      r.dominant_root = p.imag() < 0.0 ? std::conj(p) : p;
    }
  }
  if (static_cast<int>(r.roots.size()) != sheet.zeros) {
    r.note = "located " + std::to_string(r.roots.size()) + " of " + std::to_string(sheet.zeros) +
             " principal-sheet roots";
  }
  if (static_cast<int>(r.rhp_roots.size()) != rhp.zeros) {
    r.note += (r.note.empty() ? "" : "; ") + std::string("located ") +
              std::to_string(r.rhp_roots.size()) + " of " + std::to_string(rhp.zeros) +
              " right-half-plane roots";
  }
  r.margins = stability_margins(plant, gains, margin_options);
  return r;
}

}  // namespace bolter::analysis
