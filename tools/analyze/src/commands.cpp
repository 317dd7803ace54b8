#include "commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/config/schema.hpp"
#include "bolter/shaping/shaper.hpp"
#include "csv.hpp"
#include "discrete_options.hpp"
#include "evaluate.hpp"
#include "gnuplot.hpp"
#include "specs.hpp"
#include "tracking.hpp"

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

// With --params/--joint the joint's file says what these options would.
void refuse_with_joint(const std::optional<std::string>& given, std::string_view option) {
  if (given)
    throw SpecError(
        fmt::format("{} cannot be given with --params/--joint: the joint's parameter "
                    "file sets it",
                    option));
}

std::string required(const std::optional<std::string>& v, std::string_view option,
                     std::string_view what) {
  if (!v)
    throw SpecError(fmt::format("{} {} is required (or --params FILE --joint N)", option, what));
  return *v;
}

// The plant of an analysis: the joint's design plant, or --plant (default paper).
PlantSpec plant_of(const std::optional<DeployedJoint>& joint,
                   const std::optional<std::string>& plant_option) {
  if (joint) {
    refuse_with_joint(plant_option, "--plant");
    return {joint->setup.design_plant, joint->label};
  }
  return parse_plant_spec(plant_option.value_or(kDefaultPlant));
}

void describe(nlohmann::json& out, const DeployedJoint& joint) {
  out["joint"] = joint.label;
  out["model"] = joint.model;
  out["gains_source"] = joint.setup.gains_source;
  out["shaper_source"] = joint.setup.shaper_source;
}

}  // namespace

CommandResult run_step(const StepOptions& opt) {
  StepRequest req;
  const auto joint = deployed_joint(opt.joint, services::WithShaper::kYes);
  const auto plant = plant_of(joint, opt.plant);
  req.plant = plant.plant;
  if (joint) {
    // As the controller runs it: sampled at the joint's period with its own realisation.
    refuse_with_joint(opt.controller, "--controller");
    refuse_with_joint(opt.shaper, "--shaper");
    refuse_with_joint(opt.ts, "--ts");
    req.controller = controller_spec_of(*joint);
    req.deployed_controller = joint->setup.controller;
    req.designed_shaper = joint->setup.shaper;
    req.ts_s = joint->setup.ts_s;
  } else {
    req.controller = parse_controller_spec(required(opt.controller, "--controller", "SPEC"));
    if (opt.shaper) req.shaper = parse_shaper_spec(*opt.shaper);
    if (opt.ts) req.ts_s = parse_finite_double(*opt.ts, "--ts");
  }
  if (opt.duration) req.duration_s = parse_finite_double(*opt.duration, "--duration");
  req.amplitude = option_number(opt.amplitude, "--amplitude", 1.0);
  if (req.ts_s && !(*req.ts_s > 0.0)) throw SpecError("--ts must be > 0 s");
  if (req.duration_s && !(*req.duration_s > 0.0)) throw SpecError("--duration must be > 0 s");

  const StepRun run = as_bad_input([&] { return run_step_request(req); });
  CommandResult result;
  result.json = step_json(run);
  result.json["plant"] = plant.name;
  result.json["controller"] = req.controller.text;
  if (joint) describe(result.json, *joint);
  if (opt.feedforward || opt.feedforward_acceleration || opt.ramp_velocity) {
    if (!run.sampled)
      throw SpecError(
          "--feedforward needs the sampled loop: give --ts (or --params FILE --joint N)");
    TrackingRequest t;
    t.plant = req.plant;
    t.controller = req.deployed_controller ? *req.deployed_controller
                                           : to_controller_params(req.controller, run.ts_s);
    t.shaper = run.shaper;
    t.velocity_m_s = option_number(opt.ramp_velocity, "--ramp-velocity", 0.25);
    // The joint's own feed-forward when its file has one; else the inverse of the plant's eq. 1
    // with the schema's default ramp (50 ms).
    const bool own = joint && joint->setup.feedforward.enabled();
    const double ramp_s =
        own ? static_cast<double>(joint->setup.feedforward.ramp_ticks) * run.ts_s : 0.05;
    if (own && !opt.feedforward_acceleration)
      t.feedforward = joint->setup.feedforward;
    else
      t.feedforward = controller::FeedForwardParams::for_plant(
          req.plant.velocity_gain, req.plant.omega_h, req.plant.zeta_h,
          opt.feedforward_acceleration ? controller::FeedForwardMode::kAcceleration
                                       : controller::FeedForwardMode::kVelocity,
          ramp_s, run.ts_s);
    t.duration_s = run.duration_s + static_cast<double>(t.feedforward.ramp_ticks) * run.ts_s;
    const auto tr = as_bad_input([&] { return run_tracking(t); });
    result.json["tracking"] = tracking_json(t, tr);
  }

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
  const auto joint = deployed_joint(opt.joint, services::WithShaper::kNo);
  const auto plant = plant_of(joint, opt.plant);
  if (joint) refuse_with_joint(opt.controller, "--controller");
  const auto ctrl = joint ? controller_spec_of(*joint)
                          : parse_controller_spec(required(opt.controller, "--controller", "SPEC"));
  const auto report =
      as_bad_input([&] { return analysis::analyze_stability(plant.plant, ctrl.gains); });
  CommandResult result;
  result.json = stability_json(report, plant.plant, ctrl.gains);
  result.json["plant"] = plant.name;
  // controller/feed_forward.hpp: F acts on the reference, 1 + C P = 0 does not contain it.
  result.json["feedforward"] =
      "a reference feed-forward is outside the loop: it does not change these roots or margins";
  if (joint) describe(result.json, *joint);
  return result;
}

