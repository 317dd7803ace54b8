// Section 1 of the paper report: the paper's controllers, eqs. 21, 25, 28 and Figs. 6, 7.
#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

void paper_controllers_section(Report& rep) {
  auto& claims = rep.claims;
  auto& plots = rep.plots;
  auto& md = rep.md;
  const auto& dir = rep.dir;
  const LinearPlant& plant = rep.plant;
  // ---------------------------------------------------------------- 1. Paper's controllers
  const ControllerGains c_fo = fopd(paper::kKp, paper::kKd, paper::kMu);
  const ControllerGains c_pd = pd(paper::kKp, paper::kKd);
  const LoopFacts f_fo = loop_facts(plant, c_fo);
  const LoopFacts f_pd = loop_facts(plant, c_pd);
  md << "## 1. The paper's controller C(s) = 32 (1 + 0.189 s^0.308) and the PD it implies\n\n"
     << "**Assumption (integer PD).** The paper never prints its integer PD. Its eq. 25 writes the "
        "closed loop with k_p (1 + k_d s) and numbers 1444 (1 + 0.189 s), i.e. the same "
        "K_p = 32, K_d = 0.189 with μ = 1, so that is the PD compared here: "
        "C_PD(s) = 32 (1 + 0.189 s), ideal derivative.\n\n"
     << kFactsHeader << facts_row("FO-PD 32(1+0.189 s^0.308)", f_fo)
     << facts_row("PD 32(1+0.189 s)", f_pd) << "\n"
     << "ω_cg: gain crossover with the smallest phase margin; ω_pc, GM: the phase crossover with "
        "the smallest |gain margin|. A flat phase (constraint 12) means d arg L / d ln ω = 0 at "
        "ω_cg.\n\n";
  {
    const auto& m = f_fo.report.margins;
    const std::string computed = fmt::format(
        "closed loop {}; PM = {} deg at ω_cg = {} rad/s; d arg L/d ln ω = {} rad",
        f_fo.report.stable ? "stable"
                           : "unstable (RHP roots " + roots_text(f_fo.report.rhp_roots) + ")",
        num(m.phase_margin_deg), num(m.gain_crossover_rad_s), num(f_fo.slope_per_log, 3));
    const bool flat = f_fo.slope_per_log && std::fabs(*f_fo.slope_per_log) < 0.02;
    claims.push_back({"S3",
                      "eq. 21, C(s) = 32(1+0.189 s^0.308), meets the phase-margin, flat-phase "
                      "and |L| = 1 constraints (a robust, stable loop)",
                      computed, f_fo.report.stable && flat ? "holds" : "does not hold",
                      f_fo.report.stable ? (flat ? "" : "the phase is not flat at the crossover")
                                         : "with eq. 1's plant this controller does not even "
                                           "stabilize the loop; no (ω_cg, φ_m) is stated to check "
                                           "the constraints against"});
  }
  {
    // Eq. 25: the paper's second-order closed loop.
    const double wn = std::sqrt(paper::kClA2);
    const double zeta = paper::kClA1 / (2.0 * wn);
    const double loop_gain = paper::kKp * plant.velocity_gain;
    const auto dc = std::abs(analysis::closed_loop(plant, c_pd, analysis::Complex(1e-9, 0.0)));
    std::string computed = fmt::format(
        "(k_q/A_p) k_p = {}; the PD loop is third order with T(0) = {}; its oscillatory mode: {}",
        num(loop_gain, 5), num(dc, 4),
        f_pd.mode ? fmt::format("ω_n = {} rad/s, ζ = {} (eq. 25's: ω_n = {}, ζ = {})",
                                num(f_pd.mode->omega_n_rad_s, 5), num(f_pd.mode->zeta, 3),
                                num(wn, 5), num(zeta, 3))
                  : f_pd.mode_note);
    const bool mode_close = f_pd.mode && std::fabs(f_pd.mode->omega_n_rad_s - wn) < 0.02 * wn &&
                            std::fabs(f_pd.mode->zeta - zeta) < 0.2 * zeta;
    // Eq. 25 holds if the loop is that second-order one: its DC gain and its mode. The plant's
    // integrator and resonance make the PD loop third order, so the DC gain decides as well.
    const bool dc_matches = std::fabs(dc - paper::kClDc) < 5e-3;
    claims.push_back({"E25",
                      "eq. 25: the closed loop with k_p(1+k_d s) is 1.038 / (s²/119585 + "
                      "(12.1978/119585) s + 1)",
                      computed, dc_matches && mode_close ? "holds" : "does not hold",
                      std::string("a type-1 loop has T(0) = 1, not 1.038, and the loop is third "
                                  "order, not second") +
                          (mode_close ? "; the printed ω_n, ζ do match the PD loop's dominant "
                                        "pole pair, i.e. eq. 25 is that mode (of the integer PD, "
                                        "not of the FO-PD)"
                                      : "; the printed ω_n, ζ do not match the PD loop's "
                                        "dominant pole pair either")});
    (void)paper::kLoopGain;
  }
  {
    const auto zvd =
        shaping::design_shaper(shaping::ShaperType::kZvd, paper::kZvdOmega, paper::kZvdZeta);
    const double t = zvd.duration_s();
    claims.push_back(
        {"E28", "ZVD with ω = 345.8105, ζ = 0.0176 has T = 2π/(ω√(1-ζ²)) = 0.0182 s",
         fmt::format("last impulse at {} s; amplitudes {}, {}, {}", num(t, 4),
                     num(zvd.impulses[0].amplitude, 4), num(zvd.impulses[1].amplitude, 4),
                     num(zvd.impulses[2].amplitude, 4)),
         std::fabs(t - paper::kZvdT) < 5e-5 ? "holds" : "does not hold",
         "arithmetic; note eq. 27 writes ω_h, ξ_h (the open-loop plant's) but uses "
         "the closed-loop mode of eq. 25"});
    std::string where =
        f_fo.report.stable
            ? (f_fo.mode ? fmt::format("the FO-PD loop's dominant mode is {} rad/s, ζ = {}",
                                       num(f_fo.mode->omega_n_rad_s), num(f_fo.mode->zeta, 3))
                         : "the FO-PD loop has no oscillatory mode")
            : "the FO-PD loop is unstable, so it has no mode to shape";
    // Designed for the FO-PD loop: that loop is stable and its dominant mode is the ZVD's.
    const bool fo_mode_is_zvds =
        f_fo.report.stable && f_fo.mode &&
        std::fabs(f_fo.mode->omega_n_rad_s - paper::kZvdOmega) < 0.02 * paper::kZvdOmega &&
        std::fabs(f_fo.mode->zeta - paper::kZvdZeta) < 0.2 * paper::kZvdZeta;
    claims.push_back(
        {"S4",
         "the ZVD (ω = 345.8105, ζ = 0.0176) is designed for the loop it shapes "
         "in Fig. 7 (the FO-PD loop)",
         where + (f_pd.mode ? fmt::format("; the PD loop's is {} rad/s, ζ = {}",
                                          num(f_pd.mode->omega_n_rad_s), num(f_pd.mode->zeta, 3))
                            : ""),
         fo_mode_is_zvds ? "holds" : "does not hold",
         "the design mode is the integer-PD loop's (eq. 25 uses k_d s)"});
  }

  // Figures 6 and 7 redone.
  const std::optional<double> fig_duration =
      f_pd.report.stable ? std::nullopt : std::optional<double>(1.0);
  std::vector<Response> fig6 = {
      step("FO-PD 32(1+0.189 s^0.308)", plant, c_fo, std::nullopt, std::nullopt),
      step("PD 32(1+0.189 s)", plant, c_pd, std::nullopt, fig_duration)};
  const double t6 = fig6[1].run.duration_s;
  fig6[0] = step(fig6[0].label, plant, c_fo, std::nullopt, std::min(t6, fig6[0].run.duration_s));
  constexpr double kPaperFigureSpan = 0.3;  // s: the PD loop's 345 rad/s ringing stays visible
  plots.push_back(plot_steps(dir, "fig6_paper_fopd_vs_pd.png",
                             "Fig. 6 redone: paper's FO-PD vs PD on eq. 1 (continuous, exact)",
                             fig6, std::min(t6, kPaperFigureSpan)));
  std::vector<Response> fig7 = {fig6[0]};
  fig7.push_back(step("ZVD(345.8 rad/s, ζ 0.0176) + FO-PD", plant, c_fo,
                      zvd_spec(paper::kZvdOmega, paper::kZvdZeta), fig6[0].run.duration_s));
  std::string auto_fo_note;
  try {
    fig7.push_back(step("ZVD on identified mode + FO-PD", plant, c_fo, auto_zvd(), std::nullopt));
  } catch (const std::exception& e) {
    auto_fo_note = e.what();
  }
  plots.push_back(plot_steps(dir, "fig7_paper_fopd_zvd.png",
                             "Fig. 7 redone: paper's FO-PD with and without the paper's ZVD", fig7,
                             std::min(fig6[0].run.duration_s, kPaperFigureSpan)));
  // The same ZVD on the loop it was designed for (the PD loop).
  std::vector<Response> fig7pd = {fig6[1], step("ZVD(345.8 rad/s, ζ 0.0176) + PD", plant, c_pd,
                                                zvd_spec(paper::kZvdOmega, paper::kZvdZeta), t6)};
  try {
    fig7pd.push_back(step("ZVD on identified mode + PD", plant, c_pd, auto_zvd(), t6));
  } catch (const std::exception& e) {
    md << "(auto ZVD on the PD loop failed: " << e.what() << ")\n\n";
  }
  plots.push_back(plot_steps(dir, "fig7_paper_pd_zvd.png",
                             "The paper's ZVD on the loop it fits: PD 32(1+0.189 s) with ZVD",
                             fig7pd, std::min(t6, kPaperFigureSpan)));

  md << "### Step responses (Figs. 6 and 7 redone)\n\n" << kMetricsHeader;
  for (const auto& r : fig6) md << metrics_row(r);
  for (std::size_t i = 1; i < fig7.size(); ++i) md << metrics_row(fig7[i]);
  for (std::size_t i = 1; i < fig7pd.size(); ++i) md << metrics_row(fig7pd[i]);
  if (!auto_fo_note.empty()) {
    md << "| ZVD on identified mode + FO-PD | — | — | — | — | — | — | — | cannot be designed: "
       << auto_fo_note << " |\n";
  }
  md << "\n![Fig. 6 redone](fig6_paper_fopd_vs_pd.png)\n\n![Fig. 7 "
        "redone](fig7_paper_fopd_zvd.png)\n\n"
     << "![The paper's ZVD on the PD loop](fig7_paper_pd_zvd.png)\n\n";

  {
    const auto& fo = fig6[0].run;
    const auto& pdr = fig6[1].run;
    claims.push_back({"F6a",
                      fmt::format("Fig. 6: FO-PD peak {}, settling {} s", paper::kFig6FopdPeak,
                                  paper::kFig6FopdSettle),
                      fo.metrics
                          ? fmt::format("peak {}, settling (2 %) {} s", num(fo.metrics->peak),
                                        num(fo.metrics->settling_time_2pct_s))
                          : "unstable: the response diverges",
                      fo.metrics && std::fabs(fo.metrics->peak - paper::kFig6FopdPeak) < 0.05
                          ? "holds"
                          : (fo.metrics ? "does not hold" : "cannot be reproduced"),
                      fo.metrics ? ""
                                 : "eq. 21 with eq. 1 gives an unstable loop, so no finite peak or "
                                   "settling time exists"});
    claims.push_back(
        {"F6b",
         fmt::format("Fig. 6: PD peak {}, settling {} s", paper::kFig6PdPeak, paper::kFig6PdSettle),
         pdr.metrics ? fmt::format("peak {}, settling (2 %) {} s", num(pdr.metrics->peak),
                                   num(pdr.metrics->settling_time_2pct_s))
                     : "unstable",
         pdr.metrics && std::fabs(pdr.metrics->peak - paper::kFig6PdPeak) < 0.05 ? "holds"
                                                                                 : "does not hold",
         pdr.metrics ? fmt::format("phase margin {} deg: a lightly damped loop",
                                   num(f_pd.report.margins.phase_margin_deg))
                     : ""});
    // Internal consistency of the 75 % / 60 % statement with the paper's own Fig. 6 numbers.
    const double own_amp =
        100.0 * (1.0 - (paper::kFig6FopdPeak - 1.0) / (paper::kFig6PdPeak - 1.0));
    const double own_settle = 100.0 * (1.0 - paper::kFig6FopdSettle / paper::kFig6PdSettle);
    std::string computed = fmt::format(
        "from the paper's own Fig. 6 numbers, FO-PD vs PD: overshoot change {} %, settling change "
        "{} % "
        "(negative = FO-PD worse)",
        num(own_amp, 3), num(own_settle, 3));
    if (fo.metrics && pdr.metrics) {
      computed += fmt::format("; computed: overshoot {} % vs {} %, settling {} s vs {} s",
                              num(fo.metrics->overshoot_pct), num(pdr.metrics->overshoot_pct),
                              num(fo.metrics->settling_time_2pct_s),
                              num(pdr.metrics->settling_time_2pct_s));
    } else {
      computed += "; computed: the FO-PD loop is unstable";
    }
    // Holds if the computed responses show (at least) the claimed reductions, less 5 points.
    bool reductions_hold = false;
    if (fo.metrics && pdr.metrics && pdr.metrics->overshoot_pct > 0 &&
        fo.metrics->settling_time_2pct_s && pdr.metrics->settling_time_2pct_s &&
        *pdr.metrics->settling_time_2pct_s > 0) {
      const double amp = 100.0 * (1.0 - fo.metrics->overshoot_pct / pdr.metrics->overshoot_pct);
      const double settle =
          100.0 * (1.0 - *fo.metrics->settling_time_2pct_s / *pdr.metrics->settling_time_2pct_s);
      reductions_hold = amp >= paper::kClaimAmplitudeReductionPct - 5.0 &&
                        settle >= paper::kClaimSettleReductionPct - 5.0;
    }
    claims.push_back(
        {"F6c",
         fmt::format(
             "FO-PD reduces the maximum amplitude by {} % and the settling time by {} % vs PD",
             paper::kClaimAmplitudeReductionPct, paper::kClaimSettleReductionPct),
         computed, reductions_hold ? "holds" : "does not hold",
         "the paper's own Fig. 6 numbers say the PD has the smaller peak and the "
         "shorter settling; with eq. 1 the FO-PD of eq. 21 is unstable"});
    const auto& shaped = fig7[1].run;
    claims.push_back(
        {"F7",
         fmt::format("Fig. 7: ZVD + FO-PD lowers the peak from {} to {} ({} % less overshoot)",
                     paper::kFig7FopdPeak, paper::kFig7ShapedPeak, paper::kClaimShapedReductionPct),
         shaped.metrics
             ? fmt::format("peak {} with ZVD vs {} without", num(shaped.metrics->peak),
                           num(fo.metrics ? fo.metrics->peak : std::nan("")))
             : "still unstable with the ZVD (a feedforward filter cannot move closed-loop poles)",
         !shaped.metrics || !fo.metrics
             ? "cannot be reproduced"
             : (std::fabs(shaped.metrics->peak - paper::kFig7ShapedPeak) < 0.05 &&
                        shaped.metrics->overshoot_pct <=
                            (1.0 - paper::kClaimShapedReductionPct / 100.0) *
                                fo.metrics->overshoot_pct
                    ? "holds"
                    : "does not hold"),
         fmt::format("also, Fig. 6 gives the unshaped FO-PD peak as {} and Fig. 7 as {}",
                     paper::kFig6FopdPeak, paper::kFig7FopdPeak)});
    if (fig7pd.size() > 1 && fig7pd[0].run.metrics && fig7pd[1].run.metrics) {
      const double o0 = fig7pd[0].run.metrics->overshoot_pct;
      const double o1 = fig7pd[1].run.metrics->overshoot_pct;
      claims.push_back({"F7pd", "(not claimed) the paper's ZVD on the PD loop it was designed for",
                        fmt::format("overshoot {} % → {} %, settling (2 %) {} s → {} s", num(o0),
                                    num(o1), num(settle2(fig7pd[0])), num(settle2(fig7pd[1]))),
                        "—", "shows what the paper's ZVD does where its design mode actually is"});
    }
  }
}

}  // namespace bolter::analyze::paper_report
