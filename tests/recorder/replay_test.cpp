// Replay testing with real processes: `bolter-bag check` on the golden recordings detects a
// changed controller gain (and accepts it only within a tolerance covering its largest
// deviation), refuses recordings it cannot replay, and `bolter-bag play` republishes a recording
// that a recorder on the other vendor receives sample for sample. Each case is its own ctest test
// (CMakeLists.txt).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>

#include "../../services/recorder/test/process_support.hpp"
#include "bolter/bag/bag_tools.hpp"
#include "bolter/config/params.hpp"
#include "bolter/recorder/bag.hpp"

namespace br = bolter::recorder;
namespace bb = bolter::bag;
using namespace bolter::recorder::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

const std::string kBag = BOLTER_BAG_BINARY;
const std::string kRecorder = BOLTER_RECORDER_BINARY;
const fs::path kSourceDir = BOLTER_SOURCE_DIR_PATH;
const fs::path kGolden = kSourceDir / "tests/recorder/golden/cyclone.bag";
const fs::path kGoldenDeployment = kSourceDir / "tests/recorder/deployments/golden-cyclone.yaml";
constexpr int kExitDiverged = 1;
constexpr int kExitBadInput = 2;

// deploy/params/joints.yaml with joint 3's proportional gain changed.
fs::path params_with_changed_gain(const fs::path& dir) {
  auto text = slurp(kSourceDir / "deploy/params/joints.yaml");
  const std::string from = "3: {name: boom_extend}";
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "the parameter file changed: update this test";
  text.replace(pos, from.size(),
               "3: {name: boom_extend, controller: {gains: {kp: 0.16, kd: 0.1, mu: 0.5}}}");
  const auto file = dir / "changed-gain.yaml";
  std::ofstream(file) << text;
  return file;
}

std::string check_command(const std::string& extra) {
  return fmt::format("{} --no-progress check {} --deployment {} {}", kBag, kGolden.string(),
                     kGoldenDeployment.string(), extra);
}

}  // namespace

TEST(ReplayCheck, DetectsAChangedControllerGainAndNamesTheFirstDivergence) {
  const auto dir = fresh_dir("changed-gain");
  const auto params = params_with_changed_gain(dir);
  const auto r = run(check_command("--params " + params.string()));
  EXPECT_EQ(r.exit_code, kExitDiverged) << r.output;
  // The gain acts on joint 3's command first; its state follows one tick later.
  EXPECT_THAT(r.output, HasSubstr("FIRST DIVERGENCE: bolter/valve_command [3] tick "));
  EXPECT_THAT(r.output, HasSubstr("field spool_command"));
  EXPECT_THAT(r.output, HasSubstr("largest deviation: "));
  EXPECT_THAT(r.output, HasSubstr("DIVERGED"));
  fs::remove_all(dir);
}

// The tolerance decides at the largest deviation the changed gain causes: an exact check
// reports it (d), a tolerance just above d accepts the replay, one of d / 2 rejects it, naming
// a first divergence larger than d / 2 and no larger than d.
TEST(ReplayCheck, AcceptsTheChangedGainExactlyWhenTheToleranceCoversItsLargestDeviation) {
  const auto dir = fresh_dir("tolerance");
  const auto params = params_with_changed_gain(dir);
  const auto exact = run(check_command("--params " + params.string()));
  ASSERT_EQ(exact.exit_code, kExitDiverged) << exact.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(exact.output, m, std::regex("largest deviation: ([0-9.e+-]+) ")))
      << exact.output;
  const double d = std::stod(m[1].str());
  // Far below the whole range of the commands ([-1, 1]) and above 0: the gain changed
  // something, and a tolerance of 2 would accept any replay at all.
  ASSERT_GT(d, 0.0);
  ASSERT_LT(d, 0.5) << exact.output;

  // Printed with 6 significant digits: 1.001 d is above the exact value.
  const auto above =
      run(check_command(fmt::format("--params {} --tolerance {:.6g}", params.string(), 1.001 * d)));
  EXPECT_EQ(above.exit_code, 0) << above.output;
  EXPECT_THAT(above.output, HasSubstr("EQUAL"));

  const auto half_text = fmt::format("{:.6g}", 0.5 * d);
  const auto half =
      run(check_command(fmt::format("--params {} --tolerance {}", params.string(), half_text)));
  EXPECT_EQ(half.exit_code, kExitDiverged) << half.output;
  EXPECT_THAT(half.output, HasSubstr("tolerance " + half_text));
  ASSERT_TRUE(std::regex_search(half.output, m,
                                std::regex("FIRST DIVERGENCE: .* \\(deviation ([0-9.e+-]+)\\)")))
      << half.output;
  const double first = std::stod(m[1].str());
  EXPECT_GT(first, 0.5 * d) << half.output;
  EXPECT_LE(first, d * (1 + 1e-5)) << half.output;
  fs::remove_all(dir);
}

