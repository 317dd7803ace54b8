// The transport profile: its file (strict), what it makes of each topic, and the comparison of
// two processes' announcements. Expected values come from the profile's documented meaning
// (transport_profile.hpp, qos.hpp), not from the code's own output.
#include <gtest/gtest.h>

#include <bolter/services/profile_options.hpp>
#include <bolter/services/transport_profile.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace bs = bolter::services;

namespace {

const char* kLab =
    "name: lab\nlayout: per-joint\nhot_qos: reliable\ncommand_qos: control\nview_rate_hz: 25\n";
const char* kTail = "view_rate_hz: 50\n";  // the key after command_qos in the texts below

std::string error_of(const std::string& text) {
  try {
    bs::parse_transport_profile(text, "p.yaml");
  } catch (const bs::ProfileError& e) {
    return e.what();
  }
  return "no error";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::string* line_of(const bs::Announcement& a, const std::string& topic) {
  for (const auto& l : a.settings)
    if (l.rfind(topic + " ", 0) == 0) return &l;
  return nullptr;
}

}  // namespace

TEST(TransportProfileFile, ReadsEveryKey) {
  const auto p = bs::parse_transport_profile(kLab, "p.yaml");
  EXPECT_EQ(p.name, "lab");
  EXPECT_EQ(p.layout, bs::TopicLayout::kPerJoint);
  EXPECT_EQ(p.hot_qos, "reliable");
  EXPECT_EQ(p.command_qos, "control");
  EXPECT_EQ(p.view_rate_hz, 25.0);
  EXPECT_EQ(bs::parse_transport_profile(bs::to_yaml(p), "again"), p);
}

TEST(TransportProfileFile, UnknownKeyIsNamed) {
  const auto e = error_of(std::string(kLab) + "hot_qoss: reliable\n");
  EXPECT_TRUE(contains(e, "p.yaml")) << e;
  EXPECT_TRUE(contains(e, "unknown key 'hot_qoss'")) << e;
}

TEST(TransportProfileFile, MissingKeyIsNamed) {
  const auto e = error_of("name: x\nlayout: keyed\nhot_qos: control\n");
  EXPECT_TRUE(contains(e, "missing key 'command_qos'")) << e;
  const auto v = error_of("name: x\nlayout: keyed\nhot_qos: control\ncommand_qos: control\n");
  EXPECT_TRUE(contains(v, "missing key 'view_rate_hz'")) << v;
}

TEST(TransportProfileFile, ViewRateIsANonNegativeNumber) {
  const std::string head = "name: x\nlayout: keyed\nhot_qos: control\ncommand_qos: control\n";
  for (const char* bad : {"-1", "fast", "nan", "inf", "50Hz", "''"}) {
    const auto e = error_of(head + "view_rate_hz: " + bad + "\n");
    EXPECT_TRUE(contains(e, "view_rate_hz")) << bad << ": " << e;
    EXPECT_TRUE(contains(e, "0 or more")) << bad << ": " << e;
  }
  EXPECT_EQ(bs::parse_transport_profile(head + "view_rate_hz: 0\n", "p").view_rate_hz, 0.0);
  EXPECT_EQ(bs::parse_transport_profile(head + "view_rate_hz: 12.5\n", "p").view_rate_hz, 12.5);
}

TEST(TransportProfileViews, PeriodIsTheLoopRateOverTheViewRate) {
  bs::TransportProfile p;                           // view_rate_hz 50
  EXPECT_EQ(bs::view_period_ticks(p, 0.001), 20u);  // 1000 Hz / 50 Hz
  EXPECT_EQ(bs::view_period_ticks(p, 0.002), 10u);  // 500 Hz / 50 Hz
  p.view_rate_hz = 30.0;
  EXPECT_EQ(bs::view_period_ticks(p, 0.001), 33u);  // 33.3 rounded: 30.3 Hz
  p.view_rate_hz = 1000.0;
  EXPECT_EQ(bs::view_period_ticks(p, 0.001), 1u);  // every tick
  p.view_rate_hz = 0.0;
  EXPECT_EQ(bs::view_period_ticks(p, 0.001), 0u);  // none
  p.view_rate_hz = 2000.0;
  try {
    bs::view_period_ticks(p, 0.001);
    ADD_FAILURE() << "a view rate above the loop's was accepted";
  } catch (const bs::ProfileError& e) {
    EXPECT_TRUE(contains(e.what(), "view_rate_hz 2000 is above the loop's rate (1000 Hz)"))
        << e.what();
  }
}

TEST(TransportProfileViews, EveryLoopRateStreamAndTheControllersStatusHaveOneUnderTheirArm) {
  // The catalogue's topics of profile "control" (qos.hpp: setpoints, references, valve
  // commands, joint states) and bolter/controller_status, nothing else; per arm as their
  // topics are.
  std::vector<std::string> names;
  for (const auto& t : bs::view_topics()) {
    names.push_back(t.name);
    EXPECT_TRUE(t.per_arm) << t.name;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"bolter/controller_status/view",
                                             "bolter/joint_state/view", "bolter/reference/view",
                                             "bolter/setpoint/view", "bolter/valve_command/view"}));
  EXPECT_TRUE(bs::has_view("bolter/valve_command"));
  EXPECT_TRUE(bs::has_view("bolter/left/controller_status"));
  EXPECT_FALSE(bs::has_view("bolter/plant_status"));
  EXPECT_FALSE(bs::has_view("bolter/joint_state/3"));
  EXPECT_TRUE(bs::has_view("bolter/left/joint_state"));  // an arm's copy
  EXPECT_FALSE(bs::has_view("bolter/left/goal"));
  // A stream's view keeps the streams' period, the statuses' view every status (they come
  // every 50 ticks, below a 50 Hz view rate); no view at 0 or for a topic without one.
  EXPECT_EQ(bs::view_period_of("bolter/left/joint_state", 20), 20u);
  EXPECT_EQ(bs::view_period_of("bolter/controller_status", 20), 1u);
  EXPECT_EQ(bs::view_period_of("bolter/controller_status", 0), 0u);
  EXPECT_EQ(bs::view_period_of("bolter/goal", 20), 0u);
  // Every 20th tick at a period of 20, none at 0.
  EXPECT_TRUE(bs::on_view_tick(40, 20));
  EXPECT_FALSE(bs::on_view_tick(41, 20));
  EXPECT_FALSE(bs::on_view_tick(0, 0));
  // Best-effort, volatile, keep-last 1, no deadline: a 3 ms deadline would fire between two
  // samples of a 50 Hz view.
  const auto q = bs::view_qos();
  EXPECT_EQ(q.reliability, bolter::transport::Reliability::kBestEffort);
  EXPECT_EQ(q.durability, bolter::transport::Durability::kVolatile);
  EXPECT_EQ(q.depth, 1);
  EXPECT_FALSE(q.deadline.has_value());
}

