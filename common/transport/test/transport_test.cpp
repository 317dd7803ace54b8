// Unit tests of the transport API that need no DDS traffic: vendor and domain parsing, the QoS
// profile table, the topic catalogue against the IDL, type support (CDR) and ShutdownSignal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <bolter/msgs/testing/sample_generator.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>

namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
using bolter::msgs::StructTraits;
using ::testing::HasSubstr;

// Runs f, expecting bt::Error whose message contains every one of `parts`.
template <class F>
void expect_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no bolter::transport::Error thrown";
  } catch (const bt::Error& e) {
    for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
  }
}

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// ------------------------------------------------------------------ vendor and domain

TEST(Vendor, ParsesBothVendorNamesAndPrintsThemBack) {
  EXPECT_EQ(bt::parse_vendor("fast"), bt::Vendor::kFast);
  EXPECT_EQ(bt::parse_vendor("cyclone"), bt::Vendor::kCyclone);
  EXPECT_EQ(bt::to_string(bt::Vendor::kFast), "fast");
  EXPECT_EQ(bt::to_string(bt::Vendor::kCyclone), "cyclone");
}

TEST(Vendor, RejectsUnknownNamesNamingThem) {
  for (const char* bad : {"opendds", "Fast", "CYCLONE", "", " fast"})
    expect_error([&] { bt::parse_vendor(bad); }, {"unknown DDS vendor '" + std::string(bad) + "'"});
}

TEST(Vendor, DefaultComesFromTheEnvironment) {
  {
    ScopedEnv env("BOLTER_DDS_VENDOR", "fast");
    EXPECT_EQ(bt::default_vendor(), bt::Vendor::kFast);
  }
  {
    ScopedEnv env("BOLTER_DDS_VENDOR", nullptr);
    EXPECT_EQ(bt::default_vendor(), bt::Vendor::kCyclone);  // documented default
  }
  {
    ScopedEnv env("BOLTER_DDS_VENDOR", "rti");
    expect_error([] { bt::default_vendor(); }, {"BOLTER_DDS_VENDOR", "'rti'"});
  }
}

TEST(Domain, AcceptsTheRtpsRangeOnly) {
  // Highest domain: RTPS port 7400 + 250 d + 11 + 2*63 (participant 63) must stay below 65536,
  // so d <= (65535 - 7400 - 137) / 250 = 232.
  EXPECT_EQ(bt::parse_domain("0"), 0);
  EXPECT_EQ(bt::parse_domain("232"), 232);
  for (const char* bad : {"233", "-1", "", "1x", "0x10", "99999999999"})
    expect_error([&] { bt::parse_domain(bad); }, {"'" + std::string(bad) + "'"});
}

TEST(Domain, DefaultComesFromTheEnvironment) {
  {
    ScopedEnv env("BOLTER_DDS_DOMAIN", "17");
    EXPECT_EQ(bt::default_domain(), 17);
  }
  {
    ScopedEnv env("BOLTER_DDS_DOMAIN", nullptr);
    EXPECT_EQ(bt::default_domain(), 0);
  }
  {
    ScopedEnv env("BOLTER_DDS_DOMAIN", "many");
    expect_error([] { bt::default_domain(); }, {"BOLTER_DDS_DOMAIN", "'many'"});
  }
}

// ------------------------------------------------------------------ command line

struct CliResult {
  int exit_code;
  bt::ParticipantOptions options;
  std::string error;
};

CliResult parse_cli(std::vector<std::string> args) {
  CLI::App app{"test"};
  CliResult r{0, {}, {}};
  bt::add_transport_options(app, r.options);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    r.exit_code = e.get_exit_code();
    r.error = e.what();
  }
  return r;
}

