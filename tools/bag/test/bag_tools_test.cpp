// bolter-bag's logic on synthetic recordings (no DDS): compare, replay plan, replay deployment,
// export, info; and the binary's behaviour on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/replay_policy.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace fs = std::filesystem;
namespace br = bolter::recorder;
namespace bb = bolter::bag;
namespace msg = bolter::msg;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

constexpr double kTs = 0.001;

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() / ("bolter-bag-tools-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& n) const { return path_ / n; }

 private:
  fs::path path_;
};

struct Run {
  std::uint64_t ticks = 5;
  double gain = 1.0;           // command = gain * position (a stand-in controller)
  std::uint64_t skip_seq = 0;  // a joint-state seq never recorded (a loss)
  std::uint64_t extra_resend_tick = 99;
};

// A lockstep-like recording: two joints, states and commands per tick, two goals (one rejected).
void write_run(const fs::path& file, const Run& r) {
  br::BagWriter w(file);
  w.set_metadata("mode", "lockstep");
  const auto ts = w.add_topic("bolter/joint_state", "bolter::msg::JointState", "", "q");
  const auto tc = w.add_topic("bolter/valve_command", "bolter::msg::ValveCommand", "", "q");
  const auto tg = w.add_topic("bolter/goal", "bolter::msg::OperatorGoal", "", "q");
  const auto tgs = w.add_topic("bolter/goal_status", "bolter::msg::GoalStatus", "", "q");
  w.begin();
  const auto plant = w.add_writer(ts, "aa");
  const auto ctl = w.add_writer(tc, "bb");
  const auto launcher = w.add_writer(tg, "cc");
  const auto planner = w.add_writer(tgs, "dd");
  std::vector<std::vector<std::byte>> keep;
  auto add = [&](std::int64_t topic, std::int64_t writer, std::uint64_t seq, std::uint64_t tick,
                 std::vector<std::byte> bytes) {
    keep.push_back(std::move(bytes));
    w.add_sample(
        {topic, writer, static_cast<std::int64_t>(tick) * 1000000,
         static_cast<std::int64_t>(tick) * 1000000 + static_cast<std::int64_t>(keep.size()), seq,
         tick, keep.back()});
  };
  msg::OperatorGoal g;
  g.header().tick(1);
  g.goal_id(1);
  g.kind(msg::GOAL_MOVE_JOINTS);
  g.target({0.2, 0.45, 0.2, 0.45, 0.45, 0.1 + 0.2});
  g.duration_s(1.0);
  add(tg, launcher, 1, 1, br::encode(g));
  add(tg, launcher, 1, 1, br::encode(g));  // a re-delivery collapses by goal_id
  msg::OperatorGoal bad = g;
  bad.header().tick(3);
  bad.goal_id(2);
  bad.kind(msg::GOAL_JOG);
  bad.jog_joint(7);
  bad.jog_velocity(-0.05);
  add(tg, launcher, 2, 3, br::encode(bad));
  msg::GoalStatus rejected;
  rejected.goal_id(2);
  rejected.state(msg::GOAL_REJECTED);
  add(tgs, planner, 1, 3, br::encode(rejected));
  std::uint64_t cseq = 0;
  for (std::uint64_t k = 0; k < r.ticks; ++k) {
    for (std::uint8_t j = 1; j <= 2; ++j) {
      msg::JointState s;
      s.joint(j);
      s.header().seq(k + 1);  // per instance, as the plant emulator numbers them
      s.header().tick(k);
      s.position(0.1 * static_cast<double>(k) + j);
      if (!(j == 1 && k + 1 == r.skip_seq)) add(ts, plant, k + 1, k, br::encode(s));
      msg::ValveCommand c;
      c.joint(j);
      c.header().seq(++cseq);
      c.header().tick(k);
      c.state_tick(k);
      c.spool_command(r.gain * s.position());
      add(tc, ctl, cseq, k, br::encode(c));
      if (k == r.extra_resend_tick) {  // a re-send: same content, new number
        c.header().seq(++cseq);
        add(tc, ctl, cseq, k, br::encode(c));
      }
    }
  }
  w.commit();
  w.finish();
}

}  // namespace