TEST(TransportProfileFile, BadValuesAreNamedWithTheAcceptedOnes) {
  auto e = error_of(
      std::string("name: x\nlayout: shared\nhot_qos: control\ncommand_qos: control\n") + kTail);
  EXPECT_TRUE(contains(e, "layout")) << e;
  EXPECT_TRUE(contains(e, "'shared'")) << e;
  EXPECT_TRUE(contains(e, "per-joint | keyed")) << e;
  e = error_of(std::string("name: x\nlayout: keyed\nhot_qos: fastest\ncommand_qos: control\n") +
               kTail);
  EXPECT_TRUE(contains(e, "hot_qos")) << e;
  EXPECT_TRUE(contains(e, "'fastest'")) << e;
  EXPECT_TRUE(contains(e, "reliable-no-deadline")) << e;
  e = error_of("name: x\nlayout: keyed\nhot_qos: control\ncommand_qos: [a, b]\n");
  EXPECT_TRUE(contains(e, "'command_qos' must be a single word")) << e;
  e = error_of(
      std::string("name: 'two words'\nlayout: keyed\nhot_qos: control\ncommand_qos: control\n") +
      kTail);
  EXPECT_TRUE(contains(e, "name 'two words'")) << e;
  EXPECT_TRUE(contains(error_of("- a\n- b\n"), "is a mapping")) << error_of("- a\n");
  EXPECT_TRUE(contains(error_of("name: [\n"), "not valid YAML")) << error_of("name: [\n");
}

