#include "bolter/analysis/step_response.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>

#include "bolter/analysis/stability.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;

struct PoleTerm {
  Complex pole;
  Complex residue;  // of Y(s) = T(s) / s
};

// Fixed Talbot rule (Abate & Valko 2004): contour s(th) = r th (cot th + j), r = 2M / (5t),
// which encloses the negative real axis; F must be analytic to the right of it.
double talbot(const std::function<Complex(Complex)>& f, double t, int m) {
  const double r = 2.0 * m / (5.0 * t);
  double sum = 0.5 * (f(Complex(r, 0.0)) * std::exp(r * t)).real();
  for (int k = 1; k < m; ++k) {
    const double th = k * pi / m;
    const double cot = std::cos(th) / std::sin(th);
    const Complex s = r * th * Complex(cot, 1.0);
    const double sigma = th + (th * cot - 1.0) * cot;
    sum += (std::exp(t * s) * f(s) * Complex(1.0, sigma)).real();
  }
  return r / m * sum;
}

// Gauss-Kronrod 7-15 (QUADPACK qk15) nodes and weights on [-1, 1].
constexpr std::array<double, 8> kXgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> kWgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Panel {
  double a = 0.0;
  double b = 0.0;
  std::vector<double> value;  // Kronrod estimate per time
  double error = 0.0;         // max over times of |K - G| (already scaled)
  bool operator<(const Panel& o) const { return error < o.error; }
};

// y(t) = e^{ct} / pi * int_0^inf Re[Y(c + jw) e^{jwt}] dw for every t, adaptive GK15 with a
// global error budget (largest-error panel split first).
std::vector<double> bromwich(const std::function<Complex(Complex)>& y_of_s,
                             const std::vector<double>& times, double c, double tol) {
  const double t_max = *std::max_element(times.begin(), times.end());
  const double scale_max = std::exp(c * t_max) / pi;
  std::vector<double> scale(times.size());
  for (std::size_t j = 0; j < times.size(); ++j) scale[j] = std::exp(c * times[j]) / pi;
  auto panel = [&](double a, double b) {
    Panel p;
    p.a = a;
    p.b = b;
    p.value.assign(times.size(), 0.0);
    std::vector<double> gauss(times.size(), 0.0);
    const double h = 0.5 * (b - a);
    const double mid = 0.5 * (a + b);
    for (int i = 0; i < 15; ++i) {
      const int k = i < 7 ? i : (i == 7 ? 7 : 14 - i);
      const double x = i < 7 ? -kXgk[k] : kXgk[k];
      const double w = mid + h * x;
      const Complex y = y_of_s(Complex(c, w));
      const double wk = kWgk[k] * h;
      const bool gauss_node = k % 2 == 1;
      const double wg = gauss_node ? kWg[k / 2] * h : 0.0;
      for (std::size_t j = 0; j < times.size(); ++j) {
        const double v = y.real() * std::cos(w * times[j]) - y.imag() * std::sin(w * times[j]);
        p.value[j] += wk * v;
        if (gauss_node) gauss[j] += wg * v;
      }
    }
    for (std::size_t j = 0; j < times.size(); ++j) {
      p.error = std::max(p.error, std::abs(p.value[j] - gauss[j]) * scale[j]);
    }
    return p;
  };
  // Initial partition: [0, w1] then doubling until the tail bound |Y| w (|Y| ~ w^-p, p >= 2)
  // is negligible.
  const double w1 = std::max(c, 1e-3);
  double w_end = w1;
  while (std::abs(y_of_s(Complex(c, w_end))) * w_end * scale_max > 1e-3 * tol && w_end < 1e12) {
    w_end *= 2.0;
  }
  std::priority_queue<Panel> heap;
  double total_error = 0.0;
  for (double a = 0.0, b = w1; a < w_end; a = b, b *= 2.0) {
    Panel p = panel(a, b);
    total_error += p.error;
    heap.push(std::move(p));
  }
  for (int it = 0; it < 200000 && total_error > tol; ++it) {
    Panel worst = heap.top();
    heap.pop();
    const double m = 0.5 * (worst.a + worst.b);
    Panel left = panel(worst.a, m);
    Panel right = panel(m, worst.b);
    total_error += left.error + right.error - worst.error;
    heap.push(std::move(left));
    heap.push(std::move(right));
  }
  std::vector<double> out(times.size(), 0.0);
  while (!heap.empty()) {
    const Panel& p = heap.top();
    for (std::size_t j = 0; j < times.size(); ++j) out[j] += p.value[j];
    heap.pop();
  }
  for (std::size_t j = 0; j < times.size(); ++j) out[j] *= scale[j];
  return out;
}

struct Prepared {
  FractionalPolynomial q;
  FractionalPolynomial n;
  std::vector<PoleTerm> poles;
  double dc = 0.0;
  bool stable = false;
  bool complete = false;
  double max_real = -std::numeric_limits<double>::infinity();
};

Prepared prepare(const LinearPlant& plant, const ControllerGains& gains) {
  Prepared p;
  p.q = characteristic_function(plant, gains);
  p.n = closed_loop_numerator(plant, gains);
  const auto roots = find_roots(p.q);
  const ZeroCount rhp = count_rhp_zeros(p.q);
  p.stable = rhp.zeros == 0 && !rhp.zero_on_contour;
  p.complete = static_cast<int>(roots.size()) == count_principal_sheet_zeros(p.q).zeros;
  for (const auto& r : roots) {
    p.poles.push_back({r, p.n.evaluate(r) / (r * p.q.derivative(r))});
    p.max_real = std::max(p.max_real, r.real());
  }
  p.dc = (p.n.evaluate(0.0) / p.q.evaluate(0.0)).real();
  return p;
}

