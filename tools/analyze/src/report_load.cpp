// Section 5 of the paper report: load robustness, computed from the load-robustness grid
// (common/simulation, load_robustness.hpp; tools/bench/LOAD-RESULTS.md is the whole grid).
#include <algorithm>
#include <cmath>

#include "load_tables.hpp"
#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

void load_section(Report& rep, Tuned& tuned, double wcg, double pm) {
  auto& md = rep.md;
  md << "## 5. Load robustness: payload, plant gain and a constant load\n\n"
     << "The paper says the composite controller (FO-PD^μ by section 3 plus a ZVD) keeps the "
        "manipulator fast, stable and precise while the external load changes, and that the flat "
        "phase makes the overshoot insensitive to the plant gain. The laws PD, FO-PD^μ and "
        "FO-PI^λD^μ, each with and without the ZVD and the feed-forward, run a planned move on "
        "eq. 1 and on the nonlinear cylinder with the payload × 0.5–1.5 and the gain × 0.7–1.3, "
        "and hold position under a constant load (`bench-load` writes every case: "
        "tools/bench/LOAD-RESULTS.md).\n\n";
  simulation::LoadGridSpec spec;
  spec.wcg_rad_s = wcg;
  spec.phase_margin_deg = pm;
  simulation::LoadGrid grid;
  try {
    grid = simulation::run_load_grid(spec);
  } catch (const std::invalid_argument& e) {
    md << "The grid cannot be run at this spec: " << e.what() << "\n\n";
    rep.claims.push_back({"L", "the composite controller stays fast, stable and precise under load",
                          fmt::format("grid not run: {}", e.what()), "cannot be reproduced",
                          "every law must be tunable to the spec"});
    return;
  }
  const simulation::LoadClaimThresholds t;
  const auto f = simulation::summarize_load_claim(grid);
  const auto v = simulation::judge_load_claim(f, t);
  md << load_setup_markdown(grid) << load_summary_markdown(grid) << load_verdict_markdown(v, t);
  // The error under the constant load on the cylinder, whose leakage (the K_ce of eq. 1's load
  // path) is far smaller than eq. 1's K_ce = 2 zeta_h A^2 / (omega_h m_t) implies.
  double pd_cyl = 0.0, fo_cyl = 0.0;
  for (const auto& r : grid.results) {
    if (r.c.plant != simulation::PlantKind::kNonlinear) continue;
    if (r.c.law == simulation::Law::kPd) pd_cyl = std::max(pd_cyl, std::abs(r.m.load_error_m));
    if (r.c.law == simulation::Law::kFoPd) fo_cyl = std::max(fo_cyl, std::abs(r.m.load_error_m));
  }
  // What the payload does at the nominal gain: the range of overshoot and settling time over the
  // payload scales and both plants, the composite against PD without a shaper.
  struct Range {
    double lo = 1e300, hi = -1e300;
    void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  };
  Range fo_os, fo_ts, pd_os, pd_ts;
  for (const auto& r : grid.results) {
    if (r.c.gain_scale != 1.0 || r.c.feedforward || !r.m.settling_time_s) continue;
    if (r.c.law == simulation::Law::kFoPd && r.c.zvd) {
      fo_os.add(r.m.overshoot_pct);
      fo_ts.add(*r.m.settling_time_s);
    } else if (r.c.law == simulation::Law::kPd && !r.c.zvd) {
      pd_os.add(r.m.overshoot_pct);
      pd_ts.add(*r.m.settling_time_s);
    }
  }
  if (fo_os.hi >= fo_os.lo && pd_os.hi >= pd_os.lo) {
    const double heaviest =
        *std::max_element(spec.payload_scales.begin(), spec.payload_scales.end());
    const double wh_min = grid.nominal.omega_h / std::sqrt(heaviest);
    md << fmt::format(
        "Payload × {}–{} at the nominal gain: the composite's overshoot stays within {:.3f}–{:.3f} "
        "% and its settling time within {:.3f}–{:.3f} s on both plants (PD without a shaper: "
        "{:.3f}–{:.3f} %, {:.3f}–{:.3f} s). The heaviest payload lowers eq. 1's ω_h to {:.3g} "
        "rad/s ({} the crossover ω_cg = {} rad/s); {}.\n\n",
        spec.payload_scales.front(), spec.payload_scales.back(), fo_os.lo, fo_os.hi, fo_ts.lo,
        fo_ts.hi, pd_os.lo, pd_os.hi, pd_ts.lo, pd_ts.hi, wh_min,
        wh_min > spec.wcg_rad_s ? "still above" : "at or below", spec.wcg_rad_s,
        std::max(fo_os.hi, pd_os.hi) < 2.0 ? "neither law's overshoot reaches the 2 % band"
                                           : "the overshoot reaches the 2 % band");
  }
  md << fmt::format(
      "So: over gain × 0.7–1.3 the composite's overshoot moves by {:.3g} points (PD + ZVD: "
      "{:.3g}); "
      "without a shaper FO-PD's moves by {:.3g} against PD's {:.3g}. A constant load of {} N "
      "leaves "
      "PD up to {:.3g} mm and FO-PD^μ up to {:.3g} mm off the setpoint on eq. 1 (on the cylinder, "
      "whose leakage is far below the K_ce that eq. 1's damping implies, {:.3g} and {:.3g} mm); "
      "FO-PI^λD^μ at most {:.3g} mm: only the integral removes it. The planned move is smooth (C², "
      "jerk-limited), so with the ZVD every law's overshoot stays far below the 2 % band and the "
      "move barely tells the laws apart; section 3's steps are the sharper test of the flat "
      "phase.\n\n",
      f.composite_spread_pts, f.pd_zvd_spread_pts, f.fopd_spread_pts, f.pd_spread_pts,
      spec.load_force_n, f.pd_worst_load_error_m * 1e3, f.composite_worst_load_error_m * 1e3,
      pd_cyl * 1e3, fo_cyl * 1e3, f.integral_worst_load_error_m * 1e3);
  rep.claims.push_back(
      {"L",
       "the composite controller (FO-PD^μ + ZVD) stays fast, stable and precise while the load "
       "changes; the flat phase makes the overshoot insensitive to the plant gain",
       fmt::format("spread FO-PD+ZVD {:.4g} points, PD+ZVD {:.4g} points, FO-PD {:.4g} points, PD "
                   "{:.4g} points; settled {}; settling worst {:.4g} s, nominal {:.4g} s; final "
                   "error {:.4g} mm; load error FO-PD {:.4g} mm, PD {:.4g} mm, FO-PID {:.4g} mm; "
                   "move {:.4g} mm",
                   f.composite_spread_pts, f.pd_zvd_spread_pts, f.fopd_spread_pts, f.pd_spread_pts,
                   f.composite_all_settled ? "yes" : "no", f.composite_worst_settling_s,
                   f.composite_nominal_settling_s, f.composite_worst_final_error_m * 1e3,
                   f.composite_worst_load_error_m * 1e3, f.pd_worst_load_error_m * 1e3,
                   f.integral_worst_load_error_m * 1e3, f.move_m * 1e3),
       v.verdict, v.why});
  tuned.tuning["load_robustness"] = {
      {"verdict", v.verdict},
      {"composite_spread_pts", f.composite_spread_pts},
      {"pd_zvd_spread_pts", f.pd_zvd_spread_pts},
      {"composite_worst_load_error_m", f.composite_worst_load_error_m},
      {"pd_worst_load_error_m", f.pd_worst_load_error_m},
      {"integral_worst_load_error_m", f.integral_worst_load_error_m}};
}

}  // namespace bolter::analyze::paper_report
