#include "load_tables.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bolter/plant/load.hpp"
#include "report_parts.hpp"
#include "specs.hpp"

namespace bolter::analyze {

using simulation::Law;
using simulation::LoadGrid;
using simulation::PlantKind;

namespace {

std::string mm(double m) { return fmt::format("{:.4g}", m * 1e3); }
std::string pct(double v) { return fmt::format("{:.3f}", v); }
std::string secs(const std::optional<double>& s) {
  return s ? fmt::format("{:.3f}", *s) : std::string("not settled");
}
std::string law_label(Law l) {
  switch (l) {
    case Law::kPd:
      return "PD";
    case Law::kFoPd:
      return "FO-PD^μ";
    case Law::kFoPid:
      return "FO-PI^λD^μ";
  }
  return "?";
}
std::string plant_label(PlantKind k) { return k == PlantKind::kLinear ? "eq. 1" : "cylinder"; }
std::string rule(std::size_t columns) {
  std::string r;
  for (std::size_t i = 0; i < columns; ++i) r += "---|";
  return r;
}
bool has(const std::vector<bool>& v, bool x) { return std::find(v.begin(), v.end(), x) != v.end(); }
bool has(const std::vector<double>& v, double x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

std::string load_setup_markdown(const LoadGrid& g) {
  const auto& s = g.spec;
  std::ostringstream md;
  md << fmt::format(
      "Each law is tuned once on the nominal plant by section 3's constraints at ω_cg = {} rad/s, "
      "φ_m = {} deg (FO-PI^λD^μ: integral corner ω_cg/{}, λ = {}); the ZVD is designed on each "
      "nominal closed loop's dominant oscillatory mode; the feed-forward is the velocity term "
      "1/K_v "
      "of the nominal plant. The plant is eq. 1 per unit valve command (K_v = {:.4g} m/s per unit, "
      "ω_h = {:.4g} rad/s, ζ_h = {:.4g}) or the paper-equivalent nonlinear cylinder whose "
      "small-signal model it is (m_t = {} kg, 1 mm spool); valve command limited to ±1. "
      "Payload: moving mass × s, so on eq. 1 ω_h/√s and ζ_h·√s (K_v unchanged), on the cylinder "
      "its mass parameter. Gain: eq. 1's K_v × g, the cylinder's valve area gradient × g.\n\n"
      "Move: {} mm from mid-stroke along the planner's jerk-limited profile (v ≤ {} m/s, "
      "a ≤ {} m/s², j ≤ {} m/s³; {:.3f} s), recorded {} s longer. Overshoot and 2 % settling time "
      "(from the start of the move) by common/metrics' step_metrics, tracking RMS against the "
      "planner's setpoint while the profile runs, final error = target − y at the end. Constant "
      "load: {} N (extending) from t = 0 on a joint holding mid-stroke, error r − y after {} s. "
      "Sampled loop at {} ms (common/simulation JointLoop).\n\n",
      s.wcg_rad_s, s.phase_margin_deg, s.integral.corner_ratio, s.integral.lambda,
      g.nominal.velocity_gain, g.nominal.omega_h, g.nominal.zeta_h, g.moving_mass_kg,
      s.move_m * 1e3, s.limits.velocity, s.limits.acceleration, s.limits.jerk, g.move_duration_s,
      s.settle_s, s.load_force_n, s.load_hold_s, s.ts_s * 1e3);
  md << "| law | Kp | Kd | μ | Ki | λ | achieved ω_cg (rad/s) | PM (deg) | ZVD mode ω (rad/s), ζ "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : g.laws) {
    const auto& gn = l.tuning.gains;
    md << fmt::format(
        "| {} | {:.5g} | {:.5g} | {:.4g} | {:.4g} | {:.3g} | {:.4g} | {:.4g} | {} |\n",
        law_label(l.law), gn.kp, gn.kd, gn.mu, gn.ki, gn.lambda, l.tuning.gain_crossover_rad_s,
        l.tuning.phase_margin_deg,
        l.zvd ? fmt::format("{:.4g}, {:.3g}", l.zvd->omega_rad_s, l.zvd->zeta)
              : std::string("none"));
  }
  md << "\n";
  return md.str();
}

std::string load_summary_markdown(const LoadGrid& g) {
  const auto& s = g.spec;
  std::ostringstream md;
  // Overshoot spread over the gains.
  md << "**Overshoot spread over plant gain × " << fmt::format("{}", fmt::join(s.gain_scales, ", "))
     << "** (max − min, percentage points, payload × 1, the larger over the plants; in brackets "
        "the overshoot at gain × 1 on eq. 1):\n\n| law | ZVD | no feed-forward | feed-forward "
        "|\n|---|---|---|---|\n";
  for (const Law law : s.laws) {
    for (const bool z : s.zvd) {
      md << "| " << law_label(law) << " | " << (z ? "yes" : "no");
      for (const bool ff : {false, true}) {
        if (!has(s.feedforward, ff) || !has(s.payload_scales, 1.0) || !has(s.gain_scales, 1.0)) {
          md << " | –";
          continue;
        }
        md << fmt::format(" | {:.3f} ({})", simulation::overshoot_spread(g, law, z, ff, 1.0),
                          pct(g.at({law, z, ff, PlantKind::kLinear, 1.0, 1.0}).m.overshoot_pct));
      }
      md << " |\n";
    }
  }
  // Payload.
  md << "\n**Payload** (gain × 1, no feed-forward): overshoot (%) / 2 % settling time (s) at "
        "moving mass × "
     << fmt::format("{}", fmt::join(s.payload_scales, ", ")) << ".\n\n| law | ZVD | plant |";
  for (const double p : s.payload_scales) md << fmt::format(" × {} |", p);
  md << "\n|---|---|---|" << rule(s.payload_scales.size()) << "\n";
  for (const Law law : s.laws) {
    for (const bool z : s.zvd) {
      for (const PlantKind k : s.plants) {
        md << "| " << law_label(law) << " | " << (z ? "yes" : "no") << " | " << plant_label(k);
        for (const double p : s.payload_scales) {
          if (!has(s.gain_scales, 1.0) || !has(s.feedforward, false)) {
            md << " | –";
            continue;
          }
          const auto& m = g.at({law, z, false, k, p, 1.0}).m;
          md << " | " << pct(m.overshoot_pct) << " / " << secs(m.settling_time_s);
        }
        md << " |\n";
      }
    }
  }
  // Constant load.
  md << fmt::format(
            "\n**Constant load {} N** (payload × 1): error r − y (mm) after {} s, at gain × ",
            s.load_force_n, s.load_hold_s)
     << fmt::format("{}", fmt::join(s.gain_scales, ", "))
     << ". Eq. 1's closed form for PD (final-value theorem, plant/load.hpp): e = −F (K_ce/A²) / "
        "(Kp K_v g), K_ce/A² = 2ζ_h/(ω_h m_t), independent of the payload.\n\n| law | plant |";
  for (const double gs : s.gain_scales) md << fmt::format(" × {} |", gs);
  md << "\n|---|---|" << rule(s.gain_scales.size()) << "\n";
  for (const auto& l : g.laws) {
    for (const PlantKind k : s.plants) {
      md << "| " << law_label(l.law) << " | " << plant_label(k);
      for (const double gs : s.gain_scales) {
        if (!has(s.payload_scales, 1.0)) {
          md << " | –";
          continue;
        }
        md << " | "
           << mm(g.at({l.law, s.zvd.front(), s.feedforward.front(), k, 1.0, gs}).m.load_error_m);
      }
      md << " |\n";
    }
    if (l.law == Law::kPd && has(s.payload_scales, 1.0)) {
      md << "| PD, closed form | eq. 1";
      for (const double gs : s.gain_scales) {
        plant::LinearPlant p = g.nominal;
        p.velocity_gain *= gs;
        md << " | "
           << mm(plant::p_control_steady_error(s.load_force_n, l.tuning.gains.kp, p,
                                               g.moving_mass_kg));
      }
      md << " |\n";
    }
  }
  // Feed-forward.
  if (has(s.feedforward, false) && has(s.feedforward, true)) {
    md << "\n**Feed-forward** (tracking RMS during the move, mm, payload × 1, gain × 1): without "
          "→ with.\n\n| law | ZVD | eq. 1 | cylinder |\n|---|---|---|---|\n";
    for (const Law law : s.laws) {
      for (const bool z : s.zvd) {
        md << "| " << law_label(law) << " | " << (z ? "yes" : "no");
        for (const PlantKind k : {PlantKind::kLinear, PlantKind::kNonlinear}) {
          if (std::find(s.plants.begin(), s.plants.end(), k) == s.plants.end() ||
              !has(s.payload_scales, 1.0) || !has(s.gain_scales, 1.0)) {
            md << " | –";
            continue;
          }
          md << " | " << mm(g.at({law, z, false, k, 1.0, 1.0}).m.tracking_rms_m) << " → "
             << mm(g.at({law, z, true, k, 1.0, 1.0}).m.tracking_rms_m);
        }
        md << " |\n";
      }
    }
  }
  md << "\n";
  return md.str();
}

std::string load_verdict_markdown(const simulation::LoadClaimVerdict& v,
                                  const simulation::LoadClaimThresholds& t) {
  return fmt::format(
      "**Verdict on the claim** (the composite FO-PD^μ + ZVD keeps the joint fast, stable and "
      "precise while the load changes; the flat phase makes the overshoot insensitive to the "
      "gain): "
      "**{}**. Thresholds: settled in every case; slowest settling ≤ {} × nominal; final error and "
      "error under the constant load ≤ {} % of the move; overshoot spread ≤ max({} points, {} × "
      "PD + ZVD's); without a shaper FO-PD's spread < {} × PD's (or both ≤ {} points). {}.\n\n",
      v.verdict, t.settling_ratio, 100.0 * t.band_fraction, t.spread_floor_pts, t.spread_ratio,
      t.spread_ratio, t.spread_floor_pts, v.why);
}

std::string load_grid_markdown(const LoadGrid& g) {
  std::ostringstream md;
  md << "| law | ZVD | feed-forward | plant | payload × | gain × | overshoot (%) | settling 2 % "
        "(s) | tracking RMS (mm) | final error (mm) | error under load (mm) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : g.results) {
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                      law_label(r.c.law), r.c.zvd ? "yes" : "no", r.c.feedforward ? "yes" : "no",
                      plant_label(r.c.plant), r.c.payload_scale, r.c.gain_scale,
                      pct(r.m.overshoot_pct), secs(r.m.settling_time_s), mm(r.m.tracking_rms_m),
                      mm(r.m.final_error_m), mm(r.m.load_error_m));
  }
  return md.str();
}

