// Flat-phase tuning (paper section 3), derived from scratch (README.md next to this library):
//
//   G(jw) = Kv / (jw (1 - x^2 + j 2 zeta x)),  x = w / wh
//   arg G = -pi/2 - theta_p,   theta_p = atan2(2 zeta x, 1 - x^2) in (0, pi)   (no atan branch
//           jump at x = 1: theta_p passes pi/2 there)
//   w dtheta_p/dw = D(w) = 2 zeta x (1 + x^2) / ((1 - x^2)^2 + 4 zeta^2 x^2)
//   C(jw) = Kp (1 + r e^{j alpha}),  r = Kd w^mu,  alpha = mu pi / 2
//   arg C = atan2(r sin alpha, 1 + r cos alpha) =: phi, increasing in r from 0 to alpha
//
// Phase constraint: phi = pm - pi/2 + theta_p (the lead the controller must add). By the law
// of sines in the triangle (1, r e^{j alpha}): r = sin phi / sin(alpha - phi) and
// |1 + r e^{j alpha}| = sin alpha / sin(alpha - phi); so Kd(mu) = w^-mu sin phi / sin(alpha - phi),
// real and positive iff 0 < phi < alpha.
// Flatness: w d(arg C)/dw = mu r sin alpha / |1 + r e^{j alpha}|^2 = mu sin phi sin(alpha - phi)
// / sin alpha, so the flat-phase equation is the scalar
//   g(mu) = mu sin phi sin(mu pi/2 - phi) / sin(mu pi/2) - D(w) = 0,  mu in (2 phi / pi, 2).
// g -> -D < 0 at the lower end and -> +inf as mu -> 2, so with mu_max = 2 a solution always
// exists when 0 < phi < pi; for phi < pi/2, g is strictly increasing (unique solution).
// Magnitude: Kp = 1 / (|1 + r e^{j alpha}| |G(jw)|).
#include "bolter/analysis/tuning.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "bolter/analysis/frequency_response.hpp"
#include "bolter/analysis/stability.hpp"
#include "numeric.hpp"
#include "tuning_internal.hpp"

