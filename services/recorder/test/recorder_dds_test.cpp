// The recorder as a process over real DDS: crash safety under SIGKILL, writer identity and time
// stamps from both vendors, and zero loss over a real-time run of the whole system. Each case
// is its own ctest test in its own network namespace (CMakeLists.txt).
//
//   recorder_dds_test [--realtime-seconds S]   (default 5; the "long" ctest variant uses 60)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bolter/transport/transport.hpp>
#include <limits>
#include <map>
#include <regex>

#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/bag_stats.hpp"
#include "bolter/recorder/recording.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "process_support.hpp"

namespace bt = bolter::transport;
namespace br = bolter::recorder;
namespace msg = bolter::msg;
using namespace bolter::recorder::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

const std::string kRecorder = BOLTER_RECORDER_BINARY;
const std::string kLaunch = BOLTER_LAUNCH_BINARY;
const fs::path kSourceDir = BOLTER_SOURCE_DIR_PATH;
double g_realtime_seconds = 5.0;

constexpr auto kReadyTimeout = 20s;
constexpr const char* kTopic = "bolter/controller_status";  // reliable: no loss by design

// Reliable with room to repair: a keep-last-1 writer replaces sample k with k+1 before a lost
// first transmission of k can be re-sent (seen under ASan: the first sample, sent while the
// reader was still setting up its proxy of the writer, was gone). 1000 samples = 1 s at 1 kHz.
bt::QosProfile publisher_qos() {
  return bt::qos_profile("status").with_depth(1000).with_reliability(bt::Reliability::kReliable);
}

// Sample i of the test publisher (deterministic, so the test knows every recorded byte).
msg::ControllerStatus status_sample(std::uint64_t i, std::uint8_t joint) {
  msg::ControllerStatus s;
  s.joint(joint);
  s.header().seq(i);
  s.header().tick(i * 10);
  s.header().stamp_ns(static_cast<std::int64_t>(i) * 1000);
  s.mode(msg::MODE_ACTIVE);
  s.controller_type("fopd");
  s.kp(1.0 + static_cast<double>(i) * 1e-3);
  s.tracking_error(-static_cast<double>(i) / 3.0);
  s.message(fmt::format("sample {}", i));
  return s;
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::uint64_t last_committed(const fs::path& log) {
  std::uint64_t n = 0;
  std::istringstream in(slurp(log));
  for (std::string word; in >> word;)
    if (word == "committed") in >> n;
  return n;
}

}  // namespace

// ---------------------------------------------------------------- crash safety
// Both formats (the recorder picks MCAP by the .mcap name): the bag through SQLite's WAL, the
// MCAP file through bolter::mcap::Reader's scan of a file without summary.
class RecorderKilledWithSigkill : public ::testing::TestWithParam<std::string> {};

TEST_P(RecorderKilledWithSigkill, LeavesAReadableFileWithEverythingUpToItsLastCommit) {
  constexpr int kCommitMs = 50;
  constexpr double kRateHz = 1000.0;
  // The bound: a killed recorder loses at most 100 ms of data.
  constexpr double kMaxLossS = 0.100;
  constexpr auto kKillAfter = 1500ms + 17ms;  // mid-batch
  const auto dir = fresh_dir("sigkill" + GetParam());
  const auto bag = dir / ("killed" + GetParam());
  Child rec(
      {kRecorder, "--out", bag.string(), "--topics", kTopic, "--expect", std::string(kTopic) + "=1",
       "--commit-ms", std::to_string(kCommitMs), "--commit-log", (dir / "commits.log").string()},
      dir / "recorder.log");
  auto p = bt::Participant::create({.vendor = bt::Vendor::kCyclone, .name = "test-publisher"});
  auto w = p.create_writer<msg::ControllerStatus>(kTopic, {.qos = publisher_qos()});
  ASSERT_TRUE(rec.wait_for_output("READY", kReadyTimeout)) << rec.output();
  ASSERT_TRUE(w.wait_for_matched(1, 5s));

  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t published = 0;
  while (std::chrono::steady_clock::now() - t0 < kKillAfter) {
    w.write(status_sample(++published, 1));
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>(published / kRateHz));
  }
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(), 128 + SIGKILL);
  const auto committed = last_committed(dir / "commits.log");
  ASSERT_GT(committed, 0u) << "the recorder committed nothing in " << kKillAfter.count() << " ms";

  const auto recording = br::open_recording(bag);  // no exception: readable
  const br::Recording& r = *recording;
  EXPECT_FALSE(r.complete()) << "a killed recorder never finished the file";
  const auto stats = br::analyze(r);
  const auto* t = &stats.topics.at(0);
  ASSERT_EQ(t->name, kTopic);
  ASSERT_EQ(t->streams.size(), 1u);
  const auto& s = t->streams[0];
  EXPECT_GE(t->count, committed) << "everything acknowledged by a commit is in the file";
  EXPECT_EQ(s.first_seq, 1u);
  EXPECT_EQ(s.missing, 0u) << "no hole before the last commit";
  EXPECT_EQ(s.last_seq, t->count);
  EXPECT_LE(static_cast<double>(published - t->count), kRateHz * kMaxLossS)
      << published << " published, " << t->count << " in the file";
  // Every recorded sample is what was written. (Compared by content: Cyclone pads the bytes to
  // a multiple of 4 and says so in the encapsulation options.)
  std::uint64_t i = 0;
  r.for_each_sample({}, [&](const br::SampleView& v) {
    msg::ControllerStatus got;
    EXPECT_TRUE(br::decode(v.data, got));
    EXPECT_EQ(br::encode(got), br::encode(status_sample(++i, 1))) << "sample " << i;
    return true;
  });
  std::cout << fmt::format("published {}, last commit log {}, in the file {}\n", published,
                           committed, t->count);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, RecorderKilledWithSigkill, ::testing::Values(".bag", ".mcap"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param.substr(1);
                         });

