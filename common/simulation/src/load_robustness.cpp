#include "bolter/simulation/load_robustness.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bolter/analysis/mode.hpp"
#include "bolter/metrics/step_metrics.hpp"
#include "bolter/metrics/tracking.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/simulation/joint_loop.hpp"

namespace bolter::simulation {

std::string law_name(Law law) {
  switch (law) {
    case Law::kPd:
      return "PD";
    case Law::kFoPd:
      return "FO-PD";
    case Law::kFoPid:
      return "FO-PID";
  }
  return "?";
}

std::string plant_name(PlantKind kind) {
  return kind == PlantKind::kLinear ? "linear" : "nonlinear";
}

const LoadResult& LoadGrid::at(const LoadCase& c) const {
  for (const auto& r : results) {
    if (r.c.law == c.law && r.c.zvd == c.zvd && r.c.feedforward == c.feedforward &&
        r.c.plant == c.plant && r.c.payload_scale == c.payload_scale &&
        r.c.gain_scale == c.gain_scale)
      return r;
  }
  throw std::out_of_range(
      fmt::format("load grid has no case {} zvd {} ff {} {} payload x{} gain x{}", law_name(c.law),
                  c.zvd, c.feedforward, plant_name(c.plant), c.payload_scale, c.gain_scale));
}

namespace {

void check_axis(const std::vector<double>& v, const char* name) {
  if (v.empty()) throw std::invalid_argument(fmt::format("load grid: {} is empty", name));
  for (const double x : v) {
    if (!(std::isfinite(x) && x > 0.0)) {
      throw std::invalid_argument(
          fmt::format("load grid: {} must be finite and > 0, got {}", name, x));
    }
  }
}

void check_positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(
        fmt::format("load grid: {} must be finite and > 0, got {}", name, v));
  }
}

void check_spec(const LoadGridSpec& s) {
  if (s.laws.empty()) throw std::invalid_argument("load grid: laws is empty");
  if (s.zvd.empty()) throw std::invalid_argument("load grid: zvd is empty");
  if (s.feedforward.empty()) throw std::invalid_argument("load grid: feedforward is empty");
  if (s.plants.empty()) throw std::invalid_argument("load grid: plants is empty");
  check_axis(s.payload_scales, "payload_scales");
  check_axis(s.gain_scales, "gain_scales");
  check_positive(s.ts_s, "ts_s");
  check_positive(s.move_m, "move_m");
  check_positive(s.limits.velocity, "limits.velocity");
  check_positive(s.limits.acceleration, "limits.acceleration");
  check_positive(s.limits.jerk, "limits.jerk");
  check_positive(s.settle_s, "settle_s");
  check_positive(s.load_hold_s, "load_hold_s");
  if (!std::isfinite(s.load_force_n)) {
    throw std::invalid_argument(
        fmt::format("load grid: load_force_n must be finite, got {}", s.load_force_n));
  }
}

analysis::TuningResult tune(Law law, const plant::LinearPlant& p, const LoadGridSpec& s) {
  switch (law) {
    case Law::kPd:
      return analysis::tune_pd(p, s.wcg_rad_s, s.phase_margin_deg);
    case Law::kFoPd:
      return analysis::tune_fopd(p, s.wcg_rad_s, s.phase_margin_deg);
    case Law::kFoPid:
      return analysis::tune_fopid(p, s.wcg_rad_s, s.phase_margin_deg, s.integral);
  }
  return {};
}

// The case's loop: plant (eq. 1 or the cylinder, payload and gain applied), law, shaper and
// feed-forward; no load.
JointLoopConfig case_loop(const LoadGrid& g, const TunedLaw& law, const LoadCase& c) {
  JointLoopConfig cfg;
  const double mass = c.payload_scale * g.moving_mass_kg;
  if (c.plant == PlantKind::kLinear) {
    cfg.plant = plant::at_moving_mass(g.nominal, g.moving_mass_kg, mass);
    cfg.plant.velocity_gain *= c.gain_scale;
  } else {
    auto cyl = g.cylinder;
    cyl.mass_kg = mass;
    cyl.area_gradient_m *= c.gain_scale;
    cfg.cylinder = cyl;
    cfg.plant = g.nominal;  // unused with a cylinder
  }
  cfg.load_moving_mass_kg = mass;
  cfg.ts_s = g.spec.ts_s;
  cfg.initial_position = 0.5 * g.cylinder.stroke_m;
  cfg.controller.gains = law.tuning.gains;
  cfg.controller.sample_time_s = g.spec.ts_s;
  cfg.controller.output_min = -1.0;  // the valve's travel
  cfg.controller.output_max = 1.0;
  cfg.controller.anti_windup = controller::AntiWindup::kClamping;
  if (c.zvd) cfg.shaper = law.zvd;
  if (c.feedforward) {
    // The design model's inverse (controller/feed_forward.hpp), velocity term.
    cfg.feedforward = controller::FeedForwardParams::for_plant(
        g.nominal.velocity_gain, g.nominal.omega_h, g.nominal.zeta_h,
        controller::FeedForwardMode::kVelocity, 0.0, g.spec.ts_s);
  }
  return cfg;
}

