// bolter-launch DEPLOYMENT.yaml [--scenario FILE] [--plot OUT.png] ...
//
// Starts every process of a deployment inside one private network namespace, waits until each
// printed READY, runs the scenario's timed goals, supervises, stops everything (SIGTERM, then
// SIGKILL after the timeout), and prints per-joint metrics from the plant emulator's recording.
// Exit status: 0 all well; 130 interrupted (Ctrl-C) and stopped cleanly; 1 the run failed (a
// process crashed or was killed, READY timed out, a goal was rejected unexpectedly or not answered,
// files left in /dev/shm); 2 bad usage or a malformed deployment/scenario/missing binary (nothing
// is started).
#include <bolter/log/log.hpp>
#include <bolter/transport/cli.hpp>
#include <csignal>
#include <iostream>
#include <string>
#include <string_view>

#include "isolation.hpp"
#include "launch.hpp"
#include "options.hpp"

namespace lc = bolter::launch_cli;

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "attach") return lc::attach_main(argc, argv);
  CLI::App app{
      "bolter-launch: run a bolter deployment on this host in a private network namespace"};
  bolter::log::Program log_program{"bolter-launch"};
  bolter::log::add_options(app, log_program);
  lc::Options opt;
  std::string deployment;
  lc::add_options(app, opt, deployment);
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  opt.deployment = deployment;
  if (!lc::check_option_combinations(opt)) return 2;

  auto prepared = lc::prepare(opt);
  if (!prepared) return 2;
  auto& dep = prepared->dep;
  auto& scenario = prepared->scenario;
  if (opt.check_only) {
    std::cout << "bolter-launch: " << opt.deployment.string() << ": "
              << (opt.host.empty() ? "" : "host " + opt.host + ": ") << dep.processes.size()
              << " processes, all binaries found" << (scenario ? ", scenario valid" : "")
              << std::endl;
    return 0;
  }

  if (auto rc = lc::enter_namespace(opt, argc, argv)) return *rc;

  std::signal(SIGINT, lc::on_signal);
  std::signal(SIGTERM, lc::on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  if (!lc::make_run_dirs(opt, dep)) return 2;
  lc::Launch launch(opt, std::move(dep), std::move(scenario), prepared->ts, prepared->has_plant);
  launch.set_plans(std::move(prepared->plans));
  return launch.run();
}