TEST(Compare, IdenticalRunsAreEqualEvenWithResendsRenumbered) {
  TempDir dir;
  write_run(dir / "a.bag", {});
  write_run(dir / "b.bag", {.extra_resend_tick = 2});
  const br::BagReader a(dir / "a.bag"), b(dir / "b.bag");
  const auto r = bb::compare(a, b, {});
  EXPECT_TRUE(r.equal()) << bb::format_compare(r, {});
  EXPECT_EQ(r.compared_samples, 20u);
  ASSERT_TRUE(r.largest);
  EXPECT_EQ(r.largest->deviation, 0.0);
}

TEST(Compare, ReportsTheFirstDivergenceAndTheLargestDeviation) {
  TempDir dir;
  write_run(dir / "a.bag", {});
  write_run(dir / "b.bag", {.gain = 1.001});
  const br::BagReader a(dir / "a.bag"), b(dir / "b.bag");
  const auto r = bb::compare(a, b, {});
  EXPECT_FALSE(r.equal());
  ASSERT_TRUE(r.first);
  EXPECT_EQ(r.first->topic, "bolter/valve_command");
  EXPECT_EQ(r.first->key, "1");
  EXPECT_EQ(r.first->tick, 0u);
  EXPECT_EQ(r.first->field, "spool_command");
  EXPECT_EQ(r.first->expected, "1");
  EXPECT_EQ(std::stod(r.first->actual), 1.001);
  ASSERT_TRUE(r.largest);
  EXPECT_EQ(r.largest->tick, 4u);  // the largest command, 1.001 * (0.4 + 2)
  EXPECT_EQ(r.largest->key, "2");
  EXPECT_NEAR(r.largest->deviation, 0.001 * 2.4, 1e-12);
  EXPECT_EQ(r.divergent_values, 10u);
  const auto text = bb::format_compare(r, {});
  EXPECT_THAT(text, HasSubstr("FIRST DIVERGENCE: bolter/valve_command [1] tick 0 field "
                              "spool_command: recorded 1, replay 1.0009999999999999"));
  bb::CompareOptions loose;
  loose.tolerance = 0.01;
  EXPECT_TRUE(bb::compare(a, b, loose).equal());
  loose.tolerance = 0.0022;
  EXPECT_EQ(bb::compare(a, b, loose).divergent_values, 2u)
      << "only |du| > 0.0022: ticks 3, 4 of joint 2";
}

TEST(Compare, CountsSamplesMissingFromTheReplayAndExtraOnes) {
  TempDir dir;
  write_run(dir / "a.bag", {});
  write_run(dir / "short.bag", {.ticks = 4});
  write_run(dir / "long.bag", {.ticks = 6});
  const br::BagReader a(dir / "a.bag"), s(dir / "short.bag"), l(dir / "long.bag");
  const auto r = bb::compare(a, s, {});
  EXPECT_EQ(r.missing, 4u);
  EXPECT_EQ(r.first_missing, "bolter/joint_state [1] tick 4");
  EXPECT_EQ(bb::compare(a, l, {}).extra, 4u);
  EXPECT_THAT(bb::format_compare(r, {}), HasSubstr("MISSING in the replay: 4 samples"));
}

TEST(ReplayPlan, TurnsTheRecordedGoalsIntoAScenarioEndingWhereTheRunEnded) {
  TempDir dir;
  write_run(dir / "a.bag", {});
  const auto plan = bb::replay_plan(br::BagReader(dir / "a.bag"), kTs);
  EXPECT_EQ(plan.goals, 2u);
  EXPECT_EQ(plan.ticks, 5u);
  // Canonical goal lines (common/goals/README.md): shortest round-trip numbers, so 0.1 + 0.2
  // keeps its last digit; ticks 1, 3 and 5 of 1 ms.
  EXPECT_THAT(plan.scenario,
              HasSubstr("\n0.001 move 0.2 0.45 0.2 0.45 0.45 0.30000000000000004 duration 1\n"));
  EXPECT_THAT(plan.scenario, HasSubstr("\n0.003 jog 7 -0.05 expect-reject\n"));
  EXPECT_THAT(plan.scenario, HasSubstr("\n0.005 end\n"));
}

