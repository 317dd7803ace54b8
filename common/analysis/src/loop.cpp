#include "bolter/analysis/loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::analysis {
namespace {

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(value));
}

bool is_integer(double a) { return std::abs(a - std::round(a)) < 1e-12; }

// s^a on the principal branch; exact repeated products for integer a (no cut, no log error).
Complex power(Complex s, double a) {
  if (a == 0.0) return {1.0, 0.0};
  if (s == Complex(0.0, 0.0)) return {0.0, 0.0};
  if (is_integer(a) && a > 0.0 && a < 64.0) {
    auto n = static_cast<int>(std::round(a));
    Complex r(1.0, 0.0);
    Complex b = s;
    while (n > 0) {
      if (n & 1) r *= b;
      b *= b;
      n >>= 1;
    }
    return r;
  }
  return std::exp(a * std::log(s));
}

std::vector<FractionalTerm> multiply(const std::vector<FractionalTerm>& a,
                                     const std::vector<FractionalTerm>& b) {
  std::vector<FractionalTerm> out;
  for (const auto& x : a) {
    for (const auto& y : b) out.push_back({x.coefficient * y.coefficient, x.exponent + y.exponent});
  }
  return out;
}

std::vector<FractionalTerm> scaled(std::vector<FractionalTerm> a, double k) {
  for (auto& t : a) t.coefficient *= k;
  return a;
}

std::vector<FractionalTerm> concat(std::vector<FractionalTerm> a,
                                   const std::vector<FractionalTerm>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Numerator and denominator of L = C G as term lists: L = N / D.
struct Split {
  std::vector<FractionalTerm> n;
  std::vector<FractionalTerm> d;
};

Split split_loop(const LinearPlant& p, const ControllerGains& g) {
  validate(p);
  validate(g);
  const double wh = p.omega_h;
  // s P2(s) = s^3 / wh^2 + (2 zeta / wh) s^2 + s: the plant denominator.
  const std::vector<FractionalTerm> plant_den = {
      {1.0 / (wh * wh), 3.0}, {2.0 * p.zeta_h / wh, 2.0}, {1.0, 1.0}};
  const double k = p.velocity_gain * g.kp;
  const double tf = g.derivative_filter_s;
  switch (g.type) {
    case ControllerType::kFoPd:  // Kp (1 + Kd s^mu)
      return {scaled({{1.0, 0.0}, {g.kd, g.mu}}, k), plant_den};
    case ControllerType::kFoPid:  // Kp (s^l + Ki + Kd s^(l+mu)) / s^l
      return {scaled({{1.0, g.lambda}, {g.ki, 0.0}, {g.kd, g.lambda + g.mu}}, k),
              multiply(plant_den, {{1.0, g.lambda}})};
    case ControllerType::kPd:  // Kp (1 + (Tf + Kd) s) / (1 + Tf s)
      return {scaled({{1.0, 0.0}, {tf + g.kd, 1.0}}, k),
              multiply(plant_den, {{1.0, 0.0}, {tf, 1.0}})};
    case ControllerType::kPid:  // Kp (Ki + (1 + Ki Tf) s + (Tf + Kd) s^2) / (s (1 + Tf s))
      return {scaled({{g.ki, 0.0}, {1.0 + g.ki * tf, 1.0}, {tf + g.kd, 2.0}}, k),
              multiply(plant_den, {{1.0, 1.0}, {tf, 2.0}})};
  }
  throw std::invalid_argument("unknown controller type");
}

}  // namespace

void validate(const LinearPlant& p) {
  require(std::isfinite(p.velocity_gain) && p.velocity_gain > 0.0,
          "plant: velocity gain Kv must be finite and > 0", p.velocity_gain);
  require(std::isfinite(p.omega_h) && p.omega_h > 0.0,
          "plant: hydraulic natural frequency wh must be finite and > 0 rad/s", p.omega_h);
  require(std::isfinite(p.zeta_h) && p.zeta_h > 0.0,
          "plant: hydraulic damping zeta_h must be finite and > 0 (undamped poles on the "
          "imaginary axis are not analysed)",
          p.zeta_h);
}

