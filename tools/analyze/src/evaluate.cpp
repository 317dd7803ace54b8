#include "evaluate.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bolter/analysis/frequency_response.hpp"
#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/step_response.hpp"
#include "bolter/simulation/joint_loop.hpp"
#include "discrete_options.hpp"

namespace bolter::analyze {
namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// A record long enough to settle: 14 time constants of the slowest root (its term decays to
// e^-14 < 1e-6 of its residue); for an unstable loop, until the growing mode has gained e^6
// (~400x).
double automatic_duration(const analysis::StabilityReport& report, double shaper_duration) {
  constexpr double kMin = 0.05;
  constexpr double kMax = 60.0;
  double duration = kMin;
  if (report.stable) {
    for (const auto& p : report.roots) {
      if (p.real() < 0.0) duration = std::max(duration, 14.0 / -p.real());
    }
    duration = std::min(duration, kMax);
  } else if (report.dominant_root && report.dominant_root->real() > 0.0) {
    duration = std::clamp(6.0 / report.dominant_root->real(), kMin, 5.0);
  } else {
    duration = 1.0;
  }
  return duration + shaper_duration;
}

// Output spacing of the continuous response: at least 4000 points, and 40 per period of the
// fastest oscillatory root so peaks are resolved.
double automatic_spacing(const analysis::StabilityReport& report, double duration) {
  double dt = duration / 4000.0;
  for (const auto& p : report.roots) {
    if (std::fabs(p.imag()) > 0.0)
      dt = std::min(dt, 2.0 * std::numbers::pi / std::fabs(p.imag()) / 40.0);
  }
  return std::max(dt, duration / 50000.0);
}

}  // namespace

shaping::Shaper resolve_shaper(const ShaperSpec& spec, const plant::LinearPlant& plant,
                               const controller::ControllerGains& gains) {
  if (spec.automatic) {
    return analysis::design_shaper_for_loop(plant, gains, spec.type, spec.tolerance);
  }
  return shaping::design_shaper(spec.type, spec.omega, spec.zeta, spec.tolerance);
}

StepRun run_step_request(const StepRequest& req) {
  const auto& gains = req.controller.gains;
  analysis::validate(req.plant);
  analysis::validate(gains);
  if (!std::isfinite(req.amplitude) || req.amplitude == 0.0) {
    throw SpecError("--amplitude must be finite and non-zero");
  }
  StepRun run;
  const auto report = analysis::analyze_stability(req.plant, gains);
  run.stable = report.stable;
  if (req.designed_shaper) {
    run.shaper = req.designed_shaper;
  } else if (req.shaper) {
    run.shaper = resolve_shaper(*req.shaper, req.plant, gains);
  }
  const double shaper_duration = run.shaper ? run.shaper->duration_s() : 0.0;
  run.duration_s = req.duration_s ? *req.duration_s : automatic_duration(report, shaper_duration);
  if (!(run.duration_s > 0.0) || !std::isfinite(run.duration_s)) {
    throw SpecError("--duration must be a finite number of seconds > 0");
  }

  if (req.ts_s) {
    run.sampled = true;
    run.ts_s = *req.ts_s;
    if (!(run.ts_s > 0.0) || !std::isfinite(run.ts_s) || run.ts_s > run.duration_s) {
      throw SpecError(fmt::format("--ts must be > 0 s and <= the duration ({} s), got {}",
                                  run.duration_s, run.ts_s));
    }
    simulation::JointLoopConfig cfg;
    cfg.plant = req.plant;
    cfg.controller = req.deployed_controller ? *req.deployed_controller
                                             : to_controller_params(req.controller, run.ts_s);
    cfg.shaper = run.shaper;
    cfg.ts_s = run.ts_s;
    const auto ticks = static_cast<std::size_t>(std::llround(run.duration_s / run.ts_s));
    const auto trace = simulation::simulate_step(cfg, req.amplitude, ticks);
    run.time_s = trace.time_s;
    run.setpoint = trace.setpoint;
    run.reference = trace.reference;
    run.output = trace.position;
    run.command = trace.command;
  } else {
    run.ts_s = automatic_spacing(report, run.duration_s);
    analysis::StepOptions options;
    options.shaper = run.shaper;
    const auto response =
        analysis::closed_loop_step(req.plant, gains, run.duration_s, run.ts_s, options);
    run.time_s = response.time_s;
    run.output = response.output;
    for (auto& y : run.output) y *= req.amplitude;
    run.setpoint.assign(run.time_s.size(), req.amplitude);
    if (run.shaper) {
      // The shaped reference: a staircase sum of A_i over impulses already applied.
      run.reference.resize(run.time_s.size());
      for (std::size_t k = 0; k < run.time_s.size(); ++k) {
        double r = 0.0;
        for (const auto& imp : run.shaper->impulses) {
          if (imp.time_s <= run.time_s[k]) r += imp.amplitude;
        }
        run.reference[k] = r * req.amplitude;
      }
    } else {
      run.reference = run.setpoint;
    }
  }

  if (!run.stable) {
    run.metrics_note = "closed loop unstable: step metrics are undefined";
    return run;
  }
  bool finite =
      std::all_of(run.output.begin(), run.output.end(), [](double y) { return std::isfinite(y); });
  // The continuous loop is stable; sampling can still destabilize it (Ts too coarse for the
  // loop's bandwidth). A record that ends farther from the setpoint than the step itself, or
  // not finite, is reported as unstable rather than given metrics.
  if (!finite || std::fabs(run.output.back() - req.amplitude) > std::fabs(req.amplitude)) {
    run.stable = false;
    run.metrics_note = "the sampled loop diverges at this Ts (the continuous loop is stable)";
    return run;
  }
  // The step of the setpoint from rest at 0 to the amplitude (common/metrics/README.md).
  try {
    run.metrics =
        metrics::step_metrics(run.time_s, run.output, {.target = req.amplitude, .start = 0.0});
  } catch (const std::exception& e) {
    run.metrics_note = std::string("step metrics not computable: ") + e.what();
  }
  return run;
}