TEST(TransportProfileFile, ShippedProfilesParse) {
  for (const char* f : {"default.yaml", "control.yaml", "reliable.yaml"})
    EXPECT_NO_THROW(bs::load_transport_profile(std::string(BOLTER_PROFILES_DIR) + "/" + f)) << f;
  // The default profile is the services' defaults (--topics per-joint, --hot-qos and
  // --command-qos no-deadline).
  EXPECT_EQ(bs::load_transport_profile(std::string(BOLTER_PROFILES_DIR) + "/default.yaml"),
            bs::TransportProfile{});
}

TEST(TransportProfileSettings, PerJointLayoutHasTheTwelveJointTopicsWithTheHotQos) {
  const auto a = bs::announcement_of(bs::parse_transport_profile(kLab, "p"), "x", "h", 1);
  // 20 catalogue topics (idl/bolter.idl names them: arm_state, authority_request,
  // authority_state, controller_status, emergency_stop, goal, goal_status, heartbeat,
  // joint_state, parameter_change, plant_status, reference, run_command, run_event, run_state,
  // setpoint, shaper_status, tool_state, transport_profile, valve_command) + 6 per-joint states
  // + 6 per-joint references + 5 view topics (setpoint, reference, valve_command, joint_state,
  // controller_status).
  EXPECT_EQ(a.settings.size(), 37u);
  EXPECT_TRUE(std::is_sorted(a.settings.begin(), a.settings.end()));
  ASSERT_NE(line_of(a, "bolter/reference/3"), nullptr);
  // hot_qos reliable: control (best-effort, volatile, keep-last 1, 3 ms) made reliable.
  EXPECT_EQ(*line_of(a, "bolter/reference/3"),
            "bolter/reference/3 reliability=reliable durability=volatile history=keep_last(1) "
            "deadline=3000000ns");
  // command_qos control: the catalogue's own profile.
  EXPECT_EQ(*line_of(a, "bolter/valve_command"),
            "bolter/valve_command reliability=best_effort durability=volatile "
            "history=keep_last(1) deadline=3000000ns");
  // The keyed topic keeps the catalogue profile in the per-joint layout.
  EXPECT_EQ(*line_of(a, "bolter/joint_state"),
            "bolter/joint_state reliability=best_effort durability=volatile history=keep_last(1) "
            "deadline=3000000ns");
  EXPECT_EQ(*line_of(a, "bolter/goal"),
            "bolter/goal reliability=reliable durability=transient_local history=keep_last(8) "
            "deadline=none");
  // A view topic: best-effort, keep-last 1, no deadline, at the profile's 25 Hz.
  EXPECT_EQ(*line_of(a, "bolter/joint_state/view"),
            "bolter/joint_state/view reliability=best_effort durability=volatile "
            "history=keep_last(1) deadline=none rate_hz=25");
  EXPECT_EQ(a.digest.size(), 16u);
}

TEST(TransportProfileSettings, KeyedLayoutPutsTheHotQosOnTheKeyedTopics) {
  bs::TransportProfile p;
  p.layout = bs::TopicLayout::kKeyed;
  const auto a = bs::announcement_of(p, "x", "h", 1);
  EXPECT_EQ(a.settings.size(), 25u);  // the catalogue topics and the five views (above)
  EXPECT_EQ(line_of(a, "bolter/joint_state/1"), nullptr);
  EXPECT_EQ(*line_of(a, "bolter/joint_state"),
            "bolter/joint_state reliability=best_effort durability=volatile history=keep_last(1) "
            "deadline=none");
}