std::vector<double> step_values(const LinearPlant& plant, const ControllerGains& gains,
                                const std::vector<double>& times, const StepOptions& o,
                                const Prepared& prep) {
  std::vector<double> out(times.size(), 0.0);
  std::vector<double> positive;
  std::vector<std::size_t> index;
  for (std::size_t j = 0; j < times.size(); ++j) {
    if (!std::isfinite(times[j])) throw std::invalid_argument("step response: non-finite time");
    if (times[j] > 0.0) {
      positive.push_back(times[j]);
      index.push_back(j);
    }
  }
  if (positive.empty()) return out;
  if (o.method == InversionMethod::kBromwich) {
    const double t_max = *std::max_element(positive.begin(), positive.end());
    // Right of every pole: the argument principle says none is in the RHP when stable.
    const double c = (prep.stable ? 0.0 : std::max(0.0, prep.max_real)) + 1.0 / t_max;
    auto y_of_s = [&](Complex s) { return closed_loop(plant, gains, s) / s; };
    const auto v = bromwich(y_of_s, positive, c, o.bromwich_tolerance);
    for (std::size_t k = 0; k < v.size(); ++k) out[index[k]] = v[k];
    return out;
  }
  if (!prep.complete) {
    throw std::runtime_error(
        "step response (Talbot): not every closed-loop pole was located; use the Bromwich "
        "method");
  }
  auto remainder = [&](Complex s) {
    Complex f = prep.n.evaluate(s) / (s * prep.q.evaluate(s)) - prep.dc / s;
    for (const auto& pt : prep.poles) f -= pt.residue / (s - pt.pole);
    return f;
  };
  const bool exact_partial_fractions = prep.q.integer_orders();
  for (std::size_t k = 0; k < positive.size(); ++k) {
    const double t = positive[k];
    Complex y = prep.dc;
    for (const auto& pt : prep.poles) y += pt.residue * std::exp(pt.pole * t);
    double v = y.real();
    if (!exact_partial_fractions) v += talbot(remainder, t, o.talbot_points);
    out[index[k]] = v;
  }
  return out;
}

std::vector<double> shaped_values(const LinearPlant& plant, const ControllerGains& gains,
                                  const std::vector<double>& times, const StepOptions& o,
                                  const Prepared& prep) {
  if (!o.shaper) return step_values(plant, gains, times, o, prep);
  // y_shaped(t) = sum_i A_i y(t - t_i): evaluate y at every shifted time at once.
  const auto& imps = o.shaper->impulses;
  if (imps.empty()) throw std::invalid_argument("step response: shaper has no impulses");
  std::vector<double> shifted;
  shifted.reserve(times.size() * imps.size());
  for (const auto& imp : imps) {
    for (double t : times) shifted.push_back(t - imp.time_s);
  }
  const auto y = step_values(plant, gains, shifted, o, prep);
  std::vector<double> out(times.size(), 0.0);
  for (std::size_t i = 0; i < imps.size(); ++i) {
    for (std::size_t j = 0; j < times.size(); ++j) {
      out[j] += imps[i].amplitude * y[i * times.size() + j];
    }
  }
  return out;
}

}  // namespace

std::vector<double> closed_loop_step_at(const LinearPlant& plant, const ControllerGains& gains,
                                        const std::vector<double>& times_s,
                                        const StepOptions& options) {
  if (options.talbot_points < 8 || options.talbot_points > 200) {
    throw std::invalid_argument("step response: talbot_points must be in [8, 200]");
  }
  if (!(options.bromwich_tolerance > 0.0)) {
    throw std::invalid_argument("step response: bromwich_tolerance must be > 0");
  }
  const Prepared prep = prepare(plant, gains);
  return shaped_values(plant, gains, times_s, options, prep);
}

StepResponse closed_loop_step(const LinearPlant& plant, const ControllerGains& gains,
                              double duration_s, double dt_s, const StepOptions& options) {
  if (!std::isfinite(duration_s) || duration_s <= 0.0) {
    throw std::invalid_argument("closed_loop_step: duration must be finite and > 0 s, got " +
                                std::to_string(duration_s));
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0 || dt_s > duration_s) {
    throw std::invalid_argument("closed_loop_step: dt must be in (0, duration], got " +
                                std::to_string(dt_s));
  }
  const auto n = static_cast<std::size_t>(std::llround(duration_s / dt_s)) + 1;
  if (n > 10'000'000) throw std::invalid_argument("closed_loop_step: too many samples");
  StepResponse r;
  r.time_s.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.time_s[k] = static_cast<double>(k) * dt_s;
  if (options.talbot_points < 8 || options.talbot_points > 200) {
    throw std::invalid_argument("step response: talbot_points must be in [8, 200]");
  }
  const Prepared prep = prepare(plant, gains);
  r.output = shaped_values(plant, gains, r.time_s, options, prep);
  r.stable = prep.stable;
  r.final_value = prep.stable ? prep.dc : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace bolter::analysis