TEST(Cli, SetsVendorDomainAndConfig) {
  ScopedEnv v("BOLTER_DDS_VENDOR", nullptr);
  ScopedEnv d("BOLTER_DDS_DOMAIN", nullptr);
  const std::string config = BOLTER_TEST_FAST_XML;  // an existing file
  const auto r = parse_cli({"--dds-vendor", "fast", "--dds-domain", "7", "--dds-config", config});
  ASSERT_EQ(r.exit_code, 0) << r.error;
  EXPECT_EQ(r.options.vendor, bt::Vendor::kFast);
  EXPECT_EQ(r.options.domain, 7);
  EXPECT_EQ(r.options.config_file, config);
}

TEST(Cli, TakesDefaultsFromTheEnvironment) {
  ScopedEnv v("BOLTER_DDS_VENDOR", "fast");
  ScopedEnv d("BOLTER_DDS_DOMAIN", "3");
  const auto r = parse_cli({});
  ASSERT_EQ(r.exit_code, 0) << r.error;
  EXPECT_EQ(r.options.vendor, bt::Vendor::kFast);
  EXPECT_EQ(r.options.domain, 3);
}

TEST(Cli, LeavesVendorUnsetWithoutOptionOrEnvironment) {
  ScopedEnv v("BOLTER_DDS_VENDOR", nullptr);
  const auto r = parse_cli({});
  ASSERT_EQ(r.exit_code, 0) << r.error;
  EXPECT_FALSE(r.options.vendor.has_value());  // Participant::create then uses the default
}

TEST(Cli, RejectsBadValuesNamingThem) {
  const auto vendor = parse_cli({"--dds-vendor", "opendds"});
  EXPECT_NE(vendor.exit_code, 0);
  EXPECT_THAT(vendor.error, HasSubstr("opendds"));
  const auto domain = parse_cli({"--dds-domain", "500"});
  EXPECT_NE(domain.exit_code, 0);
  EXPECT_THAT(domain.error, HasSubstr("500"));
  const auto config = parse_cli({"--dds-config", "/nonexistent/bolter.xml"});
  EXPECT_NE(config.exit_code, 0);
  EXPECT_THAT(config.error, HasSubstr("/nonexistent/bolter.xml"));
}

TEST(Cli, ArmsAreAListOfValidNamesEachOnceAndNotWithArm) {
  CLI::App app{"test"};
  bt::ParticipantOptions options;
  std::vector<std::string> arms;
  bt::add_transport_options(app, options);
  bt::add_arms_option(app, arms, "booms");
  app.parse(std::vector<std::string>{"left", "--arms", "right", "--arms"});  // reversed
  EXPECT_EQ(arms, (std::vector<std::string>{"right", "left"}));
  arms.clear();
  app.parse(std::vector<std::string>{"right,left", "--arms"});
  EXPECT_EQ(arms, (std::vector<std::string>{"right", "left"}));
  EXPECT_FALSE(bt::arms_error(arms, ""));
  EXPECT_FALSE(bt::arms_error({}, "left"));  // one boom's process
  EXPECT_THAT(bt::arms_error({"right", "right"}, "").value_or(""), HasSubstr("names an arm twice"));
  EXPECT_THAT(bt::arms_error({"right"}, "left").value_or(""), HasSubstr("does not go with --arm"));
  CLI::App bad{"test"};
  std::vector<std::string> named;
  bt::add_arms_option(bad, named, "booms");
  EXPECT_THROW(bad.parse(std::vector<std::string>{"Right", "--arms"}), CLI::ValidationError);
}

// ------------------------------------------------------------------ QoS profiles

TEST(QosProfiles, ControlIsBestEffortNewestOnlyWithADeadline) {
  const bt::QosProfile& p = bt::qos_profile("control");
  EXPECT_EQ(p.reliability, bt::Reliability::kBestEffort);
  EXPECT_EQ(p.durability, bt::Durability::kVolatile);
  EXPECT_EQ(p.history, bt::History::kKeepLast);
  EXPECT_EQ(p.depth, 1);
  // Three periods of the 1 kHz loop: 3 * 1 ms.
  EXPECT_EQ(p.deadline, std::chrono::nanoseconds(3ms));
}

