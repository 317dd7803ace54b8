// Section 3's tuning with an integral term (fopid, pid), derived from scratch:
//
//   L(jw) = Kp F(w) G(jw),   arg G = -pi/2 - theta_p   (tuning.cpp)
//   F(w) = A(w) + Kd B(w),   A = 1 + Ki (jw)^-lambda,   B = (jw)^mu         (fopid)
//                                                     B = jw / (1 + jw Tf)  (pid)
//   Ki = w_i^lambda,  w_i = w_cg / corner_ratio  (the integral's constraint, tuning.hpp)
//
// Phase constraint, arg F(w_cg) = phi := pm - pi/2 + theta_p (the lead the law must add; the
// integral's lag makes it more than a PD's): F e^{-j phi} must be real and positive. F is affine
// in Kd, so Im(A e^{-j phi}) + Kd Im(B e^{-j phi}) = 0 gives
//   Kd = -Im(A e^{-j phi}) / Im(B e^{-j phi}),
// admissible when Kd > 0 and Re(F e^{-j phi}) > 0 (otherwise arg F = phi - pi).
// Flatness (fopid), d arg L / dw = 0 at w_cg with the gains held: w d(arg F)/dw = Im(w F'/F) with
//   w F'(w) = -lambda Ki (jw)^-lambda + mu Kd (jw)^mu,
// so the flat-phase equation is the scalar h(mu) = Im(w F'/F) - w dtheta_p/dw = 0, solved by a
// scan and Brent's method over the mu where Kd(mu) is admissible.
// Magnitude: Kp = 1 / (|F(w_cg)| |G(jw_cg)|).
// For the integer pid with Tf = 0 the phase constraint is tan phi = Kd w - Ki / w, the closed
// form the tests check this general one against.
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "bolter/analysis/tuning.hpp"
#include "numeric.hpp"
#include "tuning_internal.hpp"

namespace bolter::analysis {
namespace {

using std::numbers::pi;

struct Affine {
  Complex a, b;  // F = a + Kd b at w_cg
};

// Kd meeting arg F = phi, or NaN when no positive Kd does.
double kd_for_phase(const Affine& f, double phi) {
  const Complex rot = std::polar(1.0, -phi);
  const double den = std::imag(f.b * rot);
  if (den == 0.0) return std::nan("");
  const double kd = -std::imag(f.a * rot) / den;
  if (!(kd > 0.0) || !std::isfinite(kd) || std::real((f.a + kd * f.b) * rot) <= 0.0)
    return std::nan("");
  return kd;
}

void check_integral(const IntegralSpec& s, bool fractional, const char* who) {
  if (!std::isfinite(s.corner_ratio) || s.corner_ratio <= 1.0)
    throw std::invalid_argument(std::string(who) + ": integral corner ratio must be > 1, got " +
                                detail::num(s.corner_ratio));
  if (fractional && !(s.lambda > 0.0 && s.lambda < 2.0))
    throw std::invalid_argument(std::string(who) +
                                ": integral order lambda must be in (0, 2), got " +
                                detail::num(s.lambda));
  if (!fractional && s.lambda != 1.0)
    throw std::invalid_argument(std::string(who) + ": a pid's integral order is 1, got lambda = " +
                                detail::num(s.lambda) + " (use fopid)");
}

}  // namespace

TuningResult tune_fopid(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                        const IntegralSpec& integral, const FopdTuningOptions& options) {
  validate(plant);
  detail::check_spec(omega_cg_rad_s, phase_margin_deg, "tune_fopid");
  check_integral(integral, true, "tune_fopid");
  if (!(options.mu_min > 0.0) || !(options.mu_max <= 2.0) || !(options.mu_min < options.mu_max))
    throw std::invalid_argument("tune_fopid: need 0 < mu_min < mu_max <= 2");
  const double w = omega_cg_rad_s;
  const double lambda = integral.lambda;
  const double ki = std::pow(w / integral.corner_ratio, lambda);
  const detail::PlantPhase pp = detail::plant_phase(plant, w);
  const double phi = detail::deg2rad(phase_margin_deg) - pi / 2 + pp.theta_p;
  const Complex jw(0.0, w);
  const Complex ipart = ki * std::pow(jw, Complex(-lambda, 0.0));  // Ki (jw)^-lambda
  auto affine = [&](double mu) { return Affine{1.0 + ipart, std::pow(jw, Complex(mu, 0.0))}; };
  // h(mu) = Im(w F'/F) - D; NaN where no admissible Kd exists.
  auto h = [&](double mu) {
    const Affine f = affine(mu);
    const double kd = kd_for_phase(f, phi);
    if (std::isnan(kd)) return kd;
    const Complex F = f.a + kd * f.b;
    const Complex wdF = -lambda * ipart + mu * kd * f.b;
    return std::imag(wdF / F) - pp.w_dtheta;
  };

  TuningResult r;
  r.selection_rule = "closed-loop stable solutions first, then the smallest mu";
  r.required_lead_deg = detail::rad2deg(phi);
  r.gains.type = ControllerType::kFoPid;
  r.gains.ki = ki;
  r.gains.lambda = lambda;
  const std::size_t n = std::max<std::size_t>(options.scan_points, 16);
  const double lo = options.mu_min + 1e-12;
  const double hi = options.mu_max - 1e-12;
  double prev_mu = lo;
  double prev_h = h(lo);
  for (std::size_t i = 1; i <= n; ++i) {
    const double mu = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n);
    const double hv = h(mu);
    if (!std::isnan(prev_h) && !std::isnan(hv) && (prev_h < 0.0) != (hv < 0.0)) {
      const double m = detail::brent(h, prev_mu, mu, prev_h, hv);
      const Affine f = affine(m);
      const double kd = kd_for_phase(f, phi);
      if (!std::isnan(kd)) {
        FopdCandidate c{1.0 / (std::abs(f.a + kd * f.b) * pp.magnitude), kd, m, false};
        ControllerGains g = r.gains;
        g.kp = c.kp;
        g.kd = c.kd;
        g.mu = c.mu;
        c.closed_loop_stable = detail::loop_stable(plant, g);
        r.candidates.push_back(c);
      }
    }
    prev_mu = mu;
    prev_h = hv;
  }
  const FopdCandidate* best = nullptr;
  for (const auto& c : r.candidates)
    if (!best || (c.closed_loop_stable && !best->closed_loop_stable) ||
        (c.closed_loop_stable == best->closed_loop_stable && c.mu < best->mu))
      best = &c;
  if (!best) {
    r.reason = "no mu in (" + detail::num(options.mu_min) + ", " + detail::num(options.mu_max) +
               ") gives a positive Kd with the required " + detail::num(r.required_lead_deg) +
               " deg lead and a flat phase at w_cg = " + detail::num(w) +
               " rad/s with the integral's corner at w_cg / " + detail::num(integral.corner_ratio);
    return r;
  }
  r.gains.kp = best->kp;
  r.gains.kd = best->kd;
  r.gains.mu = best->mu;
  detail::fill_achieved(plant, w, r);
  r.feasible = best->closed_loop_stable;
  if (!r.feasible)
    r.reason = "all " + std::to_string(r.candidates.size()) +
               " solution(s) of the constraints give an unstable closed loop";
  return r;
}