TEST(TransportProfileDigest, IsFnv1a64OfTheLines) {
  // FNV-1a 64 of the empty input is its offset basis; of "a\n" computed by hand from the
  // algorithm's definition (basis ^ 'a') * prime, then ^ '\n', * prime.
  EXPECT_EQ(bs::digest_of({}), "cbf29ce484222325");
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : {'a', '\n'}) h = (h ^ c) * 0x100000001b3ULL;
  char expect[17];
  std::snprintf(expect, sizeof expect, "%016llx", static_cast<unsigned long long>(h));
  EXPECT_EQ(bs::digest_of({"a"}), expect);
  EXPECT_NE(bs::digest_of({"a", "b"}), bs::digest_of({"b", "a"}));
}

TEST(TransportProfileCompare, SameProfileAgreesWhateverItsName) {
  bs::TransportProfile a, b;
  b.name = "other-name";
  EXPECT_TRUE(bs::compare(bs::announcement_of(a, "shaper", "A", 1),
                          bs::announcement_of(b, "joint_controller.3", "B", 2))
                  .empty());
}

TEST(TransportProfileCompare, HotQosDisagreementNamesTopicAndSetting) {
  bs::TransportProfile ours, theirs;
  ours.hot_qos = "reliable-no-deadline";
  theirs.hot_qos = "no-deadline";
  const auto o = bs::announcement_of(ours, "joint_controller.3", "B", 2);
  const auto t = bs::announcement_of(theirs, "shaper", "A", 7);
  const auto d = bs::compare(o, t);
  // Reliability differs on the twelve per-joint topics, nothing else.
  ASSERT_EQ(d.size(), 12u);
  for (const auto& x : d) {
    EXPECT_EQ(x.setting, "reliability");
    EXPECT_EQ(x.theirs, "best_effort");
    EXPECT_EQ(x.ours, "reliable");
  }
  const auto it = std::find_if(d.begin(), d.end(),
                               [](const auto& x) { return x.topic == "bolter/reference/3"; });
  ASSERT_NE(it, d.end());
  EXPECT_EQ(bs::describe(t, *it),
            "shaper on host A (pid 7, profile 'default'): topic bolter/reference/3 reliability "
            "best_effort, this process reliable");
}

TEST(TransportProfileCompare, CommandQosDeadlineDisagreement) {
  bs::TransportProfile ours, theirs;
  theirs.command_qos = "control";
  const auto d =
      bs::compare(bs::announcement_of(ours, "c", "h", 1), bs::announcement_of(theirs, "e", "h", 2));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].topic, "bolter/valve_command");
  EXPECT_EQ(d[0].setting, "deadline");
  EXPECT_EQ(d[0].theirs, "3000000ns");
  EXPECT_EQ(d[0].ours, "none");
}

TEST(TransportProfileCompare, LayoutDisagreementNamesEachMissingTopic) {
  bs::TransportProfile ours, theirs;
  theirs.layout = bs::TopicLayout::kKeyed;
  const auto t = bs::announcement_of(theirs, "plant_emulator", "A", 3);
  const auto d = bs::compare(bs::announcement_of(ours, "c", "h", 1), t);
  // Twelve per-joint topics absent on their side; and the keyed bolter/joint_state and
  // bolter/reference carry hot_qos (no-deadline) in the keyed layout, but the catalogue's
  // control profile (3 ms deadline) in ours: two deadline disagreements.
  std::size_t layout = 0, deadline = 0;
  for (const auto& x : d) {
    if (x.setting == "layout") {
      ++layout;
      EXPECT_EQ(x.theirs, "absent");
      EXPECT_EQ(x.ours, "present");
    }
    if (x.setting == "deadline") ++deadline;
  }
  EXPECT_EQ(layout, 12u);
  EXPECT_EQ(deadline, 2u);
  EXPECT_EQ(d.size(), 14u);
  EXPECT_EQ(bs::describe(t, d.front()).find("plant_emulator on host A"), 0u);
}