TEST(QosProfiles, CommandKeepsTheLastValuePerInstanceForLateJoiners) {
  const bt::QosProfile& p = bt::qos_profile("command");
  EXPECT_EQ(p.reliability, bt::Reliability::kReliable);
  EXPECT_EQ(p.durability, bt::Durability::kTransientLocal);
  EXPECT_EQ(p.history, bt::History::kKeepLast);
  EXPECT_EQ(p.depth, 1);
  EXPECT_FALSE(p.deadline);
}

TEST(QosProfiles, GoalAndStatusAndEventAreReliableWithHistory) {
  const bt::QosProfile& goal = bt::qos_profile("goal");
  EXPECT_EQ(goal.reliability, bt::Reliability::kReliable);
  EXPECT_EQ(goal.durability, bt::Durability::kTransientLocal);
  EXPECT_GT(goal.depth, 1);
  const bt::QosProfile& status = bt::qos_profile("status");
  EXPECT_EQ(status.reliability, bt::Reliability::kReliable);
  EXPECT_EQ(status.durability, bt::Durability::kVolatile);
  EXPECT_GT(status.depth, 1);
  const bt::QosProfile& event = bt::qos_profile("event");
  EXPECT_EQ(event.reliability, bt::Reliability::kReliable);
  EXPECT_EQ(event.history, bt::History::kKeepLast);
  EXPECT_GE(event.depth, goal.depth);  // "deep" history: at least as deep as any other profile
  EXPECT_GE(event.depth, status.depth);
}

TEST(QosProfiles, TableHasUniqueValidNamedProfiles) {
  std::set<std::string> names;
  for (const bt::QosProfile& p : bt::qos_profiles()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_NO_THROW(bt::validate(p)) << p.name;
    EXPECT_EQ(&bt::qos_profile(p.name), &p);
  }
  EXPECT_EQ(names, (std::set<std::string>{"control", "command", "goal", "status", "event"}));
}

TEST(QosProfiles, UnknownProfileNamesItAndTheKnownOnes) {
  expect_error([] { bt::qos_profile("fastest"); }, {"'fastest'", "control", "event"});
}

TEST(QosProfiles, ModifiersChangeOnlyTheirPolicy) {
  const bt::QosProfile& base = bt::qos_profile("control");
  const bt::QosProfile slow = base.with_deadline(std::chrono::nanoseconds(5ms));
  EXPECT_EQ(slow.deadline, std::chrono::nanoseconds(5ms));
  EXPECT_EQ(slow.with_deadline(base.deadline), base);
  EXPECT_EQ(base.with_depth(4).depth, 4);
  EXPECT_EQ(base.with_reliability(bt::Reliability::kReliable).reliability,
            bt::Reliability::kReliable);
  EXPECT_EQ(base.with_durability(bt::Durability::kTransientLocal)
                .with_durability(bt::Durability::kVolatile),
            base);
}

TEST(QosProfiles, ValidateRejectsUnusableValues) {
  const bt::QosProfile& base = bt::qos_profile("status");
  expect_error([&] { bt::validate(base.with_depth(0)); }, {"'status'", "depth", "0"});
  expect_error([&] { bt::validate(base.with_deadline(std::chrono::nanoseconds(-1))); },
               {"'status'", "deadline"});
  bt::QosProfile keep_all = base;
  keep_all.history = bt::History::kKeepAll;
  keep_all.depth = 0;  // unused for keep-all
  EXPECT_NO_THROW(bt::validate(keep_all));
}

// ------------------------------------------------------------------ catalogue

