// Recorder benchmark: prints a table (not a timed test).
//
//   tools/bolter-isolated build/services/recorder/bolter-recorder-bench [--seconds S] [--rows ...]
//
// Rows:
//   storage    JointState samples pushed into the RecordingSink (SQLite, WAL, 50 ms batches) as
//              fast as one thread can: sustained samples/s until the last one is committed.
//   storage-mcap  the same samples into an MCAP file (McapStore: a zstd chunk per batch).
//   dds-<v>    a publisher (vendor v, reliable keep-all) writing JointState as fast as it can to
//              a bolter-recorder process on Cyclone (--reliable-control): samples/s recorded
//              until the publisher has every sample acknowledged, and the loss.
//   dds-cyclone-batched  the same with Cyclone's write batching on in the publisher
//              (Internal/WriteBatch: many samples per datagram), so that the recorder, not
//              the publisher's one sendmsg per sample, sets the rate.
//   system     the whole system in real time (1 kHz, mixed vendors) recorded in full: file
//              size per minute.
#include <fmt/format.h>

#include <algorithm>
#include <bolter/transport/cli.hpp>  // CLI11, with its GCC 12 warning silenced
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../test/process_support.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/bag_stats.hpp"
#include "bolter/recorder/mcap_store.hpp"
#include "bolter/recorder/recording_sink.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace br = bolter::recorder;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using namespace bolter::recorder::testing;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// The recorder under test (--recorder: another build's, or a failing one for the smoke test).
std::string recorder_binary = BOLTER_RECORDER_BINARY;
const std::string kLaunch = BOLTER_LAUNCH_BINARY;
const fs::path kSourceDir = BOLTER_SOURCE_DIR_PATH;

