// Tests of Participant and its endpoints inside one process, for both vendors (DDS traffic
// stays in this process; ctest runs it in a private network namespace via bolter_add_dds_test).
// Cross-process behaviour (all pairings, every type) is in tests/transport.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <span>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <bolter/msgs/testing/sample_generator.hpp>
#include <bolter/transport/transport.hpp>

namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
using bolter::msg::JointState;
using ::testing::HasSubstr;

constexpr auto kMatchTimeout = 10s;  // a failure bound, not a speed expectation

template <class F>
void expect_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no bolter::transport::Error thrown";
  } catch (const bt::Error& e) {
    for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
  }
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("bolter-participant-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

class OnVendor : public ::testing::TestWithParam<bt::Vendor> {
 protected:
  bt::Participant make(const std::string& name = "participant-test") {
    return bt::Participant::create({.vendor = GetParam(), .domain = 0, .name = name});
  }
};

INSTANTIATE_TEST_SUITE_P(Vendors, OnVendor,
                         ::testing::Values(bt::Vendor::kFast, bt::Vendor::kCyclone),
                         [](const auto& p) { return std::string(bt::to_string(p.param)); });

TEST_P(OnVendor, ReportsItsVendorAndDomain) {
  auto p = make();
  EXPECT_EQ(p.vendor(), GetParam());
  EXPECT_EQ(p.domain(), 0);
}

TEST_P(OnVendor, UnknownTopicWrongTypeAndUnknownProfileAreErrors) {
  auto p = make();
  expect_error([&] { p.create_writer<JointState>("bolter/nope"); },
               {"unknown topic 'bolter/nope'"});
  expect_error([&] { p.create_reader<JointState>("bolter/goal"); },
               {"'bolter/goal'", "bolter::msg::OperatorGoal", "not bolter::msg::JointState"});
  expect_error([&] { p.create_writer<JointState>("bolter/joint_state", "turbo"); },
               {"unknown QoS profile 'turbo'"});
  expect_error([&] { p.create_raw_reader("bolter/nope"); }, {"unknown topic 'bolter/nope'"});
  expect_error(
      [&] {
        p.create_writer<JointState>("bolter/joint_state",
                                    {.qos = bt::qos_profile("control").with_depth(0)});
      },
      {"depth"});
}

TEST_P(OnVendor, ExtraTopicsAreValidated) {
  const auto make_with = [&](bt::TopicInfo t) {
    return bt::Participant::create({.vendor = GetParam(), .extra_topics = {std::move(t)}});
  };
  expect_error(
      [&] {
        make_with({"test/x", "bolter::msg::Nope", "status"});
      },
      {"'test/x'", "unknown IDL type 'bolter::msg::Nope'"});
  expect_error(
      [&] {
        make_with({"bolter/goal", "bolter::msg::OperatorGoal", "goal"});
      },
      {"'bolter/goal'", "already defined"});
  expect_error([&] { make_with({"test/x", "bolter::msg::JointState", "turbo"}); }, {"'turbo'"});
  auto p = make_with({"test/ping", "bolter::msg::JointState", "control"});
  EXPECT_EQ(p.topic_info("test/ping").type_name, "bolter::msg::JointState");
  EXPECT_NO_THROW(p.create_writer<JointState>("test/ping"));
}

TEST_P(OnVendor, MissingOrInvalidConfigFileIsAnErrorNamingIt) {
  expect_error(
      [&] {
        bt::Participant::create({.vendor = GetParam(), .config_file = "/nonexistent/dds.xml"});
      },
      {"'/nonexistent/dds.xml'", "does not exist"});
  const std::string bad = write_temp("bad.xml", "<dds><profiles><participant");
  expect_error([&] { bt::Participant::create({.vendor = GetParam(), .config_file = bad}); },
               {"rejected configuration file '" + bad + "'"});
  std::filesystem::remove(bad);
}

// Two booms: a participant of arm "left" writes its arm's copy of a per-arm topic, which a
// participant of no arm reads by the full name and one of arm "right" never matches; the
// emergency stop is the machine's, the same topic for every arm.
TEST_P(OnVendor, AnArmsParticipantWritesItsArmsCopyOfPerArmTopics) {
  auto left = bt::Participant::create({.vendor = GetParam(), .name = "left", .arm = "left"});
  auto right = bt::Participant::create({.vendor = GetParam(), .name = "right", .arm = "right"});
  auto machine = make("machine");
  const bt::QosProfile reliable = bt::qos_profile("status");
  EXPECT_EQ(left.topic_info("bolter/joint_state").name, "bolter/left/joint_state");
  EXPECT_EQ(left.topic_info("bolter/emergency_stop").name, "bolter/emergency_stop");
  EXPECT_EQ(machine.topic_info("bolter/right/goal").type_name, "bolter::msg::OperatorGoal");

  auto by_full_name =
      machine.create_reader<JointState>("bolter/left/joint_state", {.qos = reliable});
  auto other_arm = right.create_reader<JointState>("bolter/joint_state", {.qos = reliable});
  auto writer = left.create_writer<JointState>("bolter/joint_state", {.qos = reliable});
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(by_full_name.wait_for_matched(1, kMatchTimeout));
  const JointState sample = bolter::msgs::testing::make_sample<JointState>(5, 2);
  writer.write(sample);
  ASSERT_TRUE(writer.wait_for_acks(kMatchTimeout));
  ASSERT_TRUE(by_full_name.wait_for_data(kMatchTimeout));
  JointState got;
  EXPECT_TRUE(by_full_name.take(got));
  // Discovery had the time of a reliable delivery to the other reader: it matched nothing.
  EXPECT_EQ(writer.status().matched, 1);
  EXPECT_EQ(other_arm.status().matched, 0);
  EXPECT_FALSE(other_arm.take(got));

  auto stop_reader = right.create_reader<bolter::msg::EmergencyStop>("bolter/emergency_stop");
  auto stop_writer = left.create_writer<bolter::msg::EmergencyStop>("bolter/emergency_stop");
  EXPECT_TRUE(stop_writer.wait_for_matched(1, kMatchTimeout));

  expect_error([&] { bt::Participant::create({.vendor = GetParam(), .arm = "Left"}); },
               {"participant arm", "'Left'"});
  expect_error([&] { machine.create_reader<JointState>("bolter/left/emergency_stop"); },
               {"unknown topic 'bolter/left/emergency_stop'"});
}

// A writer and a reader in two participants of this process (local discovery).
TEST_P(OnVendor, DeliversTypedAndRawSamplesWithListenerAndPolling) {
  auto pub = make("pub");
  auto sub = make("sub");
  const bt::QosProfile reliable = bt::qos_profile("status");
  std::mutex mutex;
  std::vector<std::vector<std::byte>> heard;
  const auto cdr = [](const JointState& s) {
    std::vector<std::byte> b;
    bt::detail::type_support<JointState>().serialize(&s, b);
    return b;
  };
  auto listened = sub.create_reader<JointState>(
      "bolter/joint_state", {.qos = reliable, .on_sample = [&](const JointState& s) {
                               std::lock_guard lock(mutex);
                               heard.push_back(cdr(s));
                             }});
  auto polled = sub.create_reader<JointState>("bolter/joint_state", {.qos = reliable});
  auto raw = sub.create_raw_reader("bolter/joint_state", {.qos = reliable});
  auto writer = pub.create_writer<JointState>("bolter/joint_state", {.qos = reliable});
  ASSERT_TRUE(writer.wait_for_matched(3, kMatchTimeout));
  ASSERT_TRUE(polled.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(raw.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(listened.wait_for_matched(1, kMatchTimeout));
  EXPECT_EQ(writer.status().matched, 3);

  JointState none;
  EXPECT_FALSE(polled.take(none));  // nothing written yet
  const JointState sample = bolter::msgs::testing::make_sample<JointState>(42, 3);
  writer.write(sample);
  ASSERT_TRUE(writer.wait_for_acks(kMatchTimeout));

  ASSERT_TRUE(polled.wait_for_data(kMatchTimeout));
  JointState got;
  ASSERT_TRUE(polled.take(got));
  EXPECT_EQ(cdr(got), cdr(sample));
  EXPECT_FALSE(polled.take(got));  // exactly one

  ASSERT_TRUE(raw.wait_for_data(kMatchTimeout));
  std::vector<std::byte> bytes;
  ASSERT_TRUE(raw.take(bytes));
  JointState decoded;
  ASSERT_TRUE(
      bt::detail::type_support<JointState>().deserialize(bytes.data(), bytes.size(), &decoded));
  EXPECT_EQ(cdr(decoded), cdr(sample));
  EXPECT_EQ(raw.type_name(), "bolter::msg::JointState");

  std::lock_guard lock(mutex);  // acked by the listener's reader too, so already delivered
  ASSERT_EQ(heard.size(), 1u);
  EXPECT_EQ(heard.front(), cdr(sample));
}

// A raw reader with on_sample: every sample from the listener, as the bytes the writer's sample
// serialises to (the round trip through the other participant must not change a byte), with
// the writer's GUID; also the transient-local history a late reader is created into.
TEST_P(OnVendor, RawListenerGetsEverySampleAsItsBytes) {
  auto pub = make("pub");
  auto sub = make("sub");
  const auto cdr = [](const JointState& s) {
    std::vector<std::byte> b;
    bt::detail::type_support<JointState>().serialize(&s, b);
    return b;
  };
  std::mutex mutex;
  std::vector<std::vector<std::byte>> heard;
  std::set<std::array<std::uint8_t, 16>> writers;
  const auto collect = [&](std::span<const std::byte> bytes, const bt::RawSampleInfo& info) {
    std::lock_guard lock(mutex);
    heard.emplace_back(bytes.begin(), bytes.end());
    writers.insert(info.writer_guid);
  };
  // History first: a transient-local keep-last-1 writer ("command") holds its last sample.
  const bt::QosProfile latched = bt::qos_profile("command");
  auto history = pub.create_writer<JointState>("bolter/joint_state", {.qos = latched});
  const JointState old = bolter::msgs::testing::make_sample<JointState>(7, 1);
  history.write(old);
  auto reader = sub.create_raw_reader("bolter/joint_state",
                                      {.qos = latched.with_depth(16), .on_sample = collect});
  ASSERT_TRUE(history.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(history.wait_for_acks(kMatchTimeout));
  std::vector<JointState> written;
  for (std::uint8_t joint = 1; joint <= 6; ++joint) {
    written.push_back(bolter::msgs::testing::make_sample<JointState>(100 + joint, joint));
    history.write(written.back());
    ASSERT_TRUE(history.wait_for_acks(kMatchTimeout));  // keep-last 1: one at a time
  }
  for (const auto end = std::chrono::steady_clock::now() + kMatchTimeout;
       std::chrono::steady_clock::now() < end; std::this_thread::sleep_for(10ms)) {
    std::lock_guard lock(mutex);
    if (heard.size() >= 7) break;
  }
  std::lock_guard lock(mutex);
  ASSERT_EQ(heard.size(), 7u);
  written.insert(written.begin(), old);
  for (std::size_t i = 0; i < written.size(); ++i) {
    JointState decoded;  // the bytes may carry up to 3 bytes of RTPS padding (Cyclone)
    ASSERT_TRUE(bt::detail::type_support<JointState>().deserialize(heard[i].data(), heard[i].size(),
                                                                   &decoded));
    EXPECT_EQ(cdr(decoded), cdr(written[i])) << "sample " << i;
  }
  ASSERT_EQ(writers.size(), 1u);
  EXPECT_NE(*writers.begin(), (std::array<std::uint8_t, 16>{}));
  std::vector<std::byte> bytes;
  EXPECT_FALSE(reader.take(bytes));  // the listener took them all
}

TEST_P(OnVendor, RawWriterFeedsTypedReaders) {
  auto pub = make("pub");
  auto sub = make("sub");
  const bt::QosProfile reliable = bt::qos_profile("status");
  auto reader =
      sub.create_reader<bolter::msg::ShaperStatus>("bolter/shaper_status", {.qos = reliable});
  auto writer = pub.create_raw_writer("bolter/shaper_status", {.qos = reliable});
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
  const auto sample = bolter::msgs::testing::make_sample<bolter::msg::ShaperStatus>(7, 2);
  std::vector<std::byte> bytes;
  bt::detail::type_support<bolter::msg::ShaperStatus>().serialize(&sample, bytes);
  writer.write(bytes);
  ASSERT_TRUE(reader.wait_for_data(kMatchTimeout));
  bolter::msg::ShaperStatus got;
  ASSERT_TRUE(reader.take(got));
  std::vector<std::byte> again;
  bt::detail::type_support<bolter::msg::ShaperStatus>().serialize(&got, again);
  EXPECT_EQ(again, bytes);
}

// Fast CDR does not pad a sample to 4 bytes, RTPS sends 4-byte multiples: a sample ending in
// a string of any length must arrive intact on every path (Cyclone pads it and declares the
// padding in the encapsulation options; it once read past its buffer instead).
TEST_P(OnVendor, SamplesOfEveryLengthModuloFourArriveIntact) {
  using bolter::msg::ControllerStatus;
  auto pub = make("pub");
  auto sub = make("sub");
  bt::QosProfile keep_all = bt::qos_profile("status");
  keep_all.history = bt::History::kKeepAll;
  auto typed_writer =
      pub.create_writer<ControllerStatus>("bolter/controller_status", {.qos = keep_all});
  auto raw_writer = pub.create_raw_writer("bolter/controller_status", {.qos = keep_all});
  auto reader = sub.create_raw_reader("bolter/controller_status", {.qos = keep_all});
  ASSERT_TRUE(typed_writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(raw_writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(2, kMatchTimeout));
  const auto& ts = bt::detail::type_support<ControllerStatus>();
  std::vector<std::vector<std::byte>> sent;
  std::set<std::size_t> residues;
  for (int len = 0; len < 4; ++len) {
    ControllerStatus s = bolter::msgs::testing::make_sample<ControllerStatus>(5, 1 + len);
    // The type's last field is a string: its length sets the sample's length modulo 4.
    s.change_reason(std::string(static_cast<std::size_t>(len), 'm'));
    std::vector<std::byte> b;
    ts.serialize(&s, b);
    residues.insert(b.size() % 4);
    sent.push_back(b);
    typed_writer.write(s);
    raw_writer.write(b);
  }
  ASSERT_EQ(residues.size(), 4u) << "the samples must cover every length modulo 4";
  ASSERT_TRUE(typed_writer.wait_for_acks(kMatchTimeout));
  ASSERT_TRUE(raw_writer.wait_for_acks(kMatchTimeout));
  std::multiset<std::vector<std::byte>> got;
  std::vector<std::byte> bytes;
  while (reader.take(bytes)) {
    ControllerStatus decoded;
    ASSERT_TRUE(ts.deserialize(bytes.data(), bytes.size(), &decoded));
    std::vector<std::byte> again;
    ts.serialize(&decoded, again);
    if (GetParam() == bt::Vendor::kCyclone) {  // as Cyclone sent it: padded, padding declared
      EXPECT_EQ(bytes.size() % 4, 0u);
      ASSERT_GE(bytes.size(), again.size());
      EXPECT_EQ(std::to_integer<std::size_t>(bytes[3]) & 3u, bytes.size() - again.size());
    }
    got.insert(again);
  }
  std::multiset<std::vector<std::byte>> expected;
  for (const auto& b : sent) expected.insert({b, b});
  EXPECT_EQ(got, expected);
}

// take_each: every waiting sample, in write order per instance (DDS orders samples within an
// instance only; Fast hands them out instance by instance), with the writer's GUID and time
// stamp, in batches larger than one middleware call (Cyclone takes 64 at a time), at most `max`.
TEST_P(OnVendor, TakeEachHandsOutEveryWaitingSampleWithItsWriter) {
  constexpr int kSamples = 150;  // > two of Cyclone's 64-sample batches
  constexpr std::size_t kFirst = 10;
  auto pub = make("pub");
  auto sub = make("sub");
  bt::QosProfile keep_all = bt::qos_profile("status");
  keep_all.history = bt::History::kKeepAll;
  auto writer = pub.create_writer<JointState>("bolter/joint_state", {.qos = keep_all});
  auto reader = sub.create_raw_reader("bolter/joint_state", {.qos = keep_all});
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
  using PerJoint = std::map<int, std::vector<std::vector<std::byte>>>;
  PerJoint sent;
  const auto& ts = bt::detail::type_support<JointState>();
  for (int i = 0; i < kSamples; ++i) {
    const JointState s =
        bolter::msgs::testing::make_sample<JointState>(static_cast<std::uint64_t>(i), 1 + i % 6);
    writer.write(s);
    ts.serialize(&s, sent[s.joint()].emplace_back());
  }
  ASSERT_TRUE(writer.wait_for_acks(kMatchTimeout));
  PerJoint got;
  std::set<std::array<std::uint8_t, 16>> writers;
  std::map<int, std::int64_t> last_stamp;
  bool stamps_ordered = true;
  const auto collect = [&](std::span<const std::byte> cdr, const bt::RawSampleInfo& info) {
    JointState decoded;
    ASSERT_TRUE(ts.deserialize(cdr.data(), cdr.size(), &decoded));
    ts.serialize(&decoded, got[decoded.joint()].emplace_back());
    writers.insert(info.writer_guid);
    stamps_ordered = stamps_ordered && info.source_timestamp_ns > 0 &&
                     info.source_timestamp_ns >= last_stamp[decoded.joint()];
    last_stamp[decoded.joint()] = info.source_timestamp_ns;
  };
  EXPECT_EQ(reader.take_each(collect, kFirst), kFirst);
  EXPECT_EQ(reader.take_each(collect), static_cast<std::size_t>(kSamples) - kFirst);
  EXPECT_EQ(reader.take_each(collect), 0u);
  EXPECT_EQ(got, sent);  // one writer, keep-all reliable: all of them, per joint in write order
  ASSERT_EQ(writers.size(), 1u);
  EXPECT_NE(*writers.begin(), (std::array<std::uint8_t, 16>{}));
  EXPECT_TRUE(stamps_ordered);
}

TEST_P(OnVendor, RefusesSamplesItCannotSendNamingTheProblem) {
  auto p = make();
  auto typed = p.create_writer<bolter::msg::ShaperStatus>("bolter/shaper_status");
  bolter::msg::ShaperStatus s;
  s.amplitudes().resize(17);  // IDL bound 16
  expect_error([&] { typed.write(s); }, {"ShaperStatus.amplitudes", "17"});
  auto raw = p.create_raw_writer("bolter/shaper_status");
  const std::vector<std::byte> xcdr2 = {std::byte{0}, std::byte{7}, std::byte{0}, std::byte{0},
                                        std::byte{1}};
  expect_error([&] { raw.write(xcdr2); }, {"bolter/shaper_status"});
  const std::vector<std::byte> truncated = {std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0},
                                            std::byte{1}};
  expect_error([&] { raw.write(truncated); }, {"bolter/shaper_status"});
}

TEST_P(OnVendor, CountsMissedDeadlinesOnBothSides) {
  // "control" promises/demands a sample per instance every 3 ms; writing once and then
  // nothing for 20 periods must be counted as missed on the writer and on the reader.
  constexpr auto kSilence = 60ms;
  auto pub = make("pub");
  auto sub = make("sub");
  std::atomic<int> reader_events{0};
  auto reader = sub.create_reader<JointState>("bolter/joint_state",
                                              {.on_status = [&](const bt::StatusEvent& e) {
                                                if (e.kind == bt::StatusKind::kDeadlineMissed)
                                                  ++reader_events;
                                              }});
  auto writer = pub.create_writer<JointState>("bolter/joint_state");
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
  writer.write(bolter::msgs::testing::make_sample<JointState>(1, 1));
  std::this_thread::sleep_for(kSilence);
  // Timers of a loaded machine may lag: wait (bounded) for the counters rather than assume.
  const auto end = std::chrono::steady_clock::now() + kMatchTimeout;
  while ((writer.status().deadline_missed == 0 || reader.status().deadline_missed == 0) &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(5ms);
  EXPECT_GE(writer.status().deadline_missed, 1u);
  EXPECT_GE(reader.status().deadline_missed, 1u);
  EXPECT_GE(reader_events.load(), 1);
}

TEST_P(OnVendor, ConfigFileIsUsed) {
  if (GetParam() == bt::Vendor::kCyclone) {
    // An interface that does not exist: Cyclone must refuse, which shows it read the file.
    const std::string cfg = write_temp(
        "cyclone.xml",
        R"(<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any"><General><Interfaces>)"
        R"(<NetworkInterface name="bolter-no-such-if0"/></Interfaces></General></Domain></CycloneDDS>)");
    // Domain 7: the domain id this test binary has not touched yet (one config per domain).
    EXPECT_THROW(bt::Participant::create({.vendor = GetParam(), .domain = 7, .config_file = cfg}),
                 bt::Error);
    // A second configuration for a domain this process already uses is refused, not ignored.
    auto in_use = make();
    expect_error(
        [&] { bt::Participant::create({.vendor = GetParam(), .domain = 0, .config_file = cfg}); },
        {"domain 0 is already in use", cfg});
    std::filesystem::remove(cfg);
  } else {
    // A lease duration nobody uses: it must show in the participant's QoS.
    constexpr int kLeaseSeconds = 42;
    const std::string cfg = write_temp(
        "fast.xml",
        R"(<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>)"
        R"(<participant profile_name="bolter_test_42" is_default_profile="true"><rtps><builtin>)"
        R"(<discovery_config><leaseDuration><sec>42</sec></leaseDuration></discovery_config>)"
        R"(</builtin></rtps></participant></profiles></dds>)");
    auto p = bt::Participant::create({.vendor = GetParam(), .domain = 7, .config_file = cfg});
    auto* dp =
        eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->lookup_participant(7);
    ASSERT_NE(dp, nullptr);
    EXPECT_EQ(dp->get_qos().wire_protocol().builtin.discovery_config.leaseDuration.seconds,
              kLeaseSeconds);
    std::filesystem::remove(cfg);
  }
}

TEST_P(OnVendor, EndpointsKeepTheirParticipantAlive) {
  bt::Writer<JointState> writer;
  {
    auto p = make();
    writer = p.create_writer<JointState>("bolter/joint_state");
  }
  EXPECT_NO_THROW(writer.write(bolter::msgs::testing::make_sample<JointState>(3, 1)));
}

}  // namespace