json step_json(const StepRun& run) {
  json j;
  j["mode"] = run.sampled ? "sampled" : "continuous";
  j["stable"] = run.stable;
  const auto& m = run.metrics;
  j["peak"] = m ? json(m->peak) : json(nullptr);
  j["overshoot_pct"] = m ? json(m->overshoot_pct) : json(nullptr);
  j["peak_time_s"] = m ? json(m->peak_time_s) : json(nullptr);
  j["rise_time_s"] = m ? optional_json(m->rise_time_s) : json(nullptr);
  j["settling_time_2pct_s"] = m ? optional_json(m->settling_time_2pct_s) : json(nullptr);
  j["settling_time_5pct_s"] = m ? optional_json(m->settling_time_5pct_s) : json(nullptr);
  j["steady_state_error"] = m ? json(m->steady_state_error) : json(nullptr);
  if (!run.metrics_note.empty()) j["note"] = run.metrics_note;
  j["duration_s"] = run.duration_s;
  j[run.sampled ? "ts_s" : "output_spacing_s"] = run.ts_s;
  j["samples"] = run.time_s.size();
  j["final_output"] = run.output.empty() ? json(nullptr) : json(run.output.back());
  j["shaper"] = run.shaper ? shaper_json(*run.shaper) : json(nullptr);
  return j;
}

json stability_json(const analysis::StabilityReport& report, const plant::LinearPlant& plant,
                    const controller::ControllerGains& gains) {
  json j;
  j["stable"] = report.stable;
  j["marginal"] = report.marginal;
  j["rhp_root_count"] = report.rhp_root_count;
  json rhp = json::array();
  for (const auto& p : report.rhp_roots) rhp.push_back({p.real(), p.imag()});
  j["rhp_roots"] = rhp;
  const auto& mg = report.margins;
  j["phase_margin_deg"] = optional_json(mg.phase_margin_deg);
  j["gain_crossover_rad_s"] = optional_json(mg.gain_crossover_rad_s);
  j["gain_margin_db"] = optional_json(mg.gain_margin_db);
  j["phase_crossover_rad_s"] = optional_json(mg.phase_crossover_rad_s);
  j["gain_crossovers_rad_s"] = mg.gain_crossovers_rad_s;
  j["phase_margins_deg"] = mg.phase_margins_deg;
  j["phase_crossovers_rad_s"] = mg.phase_crossovers_rad_s;
  j["gain_margins_db"] = mg.gain_margins_db;
  if (mg.gain_crossover_rad_s) {
    j["phase_slope_rad_per_rad_s"] = analysis::phase_slope(plant, gains, *mg.gain_crossover_rad_s);
    j["phase_slope_per_log"] = phase_slope_per_log(plant, gains, *mg.gain_crossover_rad_s);
  } else {
    j["phase_slope_rad_per_rad_s"] = nullptr;
    j["phase_slope_per_log"] = nullptr;
  }
  json roots = json::array();
  for (const auto& p : report.roots) roots.push_back({p.real(), p.imag()});
  j["roots"] = roots;
  j["dominant_root"] =
      report.dominant_root
          ? json::array({report.dominant_root->real(), report.dominant_root->imag()})
          : json(nullptr);
  if (!report.note.empty()) j["note"] = report.note;
  j["controller"] = controller_spec_string(gains);
  j["plant"] = {{"velocity_gain", plant.velocity_gain},
                {"omega_h_rad_s", plant.omega_h},
                {"zeta_h", plant.zeta_h}};
  return j;
}

