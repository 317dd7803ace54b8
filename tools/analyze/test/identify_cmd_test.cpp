// `bolter-analyze identify` on a real bag file: JointState samples of a closed-loop step written
// as the lockstep emulator publishes them (position at tick k, spool_position = the command held
// over tick k-1 -> k), with the parameter file stored in the bag as the recorder stores it. The
// expected parameters come from that parameter file through common/config.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bolter/config/params.hpp>
#include <bolter/recorder/bag.hpp>
#include <bolter/recorder/sample_codec.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bolter/analysis/tuning.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "identify_cmd.hpp"

namespace fs = std::filesystem;
namespace ba = bolter::analyze;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The deployed parameter file with every joint's Kv scaled by `gain_scale`.
std::string params_with_gain_scale(double gain_scale) {
  std::string text = slurp(fs::path(BOLTER_SOURCE_DIR) / "deploy/params/joints.yaml");
  const std::string key = "gain_scale: 1.0";
  const auto at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, key.size(), "gain_scale: " + std::to_string(gain_scale));
  return text;
}

// Joint 2 under a P law stepping 0.3 -> 0.4 m at tick 100; the other joints are not recorded.
void write_bag(const fs::path& file, const std::string& params, const bolter::plant::LinearPlant& p,
               double ts, bool skip_tick_500) {
  namespace br = bolter::recorder;
  br::BagWriter w(file, true);
  w.add_file("params", "etc/params/joints.yaml", params);
  const auto topic = w.add_topic("bolter/joint_state", "bolter::msg::JointState", "", "q");
  w.begin();
  const auto writer = w.add_writer(topic, "aa");
  bolter::plant::DiscreteLinearPlant plant(p, ts);
  plant.reset(0.3);
  double held = 0.0;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    bolter::msg::JointState s;
    s.joint(2);
    s.header().seq(k + 1);
    s.header().tick(k);
    s.position(plant.position());
    s.spool_position(held);
    const auto bytes = br::encode(s);
    if (!(skip_tick_500 && k == 500)) {
      w.add_sample({topic, writer, static_cast<std::int64_t>(k), static_cast<std::int64_t>(k),
                    k + 1, k, bytes});
    }
    held = 0.155 * ((k >= 100 ? 0.4 : 0.3) - plant.position());
    plant.step(held);
  }
  w.commit();
  w.finish();
}

// Joint 1 as the nonlinear emulator reports it: the `paper` emulator preset with a spool overlap
// of `overlap` (fraction of travel), swept open-loop 0 -> +0.1 -> -0.1 -> 0 at 0.02 per s;
// spool_position at tick k is the cylinder's normalised spool after the step into k.
void write_nonlinear_bag(const fs::path& file, const std::string& params, double overlap) {
  namespace br = bolter::recorder;
  br::BagWriter w(file, true);
  w.add_file("params", "etc/params/joints.yaml", params);
  const auto topic = w.add_topic("bolter/joint_state", "bolter::msg::JointState", "", "q");
  w.begin();
  const auto writer = w.add_writer(topic, "aa");
  auto p = bolter::plant::paper_equivalent_cylinder();
  p.deadband = overlap;
  bolter::plant::NonlinearCylinder cyl(p);
  for (std::uint64_t k = 0; k < 20000; ++k) {
    bolter::msg::JointState s;
    s.joint(1);
    s.header().seq(k + 1);
    s.header().tick(k);
    s.position(cyl.position());
    s.spool_position(cyl.state().spool);
    w.add_sample({topic, writer, static_cast<std::int64_t>(k), static_cast<std::int64_t>(k), k + 1,
                  k, br::encode(s)});
    const double a = 0.02 * 1e-3 * static_cast<double>(k);
    const double u = a < 0.1 ? a : a < 0.3 ? 0.2 - a : a - 0.4;
    cyl.step(u * p.spool_max_m, 1e-3);
  }
  w.commit();
  w.finish();
}

class IdentifyCommand : public ::testing::Test {
 protected:
  fs::path dir_ = fs::temp_directory_path() / ("bolter-identify-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
};

}  // namespace

