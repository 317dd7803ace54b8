// bolter-launch's command line: the options, their definitions for CLI11, the validation of
// the deployment and scenario before anything starts, and the run's directories.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bolter/bolting/plan.hpp"
#include "bolter/launcher/deployment.hpp"
#include "bolter/launcher/scenario.hpp"

namespace CLI {
class App;
}

namespace bolter::launch_cli {

struct Options {
  std::filesystem::path deployment;
  std::filesystem::path scenario;
  std::filesystem::path plot;
  std::filesystem::path run_dir;
  bool keep_run_dir = false;
  bool keep_going = false;  // a crash without a restart policy fails the run at its end
  std::vector<std::filesystem::path> bin_dirs;
  bool quiet = false;
  bool check_only = false;
  double duration_s = 0.0;
  double goal_timeout_s = 5.0;
  double stall_timeout_s = 15.0;  // above the emulator's 10 s wait for tick 0's commands
  std::string host;               // --host: start this host's share only
  std::filesystem::path pki;      // --pki: the PKI directory of a secured deployment
  std::string netns;              // --netns: a named namespace that other tools can join
  bool no_netns = false;          // --no-netns: the host's network, loopback DDS files forced
  std::filesystem::path runs_dir =
      "runs";                        // --runs-dir: where recordings go (one directory per run)
  bool no_record = false;            // --no-record: the deployment's recorder is not started
  std::filesystem::path record_dir;  // this run's recording directory ({record_dir}); empty: none
};

// Defines every option of the main command on `app`; the positional deployment file goes to
// `deployment` (a string: CLI11 checks it as text, Options keeps it as a path).
void add_options(CLI::App& app, Options& opt, std::string& deployment);

// Option combinations that cannot work, reported (logged) before anything is parsed; false when
// there is one.
bool check_option_combinations(const Options& opt);

// A validated run: the deployment (this host's share when --host), its scenario, the sample
// time of its parameter file, and whether any host runs a plant emulator.
struct Prepared {
  bolter::launcher::Deployment dep;
  std::optional<bolter::launcher::Scenario> scenario;
  // The scenario's plans by arm ("": a one-boom machine's), each read and IK-checked.
  std::map<std::string, bolter::bolting::Plan> plans;
  double ts = 0.001;
  bool has_plant = false;
};

// Reads and checks the deployment, the host, the PKI, the parameter file and the scenario, and
// resolves the binaries (filling opt.bin_dirs and making opt.pki absolute); nothing is started.
// An error is logged and gives nullopt (exit status 2).
std::optional<Prepared> prepare(Options& opt);

// Creates the run directory (a temporary one unless --run-dir) and, when a process records,
// the run's recording directory under --runs-dir. An error is logged and gives false.
bool make_run_dirs(Options& opt, const bolter::launcher::Deployment& dep);

}  // namespace bolter::launch_cli