TEST(ReplayPlan, ARecordingOfTwoBoomsReplaysEachArmsGoalsInTheirOrder) {
  TempDir dir;
  {
    br::BagWriter w(dir / "two.bag");
    w.set_metadata("mode", "lockstep");
    w.begin();
    std::vector<std::vector<std::byte>> keep;
    std::int64_t n = 0;
    // Goal 1 to the left boom, goal 2 to the right one, both at tick 1; 4 ticks of states each.
    for (const std::string arm : {"right", "left"}) {
      const auto ts =
          w.add_topic("bolter/" + arm + "/joint_state", "bolter::msg::JointState", "", "q");
      const auto tg = w.add_topic("bolter/" + arm + "/goal", "bolter::msg::OperatorGoal", "", "q");
      const auto plant = w.add_writer(ts, arm + "-plant");
      const auto launcher = w.add_writer(tg, arm + "-launcher");
      const auto add = [&](std::int64_t topic, std::int64_t writer, std::uint64_t tick,
                           std::vector<std::byte> bytes) {
        keep.push_back(std::move(bytes));
        ++n;
        w.add_sample({topic, writer, n, n, static_cast<std::uint64_t>(n), tick, keep.back()});
      };
      msg::OperatorGoal g;
      g.header().tick(1);
      g.goal_id(arm == "left" ? 1 : 2);
      g.kind(msg::GOAL_NAMED_POSE);
      g.pose_name(arm == "left" ? "drill" : "home");
      add(tg, launcher, 1, br::encode(g));
      for (std::uint64_t k = 0; k < 4; ++k) {
        msg::JointState s;
        s.joint(1);
        s.header().tick(k);
        add(ts, plant, k, br::encode(s));
      }
    }
    w.commit();
    w.finish();
  }
  const br::BagReader bag(dir / "two.bag");
  EXPECT_EQ(bb::recorded_arms(bag), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(bb::arm_topics({"bolter/joint_state", "bolter/emergency_stop"}, {"left", "right"}),
            (std::vector<std::string>{"bolter/left/joint_state", "bolter/right/joint_state",
                                      "bolter/emergency_stop"}));
  const auto plan = bb::replay_plan(bag, kTs);
  EXPECT_EQ(plan.goals, 2u);
  EXPECT_EQ(plan.ticks, 4u);
  // By goal id (the order the launcher sent them in), each line naming its arm.
  EXPECT_THAT(plan.scenario, HasSubstr("\n0.001 left: pose drill\n0.001 right: pose home\n"));
  EXPECT_THAT(plan.scenario, HasSubstr("\n0.004 end\n"));
}

TEST(ReplayDeployment, ReplacesTheRecorderAndPinsParametersAndPaths) {
  const std::string yaml = R"(name: x
mode: lockstep
params: ../params/joints.yaml
geometry: ../params/boom-geometry.yaml
transport_profile: /etc/bolter/profile.yaml
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}"]
  - name: helper
    service: ../bin/helper
  - name: recorder
    service: bolter-recorder
    args: [--out, old.bag]
)";
  const auto out =
      bb::replay_deployment(yaml, "/deploy/d/x.yaml", "/tmp/p.yaml", {"--out", "/tmp/new.bag"});
  EXPECT_THAT(out, HasSubstr("params: /tmp/p.yaml"));
  EXPECT_THAT(out, HasSubstr("/deploy/bin/helper"));
  // The files it names, relative to its folder, as they were for the run it describes.
  EXPECT_THAT(out, HasSubstr("geometry: /deploy/params/boom-geometry.yaml"));
  EXPECT_THAT(out, HasSubstr("transport_profile: /etc/bolter/profile.yaml"));
  EXPECT_THAT(out, HasSubstr("/tmp/new.bag"));
  EXPECT_THAT(out, Not(HasSubstr("old.bag")));
  EXPECT_THAT(out, HasSubstr("\"{mode}\""));
  EXPECT_THROW(bb::replay_deployment("just text", "/x.yaml", "/p.yaml", {}), br::BagError);
}

namespace {
// A stored deployment as the recorder keeps it (the golden ones' shape).
const std::string kStored = R"(name: golden
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    vendor: fast
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{run_dir}/golden.bag", --dds-config, /etc/x.xml]
)";

std::string stored_with(const std::string& from, const std::string& to) {
  auto s = kStored;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}
}  // namespace