namespace bolter::analysis {

namespace detail {

PlantPhase plant_phase(const LinearPlant& p, double w) {
  const double x = w / p.omega_h;
  const double a = 1.0 - x * x;
  const double b = 2.0 * p.zeta_h * x;
  PlantPhase r;
  r.theta_p = std::atan2(b, a);
  r.w_dtheta = 2.0 * p.zeta_h * x * (1.0 + x * x) / (a * a + b * b);
  r.dtheta = r.w_dtheta / w;
  r.magnitude = p.velocity_gain / (w * std::sqrt(a * a + b * b));
  return r;
}

std::string num(double v, int precision) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

void check_spec(double w, double pm_deg, const char* who) {
  if (!std::isfinite(w) || w <= 0.0) {
    throw std::invalid_argument(std::string(who) +
                                ": crossover w_cg must be finite and > 0 rad/s, got " + num(w));
  }
  if (!std::isfinite(pm_deg) || pm_deg <= 0.0 || pm_deg >= 180.0) {
    throw std::invalid_argument(std::string(who) + ": phase margin must be in (0, 180) deg, got " +
                                num(pm_deg));
  }
}

bool loop_stable(const LinearPlant& p, const ControllerGains& g) {
  const ZeroCount c = count_rhp_zeros(characteristic_function(p, g));
  return c.zeros == 0 && !c.zero_on_contour;
}

// Achieved figures from the exact L(jw): the gain crossover nearest to w_cg, its phase
// margin, the phase slope there, and closed-loop stability.
void fill_achieved(const LinearPlant& p, double w_cg, TuningResult& r) {
  auto log_mag = [&](double u) {
    return std::log(std::abs(open_loop(p, r.gains, Complex(0.0, std::exp(u)))));
  };
  double wc = w_cg;
  const double u0 = std::log(w_cg);
  const double f0 = log_mag(u0);
  if (f0 != 0.0) {
    for (double span = 1e-6; span < 1.0; span *= 4.0) {
      const double fa = log_mag(u0 - span);
      const double fb = log_mag(u0 + span);
      if ((fa > 0.0) != (f0 > 0.0)) {
        wc = std::exp(detail::brent(log_mag, u0 - span, u0, fa, f0));
        break;
      }
      if ((fb > 0.0) != (f0 > 0.0)) {
        wc = std::exp(detail::brent(log_mag, u0, u0 + span, f0, fb));
        break;
      }
    }
  }
  r.gain_crossover_rad_s = wc;
  r.phase_margin_deg =
      detail::wrap_deg(180.0 + detail::rad2deg(std::arg(open_loop(p, r.gains, Complex(0.0, wc)))));
  r.phase_slope_rad_per_rad_s = phase_slope(p, r.gains, wc);
  r.closed_loop_stable = loop_stable(p, r.gains);
}

}  // namespace detail

namespace {

using detail::check_spec;
using detail::fill_achieved;
using detail::loop_stable;
using detail::num;
using detail::plant_phase;
using detail::PlantPhase;
using std::numbers::pi;

ControllerGains fopd(double kp, double kd, double mu) {
  ControllerGains g;
  g.type = ControllerType::kFoPd;
  g.kp = kp;
  g.kd = kd;
  g.mu = mu;
  return g;
}

struct Core {
  std::string reason;  // empty when candidates were found
  double lead = 0.0;
  std::vector<FopdCandidate> candidates;
};

Core solve_fopd(const LinearPlant& p, double w, double pm, const FopdTuningOptions& o,
                bool check_stability) {
  Core c;
  const PlantPhase pp = plant_phase(p, w);
  const double phi = pm - pi / 2 + pp.theta_p;
  c.lead = phi;
  if (phi <= 0.0) {
    c.reason = "the plant alone already has " + num(detail::rad2deg(pi / 2 - pp.theta_p)) +
               " deg of phase margin at w_cg = " + num(w) +
               " rad/s, at least the requested one; a PD^mu can only add phase lead "
               "(ask for a larger margin or a higher crossover)";
    return c;
  }
  const double mu_lo = std::max(o.mu_min, 2.0 * phi / pi);
  if (mu_lo >= o.mu_max) {
    c.reason = "required phase lead " + num(detail::rad2deg(phi)) +
               " deg exceeds the maximum mu_max * 90 = " + num(o.mu_max * 90.0) +
               " deg a PD^mu can give (at w_cg = " + num(w) + " rad/s)";
    return c;
  }
  const double d = pp.w_dtheta;
  auto g = [&](double mu) {
    const double alpha = mu * pi / 2;
    return mu * std::sin(phi) * std::sin(alpha - phi) / std::sin(alpha) - d;
  };
  const std::size_t n = std::max<std::size_t>(o.scan_points, 16);
  const double lo = mu_lo + 1e-12;
  const double hi = o.mu_max - 1e-12;
  double prev_mu = lo;
  double prev_g = g(lo);
  double best_slope = prev_g + d;
  for (std::size_t i = 1; i <= n; ++i) {
    const double mu = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n);
    const double gv = g(mu);
    best_slope = std::max(best_slope, gv + d);
    if ((prev_g < 0.0) != (gv < 0.0)) {
      const double m = detail::brent(g, prev_mu, mu, prev_g, gv);
      const double alpha = m * pi / 2;
      const double r = std::sin(phi) / std::sin(alpha - phi);
      const double cmag = std::sin(alpha) / std::sin(alpha - phi);
      FopdCandidate cand{1.0 / (cmag * pp.magnitude), r / std::pow(w, m), m, false};
      if (check_stability) cand.closed_loop_stable = loop_stable(p, fopd(cand.kp, cand.kd, m));
      c.candidates.push_back(cand);
    }
    prev_mu = mu;
    prev_g = gv;
  }
  if (c.candidates.empty()) {
    c.reason = "no mu in (" + num(mu_lo) + ", " + num(o.mu_max) +
               ") makes the phase flat at w_cg = " + num(w) +
               " rad/s: the plant's phase falls at w dtheta/dw = " + num(d) +
               " and the most a PD^mu delivering the required " + num(detail::rad2deg(phi)) +
               " deg lead can return there is " + num(best_slope);
  }
  return c;
}

std::vector<Interval> to_intervals(const std::vector<double>& grid, const std::vector<bool>& ok) {
  std::vector<Interval> out;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!ok[i]) continue;
    if (i > 0 && ok[i - 1]) {
      out.back().hi = grid[i];
    } else {
      out.push_back({grid[i], grid[i]});
    }
  }
  return out;
}

}  // namespace

