// `bolter-bag check` on a lockstep run an operator retuned while it ran: bolter-console changes
// joint 3's controller gains and joint 2's shaper mid-run (commands/retune-console.txt), the
// recorder records the requests and the services' answers, and the check replays both changes
// at the ticks they took effect at. The same recording without its requests is refused, and one
// with an altered request diverges right after the tick the change took effect.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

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
constexpr int kExitDiverged = 1;
constexpr int kExitBadInput = 2;
// retune-console.txt: the ticks asked for; the run ends at 4.0 s (retune.txt) = tick 4000.
constexpr std::uint64_t kGainsAt = 1500, kShaperAt = 2200, kEndTick = 4000;

void sql(const fs::path& bag, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(bag.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << ": " << statement;
  sqlite3_free(err);
  sqlite3_close(db);
}

// The first CHANGE_ACCEPTED answer of `joint` on a status topic.
template <class Status>
std::optional<ChangeAnswer> accepted(const fs::path& file, const std::string& topic, int joint) {
  return first_change_answer<Status>(file, topic, joint, msg::CHANGE_ACCEPTED);
}

class RetunedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_dir("retune");
    const auto deployment =
        relocated_deployment(kSourceDir, "retune", kSourceDir / "deploy/params/joints.yaml", dir_);
    // The launcher runs the system in this (isolated) network namespace: the console joins it.
    Child launch({BOLTER_LAUNCH_BINARY, deployment.string(), "--scenario",
                  (kSourceDir / "tests/recorder/scenarios/retune.txt").string(), "--run-dir",
                  (dir_ / "run").string(), "--quiet"},
                 dir_ / "launch.log");
    ASSERT_TRUE(launch.wait_for_output("[recorder] READY", 60s)) << launch.output();
    const auto console =
        run(fmt::format("{} --params {} --timeout 20 --file {}", BOLTER_CONSOLE_BINARY,
                        (kSourceDir / "deploy/params/joints.yaml").string(),
                        (kSourceDir / "tests/recorder/commands/retune-console.txt").string()));
    EXPECT_EQ(console.exit_code, 0) << console.output;
    EXPECT_EQ(launch.wait(), 0) << launch.output();
    recording_ = dir_ / "run" / "retune.bag";
    ASSERT_TRUE(fs::exists(recording_)) << launch.output();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path copy(const std::string& name) {
    const auto to = dir_ / name;
    fs::copy_file(recording_, to, fs::copy_options::overwrite_existing);
    return to;
  }
  static std::string check(const fs::path& bag, int& exit_code) {
    const auto r = run(fmt::format("{} --no-progress check {}", kBag, bag.string()));
    exit_code = r.exit_code;
    return r.output;
  }

  static inline fs::path dir_, recording_;
};

}  // namespace

TEST_F(RetunedRun, RecordsBothChangesTakingEffectMidRun) {
  // The services take a change over at the first tick >= its at_tick, before the run ends.
  const auto gains = accepted<msg::ControllerStatus>(recording_, "bolter/controller_status", 3);
  ASSERT_TRUE(gains);
  EXPECT_GE(gains->tick, kGainsAt);
  EXPECT_LT(gains->tick, kEndTick);
  const auto shaper = accepted<msg::ShaperStatus>(recording_, "bolter/shaper_status", 2);
  ASSERT_TRUE(shaper);
  EXPECT_GE(shaper->tick, kShaperAt);
  EXPECT_LT(shaper->tick, kEndTick);
}

TEST_F(RetunedRun, ChecksAsEqualWithBothChangesReplayedAtTheirTicks) {
  int rc = -1;
  const auto out = check(recording_, rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("EQUAL"));
  EXPECT_THAT(out, HasSubstr("parameter changes: 2 recorded, 0 different in the replay"));
}

TEST_F(RetunedRun, RefusesTheRecordingWithoutItsParameterChangeRequests) {
  const auto gains = accepted<msg::ControllerStatus>(recording_, "bolter/controller_status", 3);
  ASSERT_TRUE(gains);
  const auto bag = copy("removed.bag");
  sql(bag,
      "DELETE FROM samples WHERE topic_id = (SELECT id FROM topics WHERE name = "
      "'bolter/parameter_change')");
  int rc = -1;
  const auto out = check(bag, rc);
  EXPECT_EQ(rc, kExitBadInput) << out;
  EXPECT_THAT(out, HasSubstr(fmt::format("joint 3's controller took parameter change {} into "
                                         "effect at tick {}, but bolter/parameter_change holds "
                                         "no such request",
                                         gains->id, gains->tick)));
}

TEST_F(RetunedRun, DivergesAtTheChangesTickWhenTheRecordedGainIsAltered) {
  const auto gains = accepted<msg::ControllerStatus>(recording_, "bolter/controller_status", 3);
  ASSERT_TRUE(gains);
  const auto bag = copy("altered.bag");
  // Every recorded copy of joint 3's gain request: kp 0.16 -> 0.15.
  std::vector<std::pair<std::int64_t, std::vector<std::byte>>> rows;
  {
    const br::BagReader reader(bag);
    br::SampleFilter f;
    f.topic_ids = {reader.find_topic("bolter/parameter_change")->id};
    reader.for_each_sample(f, [&](const br::SampleView& v) {
      msg::ParameterChange m;
      if (br::decode(v.data, m) && m.kind() == msg::CHANGE_SET_GAINS && m.joint() == 3) {
        m.kp(0.15);
        rows.emplace_back(v.id, br::encode(m));
      }
      return true;
    });
  }
  ASSERT_FALSE(rows.empty());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(bag.c_str(), &db), SQLITE_OK);
  for (const auto& [id, data] : rows) {
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE samples SET data = ? WHERE id = ?", -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_blob(st, 1, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 2, id);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  int rc = -1;
  const auto out = check(bag, rc);
  EXPECT_EQ(rc, kExitDiverged) << out;
  // Up to the change's tick T the replay runs the recorded laws on the recorded inputs. At T the
  // controller adopts the change bumplessly (discrete_controller.hpp: that sample's output
  // equals the old law's, the difference going into the transfer bias), so T's command is still
  // the recorded one; from T + 1 the altered kp acts on a non-zero error (mid-move), and the
  // joint states follow one tick after the commands.
  EXPECT_THAT(out, HasSubstr(fmt::format("FIRST DIVERGENCE: bolter/valve_command [3] tick {} ",
                                         gains->tick + 1)));
  // The change itself still took effect at its tick: only its content differs.
  EXPECT_THAT(out, HasSubstr("parameter changes: 2 recorded, 0 different in the replay"));
}