TEST_F(IdentifyCommand, EstimatesTheRecordedJointWithinTolerance) {
  for (double scale : {0.8, 1.2}) {
    SCOPED_TRACE(scale);
    const std::string params = params_with_gain_scale(scale);
    const auto cfg = bolter::config::parse_params(params, "joints.yaml");
    bolter::plant::LinearPlant truth = bolter::plant::paper_plant();  // the file's preset
    truth.velocity_gain *= cfg.joint(2).plant.gain_scale;
    const fs::path bag = dir_ / "run.bag";
    write_bag(bag, params, truth, cfg.sample_time_s(), false);

    const auto r = ba::run_identify({bag.string(), "2", std::nullopt, std::nullopt});
    ASSERT_EQ(r.exit_code, 0) << r.json.dump();
    EXPECT_EQ(r.json["sample_time_s"].get<double>(), 0.001);
    EXPECT_TRUE(r.json["excited"].get<bool>());
    EXPECT_NEAR(r.json["velocity_gain"]["value"].get<double>() / truth.velocity_gain, 1.0, 0.03);
    EXPECT_NEAR(r.json["omega_h_rad_s"]["value"].get<double>() / truth.omega_h, 1.0, 0.05);
    EXPECT_NEAR(r.json["zeta_h"]["value"].get<double>() / truth.zeta_h, 1.0, 0.05);
  }
}

TEST_F(IdentifyCommand, BinaryPrintsOneJsonObject) {
  const std::string params = params_with_gain_scale(0.8);
  const fs::path bag = dir_ / "run.bag";
  write_bag(bag, params, bolter::plant::paper_plant(), 0.001, true);
  const std::string cmd =
      std::string(BOLTER_ANALYZE_BINARY) + " identify " + bag.string() + " --joint 2 --json";
  FILE* f = ::popen(cmd.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  ASSERT_EQ(::pclose(f), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["tick_gaps"].get<int>(), 1);  // the run after the missing tick 500 is used
  EXPECT_EQ(j["first_tick"].get<int>(), 501);
  EXPECT_NEAR(j["velocity_gain"]["value"].get<double>() / 45.1, 1.0, 0.03);
}

// The dead band of a recorded nonlinear joint: the bracket contains the emulator's overlap and is
// within the bounds common/identification's deadband_test derives for this sweep (ideal spool:
// tau = 0; upper - db <= rho (2 zeta_h/omega_h + H'/2 + Ts) + 2 v_rest/Kv' = 3.3e-3,
// db - lower <= 2 H' rho + 2 v_rest/Kv' = 8.4e-3, Kv' = 0.0475 m/s per unit command; the text
// output carries the same object).
TEST_F(IdentifyCommand, ReportsTheDeadBandOfANonlinearJointWithItsBracket) {
  const fs::path bag = dir_ / "nonlinear.bag";
  constexpr double kOverlap = 0.05;
  write_nonlinear_bag(bag, params_with_gain_scale(1.0), kOverlap);
  const auto r = ba::run_identify({bag.string(), "1", std::nullopt, std::nullopt});
  const auto& d = r.json["deadband"];
  ASSERT_TRUE(d["determined"].get<bool>()) << r.json.dump();
  RecordProperty("deadband", d.dump());
  const double lower = d["lower"].get<double>(), upper = d["upper"].get<double>();
  EXPECT_LE(lower, kOverlap);
  EXPECT_GE(upper, kOverlap);
  EXPECT_LE(upper - kOverlap, 3.3e-3);
  EXPECT_LE(kOverlap - lower, 8.4e-3 + 1e-3);  // + the correction with the estimated Kv
  EXPECT_NEAR(d["value"].get<double>(), kOverlap, 0.5 * (upper - lower));
}

TEST_F(IdentifyCommand, UnknownJointAndMissingTopicAreClearErrors) {
  const fs::path bag = dir_ / "run.bag";
  write_bag(bag, params_with_gain_scale(1.0), bolter::plant::paper_plant(), 0.001, false);
  EXPECT_THROW(ba::run_identify({bag.string(), "7", std::nullopt, std::nullopt}), ba::SpecError);
  try {
    ba::run_identify({bag.string(), "3", std::nullopt, std::nullopt});
    FAIL() << "no exception";
  } catch (const ba::SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("0 JointState samples of joint 3"), std::string::npos)
        << e.what();
  }
}

