// `bolter-bag check` on a lockstep run an operator changed while it ran: bolter-console switches
// joint 3's feed-forward on (CHANGE_FEEDFORWARD, answered by its controller) and steps joint 1's
// load and payload (CHANGE_LOAD, answered by the plant emulator on bolter/plant_status) mid-run
// (commands/ffload-console.txt); the recording replays EQUAL with both changes at their ticks.
// Bad values are refused with the reason and change nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bolter/msgs.hpp>

#include "changed_run.hpp"

namespace br = bolter::recorder;
namespace msg = bolter::msg;
using namespace bolter::recorder::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

const std::string kBag = BOLTER_BAG_BINARY;
const fs::path kSourceDir = BOLTER_SOURCE_DIR_PATH;
constexpr int kExitRejected = 1;  // bolter-console: the service refused
constexpr int kExitUsage = 2;     // bolter-console: a malformed command
// ffload-console.txt: the ticks asked for; the run ends at 8.0 s (scenarios/ffload.txt) = tick
// 8000.
constexpr std::uint64_t kFeedForwardAt = 1500, kLoadAt = 1800, kEndTick = 8000;

class ChangedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_dir("ffload");
    // Joint 1 with a moving mass: the emulator gives its linear model the load path of eq. 1
    // (plant/load.hpp), so that it takes a load change. Everything else is the deployed file.
    auto params = slurp(kSourceDir / "deploy/params/joints.yaml");
    const std::string joint1 = "  1: {name: boom_lift}";
    const auto at = params.find(joint1);
    ASSERT_NE(at, std::string::npos);
    params.replace(at, joint1.size(),
                   "  1: {name: boom_lift, plant: {load: {moving_mass_kg: 2000.0}}}");
    std::ofstream(dir_ / "joints.yaml") << params;
    const auto deployment = relocated_deployment(kSourceDir, "ffload", dir_ / "joints.yaml", dir_);
    Child launch({BOLTER_LAUNCH_BINARY, deployment.string(), "--scenario",
                  (kSourceDir / "tests/recorder/scenarios/ffload.txt").string(), "--run-dir",
                  (dir_ / "run").string(), "--quiet"},
                 dir_ / "launch.log");
    ASSERT_TRUE(launch.wait_for_output("[recorder] READY", 60s)) << launch.output();
    const auto console = fmt::format("{} --params {} --timeout 20", BOLTER_CONSOLE_BINARY,
                                     (dir_ / "joints.yaml").string());
    const auto good =
        run(fmt::format("{} --file {}", console,
                        (kSourceDir / "tests/recorder/commands/ffload-console.txt").string()));
    EXPECT_EQ(good.exit_code, 0) << good.output;
    good_output_ = good.output;
    // While the run goes on: values the services refuse, and one the console's grammar does.
    out_of_range_ = run(fmt::format("{} load 1 2e7", console));
    no_load_path_ = run(fmt::format("{} load 2 -100", console));
    bad_payload_ = run(fmt::format("{} load 1 -5000 payload=2e6", console));
    unknown_mode_ = run(fmt::format("{} feedforward 3 jerk", console));
    EXPECT_EQ(launch.wait(), 0) << launch.output();
    recording_ = dir_ / "run" / "ffload.bag";
    ASSERT_TRUE(fs::exists(recording_)) << launch.output();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static inline fs::path dir_, recording_;
  static inline std::string good_output_;
  static inline RunResult out_of_range_, no_load_path_, bad_payload_, unknown_mode_;
};

}  // namespace

TEST_F(ChangedRun, BothChangesAcceptedAndInEffectMidRun) {
  EXPECT_THAT(good_output_, HasSubstr("feedforward 3 velocity at=1500: accepted"));
  EXPECT_THAT(good_output_, HasSubstr("load 1 -5000 payload=500 at=1800: accepted"));
  // The services take a change over at the first tick >= its at_tick, before the run ends.
  const auto ff = first_change_answer<msg::ControllerStatus>(recording_, "bolter/controller_status",
                                                             3, msg::CHANGE_ACCEPTED);
  ASSERT_TRUE(ff);
  EXPECT_GE(ff->tick, kFeedForwardAt);
  EXPECT_LT(ff->tick, kEndTick);
  const auto load = first_change_answer<msg::PlantStatus>(recording_, "bolter/plant_status", 1,
                                                          msg::CHANGE_ACCEPTED);
  ASSERT_TRUE(load);
  EXPECT_GE(load->tick, kLoadAt);
  EXPECT_LT(load->tick, kEndTick);
}

TEST_F(ChangedRun, ChecksAsEqualWithBothChangesReplayedAtTheirTicks) {
  const auto r = run(fmt::format("{} --no-progress check {}", kBag, recording_.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("EQUAL"));
  EXPECT_THAT(r.output, HasSubstr("parameter changes: 2 recorded, 0 different in the replay"));
}

TEST_F(ChangedRun, RefusesBadValuesNamingTheReason) {
  // plant.load.force_n's schema range is (-1e7, 1e7) N (common/config/PARAMETERS.md).
  EXPECT_EQ(out_of_range_.exit_code, kExitRejected) << out_of_range_.output;
  EXPECT_THAT(out_of_range_.output, HasSubstr("refused: force_n must be"));
  EXPECT_THAT(out_of_range_.output, HasSubstr("got 20000000"));
  // Joint 2 of the deployed file has no moving mass: its linear model has no force input.
  EXPECT_EQ(no_load_path_.exit_code, kExitRejected) << no_load_path_.output;
  EXPECT_THAT(no_load_path_.output,
              HasSubstr("refused: joint 2's linear model has no load path (give "
                        "plant.load.moving_mass_kg)"));
  // The payload travels in the message and is judged by the plant against the schema's range
  // of plant.load.payload_mass_kg, [0, 1e6) kg.
  EXPECT_EQ(bad_payload_.exit_code, kExitRejected) << bad_payload_.output;
  EXPECT_THAT(bad_payload_.output, HasSubstr("refused: payload_mass_kg must be"));
  EXPECT_THAT(bad_payload_.output, HasSubstr("got 2000000"));
  EXPECT_EQ(unknown_mode_.exit_code, kExitUsage) << unknown_mode_.output;
  EXPECT_THAT(unknown_mode_.output,
              HasSubstr("feedforward: unknown mode 'jerk' (none, velocity, acceleration)"));
  // The plant's refusals are recorded as such.
  const auto refused = first_change_answer<msg::PlantStatus>(recording_, "bolter/plant_status", 1,
                                                             msg::CHANGE_REFUSED);
  ASSERT_TRUE(refused);
  EXPECT_THAT(refused->reason, HasSubstr("force_n must be"));
}