msg::JointState state(std::uint64_t k, std::uint8_t joint) {
  msg::JointState s;
  s.joint(joint);
  s.header().seq(k + 1);
  s.header().tick(k);
  s.header().stamp_ns(static_cast<std::int64_t>(k) * 1000000);
  s.position(0.5 + 1e-6 * static_cast<double>(k));
  s.velocity(1e-3);
  return s;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One table row; `rate` is the samples/s cell (a number, or "failed").
void row(const std::string& name, const std::string& rate, const std::string& extra) {
  std::cout << fmt::format("| {:<19} | {:>12} | {} |\n", name, rate, extra) << std::flush;
}
void row(const std::string& name, double rate, const std::string& extra) {
  row(name, fmt::format("{:.0f}", rate), extra);
}

// The same samples for both formats: 1000 ticks of six joints with moving positions (so that
// compression meets data that changes), cycled.
void storage(double seconds, const fs::path& dir, bool mcap) {
  const auto file = dir / (mcap ? "storage.mcap" : "storage.bag");
  std::unique_ptr<br::SampleStore> store;
  if (mcap)
    store = std::make_unique<br::McapStore>(file, true);
  else
    store = std::make_unique<br::BagWriter>(file, true);
  br::RecordingSink sink(*store, {50ms});
  const int topic = sink.add_topic("bolter/joint_state", "bolter::msg::JointState", "bench");
  sink.start();
  std::vector<std::vector<std::byte>> samples;
  for (std::uint64_t k = 0; k < 1000; ++k)
    for (std::uint8_t j = 1; j <= 6; ++j) samples.push_back(br::encode(state(k, j)));
  const br::Guid guid{1};
  const auto t0 = Clock::now();
  std::uint64_t n = 0;
  while (seconds_since(t0) < seconds)
    for (int i = 0; i < 1000; ++i, ++n)
      sink.push(topic, guid, 0, static_cast<std::int64_t>(n), samples[n % samples.size()]);
  sink.stop();  // everything committed
  const double dt = seconds_since(t0);
  store->finish();
  row(mcap ? "storage-mcap" : "storage", static_cast<double>(n) / dt,
      fmt::format("{} samples of {} B in {:.2f} s, {:.0f} B/sample on disk", n, samples[0].size(),
                  dt, static_cast<double>(fs::file_size(file)) / static_cast<double>(n)));
}

// The loopback configuration with write batching on (for the publisher only).
fs::path batched_cyclone_config(const fs::path& dir) {
  std::ifstream in(kSourceDir / "deploy/dds/cyclonedds-loopback.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto end = xml.find("</Domain>");
  if (end == std::string::npos) throw std::runtime_error("cyclonedds-loopback.xml: no </Domain>");
  xml.insert(end, "<Internal><WriteBatch>true</WriteBatch></Internal>\n");
  const auto file = dir / "publisher-batched.xml";
  std::ofstream(file) << xml;
  return file;
}

void dds(bt::Vendor vendor, bool batched, double seconds, const fs::path& dir) {
  const auto file = dir / "dds.bag";
  fs::remove(file);
  Child rec({recorder_binary, "--out", file.string(), "--topics", "bolter/joint_state", "--expect",
             "bolter/joint_state=1", "--reliable-control", "--ready-delay-ms",
             vendor == bt::Vendor::kCyclone ? "0" : "1500"},
            dir / "recorder.log");
  auto p = bt::Participant::create(
      {.vendor = vendor,
       .name = "bench-publisher",
       .config_file = batched ? batched_cyclone_config(dir).string() : std::string()});
  const auto qos =
      bt::qos_profile("control").with_deadline({}).with_reliability(bt::Reliability::kReliable);
  bt::QosProfile keep_all = qos;
  keep_all.history = bt::History::kKeepAll;
  auto w = p.create_raw_writer("bolter/joint_state", {.qos = keep_all});
  if (!rec.wait_for_output("READY", 20s))
    throw std::runtime_error("the recorder was not READY within 20 s: " + rec.output());
  std::vector<std::vector<std::byte>> samples;
  for (std::uint64_t k = 0; k < 1000; ++k)
    for (std::uint8_t j = 1; j <= 6; ++j) samples.push_back(br::encode(state(k, j)));
  const auto t0 = Clock::now();
  std::uint64_t n = 0;
  while (seconds_since(t0) < seconds)
    for (int i = 0; i < 600; ++i) w.write(samples[n++ % samples.size()]);
  // A batched publisher runs ahead of the recorder: the rate is over the time until the
  // recorder has every sample (acknowledged), not until the last write.
  const bool all_acked = w.wait_for_acks(60s);
  const double dt = seconds_since(t0);
  rec.signal(SIGTERM);
  rec.wait();
  const br::BagReader bag(file);
  const auto recorded = static_cast<std::uint64_t>(bag.sample_count());
  row(fmt::format("dds-{}{}", bt::to_string(vendor), batched ? "-batched" : ""),
      static_cast<double>(recorded) / dt,
      fmt::format("{} published, {} recorded ({} lost) in {:.2f} s{}", n, recorded, n - recorded,
                  dt, all_acked ? "" : " (not all acknowledged within 60 s)"));
}

void system_run(double seconds, const fs::path& dir) {
  const auto dep = dir / "system.yaml";
  std::ofstream(dep) << fmt::format(
      R"(name: recorder-bench
mode: realtime
vendor: cyclone
params: {}
ready_timeout_s: 30
processes:
  - {{name: plant_emulator, service: bolter-plant-emulator,
     args: [--mode, "{{mode}}", --ticks, "{{ticks}}", --breakpoints, "{{breakpoints}}"]}}
  - {{name: "joint_controller.{{joint}}", service: bolter-joint-controller, joints: [1, 2, 3],
     args: [--joint, "{{joint}}", --mode, "{{mode}}"]}}
  - {{name: "joint_controller.{{joint}}", service: bolter-joint-controller, joints: [4, 5, 6],
     vendor: fast, args: [--joint, "{{joint}}", --mode, "{{mode}}"]}}
  - {{name: shaper, service: bolter-shaper, vendor: fast}}
  - {{name: planner, service: bolter-planner, vendor: fast, args: [--quiet]}}
  - {{name: recorder, service: {}, args: [--out, "{}", --overwrite, --expect,
     bolter/joint_state=1, --expect, bolter/valve_command=6, --ready-delay-ms, "1500"]}}
)",
      (kSourceDir / "deploy/params/joints.yaml").string(), recorder_binary,
      (dir / "system.bag").string());
  std::ofstream(dir / "system.txt") << fmt::format(
      "0.0 move 0.20 0.45 0.20 0.45 0.45 0.20\n{:.1f} move 0.25 0.40 0.25 0.40 0.40 0.25\n{:.1f} "
      "end\n",
      seconds / 2, seconds);
  const auto r = run(fmt::format("{} {} --scenario {} --quiet", kLaunch, dep.string(),
                                 (dir / "system.txt").string()));
  if (r.exit_code != 0)
    throw std::runtime_error(fmt::format("bolter-launch exited {}: {}", r.exit_code, r.output));
  const br::BagReader bag(dir / "system.bag");
  const auto stats = br::analyze(bag);
  const double size = static_cast<double>(fs::file_size(dir / "system.bag"));
  // The run is the span of the plant's states (the recording also holds start-up and shutdown).
  double run_s = 0;
  for (const auto& t : stats.topics)
    if (t.name == "bolter/joint_state")
      run_s = static_cast<double>(t.last_receive_ns - t.first_receive_ns) * 1e-9;
  row("system", static_cast<double>(stats.samples) / run_s,
      fmt::format("{:.1f} s run, {} samples, {:.1f} MB file, {:.1f} MB/min ({:.0f} B/sample)",
                  run_s, stats.samples, size / 1e6, size / run_s * 60 / 1e6,
                  size / static_cast<double>(stats.samples)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bolter-recorder-bench: recording rate and file size (run in a network namespace)"};
  double seconds = 5.0;
  fs::path dir;  // made after the options are parsed
  // Every row, in the default order: its name and what runs it.
  const std::vector<std::pair<std::string, std::function<void()>>> all_rows = {
      {"storage", [&] { storage(seconds, dir, false); }},
      {"storage-mcap", [&] { storage(seconds, dir, true); }},
      {"dds-cyclone", [&] { dds(bt::Vendor::kCyclone, false, seconds, dir); }},
      {"dds-cyclone-batched", [&] { dds(bt::Vendor::kCyclone, true, seconds, dir); }},
      {"dds-fast", [&] { dds(bt::Vendor::kFast, false, seconds, dir); }},
      {"system", [&] { system_run(seconds, dir); }}};
  std::vector<std::string> names;
  for (const auto& r : all_rows) names.push_back(r.first);
  std::vector<std::string> rows = names;
  app.add_option("--seconds", seconds, "Duration of each row")->check(CLI::PositiveNumber);
  app.add_option("--rows", rows, "Rows to run, comma-separated (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(names));
  app.add_option("--recorder", recorder_binary, "The bolter-recorder binary to measure")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  dir = fresh_dir("bench");
  row("row", "samples/s", "notes");
  std::cout << "|---|---|---|\n";
  // A row that fails (a write timing out, a process not starting) is reported as failed and the
  // others still run; its child processes are stopped by unwinding (Child's destructor).
  int failed = 0;
  for (const auto& r : rows) {
    try {
      std::find_if(all_rows.begin(), all_rows.end(), [&](const auto& e) {
        return e.first == r;
      })->second();
    } catch (const std::exception& e) {
      ++failed;
      std::string why = e.what();
      std::replace(why.begin(), why.end(), '\n', ' ');  // one table row
      row(r, "failed", why);
    }
  }
  fs::remove_all(dir);
  return failed == 0 ? 0 : 1;
}