std::string controller_spec_string(const controller::ControllerGains& g) {
  switch (g.type) {
    case controller::ControllerType::kPd:
      return g.derivative_filter_s > 0.0 ? fmt::format("pd:kp={:.17g},kd={:.17g},tf={:.17g}", g.kp,
                                                       g.kd, g.derivative_filter_s)
                                         : fmt::format("pd:kp={:.17g},kd={:.17g}", g.kp, g.kd);
    case controller::ControllerType::kPid:
      return fmt::format("pid:kp={:.17g},ki={:.17g},kd={:.17g},tf={:.17g}", g.kp, g.ki, g.kd,
                         g.derivative_filter_s);
    case controller::ControllerType::kFoPd:
      return fmt::format("fopd:kp={:.17g},kd={:.17g},mu={:.17g}", g.kp, g.kd, g.mu);
    case controller::ControllerType::kFoPid:
      return fmt::format("fopid:kp={:.17g},ki={:.17g},lambda={:.17g},kd={:.17g},mu={:.17g}", g.kp,
                         g.ki, g.lambda, g.kd, g.mu);
  }
  return "?";
}

json tuning_json(const analysis::TuningResult& r) {
  json j;
  j["feasible"] = r.feasible;
  if (!r.feasible) j["reason"] = r.reason;
  j["type"] = to_string(r.gains.type);
  j["kp"] = r.feasible ? json(r.gains.kp) : json(nullptr);
  j["kd"] = r.feasible ? json(r.gains.kd) : json(nullptr);
  j["mu"] = r.feasible ? json(r.gains.mu) : json(nullptr);
  j["gain_crossover_rad_s"] = r.feasible ? json(r.gain_crossover_rad_s) : json(nullptr);
  j["phase_margin_deg"] = r.feasible ? json(r.phase_margin_deg) : json(nullptr);
  j["phase_slope"] = r.feasible ? json(r.phase_slope_rad_per_rad_s) : json(nullptr);
  j["phase_slope_unit"] = "rad per rad/s (d arg L / d omega at omega_cg)";
  j["closed_loop_stable"] = r.closed_loop_stable;
  j["required_lead_deg"] = r.required_lead_deg;
  j["controller"] = r.feasible ? json(controller_spec_string(r.gains)) : json(nullptr);
  json cands = json::array();
  for (const auto& c : r.candidates) {
    cands.push_back(
        {{"kp", c.kp}, {"kd", c.kd}, {"mu", c.mu}, {"closed_loop_stable", c.closed_loop_stable}});
  }
  j["candidates"] = cands;
  if (!r.selection_rule.empty()) j["selection_rule"] = r.selection_rule;
  const auto intervals = [](const std::vector<analysis::Interval>& v) {
    json a = json::array();
    for (const auto& i : v) a.push_back({i.lo, i.hi});
    return a;
  };
  if (!r.feasible) {
    j["feasible_phase_margins_deg"] = intervals(r.feasible_phase_margins_deg);
    j["feasible_crossovers_rad_s"] = intervals(r.feasible_crossovers_rad_s);
  }
  return j;
}

json shaper_json(const shaping::Shaper& s) {
  json j;
  j["type"] = shaping::to_string(s.type);
  j["omega_rad_s"] = s.omega_rad_s;
  j["zeta"] = s.zeta;
  if (s.tolerance > 0.0) j["tolerance"] = s.tolerance;
  std::vector<double> a;
  std::vector<double> t;
  for (const auto& imp : s.impulses) {
    a.push_back(imp.amplitude);
    t.push_back(imp.time_s);
  }
  j["amplitudes"] = a;
  j["times_s"] = t;
  j["duration_s"] = s.duration_s();
  j["dc_gain"] = s.dc_gain();
  j["residual_vibration_at_design"] = shaping::residual_vibration(s, 1.0);
  j["insensitivity_5pct"] = shaping::insensitivity(s, 0.05);
  return j;
}

double phase_slope_per_log(const plant::LinearPlant& plant,
                           const controller::ControllerGains& gains, double omega_rad_s) {
  // d arg L / d ln w = w * d arg L / d w.
  return omega_rad_s * analysis::phase_slope(plant, gains, omega_rad_s);
}

}  // namespace bolter::analyze
