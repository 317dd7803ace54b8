// bolter-analyze: offline analysis of the joint position loop (see tools/analyze/README.md).
// With --json every subcommand prints exactly one JSON object on stdout; all logging and error
// messages go to stderr.
#include <CLI/CLI.hpp>
#include <bolter/log/log.hpp>
#include <bolter/recorder/bag.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "identify_cmd.hpp"
#include "load_tables.hpp"
#include "specs.hpp"

namespace {

using bolter::analyze::CommandResult;
using nlohmann::json;

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

// Human-readable form of a result: one "key: value" line per top-level key.
void print_text(const json& j) {
  for (const auto& [key, value] : j.items()) {
    std::cout << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump())
              << "\n";
  }
}

void emit(const json& j, bool as_json) {
  if (as_json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_text(j);
  }
  std::cout.flush();
}

int fail(const std::string& message, bool as_json, int code) {
  spdlog::error("{}", message);
  if (as_json) emit(json{{"error", message}}, true);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  bolter::log::init({"bolter-analyze"});  // until --log-level is parsed
  // --json is known before parsing so that even a command-line error comes out as JSON.
  bool as_json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--json") as_json = true;
  }

  CLI::App app{
      "bolter-analyze: stability, tuning, step responses and input shapers for the "
      "bolter joint position loop"};
  bolter::log::Program log_program{"bolter-analyze"};
  bolter::log::add_options(app, log_program);
  app.require_subcommand(1);
  bool json_flag = false;
  app.add_flag("--json", json_flag, "print one JSON object (also accepted after the subcommand)");

  // --params FILE --joint N: analyse a joint as deployed (its file's plant, gains, realisation,
  // sample time and shaper) instead of the specs.
  auto add_joint = [](CLI::App* cmd, bolter::analyze::JointSelection& sel) {
    cmd->add_option("--params", sel.params, "a parameter file: analyse one of its joints");
    cmd->add_option("--joint", sel.joint, "with --params: the joint, id 1..6 or name");
  };
  constexpr const char* kPlantHelp = "paper | table1 | FILE.yaml (default paper)";

  bolter::analyze::StepOptions step;
  auto* step_cmd = app.add_subcommand("step", "step response (continuous, or sampled with --ts)");
  add_joint(step_cmd, step.joint);
  step_cmd->add_option("--plant", step.plant, kPlantHelp);
  step_cmd->add_option("--controller", step.controller, "e.g. fopd:kp=32,kd=0.189,mu=0.308");
  step_cmd->add_option("--shaper", step.shaper, "e.g. zvd:w=345.8105,zeta=0.0176 or auto:zvd");
  step_cmd->add_option("--ts", step.ts, "sample time in s: simulate the sampled loop");
  step_cmd->add_option("--duration", step.duration, "simulated time in s (default: automatic)");
  step_cmd->add_option("--amplitude", step.amplitude, "step size in m (default 1)");
  step_cmd->add_option("--csv", step.csv, "write the time series to this CSV file");
  step_cmd->add_option("--plot", step.plot, "draw the response to this PNG file");
  step_cmd->add_flag("--feedforward", step.feedforward,
                     "also track a ramp with the velocity feed-forward 1/Kv against without "
                     "(sampled loop; a joint's own feed-forward when its file has one)");
  step_cmd->add_flag("--feedforward-acceleration", step.feedforward_acceleration,
                     "the same with the acceleration term 2 zeta_h / (omega_h Kv) as well");
  step_cmd->add_option("--ramp-velocity", step.ramp_velocity,
                       "ramp velocity of the tracking run in m/s (default 0.25)");
  step_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::StabilityOptions stab;
  auto* stab_cmd = app.add_subcommand("stability", "closed-loop stability, margins, crossovers");
  add_joint(stab_cmd, stab.joint);
  stab_cmd->add_option("--plant", stab.plant, kPlantHelp);
  stab_cmd->add_option("--controller", stab.controller, "controller spec");
  stab_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::TuneOptions tune;
  auto* tune_cmd =
      app.add_subcommand("tune", "flat-phase FO-PD tuning (section 3) for (wcg, phase margin)");
  add_joint(tune_cmd, tune.joint);
  tune_cmd->add_option("--plant", tune.plant, kPlantHelp);
  tune_cmd->add_option("--wcg", tune.wcg, "gain crossover frequency, rad/s")->required();
  tune_cmd->add_option("--pm", tune.pm, "phase margin, degrees")->required();
  tune_cmd->add_option("--mu-max", tune.mu_max, "largest allowed mu (default 2, exclusive)");
  tune_cmd->add_flag("--pd", tune.integer_pd, "tune an integer PD to the same spec instead");
  tune_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::ShaperOptions shaper;
  auto* shaper_cmd = app.add_subcommand("shaper", "design an input shaper");
  add_joint(shaper_cmd, shaper.joint);
  shaper_cmd->add_option("--type", shaper.type,
                         "zv | zvd | zvdd | ei | ei2 | ei3 | mzv (default zvd)");
  shaper_cmd->add_option("--w", shaper.w, "mode natural frequency, rad/s");
  shaper_cmd->add_option("--zeta", shaper.zeta, "mode damping ratio");
  shaper_cmd->add_option("--v", shaper.tolerance, "EI residual vibration tolerance (default 0.05)");
  shaper_cmd->add_option("--sensitivity", shaper.sensitivity_png,
                         "plot residual vibration vs frequency ratio to this PNG");
  shaper_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::PaperOptions paper;
  auto* paper_cmd =
      app.add_subcommand("paper", "write a report checking the paper's claims (Markdown + PNG)");
  paper_cmd->add_option("--out", paper.out_dir, "output directory")->capture_default_str();
  paper_cmd->add_option("--wcg", paper.wcg, "gain crossover of the tuned controllers, rad/s");
  paper_cmd->add_option("--pm", paper.pm, "phase margin of the tuned controllers, degrees");
  paper_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::BenchLoadOptions bench_load;
  auto* bench_load_cmd = app.add_subcommand(
      "bench-load",
      "run the load-robustness grid and write its tables (tools/bench/LOAD-RESULTS.md)");
  bench_load_cmd->add_option("--out", bench_load.out, "the Markdown file to write")->required();
  bench_load_cmd->add_option("--wcg", bench_load.wcg, "gain crossover of the tuned laws, rad/s");
  bench_load_cmd->add_option("--pm", bench_load.pm, "phase margin of the tuned laws, degrees");
  bench_load_cmd->add_flag("--json", json_flag, "print one JSON object");

  bolter::analyze::IdentifyOptions ident;
  auto* ident_cmd = app.add_subcommand(
      "identify", "estimate a joint's eq. 1 model (Kv, omega_h, zeta_h) from a recording");
  ident_cmd->add_option("bag", ident.bag, "the recording (.bag)")->required();
  ident_cmd->add_option("--joint", ident.joint, "joint id 1..6")->required();
  ident_cmd->add_option("--ts", ident.ts,
                        "sample time in s (default: the recorded parameter file)");
  ident_cmd->add_option("--retune", ident.retune,
                        "wcg=RAD_S,pm=DEG[,shaper=TYPE]: FO-PD and shaper on the estimate");
  ident_cmd->add_flag("--json", json_flag, "print one JSON object");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    if (as_json) return fail("help requested; run without --json to read it", true, 0);
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return fail(bolter::log::parse_error_message(app, e), as_json, kExitBadInput);
  }
  bolter::log::init(log_program);

  try {
    CommandResult result;
    if (*step_cmd) {
      result = bolter::analyze::run_step(step);
    } else if (*stab_cmd) {
      result = bolter::analyze::run_stability(stab);
    } else if (*tune_cmd) {
      result = bolter::analyze::run_tune(tune);
    } else if (*shaper_cmd) {
      result = bolter::analyze::run_shaper(shaper);
    } else if (*bench_load_cmd) {
      result = bolter::analyze::run_bench_load(bench_load);
    } else if (*ident_cmd) {
      result = bolter::analyze::run_identify(ident);
    } else {
      result = bolter::analyze::run_paper(paper);
    }
    if (result.exit_code != 0 && result.json.contains("reason")) {
      std::cerr << "bolter-analyze: " << result.json["reason"].get<std::string>() << "\n";
    }
    emit(result.json, as_json);
    return result.exit_code;
  } catch (const bolter::analyze::SpecError& e) {
    return fail(bolter::log::parse_error_message(app, e), as_json, kExitBadInput);
  } catch (const bolter::recorder::BagError& e) {
    return fail(e.what(), as_json, kExitBadInput);
  } catch (const std::exception& e) {
    return fail(e.what(), as_json, kExitFailure);
  }
}