// The catalogue must say what the IDL's comments say: each `// Topic "name"` comment is followed
// by the struct that topic carries. Read independently from the IDL source.
std::map<std::string, std::string> topics_from_idl_comments() {
  std::ifstream in(BOLTER_TEST_IDL_FILE);
  std::stringstream text;
  text << in.rdbuf();
  const std::string idl = text.str();
  const std::regex pattern(R"re(Topic "([^"]+)"[\s\S]*?struct\s+(\w+))re");
  std::map<std::string, std::string> out;
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), pattern);
       it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = "bolter::msg::" + (*it)[2].str();
  return out;
}

TEST(Catalogue, MatchesTheTopicCommentsOfTheIdl) {
  const auto from_idl = topics_from_idl_comments();
  ASSERT_FALSE(from_idl.empty());
  std::map<std::string, std::string> from_catalogue;
  for (const bt::TopicInfo& t : bt::topics()) from_catalogue[t.name] = t.type_name;
  EXPECT_EQ(from_catalogue, from_idl);
}

TEST(Catalogue, EveryTopLevelStructHasExactlyOneTopic) {
  // Top-level = not a member type of another struct (SampleHeader is only nested).
  std::set<std::string> nested;
  bolter::msgs::AllStructs* tag = nullptr;
  [&]<class... T>(bolter::msgs::TypeList<T...>*) {
    (
        [&] {
          const T sample{};
          StructTraits<T>::visit(sample, [&]<class V>(const bolter::msgs::Field&, const V&) {
            if constexpr (bolter::msgs::Message<V>)
              nested.insert(std::string(StructTraits<V>::kTypeName));
          });
        }(),
        ...);
  }(tag);
  std::map<std::string, int> topics_per_type;
  for (const bt::TopicInfo& t : bt::topics()) ++topics_per_type[t.type_name];
  for (std::string_view type : bolter::msgs::kStructTypeNames) {
    const std::string name(type);
    EXPECT_EQ(topics_per_type[name], nested.count(name) ? 0 : 1) << name;
  }
}

TEST(Catalogue, NamesAreUniqueAndProfilesExist) {
  std::set<std::string> names;
  for (const bt::TopicInfo& t : bt::topics()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_NO_THROW(bt::qos_profile(t.default_profile)) << t.name;
    EXPECT_EQ(bt::find_topic(t.name), &t);
  }
}

TEST(Catalogue, PerArmTopicsAreNamedUnderTheArmAndTheMachinesAreNot) {
  // What stops or paces every boom at once, or names its sender in the sample, is the machine's
  // (catalogue.cpp); everything else exists once per arm.
  const std::set<std::string> machine = {"bolter/emergency_stop", "bolter/run_command",
                                         "bolter/run_event", "bolter/heartbeat",
                                         "bolter/transport_profile"};
  for (const bt::TopicInfo& t : bt::topics()) {
    EXPECT_EQ(t.per_arm, !machine.contains(t.name)) << t.name;
    const std::string left = bt::arm_topic("left", t);
    EXPECT_EQ(left, t.per_arm ? "bolter/left/" + t.name.substr(7) : t.name);
    EXPECT_EQ(bt::arm_topic("", t), t.name);
    const auto resolved = bt::resolve_topic(left);
    ASSERT_TRUE(resolved) << left;
    EXPECT_EQ(resolved->name, left);
    EXPECT_EQ(resolved->type_name, t.type_name);
    EXPECT_EQ(resolved->default_profile, t.default_profile);
  }
  const auto split = bt::split_arm_topic("bolter/left/joint_state/3");
  ASSERT_TRUE(split);
  EXPECT_EQ(split->first, "left");
  EXPECT_EQ(split->second, "bolter/joint_state/3");
  EXPECT_FALSE(bt::split_arm_topic("bolter/joint_state"));
  EXPECT_FALSE(bt::resolve_topic("bolter/left/emergency_stop"));  // the machine's
  EXPECT_FALSE(bt::resolve_topic("bolter/Left/goal"));            // not an arm's name
  EXPECT_FALSE(bt::resolve_topic("bolter/left/nope"));
}