void validate(const ControllerGains& g) {
  require(std::isfinite(g.kp) && g.kp > 0.0, "controller: kp must be finite and > 0", g.kp);
  require(std::isfinite(g.kd) && g.kd >= 0.0, "controller: kd must be finite and >= 0", g.kd);
  const bool fractional = g.type == ControllerType::kFoPd || g.type == ControllerType::kFoPid;
  if (fractional) {
    require(std::isfinite(g.mu) && g.mu > 0.0 && g.mu < 2.0,
            "controller: derivative order mu must be in (0, 2)", g.mu);
  } else {
    require(std::isfinite(g.derivative_filter_s) && g.derivative_filter_s >= 0.0,
            "controller: derivative filter Tf must be finite and >= 0 s", g.derivative_filter_s);
  }
  if (g.type == ControllerType::kPid || g.type == ControllerType::kFoPid) {
    // ki = 0 would cancel the integrator's pole against a closed-loop zero at s = 0.
    require(std::isfinite(g.ki) && g.ki > 0.0,
            "controller: ki must be finite and > 0 for an integral law (use pd/fopd for none)",
            g.ki);
  }
  if (g.type == ControllerType::kFoPid) {
    require(std::isfinite(g.lambda) && g.lambda > 0.0 && g.lambda < 2.0,
            "controller: integral order lambda must be in (0, 2)", g.lambda);
  }
}

Complex open_loop(const LinearPlant& plant, const ControllerGains& gains, Complex s) {
  return gains.evaluate(s) * plant.evaluate(s);
}

Complex closed_loop(const LinearPlant& plant, const ControllerGains& gains, Complex s) {
  const Complex l = open_loop(plant, gains, s);
  return l / (1.0 + l);
}

FractionalPolynomial::FractionalPolynomial(std::vector<FractionalTerm> terms) {
  std::sort(terms.begin(), terms.end(), [](const FractionalTerm& a, const FractionalTerm& b) {
    return a.exponent < b.exponent;
  });
  for (const auto& t : terms) {
    if (!std::isfinite(t.coefficient) || !std::isfinite(t.exponent) || t.exponent < 0.0) {
      throw std::invalid_argument(
          "FractionalPolynomial: terms need finite coefficients and "
          "exponents >= 0");
    }
    if (t.coefficient == 0.0) continue;
    if (!terms_.empty() && std::abs(terms_.back().exponent - t.exponent) < 1e-13) {
      terms_.back().coefficient += t.coefficient;
    } else {
      terms_.push_back(t);
    }
  }
  std::erase_if(terms_, [](const FractionalTerm& t) { return t.coefficient == 0.0; });
}

Complex FractionalPolynomial::evaluate(Complex s) const {
  Complex v(0.0, 0.0);
  for (const auto& t : terms_) v += t.coefficient * power(s, t.exponent);
  return v;
}

Complex FractionalPolynomial::evaluate_polar(double r, double theta) const {
  Complex v(0.0, 0.0);
  for (const auto& t : terms_) {
    if (t.exponent == 0.0) {
      v += t.coefficient;
    } else {
      v += t.coefficient * std::pow(r, t.exponent) *
           Complex(std::cos(t.exponent * theta), std::sin(t.exponent * theta));
    }
  }
  return v;
}

Complex FractionalPolynomial::derivative(Complex s) const {
  Complex v(0.0, 0.0);
  for (const auto& t : terms_) {
    if (t.exponent != 0.0) v += t.coefficient * t.exponent * power(s, t.exponent) / s;
  }
  return v;
}

double FractionalPolynomial::max_exponent() const {
  return terms_.empty() ? 0.0 : terms_.back().exponent;
}

bool FractionalPolynomial::integer_orders() const {
  return std::all_of(terms_.begin(), terms_.end(),
                     [](const FractionalTerm& t) { return is_integer(t.exponent); });
}

double FractionalPolynomial::root_radius_bound() const {
  if (terms_.size() < 2) return 1.0;
  const auto& top = terms_.back();
  auto dominated = [&](double r) {
    double rest = 0.0;
    for (std::size_t k = 0; k + 1 < terms_.size(); ++k) {
      rest += std::abs(terms_[k].coefficient) * std::pow(r, terms_[k].exponent);
    }
    return std::abs(top.coefficient) * std::pow(r, top.exponent) > 2.0 * rest;
  };
  double r = 1e-3;
  while (!dominated(r) && r < 1e300) r *= 2.0;
  return r;
}

FractionalPolynomial characteristic_function(const LinearPlant& plant,
                                             const ControllerGains& gains) {
  const Split s = split_loop(plant, gains);
  return FractionalPolynomial(concat(s.d, s.n));
}

FractionalPolynomial closed_loop_numerator(const LinearPlant& plant, const ControllerGains& gains) {
  return FractionalPolynomial(split_loop(plant, gains).n);
}

}  // namespace bolter::analysis