TEST(ReplayPolicy, RebuildsAStoredDeploymentFromTheAllowListOnly) {
  const auto out = bb::trusted_replay_deployment(kStored, "r.bag: stored deployment", "/w/p.yaml",
                                                 {"--out", "/w/replay.bag"});
  EXPECT_THAT(out.yaml, HasSubstr("params: /w/p.yaml"));
  EXPECT_THAT(out.yaml, HasSubstr("service: bolter-plant-emulator"));
  EXPECT_THAT(out.yaml, HasSubstr("\"{run_dir}/plant.csv\""));
  EXPECT_THAT(out.yaml, HasSubstr("/w/replay.bag"));
  EXPECT_THAT(out.yaml, Not(HasSubstr("/etc/x.xml")));  // the stored recorder is dropped
  EXPECT_THAT(out.yaml, Not(HasSubstr("joints.yaml")));
  EXPECT_TRUE(out.mixed_vendors);
}

TEST(ReplayPolicy, AStoredTransportProfileIsReplacedByTheReplaysCopy) {
  const auto stored = stored_with("processes:", "transport_profile: /elsewhere/x.yaml\nprocesses:");
  const auto out = bb::trusted_replay_deployment(stored, "r.bag: stored deployment", "/w/p.yaml",
                                                 {}, "/w/transport_profile.yaml");
  EXPECT_THAT(out.yaml, HasSubstr("transport_profile: /w/transport_profile.yaml"));
  EXPECT_THAT(out.yaml, Not(HasSubstr("/elsewhere/x.yaml")));
  EXPECT_THAT(out.yaml, HasSubstr("\"{profile}\""));  // in the common args of every process
  try {
    bb::trusted_replay_deployment(stored, "r.bag: stored deployment", "/w/p.yaml", {});
    ADD_FAILURE() << "accepted without a recorded profile";
  } catch (const br::BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("transport_profile: the recording holds no transport profile"));
  }
  // A process may name the replay's profile only as {profile}.
  const auto own = stored_with("args: [--joint", "args: [--profile, /tmp/p.yaml, --joint");
  try {
    bb::trusted_replay_deployment(own, "r.bag: stored deployment", "/w/p.yaml", {});
    ADD_FAILURE() << "accepted a profile path";
  } catch (const br::BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the transport profile of a replay is its own ({profile})"));
  }
}

TEST(ReplayPolicy, RefusesWhatARecordingMayNotNameAndNamesTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {stored_with("service: bolter-plant-emulator", "service: /bin/sh"),
       "processes[0].service: '/bin/sh' is not a service a replay runs"},
      {stored_with("service: bolter-plant-emulator", "service: ../bin/bolter-plant-emulator"),
       "processes[0].service: '../bin/bolter-plant-emulator'"},
      {stored_with("\"{run_dir}/plant.csv\"", "/tmp/plant.csv"),
       "processes[0] 'plant_emulator'.args[5] (value of --record): '/tmp/plant.csv' is a path "
       "outside"},
      {stored_with("\"{run_dir}/plant.csv\"", "\"{run_dir}/a/../../x\""),
       "'..' is not a plain file or directory name"},
      {stored_with("--ticks, \"{ticks}\"", "--ticks, \"{record_dir}\""),
       "(value of --ticks): '{record_dir}' is not a number"},
      {stored_with("args: [--joint", "args: [--dds-config, /x.xml, --joint"),
       "processes[1] 'joint_controller.{joint}'.args[0]: '--dds-config' is not an option a replay "
       "passes to bolter-joint-controller"},
      {stored_with("args: [--joint", "args: [--force-unstable, --joint, \"{joint}\", x, --joint"),
       "args[3]: 'x' is not an option"},
      {stored_with("name: plant_emulator", "name: ../plant"), "processes[0].name: '../plant'"},
      {stored_with("mode: lockstep", "mode: realtime"), "mode: a replay runs in lockstep only"},
      {stored_with("vendor: fast", "vendor: other"),
       "processes[1] 'joint_controller.{joint}'.vendor: 'other' is not fast or cyclone"},
      {stored_with("processes:", "security: {pki: /x}\nprocesses:"), "security: not taken from"},
      {stored_with("name: golden", "name: " + std::string(300, 'g')), "name: 300 bytes"},
      {stored_with("name: golden", "name: \"g\\e[2J\""), "name: 'g\\x1b[2J' holds a control"},
      {stored_with("name: golden", "name: g\xff"), "content: not UTF-8 text"},
      {"processes: " + std::string(40, '[') + std::string(40, ']'), "content: nested 40 levels"},
  };
  for (const auto& [yaml, expected] : cases) {
    try {
      bb::trusted_replay_deployment(yaml, "r.bag: stored deployment", "/w/p.yaml", {});
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const br::BagError& e) {
      EXPECT_THAT(e.what(), HasSubstr("r.bag: stored deployment: ")) << yaml;
      EXPECT_THAT(e.what(), HasSubstr(expected)) << yaml;
    }
  }
}

