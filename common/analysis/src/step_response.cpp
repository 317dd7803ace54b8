#include "bolter/analysis/step_response.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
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

// y(t) = e^{ct} / pi * int_0^inf Re[Y(c + jw) e^{jwt}] dw by the trapezoid rule with step dw
// (half weight at w = 0). By Poisson summation the infinite rule is exact up to the aliases
// sum_{k >= 1} e^{-2kcT} y(t + 2kT), T = pi / dw (y is causal, so negative aliases vanish for
// t < 2T). With growth rate sigma of y, (c - sigma) 2T = 25 makes them ~1e-11 relative.
// The tail j > n of the sum F_j z^j (z = e^{j dw t}, F_j ~ w^-p smooth there) is summed by
// Euler's transformation, sum_m a_m z^m = sum_k z^k D^k a_0 / (1 - z)^(k+1) (D the forward
// difference), to three terms; each further term is smaller by ~p / (W t), so the remainder
// is ~ e^{ct}/pi |F(W)| (p / (W t))^3 / t. W is doubled until that is below the tolerance at
// t_ref = max(smallest t, 1e-3 largest t) and W t_ref >= 50.
std::vector<double> bromwich(const std::function<Complex(Complex)>& y_of_s,
                             const std::vector<double>& times, double sigma, double tol) {
  const double t_max = *std::max_element(times.begin(), times.end());
  const double t_min = *std::min_element(times.begin(), times.end());
  const double t_ref = std::max(t_min, 1e-3 * t_max);
  constexpr double kAmplification = 2.0;  // (c - sigma) t_max: e^2 on the truncation error
  constexpr double kAliasExponent = 25.0;
  constexpr double kDecay = 4.0;  // upper bound on the decay power p of |Y| used for the tail
  const double c = sigma + kAmplification / t_max;
  const double period = kAliasExponent / (2.0 * (c - sigma));  // T
  const double dw = pi / period;
  const double amp = std::exp(c * t_max) / pi;
  auto tail_error = [&](double w) {
    const double q = kDecay / (w * t_ref);
    return amp * std::abs(y_of_s(Complex(c, w))) * q * q * q / t_ref;
  };
  double w_end = std::max(16.0 * dw, 50.0 / t_ref);
  while (tail_error(w_end) > 0.1 * tol && w_end < 1e12) w_end *= 2.0;
  constexpr std::size_t kMaxNodes = std::size_t{1} << 23;
  const auto n = std::min(kMaxNodes, static_cast<std::size_t>(std::ceil(w_end / dw)));
  std::vector<Complex> f(n + 4);
  for (std::size_t j = 0; j < f.size(); ++j) {
    f[j] = y_of_s(Complex(c, static_cast<double>(j) * dw));
  }
  f[0] *= 0.5;
  const Complex d1 = f[n + 2] - f[n + 1];
  const Complex d2 = f[n + 3] - 2.0 * f[n + 2] + f[n + 1];
  std::vector<double> out(times.size(), 0.0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const Complex rot = std::polar(1.0, dw * t);
    Complex z(1.0, 0.0);
    double sum = 0.0;
    for (std::size_t j = 0; j <= n; ++j) {
      if ((j & 1023) == 0) z = std::polar(1.0, static_cast<double>(j) * dw * t);  // no drift
      sum += f[j].real() * z.real() - f[j].imag() * z.imag();
      z *= rot;
    }
    const Complex one_minus = 1.0 - rot;
    const Complex tail = std::polar(1.0, static_cast<double>(n + 1) * dw * t) *
                         (f[n + 1] / one_minus + rot * d1 / (one_minus * one_minus) +
                          rot * rot * d2 / (one_minus * one_minus * one_minus));
    out[k] = std::exp(c * t) / pi * dw * (sum + tail.real());
  }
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
    // Growth rate: 0 (the step) when the argument principle finds no RHP pole, else the
    // rightmost located pole.
    const double sigma = prep.stable ? 0.0 : std::max(0.0, prep.max_real);
    auto y_of_s = [&](Complex s) { return closed_loop(plant, gains, s) / s; };
    const auto v = bromwich(y_of_s, positive, sigma, o.bromwich_tolerance);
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
