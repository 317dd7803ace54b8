// System tests of bolter-launch as a user drives it: scenarios, jogging by name, stepping to
// goal ticks, recordings, transport profiles, Ctrl-C, and malformed input. Each test case is its
// own ctest test (tests/system/CMakeLists.txt), in its own network namespace.
#include "system_test_support.hpp"

using namespace bolter::system_test;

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

// A scenario's bolting plans are checked before anything starts, through the boom that drills
// each: the geometry file's boom of the line's arm. Refused, naming the scenario line: a plan for
// the other boom, and the shipped left plan on a machine whose left boom is mounted 3 m further
// back (its `booms:` placement; the plan's holes are out of that boom's reach, though in the
// mirror image's, which system.two_booms_bolting drills).
TEST(Launcher, MalformedPlansAreRefusedNamingTheLineBeforeAnythingStarts) {
  const auto dir = fresh_dir("bad-plans");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto deploy = kSourceDir / "deploy";
  std::string geometry = slurp(deploy / "params/boom-geometry.yaml");
  const std::string left = "left: {mirror: true}";
  ASSERT_NE(geometry.find(left), std::string::npos) << "the shipped file places its left boom";
  const std::string setback = write(
      "setback.yaml", geometry.replace(geometry.find(left), left.size(),
                                       "left: {mirror: true, swing_pivot_m: [-2.70, 1.00, 1.20]}"));
  std::string dep = slurp(kSystemDir / "deployments/two-booms-bolting.yaml");
  for (const std::string key : {"params: ", "geometry: ", "transport_profile: "}) {
    const auto at = dep.find("\n" + key) + 1 + key.size();
    const auto end = dep.find_first_of(" \n", at);
    const fs::path file =
        fs::weakly_canonical(kSystemDir / "deployments" / dep.substr(at, end - at));
    dep.replace(at, end - at, key == "geometry: " ? setback : file.string());
  }
  const std::string setback_dep = write("setback-booms.yaml", dep);
  // A scenario file NAME that runs the shipped plan PLAN on boom ARM, from the drill pose.
  const auto scenario = [&](const std::string& name, const std::string& arm,
                            const std::string& plan) {
    return write(name, fmt::format("0 pose drill\n6 {0}: plan {1}\n6 {0}: confirm\n20 end\n", arm,
                                   (deploy / "plans" / plan).string()));
  };

  auto r = launch("two-booms-bolting.yaml",
                  "--scenario " + scenario("swapped.txt", "right", "roof-3x3-left.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("swapped.txt:2: the plan is for the left boom (its 'boom' key), "
                                  "the line runs it on the right boom"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("started")));

  r = run(fmt::format("{} {} --scenario {}", kLaunch, setback_dep,
                      scenario("setback.txt", "left", "roof-3x3-left.yaml")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, ::testing::ContainsRegex(
                            "setback.txt:2: .*roof-3x3-left.yaml:[0-9]+: hole 1 \\(row 1 hole 1\\) "
                            "is outside the workspace"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("started")));
  // The right boom of that machine is where it was: its plan passes (--check: validated, nothing
  // started).
  r = run(fmt::format("{} {} --check --scenario {}", kLaunch, setback_dep,
                      scenario("right.txt", "right", "roof-3x3.yaml")));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scenario valid"));
  fs::remove_all(dir);
}
