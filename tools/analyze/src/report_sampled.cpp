// Section 4 of the paper report: the tuned loops sampled as the services run them.
#include <algorithm>
#include <cmath>

#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

void sampled_section(Report& rep, const Tuned& t) {
  auto& plots = rep.plots;
  auto& md = rep.md;
  const auto& dir = rep.dir;
  const LinearPlant& plant = rep.plant;
  const auto& tuned_fo = t.fo;
  const auto& tuned_pd = t.pd;
  const auto& fo_r = t.fo_r;
  const auto& pd_r = t.pd_r;
  // ---------------------------------------------------------------- 4. Sampled loop
  {
    constexpr double kTs = 1e-3;  // the services' default control rate, 1 kHz
    md << "## 4. The same tuned loops sampled as the services run them (Ts = 1 ms)\n\n"
       << "common/simulation's lockstep loop (SampledShaper, then the discrete controller of "
          "common/controller with its default fractional approximation, then the exact ZOH "
          "plant); the deviation is from the exact continuous response above.\n\n"
       << "| loop | max \\|y_sampled − y_continuous\\| | overshoot (%) | settling 2 % (s) |\n"
          "|---|---|---|---|\n";
    std::vector<Response> sampled_plots;
    for (const auto* g : {&tuned_fo.gains, &tuned_pd.gains}) {
      StepRequest req;
      req.plant = plant;
      req.controller.gains = *g;
      req.controller.text = controller_spec_string(*g);
      req.ts_s = kTs;
      req.duration_s = fo_r.run.duration_s;
      const StepRun srun = run_step_request(req);
      const auto yc = analysis::closed_loop_step_at(plant, *g, srun.time_s);
      double worst = 0.0;
      for (std::size_t i = 0; i < yc.size(); ++i)
        worst = std::max(worst, std::fabs(srun.output[i] - yc[i]));
      const std::string name = g->type == ControllerType::kFoPd ? "tuned FO-PD" : "tuned PD";
      md << fmt::format("| {} | {:.3e} | {} | {} |\n", name, worst,
                        srun.metrics ? num(srun.metrics->overshoot_pct) : "—",
                        srun.metrics ? num(srun.metrics->settling_time_2pct_s) : "—");
      sampled_plots.push_back({name + ", sampled 1 kHz", srun});
    }
    sampled_plots.push_back({"tuned FO-PD, continuous", fo_r.run});
    sampled_plots.push_back({"tuned PD, continuous", pd_r.run});
    plots.push_back(plot_steps(dir, "sampled_vs_continuous.png",
                               "Sampled loop (Ts = 1 ms) against the exact continuous response",
                               sampled_plots));
    md << "\n![sampled vs continuous](sampled_vs_continuous.png)\n\n";
  }
}

}  // namespace bolter::analyze::paper_report
