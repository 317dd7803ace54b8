// Section 2 of the paper report: section 3's tuning method at a stated spec, FO-PD against PD.
#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

Tuned tuning_section(Report& rep, double wcg, double pm) {
  auto& claims = rep.claims;
  auto& plots = rep.plots;
  auto& md = rep.md;
  const auto& dir = rep.dir;
  const LinearPlant& plant = rep.plant;
  // ---------------------------------------------------------------- 2. Section 3 tuning
  md << "## 2. Section 3's method with a sensible spec\n\n";
  const double plant_phase_deg =
      std::arg(plant.evaluate(analysis::Complex(0.0, wcg))) * 180.0 / kPi;
  const double p_only_limit = 2.0 * plant.zeta_h * plant.omega_h;  // Kp Kv < 2 zeta wh (Routh)
  md << fmt::format(
      "**Spec: ω_cg = {} rad/s, φ_m = {} deg.** Why: the plant's resonance is at ω_h = {} rad/s "
      "with ζ_h = {}; above it the plant's phase falls by 180 deg within about a decade, so a "
      "crossover is only robust below ω_h. A pure gain loop is stable only for K_p K_v < 2 ζ_h ω_h "
      "= {} 1/s (Routh), i.e. crossover ≲ {} rad/s; ω_cg = {} rad/s ({} ω_h) asks the derivative "
      "term for a moderate speed-up. The plant's own phase at ω_cg is {} deg, so φ_m = {} deg "
      "requires a lead of {} deg, which a PD^μ can supply, and φ_m = 60 deg is the usual choice "
      "for about 10 % overshoot in a second-order-like loop. (`--wcg`, `--pm` change it.)\n\n",
      num(wcg), num(pm), num(plant.omega_h), num(plant.zeta_h, 3), num(p_only_limit),
      num(p_only_limit), num(wcg), num(wcg / plant.omega_h, 2), num(plant_phase_deg), num(pm),
      num(pm - 180.0 - plant_phase_deg));

  Tuned t;
  t.fo = analysis::tune_fopd(plant, wcg, pm);
  t.pd = analysis::tune_pd(plant, wcg, pm);
  const auto& tuned_fo = t.fo;
  const auto& tuned_pd = t.pd;
  analysis::FopdTuningOptions paper_range;
  paper_range.mu_max = paper::kMuMaxStated;
  const auto tuned_fo_mu1 = analysis::tune_fopd(plant, wcg, pm, paper_range);
  t.tuning = {{"fopd", tuning_json(tuned_fo)},
              {"pd", tuning_json(tuned_pd)},
              {"fopd_mu_le_1", tuning_json(tuned_fo_mu1)}};

  md << "| tuning | feasible | K_p | K_d | μ | achieved ω_cg (rad/s) | achieved PM (deg) | d arg "
        "L/dω "
        "(rad per rad/s) | closed loop stable | note "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto tune_row = [&](const std::string& name, const analysis::TuningResult& r) {
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", name,
                      r.feasible ? "yes" : "**no**", r.feasible ? num(r.gains.kp, 6) : "—",
                      r.feasible ? num(r.gains.kd, 6) : "—", r.feasible ? num(r.gains.mu, 6) : "—",
                      r.feasible ? num(r.gain_crossover_rad_s, 8) : "—",
                      r.feasible ? num(r.phase_margin_deg, 8) : "—",
                      r.feasible ? num(r.phase_slope_rad_per_rad_s, 3) : "—",
                      r.closed_loop_stable ? "yes" : "no",
                      r.feasible ? r.selection_rule : r.reason);
  };
  tune_row("FO-PD, μ ∈ (0, 2)", tuned_fo);
  tune_row("FO-PD, μ ∈ (0, 1] as section 3.1 states", tuned_fo_mu1);
  tune_row("integer PD, same (ω_cg, φ_m)", tuned_pd);
  md << "\n";
  claims.push_back(
      {"S3.1", "μ ∈ (0, 1] suffices for the three constraints on this plant",
       tuned_fo_mu1.feasible
           ? fmt::format("feasible with μ = {}", num(tuned_fo_mu1.gains.mu))
           : "infeasible: " + tuned_fo_mu1.reason +
                 (tuned_fo_mu1.feasible_crossovers_rad_s.empty()
                      ? fmt::format("; with μ ≤ 1 no crossover in {}…{} rad/s is feasible at "
                                    "φ_m = {} deg",
                                    num(1e-3 * plant.omega_h), num(1e2 * plant.omega_h), num(pm))
                      : ""),
       tuned_fo_mu1.feasible ? "holds" : "does not hold",
       tuned_fo.feasible ? fmt::format("at this spec the flat-phase solution needs μ = {}",
                                       num(tuned_fo.gains.mu))
                         : ""});

  auto& fo_r = t.fo_r;
  auto& pd_r = t.pd_r;
  if (tuned_fo.feasible && tuned_pd.feasible) {
    const LoopFacts tf = loop_facts(plant, tuned_fo.gains);
    const LoopFacts tp = loop_facts(plant, tuned_pd.gains);
    // Independent check of the three constraints from the exact L(jw).
    const auto L = analysis::open_loop(plant, tuned_fo.gains, analysis::Complex(0.0, wcg));
    md << kFactsHeader << facts_row("tuned FO-PD", tf) << facts_row("tuned PD", tp) << "\n"
       << fmt::format(
              "Check of the FO-PD against the three constraints from the exact L(jω_cg): "
              "|L| − 1 = {:.3e}, 180 + arg L − φ_m = {:.3e} deg, d arg L/dω = {:.3e} rad per "
              "rad/s.\n\n",
              std::abs(L) - 1.0, 180.0 + std::arg(L) * 180.0 / kPi - pm,
              analysis::phase_slope(plant, tuned_fo.gains, wcg));

    const std::string fo_label = fmt::format("tuned FO-PD (μ = {})", num(tuned_fo.gains.mu, 3));
    fo_r = step(fo_label, plant, tuned_fo.gains, std::nullopt, std::nullopt);
    pd_r = step("tuned PD", plant, tuned_pd.gains, std::nullopt, std::nullopt);
    const double tb = std::max(fo_r.run.duration_s, pd_r.run.duration_s);
    t.tb = tb;
    fo_r = step(fo_label, plant, tuned_fo.gains, std::nullopt, tb);
    pd_r = step("tuned PD", plant, tuned_pd.gains, std::nullopt, tb);
    std::vector<Response> b6 = {fo_r, pd_r};
    std::vector<Response> b7 = {fo_r};
    std::vector<Response> b7pd = {pd_r};
    try {
      b7.push_back(
          step("ZVD on identified mode + tuned FO-PD", plant, tuned_fo.gains, auto_zvd(), tb));
    } catch (const std::exception& e) {
      md << "ZVD on the tuned FO-PD loop: cannot be designed: " << e.what() << "\n\n";
    }
    try {
      b7pd.push_back(
          step("ZVD on identified mode + tuned PD", plant, tuned_pd.gains, auto_zvd(), tb));
    } catch (const std::exception& e) {
      md << "ZVD on the tuned PD loop: cannot be designed: " << e.what() << "\n\n";
    }
    plots.push_back(plot_steps(
        dir, "fig6_tuned_fopd_vs_pd.png",
        fmt::format("Tuned to wcg = {} rad/s, PM = {} deg: FO-PD vs PD", num(wcg), num(pm)), b6));
    std::vector<Response> b7all = b7;
    b7all.insert(b7all.end(), b7pd.begin(), b7pd.end());
    plots.push_back(
        plot_steps(dir, "fig7_tuned_zvd.png",
                   "Tuned loops with and without a ZVD on the identified closed-loop mode", b7all));
    md << kMetricsHeader;
    for (const auto& r : b7all) md << metrics_row(r);
    md << "\n![tuned FO-PD vs PD](fig6_tuned_fopd_vs_pd.png)\n\n![tuned loops with "
          "ZVD](fig7_tuned_zvd.png)\n\n";

    if (fo_r.run.metrics && pd_r.run.metrics) {
      const auto& a = *fo_r.run.metrics;
      const auto& b = *pd_r.run.metrics;
      const bool better = a.overshoot_pct < b.overshoot_pct && settle2(fo_r) && settle2(pd_r) &&
                          *settle2(fo_r) < *settle2(pd_r);
      claims.push_back(
          {"C2", "FO-PD beats an integer PD in overshoot and settling (same spec)",
           fmt::format("overshoot {} % vs {} %; settling (2 %) {} s vs {} s", num(a.overshoot_pct),
                       num(b.overshoot_pct), num(a.settling_time_2pct_s),
                       num(b.settling_time_2pct_s)),
           better ? "holds" : "does not hold",
           fmt::format("both tuned to the same (ω_cg, φ_m); the FO-PD has the {} "
                       "overshoot and the {} settling time",
                       a.overshoot_pct < b.overshoot_pct ? "smaller" : "larger",
                       settle2(fo_r) && settle2(pd_r) && *settle2(fo_r) < *settle2(pd_r)
                           ? "shorter"
                           : "longer (or undefined)")});
    }
    if (b7.size() > 1 && b7[0].run.metrics && b7[1].run.metrics) {
      const double o0 = b7[0].run.metrics->overshoot_pct;
      const double o1 = b7[1].run.metrics->overshoot_pct;
      claims.push_back(
          {"C3", "a ZVD in front of the FO-PD loop halves the overshoot (50 %)",
           fmt::format("overshoot {} % → {} % ({} % less), settling (2 %) {} s → {} s", num(o0),
                       num(o1), num(o0 > 0 ? 100.0 * (1.0 - o1 / o0) : std::nan(""), 3),
                       num(settle2(b7[0])), num(settle2(b7[1]))),
           o0 > 0 && o1 <= 0.5 * o0 ? "holds" : "does not hold",
           "ZVD designed on the identified dominant closed-loop pole pair of the tuned FO-PD "
           "loop"});
    }
  } else {
    md << "The tuning is infeasible at this spec, so parts (b) and (c) cannot be computed: "
       << (tuned_fo.feasible ? "" : tuned_fo.reason) << " "
       << (tuned_pd.feasible ? "" : tuned_pd.reason) << "\n\n";
    claims.push_back({"C2", "tuned FO-PD vs PD", "tuning infeasible at the chosen spec",
                      "cannot be reproduced", tuned_fo.reason});
  }
  return t;
}

}  // namespace bolter::analyze::paper_report
