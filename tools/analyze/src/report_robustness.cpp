// Section 3 of the paper report: the tuned loops under a ±30 % plant gain change.
#include <algorithm>
#include <cmath>

#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

void robustness_section(Report& rep, Tuned& t) {
  auto& claims = rep.claims;
  auto& plots = rep.plots;
  auto& md = rep.md;
  const auto& dir = rep.dir;
  const LinearPlant& plant = rep.plant;
  const auto& tuned_fo = t.fo;
  const auto& tuned_pd = t.pd;
  const double tb = t.tb;
  // ---------------------------------------------------------------- 3. Robustness
  md << "## 3. Robustness: overshoot under a ±30 % plant gain change\n\n"
     << "The same tuned controllers on K_v × 0.7, 1.0, 1.3 (continuous, exact).\n\n"
     << "| K_v scale | FO-PD stable | FO-PD PM (deg) | FO-PD overshoot (%) | FO-PD settling 2 % "
        "(s) | PD stable | PD PM (deg) | PD overshoot (%) | PD settling 2 % (s) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<Response> rob;
  std::vector<double> fo_os;
  std::vector<double> pd_os;
  json robust = json::array();
  for (const double k : kGainScales) {
    LinearPlant pk = plant;
    pk.velocity_gain *= k;
    const auto sf = analysis::analyze_stability(pk, tuned_fo.gains);
    const auto sp = analysis::analyze_stability(pk, tuned_pd.gains);
    auto rf = step(fmt::format("FO-PD, Kv x {}", k), pk, tuned_fo.gains, std::nullopt, tb);
    auto rp = step(fmt::format("PD, Kv x {}", k), pk, tuned_pd.gains, std::nullopt, tb);
    fo_os.push_back(overshoot_or_nan(rf));
    pd_os.push_back(overshoot_or_nan(rp));
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k,
                      sf.stable ? "yes" : "no", num(sf.margins.phase_margin_deg), num(fo_os.back()),
                      num(settle2(rf)), sp.stable ? "yes" : "no", num(sp.margins.phase_margin_deg),
                      num(pd_os.back()), num(settle2(rp)));
    robust.push_back({{"gain_scale", k},
                      {"fopd_overshoot_pct", fo_os.back()},
                      {"pd_overshoot_pct", pd_os.back()}});
    rob.push_back(std::move(rf));
    rob.push_back(std::move(rp));
  }
  // Overshoot against gain scale, finer sweep, for the plot.
  Plot po;
  po.title = "Overshoot against plant gain change (tuned FO-PD vs tuned PD)";
  po.xlabel = "plant gain K_v / nominal (-)";
  po.ylabel = "overshoot (%)";
  PlotSeries sfo{"tuned FO-PD", {}, {}, "linespoints", "linewidth 2"};
  PlotSeries spd{"tuned PD", {}, {}, "linespoints", "linewidth 2 dashtype 2"};
  for (int i = 0; i <= 16; ++i) {  // K_v x 0.6 .. 1.4
    const double k = 0.6 + 0.05 * i;
    LinearPlant pk = plant;
    pk.velocity_gain *= k;
    sfo.x.push_back(k);
    spd.x.push_back(k);
    sfo.y.push_back(overshoot_or_nan(step("", pk, tuned_fo.gains, std::nullopt, tb)));
    spd.y.push_back(overshoot_or_nan(step("", pk, tuned_pd.gains, std::nullopt, tb)));
  }
  po.series = {sfo, spd};
  render_png(po, (dir / "robust_overshoot.png").string());
  plots.push_back("robust_overshoot.png");
  plots.push_back(plot_steps(dir, "robust_steps.png", "Step responses at Kv x 0.7, 1.0, 1.3", rob));
  md << "\n![overshoot vs gain](robust_overshoot.png)\n\n![steps at three "
        "gains](robust_steps.png)\n\n";
  const auto spread = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
  };
  const double sfo_spread = spread(fo_os);
  const double spd_spread = spread(pd_os);
  const bool finite =
      std::all_of(fo_os.begin(), fo_os.end(), [](double v) { return std::isfinite(v); }) &&
      std::all_of(pd_os.begin(), pd_os.end(), [](double v) { return std::isfinite(v); });
  claims.push_back(
      {"R",
       "with the flat phase, the overshoot stays (nearly) unchanged when the plant gain changes",
       fmt::format("overshoot over K_v × 0.7…1.3: FO-PD {}–{} % (spread {} points), PD {}–{} % "
                   "(spread {} points)",
                   num(*std::min_element(fo_os.begin(), fo_os.end())),
                   num(*std::max_element(fo_os.begin(), fo_os.end())), num(sfo_spread, 3),
                   num(*std::min_element(pd_os.begin(), pd_os.end())),
                   num(*std::max_element(pd_os.begin(), pd_os.end())), num(spd_spread, 3)),
       !finite ? "cannot be reproduced"
               : (sfo_spread < 0.5 * spd_spread ? "holds" : "does not hold"),
       "verdict 'holds' needs the FO-PD's overshoot spread to be under half the PD's"});
  t.tuning["robustness"] = robust;
}

}  // namespace bolter::analyze::paper_report