TuningResult tune_fopd(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                       const FopdTuningOptions& options) {
  validate(plant);
  check_spec(omega_cg_rad_s, phase_margin_deg, "tune_fopd");
  if (!(options.mu_min > 0.0) || !(options.mu_max <= 2.0) || !(options.mu_min < options.mu_max)) {
    throw std::invalid_argument("tune_fopd: need 0 < mu_min < mu_max <= 2, got mu_min = " +
                                num(options.mu_min) + ", mu_max = " + num(options.mu_max));
  }
  TuningResult r;
  r.selection_rule = "closed-loop stable solutions first, then the smallest mu";
  const Core core =
      solve_fopd(plant, omega_cg_rad_s, detail::deg2rad(phase_margin_deg), options, true);
  r.required_lead_deg = detail::rad2deg(core.lead);
  r.candidates = core.candidates;
  const FopdCandidate* best = nullptr;
  for (const auto& c : r.candidates) {
    if (!best || (c.closed_loop_stable && !best->closed_loop_stable) ||
        (c.closed_loop_stable == best->closed_loop_stable && c.mu < best->mu)) {
      best = &c;
    }
  }
  if (best) {
    r.gains = fopd(best->kp, best->kd, best->mu);
    fill_achieved(plant, omega_cg_rad_s, r);
    r.feasible = best->closed_loop_stable;
    if (!r.feasible) {
      r.reason = "all " + std::to_string(r.candidates.size()) +
                 " solution(s) of the three constraints give an unstable closed loop";
    }
  } else {
    r.reason = core.reason;
    r.gains.type = ControllerType::kFoPd;
  }
  if (!r.feasible && options.scan_feasible_region) {
    FopdTuningOptions quick = options;
    quick.scan_points = std::min<std::size_t>(options.scan_points, 400);
    auto feasible_at = [&](double w, double pm_deg) {
      for (const auto& c : solve_fopd(plant, w, detail::deg2rad(pm_deg), quick, true).candidates) {
        if (c.closed_loop_stable) return true;
      }
      return false;
    };
    std::vector<double> pms;
    std::vector<bool> ok_pm;
    for (double pm = 1.0; pm < 180.0; pm += 1.0) {
      pms.push_back(pm);
      ok_pm.push_back(feasible_at(omega_cg_rad_s, pm));
    }
    r.feasible_phase_margins_deg = to_intervals(pms, ok_pm);
    const auto ws = log_space(1e-3 * plant.omega_h, 1e2 * plant.omega_h, 101);
    std::vector<bool> ok_w;
    for (double w : ws) ok_w.push_back(feasible_at(w, phase_margin_deg));
    r.feasible_crossovers_rad_s = to_intervals(ws, ok_w);
  }
  return r;
}

TuningResult tune_pd(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                     const PdTuningOptions& options) {
  validate(plant);
  check_spec(omega_cg_rad_s, phase_margin_deg, "tune_pd");
  const double tf = options.derivative_filter_s;
  if (!std::isfinite(tf) || tf < 0.0) {
    throw std::invalid_argument("tune_pd: derivative filter Tf must be finite and >= 0 s, got " +
                                num(tf));
  }
  const double w = omega_cg_rad_s;
  const PlantPhase pp = plant_phase(plant, w);
  const double phi = detail::deg2rad(phase_margin_deg) - pi / 2 + pp.theta_p;
  const double beta = std::atan(w * tf);  // lag of the filter pole at w
  TuningResult r;
  r.selection_rule = "unique (closed form)";
  r.required_lead_deg = detail::rad2deg(phi);
  r.gains.type = ControllerType::kPd;
  r.gains.derivative_filter_s = tf;
  // C = Kp (1 + j w (Kd + Tf)) / (1 + j w Tf): lead atan(w (Kd + Tf)) - beta, so
  // Kd w = tan(phi + beta) - w Tf, feasible for 0 < phi < pi/2 - beta.
  const double max_lead = pi / 2 - beta;
  // Phase margins reachable at this w: lead in (0, max_lead) <=> pm in (pi/2 - theta_p,
  // pi - theta_p - beta).
  const double pm_lo = detail::rad2deg(pi / 2 - pp.theta_p);
  const double pm_hi = detail::rad2deg(pi - pp.theta_p - beta);
  if (phi <= 0.0 || phi >= max_lead) {
    r.reason = phi <= 0.0 ? "the plant alone already has " + num(pm_lo) +
                                " deg of phase margin at w_cg; a PD can only add lead"
                          : "required phase lead " + num(detail::rad2deg(phi)) +
                                " deg reaches the maximum " + num(detail::rad2deg(max_lead)) +
                                " deg a PD" + (tf > 0.0 ? " with this derivative filter" : "") +
                                " can give at w_cg";
    if (pm_hi > std::max(pm_lo, 0.0))
      r.feasible_phase_margins_deg = {{std::max(pm_lo, 0.0), pm_hi}};
    const auto ws = log_space(1e-3 * plant.omega_h, 1e2 * plant.omega_h, 101);
    std::vector<bool> ok;
    for (double wi : ws) {
      const PlantPhase q = plant_phase(plant, wi);
      const double lead = detail::deg2rad(phase_margin_deg) - pi / 2 + q.theta_p;
      ok.push_back(lead > 0.0 && lead < pi / 2 - std::atan(wi * tf));
    }
    r.feasible_crossovers_rad_s = to_intervals(ws, ok);
    return r;
  }
  const double kd = std::tan(phi + beta) / w - tf;
  const Complex jw(0.0, w);
  const double cmag = std::abs(1.0 + kd * jw / (1.0 + tf * jw));
  r.gains.kp = 1.0 / (cmag * pp.magnitude);
  r.gains.kd = kd;
  fill_achieved(plant, w, r);
  r.feasible = r.closed_loop_stable;
  if (!r.feasible) r.reason = "the PD meeting the spec gives an unstable closed loop";
  return r;
}

}  // namespace bolter::analysis