// --retune: the printed change, spliced into the recorded parameter file, is a valid file whose
// joint 2 has the identified plant and the gains section 3's tuning gives on the true plant.
TEST_F(IdentifyCommand, RetunePrintsAParameterFileChangeWithTheTunedGains) {
  const std::string params = params_with_gain_scale(0.8);
  bolter::plant::LinearPlant truth = bolter::plant::paper_plant();
  truth.velocity_gain *= 0.8;
  const fs::path bag = dir_ / "run.bag";
  write_bag(bag, params, truth, 0.001, false);
  const auto r = ba::run_identify({bag.string(), "2", std::nullopt, "wcg=12,pm=70,shaper=zv"});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  const std::string change = r.json["retune"]["params_change"].get<std::string>();
  const std::string head = "joints:\n  2:\n";
  ASSERT_EQ(change.rfind(head, 0), 0u) << change;
  std::string merged = params;
  const std::string entry = "  2: {name: boom_swing}\n";
  const auto at = merged.find(entry);
  ASSERT_NE(at, std::string::npos);
  merged.replace(at, entry.size(), "  2:\n    name: boom_swing\n" + change.substr(head.size()));
  const auto cfg = bolter::config::parse_params(merged, "merged.yaml");
  const auto& j2 = cfg.joint(2);
  ASSERT_TRUE(j2.plant.linear.has_value());
  EXPECT_NEAR(j2.plant.linear->velocity_gain / truth.velocity_gain, 1.0, 0.03);
  EXPECT_NEAR(j2.plant.linear->omega_h / truth.omega_h, 1.0, 0.05);
  const auto expected = bolter::analysis::tune_fopd(truth, 12.0, 70.0);
  ASSERT_TRUE(expected.feasible);
  ASSERT_NE(j2.controller.gains(), nullptr);
  EXPECT_NEAR(j2.controller.gains()->kp / expected.gains.kp, 1.0, 0.03);
  EXPECT_NEAR(j2.controller.gains()->kd / expected.gains.kd, 1.0, 0.03);
  EXPECT_NEAR(j2.controller.gains()->mu / expected.gains.mu, 1.0, 0.03);
  EXPECT_EQ(j2.shaper.type, bolter::config::ShaperType::kZv);
  ASSERT_TRUE(j2.shaper.mode.has_value());
  EXPECT_THROW(ba::run_identify({bag.string(), "2", std::nullopt, "wcg=12"}), ba::SpecError);
}

// A real recording: the golden lockstep run of bolter-launch (tests/recorder/golden/cyclone.bag:
// the emulator's linear joints, the deployed controllers, planner and shaper, 0.15 s). The
// expected plant is the one the parameter file stored in the bag defines, read through
// common/config. The run's planned, shaped moves are smooth and short: they fix the model on
// these noise-free data but do not excite the hydraulic mode by the library's criterion, and the
// command says so.
TEST(IdentifyGoldenRecording, MatchesTheRecordedParameterFileAndReportsWeakExcitation) {
  const fs::path bag = fs::path(BOLTER_SOURCE_DIR) / "tests/recorder/golden/cyclone.bag";
  std::optional<bolter::config::Params> cfg;
  for (const auto& f : bolter::recorder::BagReader(bag).files()) {
    if (f.role == "params") cfg = bolter::config::parse_params(f.content, f.path);
  }
  ASSERT_TRUE(cfg.has_value()) << "no parameter file in " << bag;
  for (int j = 1; j <= 6; ++j) {
    SCOPED_TRACE(j);
    const auto& pc = cfg->joint(j).plant;
    ASSERT_EQ(pc.model, bolter::config::PlantModel::kLinear);
    ASSERT_EQ(pc.preset, bolter::config::PlantPreset::kPaper);
    bolter::plant::LinearPlant truth = bolter::plant::paper_plant();
    truth.velocity_gain *= pc.gain_scale;
    const auto r = ba::run_identify({bag.string(), std::to_string(j), std::nullopt, std::nullopt});
    ASSERT_EQ(r.exit_code, 0) << r.json.dump();
    EXPECT_EQ(r.json["tick_gaps"].get<int>(), 0);
    EXPECT_NEAR(r.json["velocity_gain"]["value"].get<double>() / truth.velocity_gain, 1.0, 0.03);
    EXPECT_NEAR(r.json["omega_h_rad_s"]["value"].get<double>() / truth.omega_h, 1.0, 0.05);
    EXPECT_NEAR(r.json["zeta_h"]["value"].get<double>() / truth.zeta_h, 1.0, 0.05);
    EXPECT_FALSE(r.json["excited"].get<bool>());
    EXPECT_NE(r.json["message"].get<std::string>().find("does not excite the hydraulic mode"),
              std::string::npos);
  }
  // No controller is designed on a mode the record does not determine.
  const auto r = ba::run_identify({bag.string(), "1", std::nullopt, "wcg=12,pm=70"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.json["reason"].get<std::string>().find("--retune refused"), std::string::npos);
  EXPECT_FALSE(r.json.contains("retune"));
}