CommandResult run_tune(const TuneOptions& opt) {
  // On the joint's design plant: what its file's `tuning:` would give for this spec.
  const auto joint = deployed_joint(opt.joint, services::WithShaper::kNo);
  const auto plant = plant_of(joint, opt.plant);
  const double wcg = parse_finite_double(opt.wcg, "--wcg");
  const double pm = parse_finite_double(opt.pm, "--pm");
  check_param("controller.tuning.wcg_rad_s", wcg, "--wcg");
  check_param("controller.tuning.phase_margin_deg", pm, "--pm");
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
  if (joint) describe(result.json, *joint);
  result.exit_code = r.feasible ? 0 : 1;
  return result;
}

namespace {

// The joint's own shaper (as its file designs it), or one designed from --type/--w/--zeta.
shaping::Shaper shaper_of(const ShaperOptions& opt, const std::optional<DeployedJoint>& joint) {
  if (joint) {
    for (const auto& [given, name] : {std::pair{opt.type, "--type"},
                                      {opt.w, "--w"},
                                      {opt.zeta, "--zeta"},
                                      {opt.tolerance, "--v"}})
      refuse_with_joint(given, name);
    if (!joint->setup.shaper)
      throw SpecError(fmt::format("{} has no shaper (shaper: none)", joint->label));
    return *joint->setup.shaper;
  }
  const auto type = parse_shaper_type(opt.type.value_or("zvd"));
  const double w = parse_finite_double(required(opt.w, "--w", "RAD_S"), "--w");
  const double zeta = parse_finite_double(required(opt.zeta, "--zeta", "Z"), "--zeta");
  const double tol =
      option_number(opt.tolerance, "--v", config::param("shaper.tolerance").default_value);
  check_param("shaper.design.omega_rad_s", w, "--w");
  check_param("shaper.design.zeta", zeta, "--zeta");
  check_param("shaper.tolerance", tol, "--v");
  return as_bad_input([&] { return shaping::design_shaper(type, w, zeta, tol); });
}

}  // namespace

CommandResult run_shaper(const ShaperOptions& opt) {
  const auto joint = deployed_joint(opt.joint, services::WithShaper::kYes);
  const auto shaper = shaper_of(opt, joint);
  const auto type = shaper.type;
  const double w = shaper.omega_rad_s;
  const double zeta = shaper.zeta;
  CommandResult result;
  result.json = shaper_json(shaper);
  if (joint) describe(result.json, *joint);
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