TEST(ReplayCheck, RefusesRecordingsItCannotReplay) {
  const auto dir = fresh_dir("refuse");
  {
    br::BagWriter w(dir / "realtime.bag");
    w.set_metadata("mode", "realtime");
    w.finish();
  }
  auto r = run(fmt::format("{} check {}", kBag, (dir / "realtime.bag").string()));
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_THAT(r.output, HasSubstr("lockstep recordings only (this one is 'realtime')"));
  {
    br::BagWriter w(dir / "nodeployment.bag");
    w.set_metadata("mode", "lockstep");
    w.finish();
  }
  r = run(fmt::format("{} check {}", kBag, (dir / "nodeployment.bag").string()));
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds no deployment file"));
  fs::remove_all(dir);
}

class PlayOnVendor : public ::testing::TestWithParam<std::string> {};

TEST_P(PlayOnVendor, RepublishesEverySampleForARecorderOnTheOtherVendor) {
  const std::string player = GetParam();
  const std::string recorder = player == "fast" ? "cyclone" : "fast";
  constexpr double kRate = 0.5;  // half speed: the recorded run took a few hundred ms
  const auto dir = fresh_dir("play-" + player);
  Child rec({kRecorder, "--out", (dir / "played.bag").string(), "--dds-vendor", recorder,
             "--topics", "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command",
             // Reliable on both sides: over best-effort the ASan stage lost 5 valve commands
             // of one tick once (a starved receiver), which says nothing about play.
             "--reliable-control", "--expect", "bolter/joint_state=1", "--expect",
             "bolter/valve_command=1"},
            dir / "recorder.log");
  const auto r = run(
      fmt::format("{} --no-progress play {} --reliable --dds-vendor {} --rate {} --wait-ms 2500",
                  kBag, kGolden.string(), player, kRate));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(rec.output(), HasSubstr("READY")) << "the recorder matched the player in time";
  rec.signal(SIGTERM);
  ASSERT_EQ(rec.wait(), 0) << rec.output();

  const br::BagReader golden(kGolden), played(dir / "played.bag");
  const auto result = bb::compare(golden, played, {});
  EXPECT_TRUE(result.equal()) << bb::format_compare(result, {});
  EXPECT_GT(result.compared_samples, 1000u);
  // The recorded timing, stretched by 1 / rate. Never faster than that; not slower either, a
  // real-time property that a sanitized build (player and recorder several times slower, about
  // 1 800 samples sent reliably in 0.34 s) cannot keep: there only the lower bound is checked.
  const auto gs = br::analyze(golden), ps = br::analyze(played);
  EXPECT_EQ(ps.samples, gs.samples);
  const double want_s = gs.duration_s() / kRate, slack_s = 0.05 + 0.2 * want_s;
  EXPECT_GE(ps.duration_s(), want_s - slack_s);
#if !defined(BOLTER_ASAN)
  EXPECT_LE(ps.duration_s(), want_s + slack_s);
#endif
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, PlayOnVendor, ::testing::Values("cyclone", "fast"));

