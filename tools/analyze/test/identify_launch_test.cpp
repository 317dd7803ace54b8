// `bolter-analyze identify` on a fresh recording: a short lockstep run of bolter-launch (the
// golden deployment and scenario of tests/recorder) with every joint's Kv scaled by 0.8 in its
// parameter file and joint 4's hydraulic mode shifted. The expected plant is what that file
// defines, read through common/config. Runs inside a private network namespace (ctest:
// tools/bolter-isolated).
#include <gtest/gtest.h>
#include <unistd.h>

#include <bolter/config/params.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bolter/plant/hydraulic_params.hpp"
#include "identify_cmd.hpp"

namespace fs = std::filesystem;
namespace ba = bolter::analyze;

namespace {

const fs::path kSource = BOLTER_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

}  // namespace

TEST(IdentifyLaunchedRun, EstimatesTheGainScaleOfTheRunsParameterFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("bolter-identify-launch-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string params = slurp(kSource / "deploy/params/joints.yaml");
  replace(params, "gain_scale: 1.0", "gain_scale: 0.8");
  // Joint 4: a custom plant with the hydraulic mode shifted by +20 % (and the gain scaled too).
  replace(params, "  4: {name: drill_tilt}",
          "  4:\n    name: drill_tilt\n    plant: {preset: custom, linear: {velocity_gain: 45.1, "
          "omega_h_rad_s: 25.08, zeta_h: 0.35}}");
  std::ofstream(dir / "joints.yaml") << params;
  std::string deployment = slurp(kSource / "tests/recorder/deployments/golden-cyclone.yaml");
  replace(deployment, "../../../deploy/params/joints.yaml", (dir / "joints.yaml").string());
  replace(deployment, "tests/recorder/deployments/golden-cyclone.yaml",
          (dir / "deployment.yaml").string());
  replace(deployment, "services/recorder/dds/cyclonedds-recorder.xml",
          (kSource / "services/recorder/dds/cyclonedds-recorder.xml").string());
  std::ofstream(dir / "deployment.yaml") << deployment;

  const std::string cmd = std::string(BOLTER_LAUNCH_BINARY) + " " +
                          (dir / "deployment.yaml").string() + " --scenario " +
                          (kSource / "tests/recorder/scenarios/golden.txt").string() +
                          " --run-dir " + (dir / "run").string() + " --quiet 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  ASSERT_EQ(::pclose(f), 0) << cmd << "\n" << out;
  const fs::path bag = dir / "run" / "golden.bag";
  ASSERT_TRUE(fs::exists(bag)) << out;

  const auto cfg = bolter::config::load_params((dir / "joints.yaml").string());
  for (int j = 1; j <= 6; ++j) {
    SCOPED_TRACE(j);
    const auto& pc = cfg.joint(j).plant;
    ASSERT_EQ(pc.gain_scale, 0.8);
    bolter::plant::LinearPlant truth = bolter::plant::paper_plant();
    if (j == 4) {
      ASSERT_EQ(pc.preset, bolter::config::PlantPreset::kCustom);
      ASSERT_TRUE(pc.linear.has_value());
      truth = *pc.linear;
    } else {
      ASSERT_EQ(pc.preset, bolter::config::PlantPreset::kPaper);
    }
    truth.velocity_gain *= pc.gain_scale;
    const auto r = ba::run_identify({bag.string(), std::to_string(j), std::nullopt, std::nullopt});
    ASSERT_EQ(r.exit_code, 0) << r.json.dump();
    EXPECT_GT(r.json["samples"].get<int>(), 100);
    EXPECT_NEAR(r.json["velocity_gain"]["value"].get<double>() / truth.velocity_gain, 1.0, 0.03);
    EXPECT_NEAR(r.json["omega_h_rad_s"]["value"].get<double>() / truth.omega_h, 1.0, 0.05);
    EXPECT_NEAR(r.json["zeta_h"]["value"].get<double>() / truth.zeta_h, 1.0, 0.05);
  }
  fs::remove_all(dir);
}