TuningResult tune_pid(const LinearPlant& plant, double omega_cg_rad_s, double phase_margin_deg,
                      const IntegralSpec& integral, const PdTuningOptions& options) {
  validate(plant);
  detail::check_spec(omega_cg_rad_s, phase_margin_deg, "tune_pid");
  check_integral(integral, false, "tune_pid");
  const double tf = options.derivative_filter_s;
  if (!std::isfinite(tf) || tf < 0.0)
    throw std::invalid_argument("tune_pid: derivative filter Tf must be finite and >= 0 s, got " +
                                detail::num(tf));
  const double w = omega_cg_rad_s;
  const double ki = w / integral.corner_ratio;
  const detail::PlantPhase pp = detail::plant_phase(plant, w);
  const double phi = detail::deg2rad(phase_margin_deg) - pi / 2 + pp.theta_p;
  const Complex jw(0.0, w);
  const Affine f{1.0 + ki / jw, jw / (1.0 + tf * jw)};
  TuningResult r;
  r.selection_rule = "unique (closed form)";
  r.required_lead_deg = detail::rad2deg(phi);
  r.gains.type = ControllerType::kPid;
  r.gains.ki = ki;
  r.gains.derivative_filter_s = tf;
  const double kd = kd_for_phase(f, phi);
  if (std::isnan(kd)) {
    r.reason = "no positive Kd gives the required " + detail::num(r.required_lead_deg) +
               " deg of lead at w_cg = " + detail::num(w) + " rad/s with the integral's corner at" +
               " w_cg / " + detail::num(integral.corner_ratio) +
               (phi > 0.0 ? " (too much lead for a pid)" : " (the plant needs no lead)");
    return r;
  }
  r.gains.kd = kd;
  r.gains.kp = 1.0 / (std::abs(f.a + kd * f.b) * pp.magnitude);
  detail::fill_achieved(plant, w, r);
  r.feasible = r.closed_loop_stable;
  if (!r.feasible) r.reason = "the pid meeting the spec gives an unstable closed loop";
  return r;
}

}  // namespace bolter::analysis
