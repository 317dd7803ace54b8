// Smoke tests of every binary as a user meets it: --help, bad options, refused gains. Registered
// as the ctest test system.binaries_smoke (tests/system/CMakeLists.txt).
#include "system_test_support.hpp"

using namespace bolter::system_test;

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
      {kBuildDir + "/services/recorder/bolter-recorder", "--out /nonexistent/smoke.bag"},
      {kBuildDir + "/services/bridge/bolter-bridge", ""}};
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
