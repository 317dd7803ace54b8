#include "commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/shaping/shaper.hpp"
#include "csv.hpp"
#include "evaluate.hpp"
#include "gnuplot.hpp"
#include "specs.hpp"

namespace bolter::analyze {
namespace {

using nlohmann::json;

double option_number(const std::optional<std::string>& v, std::string_view name, double fallback) {
  return v ? parse_finite_double(*v, name) : fallback;
}

// Library argument checks (std::invalid_argument) are bad input too: report them as such.
template <typename Fn>
auto as_bad_input(Fn fn) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw SpecError(e.what());
  }
}

}  // namespace

CommandResult run_step(const StepOptions& opt) {
  StepRequest req;
  const auto plant = parse_plant_spec(opt.plant);
  req.plant = plant.plant;
  req.controller = parse_controller_spec(opt.controller);
  if (opt.shaper) req.shaper = parse_shaper_spec(*opt.shaper);
  if (opt.ts) req.ts_s = parse_finite_double(*opt.ts, "--ts");
  if (opt.duration) req.duration_s = parse_finite_double(*opt.duration, "--duration");
  req.amplitude = option_number(opt.amplitude, "--amplitude", 1.0);
  if (req.ts_s && !(*req.ts_s > 0.0)) throw SpecError("--ts must be > 0 s");
  if (req.duration_s && !(*req.duration_s > 0.0)) throw SpecError("--duration must be > 0 s");

  const StepRun run = as_bad_input([&] { return run_step_request(req); });
  CommandResult result;
  result.json = step_json(run);
  result.json["plant"] = plant.name;
  result.json["controller"] = req.controller.text;

  if (opt.csv) {
    std::vector<Column> cols = {{"t_s", run.time_s},
                                {"setpoint_m", run.setpoint},
                                {"reference_m", run.reference},
                                {"position_m", run.output}};
    if (run.sampled) cols.push_back({"command", run.command});
    write_csv(*opt.csv, cols);
    result.json["csv"] = *opt.csv;
  }
  if (opt.plot) {
    Plot p;
    p.title = fmt::format(
        "Step response ({}), plant {}, {}{}",
        run.sampled ? fmt::format("sampled, Ts = {} s", run.ts_s) : "continuous", plant.name,
        req.controller.text,
        run.shaper ? ", shaper " + std::string(shaping::to_string(run.shaper->type)) : "");
    p.xlabel = "time t (s)";
    p.ylabel = "position x_p (m)";
    p.series.push_back({"position y(t)", run.time_s, run.output, "lines", "linewidth 2"});
    if (run.shaper)
      p.series.push_back({"shaped reference", run.time_s, run.reference, "steps", "dashtype 2"});
    p.series.push_back({"setpoint r(t)", run.time_s, run.setpoint, "lines", "dashtype 3"});
    render_png(p, *opt.plot);
    result.json["plot"] = *opt.plot;
  }
  return result;
}

CommandResult run_stability(const StabilityOptions& opt) {
  const auto plant = parse_plant_spec(opt.plant);
  const auto ctrl = parse_controller_spec(opt.controller);
  const auto report =
      as_bad_input([&] { return analysis::analyze_stability(plant.plant, ctrl.gains); });
  CommandResult result;
  result.json = stability_json(report, plant.plant, ctrl.gains);
  result.json["plant"] = plant.name;
  return result;
}

CommandResult run_tune(const TuneOptions& opt) {
  const auto plant = parse_plant_spec(opt.plant);
  const double wcg = parse_finite_double(opt.wcg, "--wcg");
  const double pm = parse_finite_double(opt.pm, "--pm");
  if (!(wcg > 0.0)) throw SpecError(fmt::format("--wcg must be > 0 rad/s, got {}", wcg));
  if (!(pm > 0.0 && pm < 180.0))
    throw SpecError(fmt::format("--pm must be in (0, 180) deg, got {}", pm));
  analysis::TuningResult r;
  if (opt.integer_pd) {
    if (opt.mu_max) throw SpecError("--mu-max applies to the FO-PD tuning, not --pd");
    r = as_bad_input([&] { return analysis::tune_pd(plant.plant, wcg, pm); });
  } else {
    analysis::FopdTuningOptions o;
    o.mu_max = option_number(opt.mu_max, "--mu-max", 2.0);
    if (!(o.mu_max > o.mu_min && o.mu_max <= 2.0)) {
      throw SpecError(fmt::format("--mu-max must be in ({}, 2], got {}", o.mu_min, o.mu_max));
    }
    r = as_bad_input([&] { return analysis::tune_fopd(plant.plant, wcg, pm, o); });
  }
  CommandResult result;
  result.json = tuning_json(r);
  result.json["plant"] = plant.name;
  result.json["spec"] = {{"wcg_rad_s", wcg}, {"pm_deg", pm}};
  result.exit_code = r.feasible ? 0 : 1;
  return result;
}

CommandResult run_shaper(const ShaperOptions& opt) {
  const auto type = parse_shaper_type(opt.type);
  const double w = parse_finite_double(opt.w, "--w");
  const double zeta = parse_finite_double(opt.zeta, "--zeta");
  const double tol = option_number(opt.tolerance, "--v", shaping::kDefaultEiTolerance);
  if (!(w > 0.0)) throw SpecError(fmt::format("--w must be > 0 rad/s, got {}", w));
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw SpecError(fmt::format("--zeta must be in [0, 1), got {}", zeta));
  if (!(tol > 0.0 && tol < 0.3))
    throw SpecError(fmt::format("--v must be in (0, 0.3), got {}", tol));
  const auto shaper = as_bad_input([&] { return shaping::design_shaper(type, w, zeta, tol); });
  CommandResult result;
  result.json = shaper_json(shaper);
  if (opt.sensitivity_png) {
    constexpr double kLo = 0.05;  // sensitivity_curve needs ratio_lo > 0
    constexpr double kHi = 2.0;
    constexpr std::size_t kPoints = 801;
    const auto curve = shaping::sensitivity_curve(shaper, kLo, kHi, kPoints);
    Plot p;
    p.title = fmt::format("Residual vibration of {} designed for w = {} rad/s, zeta = {}",
                          shaping::to_string(type), w, zeta);
    p.xlabel = "frequency ratio w_actual / w_design (-)";
    p.ylabel = "residual vibration V (fraction of unshaped)";
    PlotSeries s{std::string(shaping::to_string(type)), {}, {}, "lines", "linewidth 2"};
    for (const auto& pt : curve) {
      s.x.push_back(pt.frequency_ratio);
      s.y.push_back(pt.residual);
    }
    p.series.push_back(s);
    p.hlines = {0.05};
    render_png(p, *opt.sensitivity_png);
    result.json["sensitivity_plot"] = *opt.sensitivity_png;
  }
  return result;
}

}  // namespace bolter::analyze