// ---------------------------------------------------------------- identity and time stamps
class RecorderOnVendor : public ::testing::TestWithParam<bt::Vendor> {};

TEST_P(RecorderOnVendor, RecordsWriterIdentityAndTimeStampsFromBothVendors) {
  constexpr std::uint64_t kSamples = 100;
  const auto dir = fresh_dir("identity");
  const auto bag = dir / "id.bag";
  Child rec(
      {kRecorder, "--out", bag.string(), "--topics", kTopic, "--expect", std::string(kTopic) + "=2",
       "--ready-delay-ms", "1500", "--dds-vendor", std::string(bt::to_string(GetParam()))},
      dir / "recorder.log");
  auto fast = bt::Participant::create({.vendor = bt::Vendor::kFast, .name = "pub-fast"});
  auto cyc = bt::Participant::create({.vendor = bt::Vendor::kCyclone, .name = "pub-cyclone"});
  auto wf = fast.create_writer<msg::ControllerStatus>(kTopic, {.qos = publisher_qos()});
  auto wc = cyc.create_writer<msg::ControllerStatus>(kTopic, {.qos = publisher_qos()});
  ASSERT_TRUE(rec.wait_for_output("READY", kReadyTimeout)) << rec.output();
  ASSERT_TRUE(wf.wait_for_matched(1, 5s) && wc.wait_for_matched(1, 5s));
  const auto t0 = now_ns();
  for (std::uint64_t i = 1; i <= kSamples; ++i) {
    wf.write(status_sample(i, 1));
    wc.write(status_sample(i, 2));
    std::this_thread::sleep_for(1ms);
  }
  const auto t1 = now_ns();
  EXPECT_TRUE(wf.wait_for_acks(5s) && wc.wait_for_acks(5s));
  rec.signal(SIGTERM);
  ASSERT_EQ(rec.wait(), 0) << rec.output();
  EXPECT_THAT(rec.output(), HasSubstr("SUMMARY recorder samples=200"));

  br::BagReader r(bag);
  EXPECT_TRUE(r.complete());
  const auto writers = r.writers();
  ASSERT_EQ(writers.size(), 2u);
  EXPECT_NE(writers[0].guid, writers[1].guid);
  for (const auto& w : writers) {
    EXPECT_EQ(w.guid.size(), 32u);
    EXPECT_NE(w.guid, std::string(32, '0')) << "a real GUID";
  }
  std::map<std::int64_t, std::uint64_t> next;  // writer -> next expected seq
  std::map<std::int64_t, int> joint_of_writer;
  r.for_each_sample({}, [&](const br::SampleView& v) {
    EXPECT_GE(v.source_ns, t0);
    EXPECT_LE(v.source_ns, t1);
    EXPECT_GE(v.receive_ns, v.source_ns - 1000000) << "same host clock";
    msg::ControllerStatus s;
    EXPECT_TRUE(br::decode(v.data, s));
    auto& n = next[v.writer_id];
    EXPECT_EQ(s.header().seq(), ++n);
    // The wire bytes as sent: Fast DDS's serializer leaves its padding bytes unset, so compare
    // what they encode.
    EXPECT_EQ(br::encode(s), br::encode(status_sample(n, s.joint())));
    auto [it, fresh] = joint_of_writer.emplace(v.writer_id, s.joint());
    EXPECT_EQ(it->second, s.joint()) << "one writer id per publishing participant";
    return true;
  });
  for (const auto& [w, n] : next) EXPECT_EQ(n, kSamples);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecorderOnVendor,
                         ::testing::Values(bt::Vendor::kCyclone, bt::Vendor::kFast),
                         [](const auto& param_info) {
                           return std::string(bt::to_string(param_info.param));
                         });

