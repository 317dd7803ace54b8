// System tests: the distributed closed loop started by bolter-launch, against the monolithic
// sampled loop (common/simulation) and the offline analysis (common/analysis), plus the
// launcher's and the binaries' behaviour as a user sees it. Each test case is registered as its
// own ctest test (tests/system/CMakeLists.txt) and so runs in its own network namespace.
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

namespace fs = std::filesystem;
namespace bl = bolter::launcher;
namespace bs = bolter::services;
using ::testing::HasSubstr;

namespace {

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
RunResult run(const std::string& cmd) {
  RunResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / fmt::format("bolter-system-{}-{}", name, ::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunResult launch(const std::string& deployment, const std::string& extra) {
  return run(
      fmt::format("{} {} {}", kLaunch, (kSystemDir / "deployments" / deployment).string(), extra));
}

// The pids the launcher reports ("bolter-launch: started name=pid ...").
std::vector<pid_t> started_pids(const std::string& out) {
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

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool process_alive(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

std::set<std::string> shm_dds_files() {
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

bolter::config::Params default_params() {
  return bolter::config::load_params((kSourceDir / "deploy/params/joints.yaml").string());
}

// The monolithic reference of a lockstep run with the real planner: the planner library fed the
// scenario's goals exactly as the planner service does (services/planner/README.md: a goal with
// header.tick = T is submitted before step(T+1) with effect_tick = T), each joint's JointLoop
// ticked with the planner's setpoint sp_k = step(k).
std::array<bolter::simulation::Trace, kJoints> monolithic(const bolter::config::Params& params,
                                                          const bl::Scenario& sc,
                                                          std::uint64_t ticks) {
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
      const auto s = loops[j].tick(k == 0 ? 0.0 : sp[j].position);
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

Compared compare(const bl::Recording& rec,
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
void expect_distributed_equals_monolithic(const std::string& deployment) {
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

}  // namespace

// ---------------------------------------------------------------- (a) distributed == monolithic
TEST(DistributedEqualsMonolithic, OnCyclone) {
  expect_distributed_equals_monolithic("cyclone.yaml");
}
TEST(DistributedEqualsMonolithic, OnFast) { expect_distributed_equals_monolithic("fast.yaml"); }
TEST(DistributedEqualsMonolithic, OnMixedVendors) {
  expect_distributed_equals_monolithic("mixed.yaml");
}

// The six controllers composed into one process (one participant, six nodes) compute what six
// processes do: the same trajectory as the monolithic loop.
TEST(DistributedEqualsMonolithic, WithTheControllersComposedInOneProcess) {
  expect_distributed_equals_monolithic("composed.yaml");
}
TEST(DistributedEqualsMonolithic, TwoIdenticalRunsAreIdenticalBitForBit) {
  std::vector<std::string> csvs;
  for (int run_no = 0; run_no < 2; ++run_no) {
    const auto dir = fresh_dir(fmt::format("repeat{}", run_no));
    const auto r = launch("cyclone.yaml",
                          fmt::format("--scenario {} --run-dir {} --quiet",
                                      (kSystemDir / "scenarios/move.txt").string(), dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // Compare the deterministic columns as text: %.17g is an exact image of each double.
    // (r/sp are what the emulator observed of the references, not part of the loop.)
    std::ifstream in(dir / "plant.csv");
    std::string header, line, kept;
    std::getline(in, header);
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      size_t i = 0;
      for (std::string cell; std::getline(ls, cell, ','); ++i)
        if (names[i][0] == 'q' || names[i][0] == 'v' || names[i][0] == 'u' || names[i][0] == 'f' ||
            names[i] == "tick")
          kept += cell + ",";
      kept += "\n";
    }
    csvs.push_back(kept);
    fs::remove_all(dir);
  }
  ASSERT_FALSE(csvs[0].empty());
  EXPECT_TRUE(csvs[0] == csvs[1]) << "two lockstep runs of the same scenario differ";
}

// ---------------------------------------------------------------- (b) shaping
// A step on every joint (setpoint x0 from tick 1, x0 + A_j from tick 2, as
// simulation::simulate_step; A_j differs per joint in size and sign, see step-*.yaml), run
// distributed with and without the ZVD shaper. The loop is linear and never saturates here
// (largest command ~ kp (1 + kd wh^mu) |A| = 0.155 (1 + 0.1 sqrt(1000)) 0.25 = 0.16), so the
// overshoot in percent of the step is the same for every amplitude and sign. The prediction is
// the exact continuous unit-step response of each joint's loop (analysis::closed_loop_step), with
// the same shaper in front for the shaped case.
// Tolerance: the distributed loop is the sampled loop (test (a): equal to 1e-9), which differs
// from the continuous one by the zero-order hold, an error of first order in Ts, and by the
// Oustaloup approximation of s^0.5. Simulating this loop (simulate_step, no shaper) at Ts = 1 ms
// and 0.2 ms gives 5.91 % and 5.64 % against 5.43 % continuous: about 0.34 percentage point per
// ms of sample time, 0.48 pp in all at 1 ms, of which ~0.14 pp remain as Ts -> 0 (the
// approximation). 1 pp keeps a factor 2 over that; the predicted reduction must be at least three
// times the tolerance for the comparison to mean anything (checked).
constexpr double kOvershootTolerancePct = 1.0;
constexpr std::array<double, 6> kStepAmplitude = {0.05, -0.10, 0.15, -0.20, 0.10, 0.25};  // m
constexpr double kStepDuration = 1.5;  // s of simulated time

double measured_overshoot_pct(const bl::Recording& rec, int joint, double x0) {
  const double a = kStepAmplitude[static_cast<size_t>(joint - 1)];
  const auto& q = rec.column(fmt::format("q{}", joint));
  const auto& t = rec.column("t_s");
  // From the tick the step reaches the reference (kStepTick), as simulate_step.
  std::vector<double> tt, yy;
  for (size_t k = bolter::simulation::kStepTick; k < rec.rows; ++k) {
    tt.push_back(t[k]);
    yy.push_back(q[k]);
  }
  // The step from where the joint is when the step reaches the reference to the target.
  return bolter::metrics::step_metrics(tt, yy, {.target = x0 + a, .start = std::nullopt})
      .overshoot_pct;
}

double predicted_overshoot_pct(const bs::JointSetup& s, bool shaped) {
  bolter::analysis::StepOptions opt;
  if (shaped) opt.shaper = s.shaper;
  const auto resp = bolter::analysis::closed_loop_step(s.design_plant, s.controller.gains,
                                                       kStepDuration, s.ts_s, opt);
  return bolter::metrics::step_metrics(resp.time_s, resp.output, {.target = 1.0, .start = 0.0})
      .overshoot_pct;
}

TEST(CompositeController, ShapingReducesEachJointsStepOvershootAsPredicted) {
  std::array<bl::Recording, 2> recs;
  const std::array<std::string, 2> deployments = {"step-unshaped.yaml", "step-shaped.yaml"};
  for (size_t i = 0; i < 2; ++i) {
    const auto dir = fresh_dir(fmt::format("step{}", i));
    const auto r = launch(deployments[i], fmt::format("--duration {} --run-dir {} --quiet",
                                                      kStepDuration, dir.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    recs[i] = bl::read_recording(dir / "plant.csv");
    fs::remove_all(dir);
  }
  const auto params = default_params();
  const auto x0 = bs::initial_positions(params, "home");
  for (int j = 1; j <= kJoints; ++j) {
    const auto setup = bs::joint_setup(params.joint(j));
    ASSERT_TRUE(setup.shaper.has_value()) << "the default parameters shape every joint";
    const double x = x0[static_cast<size_t>(j - 1)];
    const double m_off = measured_overshoot_pct(recs[0], j, x);
    const double m_on = measured_overshoot_pct(recs[1], j, x);
    const double p_off = predicted_overshoot_pct(setup, false);
    const double p_on = predicted_overshoot_pct(setup, true);
    std::cout << fmt::format(
        "joint {}: overshoot without shaper {:.3f} % (predicted {:.3f} %), "
        "with ZVD {:.3f} % (predicted {:.3f} %)\n",
        j, m_off, p_off, m_on, p_on);
    EXPECT_NEAR(m_off, p_off, kOvershootTolerancePct) << "joint " << j;
    EXPECT_NEAR(m_on, p_on, kOvershootTolerancePct) << "joint " << j;
    EXPECT_NEAR(m_off - m_on, p_off - p_on, 2 * kOvershootTolerancePct) << "joint " << j;
    EXPECT_GT(p_off - p_on, 3 * kOvershootTolerancePct)
        << "joint " << j << ": the predicted reduction is too small for this test to mean anything";
  }
}

// The physical preset: six nonlinear Table 1 cylinders in the emulator, FO-PD gains tuned at
// configure time on their small-signal model (tests/system/params/nonlinear.yaml). The planned
// move (0.1 m on every joint, finished after ~0.5 s) must be followed to within the 2 % settling
// band of its step by the end of the 0.8 s scenario, in both directions (extending and
// retracting differ in a single-rod cylinder).
TEST(NonlinearPlant, FollowsAPlannedMoveOnEveryJoint) {
  const auto dir = fresh_dir("nonlinear");
  const auto scenario_file = kSystemDir / "scenarios/move.txt";
  const auto r = launch("nonlinear.yaml", fmt::format("--scenario {} --run-dir {} --quiet",
                                                      scenario_file.string(), dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(" lockstep_timeouts=0 ")) << r.output;
  const auto rec = bl::read_recording(dir / "plant.csv");
  const auto sc = bl::parse_scenario_file(scenario_file);
  const auto x0 = bs::initial_positions(
      bolter::config::load_params((kSystemDir / "params/nonlinear.yaml").string()), "home");
  for (int j = 1; j <= kJoints; ++j) {
    const auto idx = static_cast<size_t>(j - 1);
    const double target = sc.steps[0].goal.targets[idx];
    const auto m = bolter::metrics::step_metrics(
        rec.column("t_s"), rec.column(fmt::format("q{}", j)), {.target = target, .start = x0[idx]});
    EXPECT_TRUE(m.settling_time_2pct_s.has_value())
        << "joint " << j << ": steady-state error " << m.steady_state_error << " m";
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- (c) launcher integration
TEST(Launcher, RunsADeploymentWithAScenarioAndLeavesNothingBehind) {
  const auto shm_before = shm_dds_files();
  const auto dir = fresh_dir("launcher");
  const auto png = dir / "run.png";
  const auto r = launch(
      "cyclone.yaml", fmt::format("--scenario {} --plot {}",
                                  (kSystemDir / "scenarios/two-moves.txt").string(), png.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("processes ready"));
  EXPECT_THAT(r.output, HasSubstr("accepted"));
  EXPECT_THAT(r.output, HasSubstr("rejected"));  // the expect-reject goal, reason printed
  EXPECT_THAT(r.output, HasSubstr("per-joint metrics"));
  for (int j = 1; j <= kJoints; ++j)
    EXPECT_THAT(r.output, ::testing::ContainsRegex(fmt::format("move 0.20 0.45 [^\n]* {} ", j)));
  EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 1000) << "no plot written";
  const auto pids = started_pids(r.output);
  EXPECT_EQ(pids.size(), 9u);
  for (const auto pid : pids) EXPECT_FALSE(process_alive(pid)) << "pid " << pid << " survived";
  std::set<std::string> left;
  for (const auto& f : shm_dds_files())
    if (!shm_before.count(f)) left.insert(f);
  EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << ::testing::PrintToString(left);
  fs::remove_all(dir);
}

// A scenario names its joint as the console does (the deployment's parameter file): the jog
// is accepted and moves that joint, and only that one.
TEST(Launcher, JogsAJointByTheNameOfTheDeploymentsParameterFile) {
  const auto dir = fresh_dir("jog-by-name");
  const auto r =
      launch("cyclone.yaml",
             fmt::format("--scenario {} --run-dir {} --quiet",
                         (kSystemDir / "scenarios/jog-by-name.txt").string(), dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rec = bl::read_recording(dir / "plant.csv");
  const auto moved = [&](int j) {
    const auto& q = rec.column(fmt::format("q{}", j));
    return std::abs(q.back() - q.front());
  };
  // 0.05 m/s for 0.2 s is at most 10 mm; the ramps and the loop's lag take some of it.
  EXPECT_GT(moved(1), 0.002);
  EXPECT_LT(moved(1), 0.0105);
  for (int j = 2; j <= kJoints; ++j) EXPECT_LT(moved(j), 0.25 * moved(1)) << "joint " << j;
  fs::remove_all(dir);
}

// In lockstep the launcher holds the plant before tick 0 and steps it (RUN_STEP_TO_TICK) from
// one goal tick to the next: the plant holds exactly before each of them and nowhere else.
// two-moves.txt at Ts = 1 ms: goals at 0.0 s (tick 1: tick 0 is the initial state), 0.4 s and
// 0.5 s, so holds before ticks 0, 1, 400 and 500, then RUN_RESUME to the end at 900.
TEST(Launcher, StepsThePlantExactlyToEachGoalTick) {
  const auto r =
      launch("cyclone.yaml", "--scenario " + (kSystemDir / "scenarios/two-moves.txt").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::uint64_t> holds;
  const std::regex hold_re("plant emulator RUN_PAUSED at tick ([0-9]+)");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), hold_re);
       it != std::sregex_iterator(); ++it)
    holds.push_back(std::stoull((*it)[1].str()));
  EXPECT_EQ(holds, (std::vector<std::uint64_t>{0, 1, 400, 500})) << r.output;
  std::vector<std::string> commands;
  const std::regex command_re("run command [0-9]+ (RUN_[A-Z_]+ tick [0-9]+)");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), command_re);
       it != std::sregex_iterator(); ++it)
    commands.push_back((*it)[1].str());
  EXPECT_EQ(commands,
            (std::vector<std::string>{"RUN_STEP_TO_TICK tick 1", "RUN_STEP_TO_TICK tick 400",
                                      "RUN_STEP_TO_TICK tick 500", "RUN_RESUME tick 500"}))
      << r.output;
  EXPECT_THAT(r.output, HasSubstr("plant emulator RUN_ENDED at tick 900"));
}

// The shipped composed deployment (four processes, the six controllers in one, and the
// recorder every shipped deployment has) runs a move, reports every joint's metrics and keeps
// its recording in --runs-dir, with runs/latest pointing at it.
TEST(Launcher, ShippedComposedDeploymentRunsAMoveAndKeepsItsRecording) {
  const auto dir = fresh_dir("composed");
  const auto runs = dir / "runs";
  const auto r = run(fmt::format("{} {} --scenario {} --run-dir {} --runs-dir {}", kLaunch,
                                 (kSourceDir / "deploy/deployments/local-composed.yaml").string(),
                                 (kSystemDir / "scenarios/move.txt").string(),
                                 (dir / "run").string(), runs.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("all 5 processes ready"));
  EXPECT_THAT(r.output, HasSubstr("per-joint metrics"));
  for (int j = 1; j <= kJoints; ++j)
    EXPECT_THAT(r.output, HasSubstr(fmt::format("SUMMARY joint_controller.{}: ", j)));
  EXPECT_EQ(started_pids(r.output).size(), 5u);
  // One run directory named after the deployment and the UTC time, and latest -> it.
  std::vector<fs::path> run_dirs;
  for (const auto& e : fs::directory_iterator(runs))
    if (e.is_directory() && !e.is_symlink()) run_dirs.push_back(e.path());
  ASSERT_EQ(run_dirs.size(), 1u) << r.output;
  EXPECT_THAT(run_dirs[0].filename().string(),
              ::testing::MatchesRegex("local-composed-[0-9]{8}T[0-9]{6}Z"));
  EXPECT_EQ(fs::read_symlink(runs / "latest"), run_dirs[0].filename());
  const auto bag = run_dirs[0] / "run.bag";
  EXPECT_TRUE(fs::exists(bag) && fs::file_size(bag) > 10000) << r.output;
  EXPECT_THAT(r.output, HasSubstr("recording kept: " + bag.string()));
  // The recording keeps the deployment's transport profile and the processes' announcements,
  // and `bolter-bag check` replays it with that profile: the replay reproduces the run.
  const auto info = run(fmt::format("{}/tools/bag/bolter-bag info {}", kBuildDir, bag.string()));
  EXPECT_THAT(info.output, ::testing::ContainsRegex("transport_profile: [^ ]*default.yaml"))
      << info.output;
  EXPECT_THAT(info.output, HasSubstr("bolter/transport_profile")) << info.output;
  const auto work = dir / "check";
  const auto check = run(fmt::format("{}/tools/bag/bolter-bag --no-progress check {} --work-dir {}",
                                     kBuildDir, bag.string(), work.string()));
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_THAT(check.output, ::testing::Not(HasSubstr("transport profile disagrees")))
      << check.output;
  EXPECT_EQ(slurp(work / "transport_profile.yaml"),
            slurp(kSourceDir / "deploy/profiles/default.yaml"));
  EXPECT_THAT(slurp(work / "deployment.yaml"),
              HasSubstr("transport_profile: " + (work / "transport_profile.yaml").string()));
  fs::remove_all(dir);
}

// The transport profile deploy/profiles/control.yaml (the catalogue's own "control" QoS on the
// hot path), passed by the launcher to every process: the controllers match the plant and the
// shaper, the move runs, and every process finds every other's profile the same.
TEST(Launcher, RunsAMoveWithTheCatalogueControlQos) {
  const auto r =
      launch("control-qos.yaml", "--scenario " + (kSystemDir / "scenarios/move.txt").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("processes ready"));
  // Every pair of processes compares both ways: e.g. the plant heard the shaper.
  EXPECT_THAT(r.output, HasSubstr("transport profile 'control'"));
  EXPECT_THAT(r.output, HasSubstr("agrees with shaper"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("transport profile disagrees")));
  for (int j = 1; j <= kJoints; ++j)
    EXPECT_THAT(r.output, ::testing::ContainsRegex(fmt::format("move 0.20 0.45 [^\n]* {} ", j)));
}

// --no-record leaves the recorder out and writes nothing into --runs-dir.
TEST(Launcher, NoRecordStartsNoRecorder) {
  const auto dir = fresh_dir("norecord");
  const auto runs = dir / "runs";
  const auto r = run(fmt::format(
      "{} {} --scenario {} --run-dir {} --runs-dir {} --no-record", kLaunch,
      (kSourceDir / "deploy/deployments/local-composed.yaml").string(),
      (kSystemDir / "scenarios/move.txt").string(), (dir / "run").string(), runs.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(started_pids(r.output).size(), 4u);
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("recorder")));
  EXPECT_FALSE(fs::exists(runs));
  fs::remove_all(dir);
}

TEST(Launcher, CtrlCStopsEverythingCleanly) {
  // Without a scenario the system runs until interrupted.
  const auto log = fresh_dir("ctrlc") / "out.txt";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c",
            fmt::format("exec {} {} > {} 2>&1", kLaunch,
                        (kSystemDir / "deployments/cyclone.yaml").string(), log.string())
                .c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until it reports every process ready (bounded), then interrupt it.
  std::string out;
  for (int i = 0; i < 600 && out.find("processes ready") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    out = slurp(log);
  }
  ASSERT_THAT(out, HasSubstr("processes ready"));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  out = slurp(log);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << out;
  EXPECT_THAT(out, HasSubstr("everything stopped cleanly"));
  for (const auto p : started_pids(out)) EXPECT_FALSE(process_alive(p)) << "pid " << p;
  fs::remove_all(log.parent_path());
}

TEST(Launcher, MalformedDeploymentIsRejectedNamingTheEntry) {
  const auto r = launch("broken-malformed.yaml", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("broken-malformed.yaml"));
  EXPECT_THAT(r.output, HasSubstr("process 'plant_emulator': unknown key 'argz'"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("started")));
}

TEST(Launcher, MissingBinaryIsRejectedNamingIt) {
  const auto r = launch("broken-missing-binary.yaml", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("process 'ghost'"));
  EXPECT_THAT(r.output, HasSubstr("'bolter-ghost-service' not found"));
}

TEST(Launcher, MalformedScenarioAndMissingFilesAreRejected) {
  auto r = launch("cyclone.yaml", "--scenario " + (kSystemDir / "scenarios/bad-line.txt").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output,
              HasSubstr("bad-line.txt:1: move needs six positions (m, joints 1..6), got 3"));
  r = run(kLaunch + " /nonexistent/deployment.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/deployment.yaml: cannot open"));
  // /proc refuses new directories: the run directory is named, nothing is started.
  r = launch("cyclone.yaml", "--run-dir /proc/bolter-no-such/run");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--run-dir '/proc/bolter-no-such/run': cannot create it"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("started")));
}

// ---------------------------------------------------------------- (d) smoke tests of the binaries
TEST(Binaries, HelpWorksAndBadOptionsFailWithAClearMessage) {
  const auto params = (kSourceDir / "deploy/params/joints.yaml").string();
  // Each binary with its required arguments, so that the unknown option is the only error.
  const std::vector<std::pair<std::string, std::string>> bins = {
      {kBuildDir + "/services/plant_emulator/bolter-plant-emulator", "--params " + params},
      {kBuildDir + "/services/joint_controller/bolter-joint-controller",
       "--joint 1 --params " + params},
      {kBuildDir + "/services/shaper/bolter-shaper", "--params " + params},
      {kLaunch, (kSystemDir / "deployments/cyclone.yaml").string()},
      {kBuildDir + "/tests/system/bolter-step-source", "--params " + params},
      {kBuildDir + "/services/planner/bolter-planner", "--params " + params},
      {kBuildDir + "/services/recorder/bolter-recorder", "--out /nonexistent/smoke.bag"}};
  for (const auto& [b, required] : bins) {
    auto r = run(b + " --help");
    EXPECT_EQ(r.exit_code, 0) << b << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("Usage"));
    r = run(b + " " + required + " --no-such-option");
    EXPECT_NE(r.exit_code, 0) << b;
    EXPECT_THAT(r.output, HasSubstr("--no-such-option")) << b;
  }
  auto r = run(kBuildDir +
               "/services/joint_controller/bolter-joint-controller --joint 7 --params " + params);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--joint"));
  r = run(kBuildDir +
          "/services/joint_controller/bolter-joint-controller --joint-name elbow --params " +
          params);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("no joint named 'elbow'"));
  // Composed: every joint once, each in range.
  r = run(kBuildDir + "/services/joint_controller/bolter-joint-controller --joint 1,2,1 --params " +
          params);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("a joint is given twice"));
  r = run(kBuildDir + "/services/joint_controller/bolter-joint-controller --joint 1,9 --params " +
          params);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--joint"));
  r = run(kBuildDir + "/services/plant_emulator/bolter-plant-emulator --params /nonexistent.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent.yaml"));
  r = run(kBuildDir + "/services/plant_emulator/bolter-plant-emulator --params " + params +
          " --breakpoints 0,x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("'x' is not a tick number"));
  const auto dir = fresh_dir("smoke-recorder");
  r = run(kBuildDir + "/services/recorder/bolter-recorder --out " + (dir / "r.bag").string() +
          " --expect bolter/setpoint=many");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--expect 'bolter/setpoint=many': N must be a whole number"));
  fs::remove_all(dir);
}

TEST(Binaries, ControllerRefusesGainsTheStabilityAnalysisFindsUnstable) {
  // The paper's printed gains (kp 32, kd 0.189, mu 0.308) on eq. 1 as printed: unstable (the
  // loop gain is about +40 dB where the phase crosses -180 deg; see deploy/params/joints.yaml).
  const auto params = (kSystemDir / "params/paper-gains-unstable.yaml").string();
  const auto bin = kBuildDir + "/services/joint_controller/bolter-joint-controller";
  auto r = run(bin + " --joint 1 --params " + params);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("refusing to activate"));
  EXPECT_THAT(r.output, HasSubstr("unstable"));
  EXPECT_THAT(r.output, HasSubstr("right half plane"));
  // Composed: the process refuses as a whole, naming the first joint it refused, before any
  // participant exists (every joint of this file carries the same unstable gains).
  r = run(bin + " --joint 2,1 --params " + params);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("joint 2: refusing to activate"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("READY")));
}
