#pragma once
// The computations behind the subcommands and the paper report, on parsed specs. Each one calls
// the libraries (common/analysis, common/shaping, common/metrics, common/simulation) and turns
// the result into plain data or JSON; no printing here.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/controller/controller_params.hpp"
#include "bolter/metrics/step_metrics.hpp"
#include "bolter/shaping/shaper.hpp"
#include "specs.hpp"

namespace bolter::analyze {

// The shaper a ShaperSpec stands for on this loop ("auto" designs on the dominant mode).
shaping::Shaper resolve_shaper(const ShaperSpec& spec, const plant::LinearPlant& plant,
                               const controller::ControllerGains& gains);

struct StepRequest {
  plant::LinearPlant plant;
  ControllerSpec controller;
  std::optional<ShaperSpec> shaper;
  // A joint of a parameter file: the controller as the service runs it (discrete realisation,
  // limits; used by the sampled loop instead of `controller`'s) and the shaper it designed.
  std::optional<controller::ControllerParams> deployed_controller;
  std::optional<shaping::Shaper> designed_shaper;
  std::optional<double> ts_s;        // set: sampled loop (common/simulation); else continuous
  std::optional<double> duration_s;  // empty: chosen from the closed-loop roots
  double amplitude = 1.0;            // step size of the setpoint, m
};

struct StepRun {
  bool sampled = false;
  bool stable = false;  // from the exact characteristic function (argument principle)
  double duration_s = 0.0;
  double ts_s = 0.0;  // sample time (sampled) or output spacing (continuous)
  std::vector<double> time_s;
  std::vector<double> setpoint;   // r(t)
  std::vector<double> reference;  // shaped reference (= setpoint without a shaper)
  std::vector<double> output;     // y(t), m
  std::vector<double> command;    // u(t) (sampled loop only)
  std::optional<shaping::Shaper> shaper;
  std::optional<metrics::StepMetrics> metrics;  // empty when unstable or not computable
  std::string metrics_note;
};

// Throws SpecError for bad numbers (ts, duration), std::exception for failures.
StepRun run_step_request(const StepRequest& request);

// Keys of the step subcommand (metrics null when unstable).
nlohmann::json step_json(const StepRun& run);

// A stability report as the stability subcommand prints it.
nlohmann::json stability_json(const analysis::StabilityReport& report,
                              const plant::LinearPlant& plant,
                              const controller::ControllerGains& gains);

// "fopd:kp=...,kd=...,mu=..." with every digit needed to read the same doubles back.
std::string controller_spec_string(const controller::ControllerGains& gains);

nlohmann::json tuning_json(const analysis::TuningResult& result);
nlohmann::json shaper_json(const shaping::Shaper& shaper);

// d arg L / d ln w at w (dimensionless flatness figure; 0 = flat), rad per decade / ln 10.
double phase_slope_per_log(const plant::LinearPlant& plant,
                           const controller::ControllerGains& gains, double omega_rad_s);

}  // namespace bolter::analyze