bool all_finite(const std::vector<double>& v) {
  for (const double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// The move along the profile (header): the planner's hold for ticks 0 and 1 (filling the
// shaper's history, as simulate_step), then sp_k = y_0 + profile(t), t = (k - 2) Ts.
void run_move(const JointLoopConfig& cfg, const planner::JerkProfile& profile,
              const LoadGridSpec& s, LoadMetrics& m) {
  JointLoop loop(cfg);
  const double y0 = cfg.initial_position;
  loop.tick(y0);
  loop.tick(y0);
  const auto n = static_cast<std::size_t>(std::ceil((profile.duration() + s.settle_s) / s.ts_s));
  std::vector<double> t(n), y(n), sp_move, y_move;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) * s.ts_s;
    const auto st = profile.at(t[i]);
    const auto sample = loop.tick(y0 + st.position, st.velocity, st.acceleration);
    y[i] = sample.position;
    if (t[i] <= profile.duration()) {
      sp_move.push_back(sample.setpoint);
      y_move.push_back(sample.position);
    }
  }
  m.finite = all_finite(y);
  if (!m.finite) return;
  const auto sm = metrics::step_metrics(t, y, {y0 + s.move_m, y0});
  m.overshoot_pct = sm.overshoot_pct;
  m.settling_time_s = sm.settling_time_2pct_s;
  m.final_error_m = sm.steady_state_error;
  m.tracking_rms_m = metrics::tracking_error(sp_move, y_move).rms;
}

// The hold at y_0 under the constant force from t = 0; returns r - y at the end (NaN if the
// record is not finite).
double run_hold(JointLoopConfig cfg, const LoadGridSpec& s) {
  cfg.shaper.reset();
  cfg.feedforward = {};
  cfg.load.force_n = s.load_force_n;
  JointLoop loop(cfg);
  const double y0 = cfg.initial_position;
  const auto n = static_cast<std::size_t>(std::ceil(s.load_hold_s / s.ts_s));
  for (std::size_t i = 0; i <= n; ++i) loop.tick(y0);
  const double e = y0 - loop.position();
  return std::isfinite(e) ? e : std::nan("");
}

}  // namespace

LoadGrid run_load_grid(const LoadGridSpec& spec) {
  check_spec(spec);
  LoadGrid g;
  g.spec = spec;
  g.cylinder = plant::paper_equivalent_cylinder();
  g.moving_mass_kg = g.cylinder.mass_kg;
  g.nominal = plant::paper_plant();
  g.nominal.velocity_gain *= g.cylinder.spool_max_m;  // per unit command (header)
  const auto profile = planner::JerkProfile::rest_to_rest(spec.move_m, spec.limits);
  g.move_duration_s = profile.duration();

  for (const Law law : spec.laws) {
    TunedLaw t;
    t.law = law;
    t.tuning = tune(law, g.nominal, spec);
    if (!t.tuning.feasible) {
      throw std::invalid_argument(
          fmt::format("load grid: {} cannot be tuned to w_cg {} rad/s, "
                      "phase margin {} deg: {}",
                      law_name(law), spec.wcg_rad_s, spec.phase_margin_deg, t.tuning.reason));
    }
    try {
      t.zvd =
          analysis::design_shaper_for_loop(g.nominal, t.tuning.gains, shaping::ShaperType::kZvd);
    } catch (const std::invalid_argument& e) {
      for (const bool z : spec.zvd) {
        if (z) {
          throw std::invalid_argument(
              fmt::format("load grid: no ZVD for {}: {}", law_name(law), e.what()));
        }
      }
    }
    g.laws.push_back(t);
  }

  for (const auto& law : g.laws) {
    for (const PlantKind kind : spec.plants) {
      for (const double ps : spec.payload_scales) {
        for (const double gs : spec.gain_scales) {
          LoadCase base{law.law, false, false, kind, ps, gs};
          const double load_error = run_hold(case_loop(g, law, base), spec);
          for (const bool z : spec.zvd) {
            for (const bool ff : spec.feedforward) {
              LoadResult r;
              r.c = base;
              r.c.zvd = z;
              r.c.feedforward = ff;
              run_move(case_loop(g, law, r.c), profile, spec, r.m);
              r.m.load_error_m = load_error;
              r.m.finite = r.m.finite && std::isfinite(load_error);
              g.results.push_back(r);
            }
          }
        }
      }
    }
  }
  return g;
}

}  // namespace bolter::simulation