TEST(Catalogue, AnArmsNameIsShortLowerCaseAndNotATopics) {
  EXPECT_FALSE(bt::arm_name_error("left"));
  EXPECT_FALSE(bt::arm_name_error("boom_2"));
  for (const char* bad : {"", "Left", "2nd", "a-b", "a/b", "abcdefghijklmnopq", "goal"})
    EXPECT_TRUE(bt::arm_name_error(bad)) << bad;
  EXPECT_THROW(bt::arm_topic("Left", bt::topic_info("bolter/goal")), bt::Error);
}

TEST(Catalogue, ProfilesFollowTheIdlComments) {
  // idl/bolter.idl: setpoints, references, valve commands and joint states are control streams;
  // the goal is reliable and transient-local; the emergency stop transient-local.
  for (const char* control :
       {"bolter/setpoint", "bolter/reference", "bolter/valve_command", "bolter/joint_state"})
    EXPECT_EQ(bt::topic_info(control).default_profile, "control") << control;
  for (const char* latched : {"bolter/goal", "bolter/goal_status", "bolter/shaper_status",
                              "bolter/emergency_stop", "bolter/authority_state"}) {
    const bt::QosProfile& p = bt::qos_profile(bt::topic_info(latched).default_profile);
    EXPECT_EQ(p.reliability, bt::Reliability::kReliable) << latched;
    EXPECT_EQ(p.durability, bt::Durability::kTransientLocal) << latched;
  }
  EXPECT_EQ(bt::qos_profile(bt::topic_info("bolter/controller_status").default_profile).reliability,
            bt::Reliability::kReliable);
  // Authority requests: reliable, volatile (a planner that starts later never acts on one).
  const bt::QosProfile& request =
      bt::qos_profile(bt::topic_info("bolter/authority_request").default_profile);
  EXPECT_EQ(request.reliability, bt::Reliability::kReliable);
  EXPECT_EQ(request.durability, bt::Durability::kVolatile);
}

TEST(Catalogue, UnknownTopicNamesItAndTheKnownOnes) {
  EXPECT_EQ(bt::find_topic("bolter/nope"), nullptr);
  expect_error([] { bt::topic_info("bolter/nope"); }, {"'bolter/nope'", "bolter/joint_state"});
}

// ------------------------------------------------------------------ type support (CDR)

template <class T>
class TypeSupportOf : public ::testing::Test {};
template <class L>
struct ToGtest;
template <class... T>
struct ToGtest<bolter::msgs::TypeList<T...>> {
  using type = ::testing::Types<T...>;
};
class TypeNames {
 public:
  template <class T>
  static std::string GetName(int) {
    const std::string_view n = StructTraits<T>::kTypeName;
    return std::string(n.substr(n.rfind(':') + 1));
  }
};
TYPED_TEST_SUITE(TypeSupportOf, ToGtest<bolter::msgs::AllStructs>::type, TypeNames);

TYPED_TEST(TypeSupportOf, RoundTripsGeneratedSamplesBitForBit) {
  constexpr int kSamples = 100;
  const auto& ts = bt::detail::type_support<TypeParam>();
  EXPECT_EQ(ts.type_name, bolter::msgs::type_name<TypeParam>());
  EXPECT_EQ(bt::detail::find_type_support(ts.type_name), &ts);
  for (int seed = 0; seed < kSamples; ++seed) {
    const auto sample = bolter::msgs::testing::make_sample<TypeParam>(seed, 1 + seed % 6);
    std::vector<std::byte> bytes;
    ts.serialize(&sample, bytes);
    // Header: plain CDR, little endian (00 01), options 00 00.
    ASSERT_GE(bytes.size(), 4u);
    EXPECT_EQ(std::to_integer<int>(bytes[1]), 1);
    TypeParam back;
    ASSERT_TRUE(ts.deserialize(bytes.data(), bytes.size(), &back)) << "seed " << seed;
    std::vector<std::byte> again;
    ts.serialize(&back, again);
    EXPECT_EQ(again, bytes) << "seed " << seed;  // bytes, not ==: NaNs must survive too
  }
}