// ---------------------------------------------------------------- zero loss, whole system
namespace {

// The whole system in real time on both vendors (the mixed layout) with a recorder of every
// catalogue topic on Cyclone.
std::string realtime_deployment(const fs::path& dir) {
  return fmt::format(
      R"(name: recorder-zero-loss
domain: 0
mode: realtime
vendor: cyclone
params: {params}
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{{mode}}", --ticks, "{{ticks}}", --breakpoints, "{{breakpoints}}"]
  - name: joint_controller.{{joint}}
    service: bolter-joint-controller
    joints: [1, 2, 3]
    args: [--joint, "{{joint}}", --mode, "{{mode}}"]
  - name: joint_controller.{{joint}}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    vendor: fast
    args: [--joint, "{{joint}}", --mode, "{{mode}}"]
  - name: shaper
    service: bolter-shaper
    vendor: fast
  - name: planner
    service: bolter-planner
    vendor: fast
    args: [--quiet]
  - name: recorder
    service: {recorder}
    args: [--out, "{bag}", --deployment, "{self}", --meta, "mode={{mode}}",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6,
           --expect, bolter/setpoint=1, --expect, bolter/reference=1,
           --expect, bolter/arm_state=1, --expect, bolter/controller_status=6,
           --expect, bolter/shaper_status=1, --expect, bolter/goal_status=1,
           --expect, bolter/heartbeat=9, --ready-delay-ms, "1500", --progress,
           --dds-config, "{dds_config}"]
)",
      fmt::arg("params", (kSourceDir / "deploy/params/joints.yaml").string()),
      fmt::arg("recorder", kRecorder), fmt::arg("bag", (dir / "run.bag").string()),
      fmt::arg("self", (dir / "deployment.yaml").string()),
      fmt::arg("dds_config",
               (kSourceDir / "services/recorder/dds/cyclonedds-recorder.xml").string()));
}

// Moves back and forth between two poses every 2 s for the whole run.
std::string back_and_forth(double seconds) {
  std::string s = "# generated by recorder_dds_test\n";
  for (int i = 0; 2.0 * i < seconds - 1.0; ++i)
    s +=
        fmt::format("{:.1f} move {}\n", 2.0 * i,
                    i % 2 == 0 ? "0.20 0.45 0.20 0.45 0.45 0.20" : "0.25 0.40 0.25 0.40 0.40 0.25");
  return s + fmt::format("{:.1f} end\n", seconds);
}

std::uint64_t number_after(const std::string& text, const std::regex& re) {
  std::smatch m;
  if (!std::regex_search(text, m, re)) return 0;
  return std::stoull(m[1].str());
}

}  // namespace