TEST(ReplayPolicy, AStoredDeploymentOfTwoBoomsKeepsItsArmsAndPerArmEntries) {
  const std::string stored = R"(name: two
mode: lockstep
arms: [{name: right}, {name: left}]
processes:
  - name: "{arm}.plant"
    service: bolter-plant-emulator
    arms: all
    args: [--record, "{run_dir}/plant-{arm}.csv"]
  - name: "{arm}.c.{joint}"
    service: bolter-joint-controller
    arms: [left]
    joints: [1, 2]
)";
  const auto out = bb::trusted_replay_deployment(stored, "r.bag: stored deployment", "/w/p.yaml",
                                                 {"--out", "/w/replay.bag"});
  const YAML::Node root = YAML::Load(out.yaml);
  ASSERT_EQ(root["arms"].size(), 2u);
  EXPECT_EQ(root["arms"][1]["name"].as<std::string>(), "left");
  EXPECT_EQ(root["processes"][0]["arms"].size(), 2u);  // "all", spelled out
  EXPECT_EQ(root["processes"][1]["arms"][0].as<std::string>(), "left");
  EXPECT_THAT(out.yaml, HasSubstr("\"{run_dir}/plant-{arm}.csv\""));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"arms: [{name: Right}]\nprocesses: [{service: bolter-shaper}]",
       "arms[0].name: an arm's name"},
      {"arms: [{name: a, params: /x.yaml}]\nprocesses: [{service: bolter-shaper}]",
       "arms[0].params: not taken from a recording"},
      {"arms: [{name: a}, {name: a}]\nprocesses: [{service: bolter-shaper}]",
       "a second arm called 'a'"},
      {"processes: [{name: \"{arm}.s\", service: bolter-shaper, arms: all}]",
       "processes[0] '{arm}.s'.arms: the deployment has no arms section"},
      {"arms: [{name: a}]\nprocesses: [{name: \"{arm}.s\", service: bolter-shaper, arms: [b]}]",
       "'b' is not one of the deployment's arms"},
      {"arms: [{name: a}]\nprocesses: [{name: s, service: bolter-shaper, arms: all}]",
       "a per-arm entry needs {arm} in its name"},
      {"arms: [{name: a}, {name: b}]\nprocesses:\n  - {name: \"{arm}.s\", service: "
       "bolter-shaper, arms: all}\n  - {name: a.s, service: bolter-shaper}",
       "a second process called 'a.s'"},
  };
  for (const auto& [yaml, expected] : cases) {
    try {
      bb::trusted_replay_deployment(yaml, "r.bag: stored deployment", "/w/p.yaml", {});
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const br::BagError& e) {
      EXPECT_THAT(e.what(), HasSubstr(expected)) << yaml;
    }
  }
}