TYPED_TEST(TypeSupportOf, RejectsTruncatedAndForeignEncodings) {
  const auto& ts = bt::detail::type_support<TypeParam>();
  const auto sample = bolter::msgs::testing::make_sample<TypeParam>(7, 2);
  std::vector<std::byte> bytes;
  ts.serialize(&sample, bytes);
  TypeParam out;
  // Shorter than any sample: the header alone, then one byte of payload less than written.
  EXPECT_FALSE(ts.deserialize(bytes.data(), 4, &out));
  EXPECT_FALSE(ts.deserialize(bytes.data(), bytes.size() - 1, &out));
  // An XCDR2 header (00 07) on XCDR1 bytes is not ours to decode.
  std::vector<std::byte> xcdr2 = bytes;
  xcdr2[1] = std::byte{7};
  EXPECT_FALSE(ts.deserialize(xcdr2.data(), xcdr2.size(), &out));
}

TEST(TypeSupport, RefusesSequencesLongerThanTheirBoundNamingTheField) {
  // idl/bolter.idl: ShaperStatus.amplitudes is sequence<double, 16>.
  constexpr std::size_t kBound = 16;
  bolter::msg::ShaperStatus s;
  s.amplitudes().assign(kBound, 0.0625);
  std::vector<std::byte> bytes;
  const auto& ts = bt::detail::type_support<bolter::msg::ShaperStatus>();
  EXPECT_NO_THROW(ts.serialize(&s, bytes));
  s.amplitudes().push_back(0.0);
  expect_error([&] { ts.serialize(&s, bytes); }, {"ShaperStatus.amplitudes", "17", "16"});
  // Nested: RunEvent.tags is sequence<string<64>, 8>.
  bolter::msg::RunEvent e;
  e.tags().resize(9);
  expect_error([&] { bt::detail::type_support<bolter::msg::RunEvent>().serialize(&e, bytes); },
               {"RunEvent.tags", "9", "8"});
}

TEST(TypeSupport, RejectsReceivedSequenceCountsPastTheirBoundOrTheBytesLeft) {
  // A RunEvent with kind = text = "" and eight empty tags, as XCDR1 after the 4-byte header:
  // header 3 x 8 B (0..24), kind: count 1 + NUL (24..29), text: pad to 32, count 1 + NUL
  // (32..37), tags: pad to 40, count at 40..44, then per tag a count 1 + NUL, padded to 4.
  constexpr std::size_t kTagsCountAt = 4 + 40;
  const auto& ts = bt::detail::type_support<bolter::msg::RunEvent>();
  bolter::msg::RunEvent e;
  e.tags().resize(8);
  std::vector<std::byte> bytes;
  ts.serialize(&e, bytes);
  auto set_count = [](std::vector<std::byte>& b, std::uint32_t n) {
    std::memcpy(b.data() + kTagsCountAt, &n, sizeof n);
  };
  bolter::msg::RunEvent out;
  ASSERT_TRUE(ts.deserialize(bytes.data(), bytes.size(), &out));
  ASSERT_EQ(out.tags().size(), 8u);  // the layout above is the one on the wire
  // A ninth tag really present in the bytes: still past sequence<string<64>, 8>.
  auto nine = bytes;
  while ((nine.size() - 4) % 4 != 0) nine.push_back(std::byte{0});
  for (const int b : {1, 0, 0, 0, 0}) nine.push_back(std::byte(b));
  set_count(nine, 9);
  EXPECT_FALSE(ts.deserialize(nine.data(), nine.size(), &out));
  // A hostile count (tests/fuzz found it: the generated code resized to it before reading):
  // rejected at once, without allocating.
  auto huge = bytes;
  set_count(huge, 0xffffffffu);
  EXPECT_FALSE(ts.deserialize(huge.data(), huge.size(), &out));
}