CommandResult run_bench_load(const BenchLoadOptions& opt) {
  simulation::LoadGridSpec spec;
  spec.wcg_rad_s = opt.wcg ? parse_finite_double(*opt.wcg, "--wcg") : paper_report::kDefaultWcg;
  spec.phase_margin_deg = opt.pm ? parse_finite_double(*opt.pm, "--pm") : paper_report::kDefaultPm;
  if (!(spec.wcg_rad_s > 0.0)) throw SpecError("--wcg must be > 0 rad/s");
  if (!(spec.phase_margin_deg > 0.0 && spec.phase_margin_deg < 180.0)) {
    throw SpecError("--pm must be in (0, 180) deg");
  }
  if (opt.out.empty()) throw SpecError("bench-load needs --out FILE");
  const auto grid = simulation::run_load_grid(spec);
  const simulation::LoadClaimThresholds thresholds;
  const auto figures = simulation::summarize_load_claim(grid);
  const auto verdict = simulation::judge_load_claim(figures, thresholds);
  std::ofstream out(opt.out);
  out << "## Setup\n\n"
      << load_setup_markdown(grid) << "## Summary\n\n"
      << load_summary_markdown(grid) << load_verdict_markdown(verdict, thresholds)
      << "## Every case\n\n"
      << load_grid_markdown(grid);
  if (!out) throw std::runtime_error("bench-load: cannot write " + opt.out);
  CommandResult r;
  r.json = {{"out", opt.out},
            {"cases", grid.results.size()},
            {"verdict", verdict.verdict},
            {"why", verdict.why},
            {"composite_spread_pts", figures.composite_spread_pts},
            {"pd_zvd_spread_pts", figures.pd_zvd_spread_pts},
            {"fopd_spread_pts", figures.fopd_spread_pts},
            {"pd_spread_pts", figures.pd_spread_pts},
            {"composite_worst_settling_s", figures.composite_worst_settling_s},
            {"composite_worst_load_error_m", figures.composite_worst_load_error_m},
            {"pd_worst_load_error_m", figures.pd_worst_load_error_m},
            {"integral_worst_load_error_m", figures.integral_worst_load_error_m}};
  return r;
}

}  // namespace bolter::analyze