TEST(ReplayPolicy, TextFromAFileIsShownEscapedAndUtf8IsCheckedStrictly) {
  EXPECT_EQ(bb::printable("a\x1b[2Jb\xff"
                          "c\\"),
            "a\\x1b[2Jb\\xffc\\\\");
  EXPECT_EQ(bb::printable("caf\xc3\xa9\nx", 100, true), "caf\xc3\xa9\nx");
  EXPECT_EQ(bb::printable("abcdef", 3), "abc... (6 bytes)");
  EXPECT_TRUE(bb::valid_utf8("caf\xc3\xa9 \xf0\x9f\x99\x82"));
  EXPECT_FALSE(bb::valid_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(bb::valid_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(bb::valid_utf8("\xf4\x90\x80\x80"));  // beyond U+10FFFF
  EXPECT_FALSE(bb::valid_utf8("\xe2\x82"));          // cut short
}

TEST(Export, WritesOneRowPerSampleWithTheChosenFieldsAndInstance) {
  TempDir dir;
  write_run(dir / "a.bag", {});
  const br::BagReader bag(dir / "a.bag");
  std::ostringstream all;
  EXPECT_EQ(bb::export_csv(bag, "bolter/joint_state", all), 10u);
  EXPECT_THAT(all.str(), HasSubstr("receive_s,source_ns,writer,joint,header.seq,header.stamp_ns,"
                                   "header.tick,position,velocity,"));
  std::ostringstream one;
  EXPECT_EQ(bb::export_csv(bag, "bolter/joint_state", one,
                           {.fields = {"header.tick", "position"}, .key = "2"}),
            5u);
  std::istringstream lines(one.str());
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header, "receive_s,source_ns,writer,header.tick,position");
  EXPECT_THAT(first, ::testing::EndsWith(",aa,0,2"));
  std::ostringstream sink;
  EXPECT_THROW(bb::export_csv(bag, "bolter/nope", sink), br::BagError);
  try {
    bb::export_csv(bag, "bolter/joint_state", sink, {.fields = {"pos"}, .key = {}});
    FAIL();
  } catch (const br::BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no field 'pos'"));
  }
}

TEST(Info, ReportsCountsAndMissedSamplesOfEachWriter) {
  TempDir dir;
  write_run(dir / "a.bag", {.skip_seq = 3});
  const br::BagReader bag(dir / "a.bag");
  const auto stats = br::analyze(bag);
  const auto text = bb::format_info(bag, stats);
  EXPECT_THAT(text, HasSubstr("state:     complete"));
  EXPECT_THAT(text, HasSubstr("writer aa key 1: seq 1..5, 4 recorded, 1 missed in 1 gap(s)"));
  const auto& js = stats.topics[0];
  EXPECT_TRUE(js.per_instance) << "the plant numbers each joint's states";
  EXPECT_EQ(js.missing(), 1u);
  EXPECT_EQ(stats.topics[1].missing(), 0u) << "the controller numbers its commands";
}

TEST(Binary, BadFilesAndOptionsFailWithAClearMessage) {
  TempDir dir;
  const std::string bag = BOLTER_BAG_BINARY;
  auto run = [](const std::string& cmd) {
    std::string out;
    FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    const int st = ::pclose(p);
    return std::pair{WEXITSTATUS(st), out};
  };
  auto [rc, out] = run(bag + " --help");
  EXPECT_EQ(rc, 0);
  EXPECT_THAT(out, HasSubstr("info"));
  std::ofstream(dir / "notes.txt") << "hello";
  std::tie(rc, out) = run(bag + " info " + (dir / "notes.txt").string());
  EXPECT_EQ(rc, 2);
  EXPECT_THAT(out, HasSubstr("not an SQLite database"));
  std::tie(rc, out) = run(bag + " info " + (dir / "none.bag").string());
  EXPECT_EQ(rc, 2);
  EXPECT_THAT(out, HasSubstr("no such file"));
  std::tie(rc, out) = run(bag + " frobnicate x");
  EXPECT_NE(rc, 0);
  write_run(dir / "a.bag", {});
  std::tie(rc, out) = run(bag + " --no-progress info " + (dir / "a.bag").string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("bolter/joint_state"));
  std::tie(rc, out) = run(bag + " export " + (dir / "a.bag").string() + " --topic bolter/none");
  EXPECT_EQ(rc, 2);
  EXPECT_THAT(out, HasSubstr("no topic 'bolter/none'"));
  const std::string recorder = BOLTER_RECORDER_BINARY;
  std::tie(rc, out) = run(recorder + " --help");
  EXPECT_EQ(rc, 0);
  EXPECT_THAT(out, HasSubstr("--out"));
  std::tie(rc, out) = run(recorder + " --out x.bag --no-such-option");
  EXPECT_NE(rc, 0);
  EXPECT_THAT(out, HasSubstr("--no-such-option"));
  std::tie(rc, out) = run(recorder + " --out " + (dir / "a.bag").string());
  EXPECT_EQ(rc, 1);
  EXPECT_THAT(out, HasSubstr("already exists"));
}