TEST(RealTimeRun, RecordsEverySamplePublishedOnEveryTopic) {
  const auto dir = fresh_dir("zero-loss");
  std::ofstream(dir / "deployment.yaml") << realtime_deployment(dir);
  std::ofstream(dir / "scenario.txt") << back_and_forth(g_realtime_seconds);
  const auto r =
      run(fmt::format("{} {} --scenario {} --quiet", kLaunch, (dir / "deployment.yaml").string(),
                      (dir / "scenario.txt").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  br::BagReader bag(dir / "run.bag");
  ASSERT_TRUE(bag.complete());
  EXPECT_EQ(bag.metadata().at("mode"), "realtime");
  const auto stats = br::analyze(bag);
  std::map<std::string, const br::TopicStats*> by_name;
  for (const auto& t : stats.topics) by_name[t.name] = &t;

  // Published counts the services report themselves.
  const auto ticks = number_after(r.output, std::regex("SUMMARY plant_emulator .* ticks=(\\d+)"));
  ASSERT_GT(ticks, 0u) << r.output;
  const auto* js = by_name.at("bolter/joint_state");
  // A real-time run: the plant publishes tick k no earlier than k periods after tick 0 (it
  // sleeps to each deadline and never catches up), so the joint states' source stamps span at
  // least (last tick - first tick) x Ts, and at most the plant's own wall time. 1e-3 of slack:
  // the stamps are CLOCK_REALTIME, which NTP may slew by up to 500 ppm against the monotonic
  // deadlines.
  constexpr double kTs = 1e-3;  // deploy/params/joints.yaml sample_time_s
  std::int64_t src_lo = std::numeric_limits<std::int64_t>::max(), src_hi = 0;
  std::uint64_t tick_lo = std::numeric_limits<std::uint64_t>::max(), tick_hi = 0;
  br::SampleFilter only_states;
  only_states.topic_ids = {js->id};
  bag.for_each_sample(only_states, [&](const br::SampleView& v) {
    src_lo = std::min(src_lo, v.source_ns);
    src_hi = std::max(src_hi, v.source_ns);
    if (v.tick) {
      tick_lo = std::min(tick_lo, *v.tick);
      tick_hi = std::max(tick_hi, *v.tick);
    }
    return true;
  });
  ASSERT_LT(tick_lo, tick_hi) << "joint states carry no ticks";
  std::smatch wall_m;
  ASSERT_TRUE(
      std::regex_search(r.output, wall_m, std::regex("SUMMARY plant_emulator .* wall_s=([0-9.]+)")))
      << r.output;
  const double wall_s = std::stod(wall_m[1].str());
  const double span_s = static_cast<double>(src_hi - src_lo) * 1e-9;
  const double tick_span_s = static_cast<double>(tick_hi - tick_lo) * kTs;
  EXPECT_GE(span_s, tick_span_s * (1.0 - 1e-3))
      << "ticks " << tick_lo << ".." << tick_hi << " published within " << span_s
      << " s: faster than real time";
  EXPECT_LE(span_s, wall_s * (1.0 + 1e-3) + kTs) << "the plant ran " << wall_s << " s";
  EXPECT_EQ(js->count, 6 * ticks) << "joint states: 6 per plant tick";
  for (const auto& s : js->streams) EXPECT_EQ(s.count, ticks) << "joint " << s.key;
  // Six controllers, each numbering its commands 1, 2, ...: each one's last number is its count.
  EXPECT_EQ(by_name.at("bolter/valve_command")->streams.size(), 6u);

  // Every writer of every topic: numbered 1.. with no hole and no repeat, so the recorded count
  // is the published count (the last sample of each writer is its count; a loss would leave a
  // hole, a loss at the very end is excluded by the services' own counts above).
  for (const auto& t : stats.topics) {
    for (const auto& s : t.streams) {
      EXPECT_EQ(s.missing, 0u) << t.name << " writer " << s.writer_guid << " key " << s.key;
      EXPECT_EQ(s.count, s.last_seq - s.first_seq + 1) << t.name;
      // Heartbeats, the shaper's status and a controller's first status (MODE_INACTIVE, sent
      // as soon as it is connected) may go out before the recorder has matched them.
      if (t.name != "bolter/heartbeat" && t.name != "bolter/shaper_status" &&
          t.name != "bolter/controller_status") {
        EXPECT_EQ(s.first_seq, 1u) << t.name << " lost its first samples";
      }
    }
  }
  for (const char* name : {"bolter/goal", "bolter/goal_status", "bolter/setpoint",
                           "bolter/reference", "bolter/arm_state", "bolter/controller_status"})
    EXPECT_GT(by_name.at(name)->count, 0u) << name;
  std::cout << fmt::format(
      "{:.0f} s real time, {} plant ticks ({:.1f} per s of source stamps), {} samples recorded\n",
      g_realtime_seconds, ticks, static_cast<double>(tick_hi - tick_lo) / span_s, stats.samples);
  fs::remove_all(dir);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--realtime-seconds") g_realtime_seconds = std::stod(argv[i + 1]);
  return RUN_ALL_TESTS();
}