// ------------------------------------------------------------------ shutdown

TEST(ShutdownSignal, TurnsSigtermIntoAFlagAndWakesWaiters) {
  bt::ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.requested());
  EXPECT_FALSE(shutdown.wait_for(1ms));
  std::raise(SIGTERM);
  EXPECT_TRUE(shutdown.requested());
  EXPECT_TRUE(shutdown.wait_for(0ms));
  EXPECT_EQ(shutdown.signal_number(), SIGTERM);
  shutdown.wait();  // returns at once once requested
}

TEST(ShutdownSignal, RequestFromCodeAndOnlyOneAtATime) {
  bt::ShutdownSignal shutdown;
  expect_error([] { bt::ShutdownSignal second; }, {"only one"});
  std::thread waiter([&] { shutdown.wait(); });
  shutdown.request();
  waiter.join();
  EXPECT_TRUE(shutdown.requested());
  EXPECT_EQ(shutdown.signal_number(), 0);
}

TEST(ShutdownSignal, SigintAlsoCounts) {
  bt::ShutdownSignal shutdown;
  std::raise(SIGINT);
  EXPECT_TRUE(shutdown.requested());
  EXPECT_EQ(shutdown.signal_number(), SIGINT);
}

// ---------------------------------------------------------------- fault injection (drop)
TEST(FaultDrop, ParsesExactAndPrefixRules) {
  const auto rules = bt::parse_drop_rules("bolter/valve_command=0.2, bolter/joint_state*=1");
  ASSERT_EQ(rules.size(), 2u);
  EXPECT_EQ(rules[0].topic, "bolter/valve_command");
  EXPECT_FALSE(rules[0].prefix);
  EXPECT_DOUBLE_EQ(rules[0].fraction, 0.2);
  EXPECT_TRUE(rules[1].prefix);
  EXPECT_EQ(bt::drop_fraction(rules, "bolter/joint_state/3"), 1.0);
  EXPECT_EQ(bt::drop_fraction(rules, "bolter/valve_command"), 0.2);
  EXPECT_FALSE(bt::drop_fraction(rules, "bolter/valve_command/1"));  // exact, not a prefix
  EXPECT_TRUE(bt::parse_drop_rules("").empty());
}

TEST(FaultDrop, RejectsMalformedRulesNamingTheEntry) {
  for (const char* bad : {"bolter/goal", "=0.5", "bolter/goal=x", "bolter/goal=1.5",
                          "bolter/goal=-0.1", "bolter/goal=nan", "a=0.1,bolter/goal=0.5x"}) {
    try {
      (void)bt::parse_drop_rules(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const bt::Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("BOLTER_FAULT_DROP")) << bad;
      EXPECT_THAT(e.what(), HasSubstr("TOPIC=FRACTION")) << bad;
    }
  }
}

TEST(FaultDrop, DropsTheConfiguredShareDeterministically) {
  // 100 000 Bernoulli(0.2) draws: standard deviation sqrt(n p (1 - p)) = 126, so +-1 000 is
  // about 8 sigma; two filters with one seed decide alike.
  constexpr int kSamples = 100000;
  constexpr double kFraction = 0.2;
  bt::DropFilter a(kFraction, 42), b(kFraction, 42), never(0.0, 1), always(1.0, 1);
  int dropped = 0, same = 0, never_dropped = 0, always_dropped = 0;
  for (int i = 0; i < kSamples; ++i) {
    const bool d = a.drop();
    dropped += d;
    same += d == b.drop();
    never_dropped += never.drop();
    always_dropped += always.drop();
  }
  EXPECT_NEAR(dropped, kFraction * kSamples, 1000);
  EXPECT_EQ(a.dropped(), static_cast<std::uint64_t>(dropped));
  EXPECT_EQ(same, kSamples);
  EXPECT_EQ(never_dropped, 0);
  EXPECT_EQ(always_dropped, kSamples);
}

}  // namespace
