#include <fmt/format.h>
#include <unistd.h>

#include <bolter/app/paths.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "bolter/bag/bag_tools.hpp"
#include "cli_support.hpp"

namespace bolter::bag::cli {

namespace br = bolter::recorder;
namespace bb = bolter::bag;

int check(const br::Recording& bag, const CheckOptions& o) {
  const fs::path work = o.work_dir.empty() ? fs::temp_directory_path() /
                                                 fmt::format("bolter-bag-check-{}", ::getpid())
                                           : fs::path(o.work_dir);
  // Everything taken from the recording is validated here, before anything is written or run.
  bb::CheckInputs in;
  in.work = fs::absolute(work);
  in.params = o.params;
  in.deployment = o.deployment;
  if (const auto cfg = bolter::app::self().recorder_dds_config; fs::exists(cfg))
    in.recorder_dds_config = cfg;
  in.feeder = self_binary();
  const auto plan = bb::plan_check(bag, in);
  bb::CompareOptions copt;
  copt.tolerance = o.tolerance;
  copt.topics = plan.compare_topics;
  fs::remove_all(work / "run");
  fs::create_directories(work / "run");
  if (o.params.empty()) std::ofstream(plan.params_file) << plan.params_text;
  if (!plan.profile_file.empty()) std::ofstream(plan.profile_file) << plan.profile_text;
  if (!plan.geometry_file.empty()) std::ofstream(plan.geometry_file) << plan.geometry_text;
  std::ofstream(work / "scenario.txt") << plan.replay.scenario;
  std::ofstream(work / "deployment.yaml") << plan.deployment;
  std::cerr << fmt::format(
      "bolter-bag check: replaying {} goal(s) and {} parameter change(s) over {} ticks in {}\n",
      plan.replay.goals, plan.changes.size(), plan.replay.ticks, work.string());
  const auto launcher = o.launcher.empty()
                            ? sibling_binary("tools/launcher/bolter-launch", "bolter-launch")
                            : o.launcher;
  const std::string cmd = fmt::format("{} {} --scenario {} --run-dir {} --quiet 2>&1", launcher,
                                      (work / "deployment.yaml").string(),
                                      (work / "scenario.txt").string(), (work / "run").string());
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw br::BagError("cannot start " + launcher);
  std::string log;
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    log += line;
    if (o.progress && std::string_view(line).find("READY") == std::string_view::npos)
      std::cerr << "  " << line;
  }
  const int rc = ::pclose(p);
  std::ofstream(work / "launch.log") << log;
  if (rc != 0) {
    std::cerr << fmt::format(
        "bolter-bag check: the replay run failed (launcher status {}); see {}\n", rc,
        (work / "launch.log").string());
    return kExitReplayFailed;
  }
  const br::BagReader replay(work / "replay.bag");
  const auto result = bb::compare(bag, replay, copt, progress_printer("comparing", o.progress));
  std::cout << bb::format_compare(result, copt);
  // The changes: each must have taken effect at its recorded tick (a replay that could not
  // stage one in time says so here rather than only as diverging commands).
  const auto differences = bb::compare_changes(plan.changes, bb::effective_changes(replay, false));
  if (!plan.changes.empty())
    std::cout << fmt::format("parameter changes: {} recorded, {} different in the replay\n",
                             plan.changes.size(), differences.size());
  for (const auto& d : differences) std::cout << "CHANGE DIVERGED: " << d << "\n";
  if (!o.keep && o.work_dir.empty()) fs::remove_all(work);
  return result.equal() && differences.empty() ? 0 : kExitDiverged;
}

}  // namespace bolter::bag::cli
