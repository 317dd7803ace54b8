// What the system tests share: running commands and bolter-launch, reading what a run leaves
// behind, and the monolithic reference a distributed lockstep run is compared against.
#pragma once

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bolter/analysis/step_response.hpp"
#include "bolter/launcher/metrics.hpp"
#include "bolter/launcher/scenario.hpp"
#include "bolter/metrics/step_metrics.hpp"
#include "bolter/planner/planner.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/simulation/joint_loop.hpp"

namespace bolter::system_test {

namespace fs = std::filesystem;
namespace bl = bolter::launcher;
namespace bs = bolter::services;
using ::testing::HasSubstr;

const fs::path kSystemDir = BOLTER_SYSTEM_TEST_DIR;
const fs::path kSourceDir = BOLTER_SOURCE_DIR_PATH;
const std::string kLaunch = BOLTER_LAUNCH_BINARY;
const std::string kBuildDir = BOLTER_BUILD_DIR_PATH;
constexpr int kJoints = 6;
// Distributed equals monolithic: the services run the same arithmetic in the same order, so
// equality is expected to be exact; 1e-9 m (and 1e-9 of the normalised command) is the
// acceptance bound.
constexpr double kEqualityTolerance = 1e-9;

struct RunResult {
  int exit_code = -1;
  std::string output;
};

// Runs a shell command line, capturing stdout+stderr.
inline RunResult run(const std::string& cmd) {
  RunResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

inline fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / fmt::format("bolter-system-{}-{}", name, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline RunResult launch(const std::string& deployment, const std::string& extra) {
  return run(
      fmt::format("{} {} {}", kLaunch, (kSystemDir / "deployments" / deployment).string(), extra));
}

// The pids the launcher reports ("bolter-launch: started name=pid ...").
inline std::vector<pid_t> started_pids(const std::string& out) {
  std::vector<pid_t> pids;
  const auto pos = out.find("bolter-launch: started ");
  if (pos == std::string::npos) return pids;
  std::istringstream line(out.substr(pos + 23, out.find('\n', pos) - pos - 23));
  for (std::string tok; line >> tok;) {
    const auto eq = tok.find('=');
    if (eq != std::string::npos) pids.push_back(static_cast<pid_t>(std::stol(tok.substr(eq + 1))));
  }
  return pids;
}

inline std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline bool process_alive(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

inline std::set<std::string> shm_dds_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const auto n = e.path().filename().string();
    if (n.find("fast") != std::string::npos || n.find("dds") != std::string::npos ||
        n.find("iox") != std::string::npos)
      out.insert(n);
  }
  return out;
}

inline bolter::config::Params default_params() {
  return bolter::config::load_params((kSourceDir / "deploy/params/joints.yaml").string());
}

// The monolithic reference of a lockstep run with the real planner: the planner library fed the
// scenario's goals exactly as the planner service does (services/planner/README.md: a goal with
// header.tick = T is submitted before step(T+1) with effect_tick = T), each joint's JointLoop
// ticked with the planner's setpoint sp_k = step(k).
inline std::array<bolter::simulation::Trace, kJoints> monolithic(
    const bolter::config::Params& params, const bl::Scenario& sc, std::uint64_t ticks) {
  const auto x0 = bs::initial_positions(params, "home");
  bolter::planner::Planner planner(params);
  planner.initialize(0, x0);
  std::vector<bolter::simulation::JointLoop> loops;
  for (int j = 1; j <= kJoints; ++j)
    loops.emplace_back(
        bs::loop_config(bs::joint_setup(params.joint(j)), x0[static_cast<size_t>(j - 1)]));
  const double ts = params.sample_time_s();
  std::array<bolter::simulation::Trace, kJoints> traces;
  std::uint64_t goal_id = 1;
  size_t next = 0;
  bolter::planner::ArmSetpoint sp{};
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (k >= 1) sp = planner.step(k);  // sp_k, computed on the state of tick k-1
    for (size_t j = 0; j < kJoints; ++j) {
      // The setpoint's derivatives too: a deployment with controller.feedforward uses them.
      const auto s = k == 0 ? loops[j].tick(0.0)
                            : loops[j].tick(sp[j].position, sp[j].velocity, sp[j].acceleration);
      traces[j].time_s.push_back(s.time_s);
      traces[j].position.push_back(s.position);
      traces[j].command.push_back(s.command);
      traces[j].reference.push_back(s.reference);
      traces[j].setpoint.push_back(s.setpoint);
    }
    // Goals of tick T = k+1 go in before step(k+1) (the launcher's breakpoint at T).
    while (next < sc.steps.size() &&
           std::max<std::uint64_t>(
               1, static_cast<std::uint64_t>(std::llround(sc.steps[next].time_s / ts))) == k + 1) {
      const auto& st = sc.steps[next++];
      bolter::planner::Goal g;
      g.id = goal_id++;
      g.kind = bolter::planner::GoalKind::GOAL_MOVE_JOINTS;
      for (size_t j = 0; j < kJoints; ++j) g.target[j] = st.goal.targets[j];
      g.duration_s = st.goal.duration;
      g.effect_tick = k + 1;
      EXPECT_TRUE(planner.submit(g).queued);
    }
  }
  return traces;
}

struct Compared {
  double max_position_diff = 0.0;
  double max_command_diff = 0.0;
  size_t rows = 0;
};

inline Compared compare(const bl::Recording& rec,
                        const std::array<bolter::simulation::Trace, kJoints>& mono) {
  Compared c;
  c.rows = rec.rows;
  for (int j = 1; j <= kJoints; ++j) {
    const auto& q = rec.column(fmt::format("q{}", j));
    const auto& u = rec.column(fmt::format("u{}", j));
    const auto& m = mono[static_cast<size_t>(j - 1)];
    for (size_t k = 0; k < rec.rows && k < m.position.size(); ++k) {
      c.max_position_diff = std::max(c.max_position_diff, std::abs(q[k] - m.position[k]));
      c.max_command_diff = std::max(c.max_command_diff, std::abs(u[k] - m.command[k]));
    }
  }
  return c;
}

// Runs a deployment with the move scenario and checks the recording against the monolithic loop.
inline void expect_distributed_equals_monolithic(const std::string& deployment) {
  const auto dir = fresh_dir(deployment);
  const auto scenario_file = kSystemDir / "scenarios/move.txt";
  const auto r = launch(deployment, fmt::format("--scenario {} --run-dir {} --quiet",
                                                scenario_file.string(), dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // A faithful lockstep run: every controller answered every tick (no tick advanced on the
  // emulator's timeout with a joint held).
  EXPECT_THAT(r.output, HasSubstr(" lockstep_timeouts=0 ")) << r.output;
  EXPECT_THAT(r.output, HasSubstr(" missing=0 ")) << r.output;
  const auto rec = bl::read_recording(dir / "plant.csv");
  const auto sc = bl::parse_scenario_file(scenario_file);
  const auto params = default_params();
  const auto ticks =
      static_cast<std::uint64_t>(std::llround(sc.end_time_s / params.sample_time_s()));
  ASSERT_EQ(rec.rows, ticks) << "the emulator records ticks 0 .. N-1";
  const auto mono = monolithic(params, sc, ticks);
  const auto c = compare(rec, mono);
  EXPECT_LE(c.max_position_diff, kEqualityTolerance);
  EXPECT_LE(c.max_command_diff, kEqualityTolerance);
  // Not vacuous: every joint moved by the planned 0.1 m (home -> the scenario's targets).
  for (int j = 1; j <= kJoints; ++j) {
    const auto& q = rec.column(fmt::format("q{}", j));
    EXPECT_GT(std::abs(q.back() - q.front()), 0.05) << "joint " << j << " did not move";
  }
  std::cout << fmt::format("{}: {} ticks, max |dq| = {:.3g} m, max |du| = {:.3g}\n", deployment,
                           c.rows, c.max_position_diff, c.max_command_diff);
  fs::remove_all(dir);
}

}  // namespace bolter::system_test