namespace {

// A fresh lockstep recording of the golden scenario that also holds `topic` (the shaped
// references, the controllers' second input; their statuses), on Cyclone.
fs::path record_golden_with(const fs::path& dir, const std::string& topic) {
  auto yaml = slurp(kGoldenDeployment);
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto pos = yaml.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    yaml.replace(pos, from.size(), to);
  };
  replace("bolter/valve_command\",", "bolter/valve_command," + topic + "\",");
  replace("tests/recorder/deployments/golden-cyclone.yaml", kGoldenDeployment.string());
  replace("../../../deploy/params/joints.yaml",
          (kSourceDir / "deploy/params/joints.yaml").string());
  replace("services/recorder/dds/cyclonedds-recorder.xml",
          (kSourceDir / "services/recorder/dds/cyclonedds-recorder.xml").string());
  std::ofstream(dir / "deployment.yaml") << yaml;
  const auto r = run(fmt::format("{} {} --scenario {} --run-dir {} --quiet", BOLTER_LAUNCH_BINARY,
                                 (dir / "deployment.yaml").string(),
                                 (kSourceDir / "tests/recorder/scenarios/golden.txt").string(),
                                 (dir / "run").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "run" / "golden.bag";
}

// The samples of `topic` in a recording whose tick is a multiple of `every`, byte for byte.
std::multiset<std::string> samples_of(const br::BagReader& bag, const std::string& topic,
                                      std::uint64_t every = 1) {
  std::multiset<std::string> out;
  const auto* t = bag.find_topic(topic);
  if (t == nullptr) return out;
  br::SampleFilter f;
  f.topic_ids = {t->id};
  bag.for_each_sample(f, [&](const br::SampleView& v) {
    if (v.tick && *v.tick % every == 0)
      out.emplace(reinterpret_cast<const char*>(v.data.data()), v.data.size());
    return true;
  });
  return out;
}

}  // namespace

TEST(PlayViews, WritesEachStreamsViewTopicAsItsWritersDo) {
  // The golden run's writers put every joint state of a tick that is a multiple of
  // P = 1 / (view_rate_hz x sample_time_s) also on bolter/joint_state/view (50 Hz of the shipped
  // profile; the sample time is the recording's parameter file's). Played, the view topic
  // carries exactly those samples, byte for byte, and no other.
  const auto dir = fresh_dir("play-views");
  Child rec(
      {kRecorder, "--out", (dir / "views.bag").string(), "--topics", "bolter/joint_state/view",
       "--reliable-control", "--expect", "bolter/joint_state/view=1"},
      dir / "recorder.log");
  const auto r = run(
      fmt::format("{} --no-progress play {} --reliable --wait-ms 2500", kBag, kGolden.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  rec.signal(SIGTERM);
  ASSERT_EQ(rec.wait(), 0) << rec.output();

  const br::BagReader golden(kGolden), views(dir / "views.bag");
  double sample_time_s = 0;
  for (const auto& f : golden.files())
    if (f.role == "params")
      sample_time_s = bolter::config::parse_params(f.content, "p").sample_time_s();
  ASSERT_GT(sample_time_s, 0) << "the golden recording holds its parameter file";
  const auto period = static_cast<std::uint64_t>(std::llround(1.0 / (50.0 * sample_time_s)));
  const auto want = samples_of(golden, "bolter/joint_state", period);
  const auto got = samples_of(views, "bolter/joint_state/view", 1);
  EXPECT_GT(want.size(), 6u * 5u) << "the golden run spans several view periods";
  EXPECT_EQ(got.size(), want.size());
  EXPECT_TRUE(got == want) << "the view samples are not the golden joint states of every " << period
                           << "th tick";
  fs::remove_all(dir);
}

TEST(PlayViews, WritesEveryControllerStatusToItsView) {
  // The controllers write every status (each 50 ticks: below the view rate) to
  // bolter/controller_status/view as well (transport_profile.hpp view_period_of). Played, the
  // view carries exactly the recording's statuses, byte for byte.
  const auto dir = fresh_dir("play-status-view");
  const auto bag = record_golden_with(dir, "bolter/controller_status");
  ASSERT_TRUE(fs::exists(bag));
  Child rec({kRecorder, "--out", (dir / "views.bag").string(), "--topics",
             "bolter/controller_status/view", "--reliable-control", "--expect",
             "bolter/controller_status/view=1"},
            dir / "recorder.log");
  const auto r =
      run(fmt::format("{} --no-progress play {} --reliable --wait-ms 2500", kBag, bag.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  rec.signal(SIGTERM);
  ASSERT_EQ(rec.wait(), 0) << rec.output();
  const auto want = samples_of(br::BagReader(bag), "bolter/controller_status");
  const auto got = samples_of(br::BagReader(dir / "views.bag"), "bolter/controller_status/view");
  // A status a joint at least (each controller's main thread writes one as its state's tick
  // enters a block of 50; the 150-tick lockstep run may pass a block between two looks).
  EXPECT_GE(want.size(), 6u);
  EXPECT_EQ(got.size(), want.size());
  EXPECT_TRUE(got == want) << "the view samples are not the recorded controller statuses";
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- one component
TEST(ComponentReplay, AControllerFedItsRecordedInputsRepeatsItsCommandsAndAChangedGainDoesNot) {
  const auto dir = fresh_dir("component");
  const auto bag = record_golden_with(dir, "bolter/reference");
  ASSERT_TRUE(fs::exists(bag));
  {
    // Recorded from the build tree with files outside it: the bag names them by file name only,
    // and its command line holds none of the recording machine's directories.
    br::BagReader reader(bag);
    std::map<std::string, std::string> names;
    for (const auto& f : reader.files()) names[f.role] = f.path;
    EXPECT_EQ(names["deployment"], "golden-cyclone.yaml");  // --deployment kGoldenDeployment
    EXPECT_EQ(names["params"], "joints.yaml");
    const auto cmd = reader.metadata().at("command_line");
    EXPECT_THAT(cmd, Not(HasSubstr(dir.string()))) << cmd;
    EXPECT_THAT(cmd, Not(HasSubstr(kSourceDir.string()))) << cmd;
    EXPECT_THAT(cmd, HasSubstr("--out golden.bag")) << cmd;
  }
  auto r = run(fmt::format("{} --no-progress check-component {} --joint 3", kBag, bag.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("fed 150 recorded ticks"));
  EXPECT_THAT(r.output, HasSubstr("EQUAL"));
  r = run(fmt::format("{} --no-progress check-component {} --joint 3 --params {}", kBag,
                      bag.string(), params_with_changed_gain(dir).string()));
  EXPECT_EQ(r.exit_code, kExitDiverged) << r.output;
  EXPECT_THAT(r.output, HasSubstr("FIRST DIVERGENCE: bolter/valve_command [3] tick "));
  // Joint 2's controller is unchanged by joint 3's gain.
  r = run(fmt::format("{} --no-progress check-component {} --joint 2 --params {}", kBag,
                      bag.string(), params_with_changed_gain(dir).string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- the committed recordings
// The golden recordings name their files relative to the repository (regenerate-golden.sh runs
// from its root) and keep no absolute path of the machine that recorded them.
TEST(GoldenRecordings, StoreNoAbsolutePathOfTheRecordingMachine) {
  for (const char* name : {"cyclone", "mixed"}) {
    br::BagReader bag(kSourceDir / "tests/recorder/golden" / (std::string(name) + ".bag"));
    std::map<std::string, std::string> files;
    for (const auto& f : bag.files()) files[f.role] = f.path;
    EXPECT_EQ(files["deployment"],
              "tests/recorder/deployments/golden-" + std::string(name) + ".yaml");
    EXPECT_EQ(files["params"], "deploy/params/joints.yaml");
    for (const auto& [key, value] : bag.metadata()) {
      std::istringstream words(value);
      for (std::string w; words >> w;) {
        const auto eq = w.find('=');
        const auto v = eq == std::string::npos ? w : w.substr(eq + 1);
        EXPECT_FALSE(!v.empty() && v.front() == '/') << name << ": " << key << ": " << w;
      }
    }
  }
}
