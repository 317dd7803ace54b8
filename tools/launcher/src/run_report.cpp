// What a run reports besides its progress: how to join a live system, the recording kept, and
// per-joint metrics (and a plot) from the plant emulator's recording.
#include <fmt/format.h>

#include <algorithm>
#include <bolter/log/log.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "bolter/launcher/metrics.hpp"
#include "launch.hpp"

namespace bolter::launch_cli {

namespace fs = std::filesystem;

std::string Launch::live_hint() const {
  std::string how;
  if (const char* ns = std::getenv("BOLTER_NETNS"); ns && *ns)
    how =
        fmt::format("join it from another terminal: bolter-launch attach {} -- bolter-console", ns);
  else if (opt_.no_netns)
    how = "it is on this host's loopback: bolter-launch attach --no-netns -- bolter-console";
  else if (host_)
    how = fmt::format("host {}'s share, on this computer's network", host_->name);
  else
    how = "in a private network namespace nothing else can join (--netns NAME makes it joinable)";
  return fmt::format("live system: running until Ctrl-C or SIGTERM; {}", how);
}

void Launch::report_recording() {
  if (opt_.record_dir.empty()) return;
  std::vector<fs::path> bags;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(opt_.record_dir, ec))
    if (e.path().extension() == ".bag") bags.push_back(e.path());
  std::sort(bags.begin(), bags.end());
  if (bags.empty()) {
    warn(fmt::format("no recording in {} (did the recorder start?)", opt_.record_dir.string()));
    return;
  }
  for (const auto& b : bags)
    say(fmt::format("recording kept: {} ({} bytes); look into it: bolter-bag info {}", b.string(),
                    fs::file_size(b, ec), b.string()));
}

void Launch::report_metrics() {
  // One boom's plant records plant.csv; each of several booms' plant-ARM.csv.
  if (dep_.arms.empty()) return report_metrics_of("", opt_.run_dir / "plant.csv", opt_.plot);
  for (const auto& arm : dep_.arms) {
    fs::path plot = opt_.plot;
    if (!plot.empty())
      plot.replace_filename(plot.stem().string() + "-" + arm.name + plot.extension().string());
    report_metrics_of(arm.name, opt_.run_dir / fmt::format("plant-{}.csv", arm.name), plot);
  }
}

void Launch::report_metrics_of(const std::string& arm, const fs::path& csv, const fs::path& plot) {
  std::error_code ec;
  if (!fs::exists(csv, ec)) {
    say(
        fmt::format("no recording (the plant emulator was not given --record {{run_dir}}/{}): "
                    "no metrics",
                    csv.filename().string()));
    return;
  }
  try {
    const auto rec = bl::read_recording(csv);
    std::vector<double> starts;
    std::vector<std::string> labels;
    if (scenario_) {
      for (const auto& st : scenario_->steps) {
        if (!st.arm.empty() && st.arm != arm) continue;
        // The command without its time (the table has a time column) and its arm.
        auto cmd = st.text.substr(st.text.find_first_not_of(" \t"));
        cmd = cmd.substr(cmd.find_first_of(" \t"));
        cmd = cmd.substr(cmd.find_first_not_of(" \t"));
        if (!st.arm.empty()) cmd = cmd.substr(cmd.find_first_not_of(" \t", st.arm.size() + 1));
        if (!starts.empty() && std::abs(starts.back() - st.time_s) < 0.5 * ts_) {
          labels.back() += "; " + cmd;
          continue;
        }
        starts.push_back(st.time_s);
        labels.push_back(cmd);
      }
    }
    if (starts.empty()) {
      starts.push_back(0.0);
      labels.push_back("whole run");
    }
    say(
        fmt::format("per-joint metrics{} ({} ticks recorded; target = the planner's final "
                    "setpoint of each segment, settling band 2 %):",
                    arm.empty() ? "" : ", arm " + arm, rec.rows));
    std::cout << bl::format_metrics(bl::segment_metrics(rec, starts, labels)) << std::flush;
    if (!plot.empty()) {
      fs::create_directories(fs::absolute(plot).parent_path());
      bl::plot_recording(csv, plot,
                         fmt::format("bolter: {}{} ({})", dep_.name,
                                     arm.empty() ? "" : ", arm " + arm, bl::to_string(dep_.mode)));
      say(fmt::format("plot written to {}", plot.string()));
    }
  } catch (const std::exception& e) {
    warn(fmt::format("metrics: {}", e.what()));
    failed_ = true;
  }
}

}  // namespace bolter::launch_cli
