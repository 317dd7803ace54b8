#pragma once
// The subcommands of bolter-analyze. Each returns the one JSON object it prints and the exit
// code; bad input throws SpecError (exit 2), other failures std::exception (exit 1).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "deployed.hpp"

namespace bolter::analyze {

struct CommandResult {
  nlohmann::json json;
  int exit_code = 0;
};

// Every analysis of one joint takes either command-line specs (--plant, --controller, ...) or a
// joint of a parameter file (`joint`: --params FILE --joint N), not both.
inline constexpr const char* kDefaultPlant = "paper";

struct StepOptions {
  JointSelection joint;
  std::optional<std::string> plant;  // default kDefaultPlant
  std::optional<std::string> controller;
  std::optional<std::string> shaper;
  std::optional<std::string> ts;         // sample time, s (string: parsed and checked by us)
  std::optional<std::string> duration;   // s
  std::optional<std::string> amplitude;  // step size, m
  std::optional<std::string> csv;
  std::optional<std::string> plot;
  // Ramp tracking with the reference feed-forward against without (tracking.hpp): velocity
  // (1/Kv), with acceleration also 2 zh/(wh Kv); sampled loop only.
  bool feedforward = false;
  bool feedforward_acceleration = false;
  std::optional<std::string> ramp_velocity;  // m/s, default 0.25
};
CommandResult run_step(const StepOptions& opt);

struct StabilityOptions {
  JointSelection joint;
  std::optional<std::string> plant;
  std::optional<std::string> controller;
};
CommandResult run_stability(const StabilityOptions& opt);

struct TuneOptions {
  JointSelection joint;
  std::optional<std::string> plant;
  std::string wcg;
  std::string pm;
  std::optional<std::string> mu_max;
  bool integer_pd = false;  // tune an integer PD to the same spec instead of an FO-PD
};
CommandResult run_tune(const TuneOptions& opt);

struct ShaperOptions {
  JointSelection joint;
  std::optional<std::string> type;  // default zvd
  std::optional<std::string> w;
  std::optional<std::string> zeta;
  std::optional<std::string> tolerance;
  std::optional<std::string> sensitivity_png;
};
CommandResult run_shaper(const ShaperOptions& opt);

struct PaperOptions {
  std::string out_dir = "paper-report";
  std::optional<std::string> wcg;  // override the tuning spec used in part (b)
  std::optional<std::string> pm;
};
CommandResult run_paper(const PaperOptions& opt);

}  // namespace bolter::analyze