TEST(TransportProfileCompare, ViewRateDisagreementNamesEachViewTopic) {
  bs::TransportProfile ours, theirs, none;  // ours at 50 Hz
  theirs.view_rate_hz = 25.0;
  none.view_rate_hz = 0.0;
  const auto o = bs::announcement_of(ours, "bridge", "h", 1);
  // At another rate: the five view topics' rate_hz differ, nothing else.
  const auto d = bs::compare(o, bs::announcement_of(theirs, "plant_emulator", "A", 3));
  ASSERT_EQ(d.size(), 5u);
  for (const auto& x : d) {
    EXPECT_EQ(x.setting, "rate_hz") << x.topic;
    EXPECT_EQ(x.theirs, "25");
    EXPECT_EQ(x.ours, "50");
  }
  // Without views: the five are absent on their side (a bridge reading them would see nothing).
  const auto n = bs::compare(o, bs::announcement_of(none, "plant_emulator", "A", 3));
  ASSERT_EQ(n.size(), 5u);
  for (const auto& x : n) {
    EXPECT_EQ(x.setting, "layout") << x.topic;
    EXPECT_EQ(x.theirs, "absent");
  }
}

TEST(TransportProfileCompare, MalformedAnnouncementLineIsReported) {
  auto t = bs::announcement_of(bs::TransportProfile{}, "x", "h", 2);
  t.settings.push_back("garbage");
  t.digest = bs::digest_of(t.settings);
  const auto d = bs::compare(bs::announcement_of(bs::TransportProfile{}, "y", "h", 1), t);
  ASSERT_FALSE(d.empty());
  EXPECT_TRUE(
      std::any_of(d.begin(), d.end(), [](const auto& x) { return x.setting == "announcement"; }));
}

namespace {
// Parses argv with a fresh app; returns the resolved profile or the error text.
std::string resolve(std::vector<std::string> args, bs::TransportProfile* out = nullptr) {
  CLI::App app;
  bs::ProfileOptions opts(app, {.topics = true, .hot_qos = true, .command_qos = true});
  std::vector<const char*> argv = {"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    const auto p = opts.resolve();
    if (out) *out = p;
    return "ok";
  } catch (const bs::ProfileError& e) {
    return e.what();
  } catch (const CLI::Error& e) {
    return std::string("cli: ") + e.what();
  }
}
const std::string kControlFile = std::string(BOLTER_PROFILES_DIR) + "/control.yaml";
}  // namespace

TEST(ProfileOptions, FlagsAloneStillWork) {
  bs::TransportProfile p;
  ASSERT_EQ(resolve({"--hot-qos", "reliable", "--topics", "keyed"}, &p), "ok");
  EXPECT_EQ(p.hot_qos, "reliable");
  EXPECT_EQ(p.layout, bs::TopicLayout::kKeyed);
  EXPECT_EQ(p.command_qos, "no-deadline");
}

TEST(ProfileOptions, ProfileFileIsRead) {
  bs::TransportProfile p;
  ASSERT_EQ(resolve({"--profile", kControlFile}, &p), "ok");
  EXPECT_EQ(p.name, "control");
  EXPECT_EQ(p.hot_qos, "control");
  EXPECT_EQ(p.command_qos, "control");
}

TEST(ProfileOptions, AgreeingFlagWithProfileIsAccepted) {
  EXPECT_EQ(resolve({"--profile", kControlFile, "--hot-qos", "control"}), "ok");
}

TEST(ProfileOptions, ConflictingFlagNamesBoth) {
  const auto e = resolve({"--profile", kControlFile, "--command-qos", "reliable"});
  EXPECT_TRUE(contains(e, "--command-qos reliable conflicts with --profile")) << e;
  EXPECT_TRUE(contains(e, "control.yaml (command_qos: control)")) << e;
}
