#include "bolter/simulation/load_claim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bolter::simulation {

double overshoot_spread(const LoadGrid& g, Law law, bool zvd, bool feedforward,
                        double payload_scale) {
  double worst = 0.0;
  for (const PlantKind kind : g.spec.plants) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const double gain : g.spec.gain_scales) {
      const double os = g.at({law, zvd, feedforward, kind, payload_scale, gain}).m.overshoot_pct;
      lo = std::min(lo, os);
      hi = std::max(hi, os);
    }
    worst = std::max(worst, hi - lo);
  }
  return worst;
}

namespace {
bool has_law(const LoadGrid& g, Law law) {
  return std::find(g.spec.laws.begin(), g.spec.laws.end(), law) != g.spec.laws.end();
}
}  // namespace

LoadClaimFigures summarize_load_claim(const LoadGrid& g) {
  LoadClaimFigures f;
  f.move_m = g.spec.move_m;
  f.composite_spread_pts = overshoot_spread(g, Law::kFoPd, true, false, 1.0);
  f.pd_zvd_spread_pts = overshoot_spread(g, Law::kPd, true, false, 1.0);
  f.fopd_spread_pts = overshoot_spread(g, Law::kFoPd, false, false, 1.0);
  f.pd_spread_pts = overshoot_spread(g, Law::kPd, false, false, 1.0);
  const auto& nominal = g.at({Law::kFoPd, true, false, PlantKind::kLinear, 1.0, 1.0});
  f.composite_all_settled = true;
  f.composite_nominal_settling_s = nominal.m.settling_time_s.value_or(std::nan(""));
  f.integral_worst_load_error_m = has_law(g, Law::kFoPid) ? 0.0 : std::nan("");
  for (const auto& r : g.results) {
    const double load = std::abs(r.m.load_error_m);
    if (r.c.law == Law::kPd) f.pd_worst_load_error_m = std::max(f.pd_worst_load_error_m, load);
    if (r.c.law == Law::kFoPid) {
      f.integral_worst_load_error_m = std::max(f.integral_worst_load_error_m, load);
    }
    if (r.c.law != Law::kFoPd || !r.c.zvd) continue;
    f.composite_worst_load_error_m = std::max(f.composite_worst_load_error_m, load);
    if (!r.m.finite || !r.m.settling_time_s) {
      f.composite_all_settled = false;
      continue;
    }
    f.composite_worst_settling_s = std::max(f.composite_worst_settling_s, *r.m.settling_time_s);
    f.composite_worst_final_error_m =
        std::max(f.composite_worst_final_error_m, std::abs(r.m.final_error_m));
  }
  return f;
}

LoadClaimVerdict judge_load_claim(const LoadClaimFigures& f, const LoadClaimThresholds& t) {
  LoadClaimVerdict v;
  const double band = t.band_fraction * f.move_m;
  v.stable = f.composite_all_settled;
  v.fast =
      v.stable && f.composite_worst_settling_s <= t.settling_ratio * f.composite_nominal_settling_s;
  v.precise =
      v.stable && f.composite_worst_final_error_m <= band && f.composite_worst_load_error_m <= band;
  const double allowed = std::max(t.spread_floor_pts, t.spread_ratio * f.pd_zvd_spread_pts);
  v.insensitive = f.composite_spread_pts <= allowed;
  v.flat_phase = f.fopd_spread_pts < t.spread_ratio * f.pd_spread_pts ||
                 (f.fopd_spread_pts <= t.spread_floor_pts && f.pd_spread_pts <= t.spread_floor_pts);
  const auto yes = [](bool b) { return b ? "yes" : "no"; };
  const auto mm = [](double m) { return fmt::format("{:.3g} mm", m * 1e3); };
  v.why = fmt::format(
      "stable: {} (every FO-PD + ZVD case settled: {}); fast: {} (slowest settling {:.3f} s vs "
      "nominal {:.3f} s, allowed x{}); precise: {} (largest final error {}, largest error under "
      "the "
      "constant force {}, allowed {} = {} % of the move); insensitive: {} (overshoot spread over "
      "gain x0.7-1.3 {:.3g} points vs PD + ZVD {:.3g}, allowed {:.3g}); flat phase: {} (without a "
      "shaper FO-PD {:.3g} points vs PD {:.3g}, needed < x{} or both <= {})",
      yes(v.stable), yes(f.composite_all_settled), yes(v.fast), f.composite_worst_settling_s,
      f.composite_nominal_settling_s, t.settling_ratio, yes(v.precise),
      mm(f.composite_worst_final_error_m), mm(f.composite_worst_load_error_m), mm(band),
      100.0 * t.band_fraction, yes(v.insensitive), f.composite_spread_pts, f.pd_zvd_spread_pts,
      allowed, yes(v.flat_phase), f.fopd_spread_pts, f.pd_spread_pts, t.spread_ratio,
      t.spread_floor_pts);
  if (v.stable && v.fast && v.precise && v.insensitive && v.flat_phase) {
    v.verdict = "holds";
  } else if (!v.stable || !v.insensitive) {
    v.verdict = "does not hold";
  } else {
    v.verdict = "holds in part";
  }
  return v;
}

}  // namespace bolter::simulation
