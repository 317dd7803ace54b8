// bolter-recorder --out FILE [--format bag|mcap] [--topics a,b | --exclude a,b]
//                 [--expect TOPIC=N ...] [--deployment FILE] [--params FILE ...] [--meta K=V ...]
//
// Records every topic of the catalogue (or the chosen ones) from either vendor as the
// serialized samples, with writer GUID, source and receive time stamps, into one SQLite bag or
// one MCAP file (services/recorder/README.md). A thin adapter: the raw readers feed the
// RecordingSink, which commits every --commit-ms.
#include <fmt/format.h>
#include <unistd.h>
#include <bolter/log/log.hpp>

#include <algorithm>
#include <bolter/app/notify.hpp>
#include <bolter/app/run_names.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bolter/msgs/idl_text.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/mcap_store.hpp"
#include "bolter/recorder/recording_sink.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/profile_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bt = bolter::transport;
namespace br = bolter::recorder;
namespace bs = bolter::services;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

constexpr auto kIdlePoll = 1ms;  // readers are keep-all: nothing is lost while we sleep
constexpr auto kProgressPeriod = 1s;
constexpr std::chrono::duration<double> kHeartbeatPeriod{1.0};  // as the other services

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw br::BagError(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The recorder's reader QoS for a topic: the topic's profile, made to match every writer the
// system may use on it and to never drop a sample in the reader's own cache. Control streams
// are best-effort (a reliable reader would not match the best-effort writers; --hot-qos
// reliable writers match it too); history keep-all; no deadline (matches any writer's).
bt::QosProfile recorder_qos(const bt::TopicInfo& topic, bool reliable_control) {
  bt::QosProfile q = bt::qos_profile(topic.default_profile);
  if (topic.default_profile == "control")
    q.reliability = reliable_control ? bt::Reliability::kReliable : bt::Reliability::kBestEffort;
  q.history = bt::History::kKeepAll;
  q.deadline.reset();
  q.name = "recorder(" + topic.default_profile + ")";
  return q;
}

std::string describe(const bt::QosProfile& q) {
  return fmt::format(
      "profile={} reliability={} durability={} history={} deadline={}", q.name,
      q.reliability == bt::Reliability::kReliable ? "reliable" : "best_effort",
      q.durability == bt::Durability::kTransientLocal ? "transient_local" : "volatile",
      q.history == bt::History::kKeepAll ? "keep_all" : fmt::format("keep_last({})", q.depth),
      q.deadline ? fmt::format("{}ns", q.deadline->count()) : "infinite");
}

// The resolved controller tunings of a parameter file (what the controllers will run).
std::string tunings_of(const std::string& params_file) {
  const auto params = bolter::config::load_params(params_file);
  std::string out;
  for (int j = 1; j <= bolter::config::kJointCount; ++j) {
    const auto s = bs::joint_setup(params.joint(j));
    const auto& g = s.controller.gains;
    out += fmt::format(
        "joint {} {}: {} kp={:.17g} ki={:.17g} kd={:.17g} lambda={:.17g} mu={:.17g} "
        "tf={:.17g} ts={:.17g} gains={} shaper={}\n",
        j, s.name, bolter::controller::type_name(g.type), g.kp, g.ki, g.kd, g.lambda, g.mu,
        g.derivative_filter_s, s.ts_s, s.gains_source, s.shaper_source);
  }
  return out;
}

// A path as a recording stores it: relative to the working directory when the file is inside it
// (the launcher and tests/recorder/regenerate-golden.sh run from the repository root, so that is
// the repository-relative path), else its file name. A recording holds the files' contents; the
// stored names only identify them, and must not carry the recording machine's directories.
std::string stored_path(const std::string& path) {
  const fs::path abs = fs::absolute(path).lexically_normal();
  const fs::path rel = abs.lexically_relative(fs::current_path());
  if (!rel.empty() && *rel.begin() != "..") return rel.string();
  return abs.filename().string();
}

// The command line with every absolute path (an argument, or the value of --opt=VALUE) stored
// as stored_path() does.
std::string stored_command_line(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    const auto eq = a.rfind("--", 0) == 0 ? a.find('=') : std::string::npos;
    if (!a.empty() && a.front() == '/')
      a = stored_path(a);
    else if (eq != std::string::npos && eq + 1 < a.size() && a[eq + 1] == '/')
      a = a.substr(0, eq + 1) + stored_path(a.substr(eq + 1));
    out += (i ? " " : "") + a;
  }
  return out;
}

// DIR/run-<UTC>.bag, a name no earlier start of this recorder used: a recorder that systemd
// restarts, or a service started again after a reboot, begins a new file beside the old ones
// instead of refusing to start or replacing a recording. Milliseconds, then -2, -3, ...
fs::path new_recording_in(const fs::path& dir, const std::string& extension) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw br::BagError("--out-dir " + dir.string() + ": cannot create it: " + ec.message());
  const std::string base =
      fmt::format("run-{}", bolter::app::utc_stamp(std::chrono::system_clock::now(),
                                                   bolter::app::StampResolution::kMilliseconds));
  fs::path file = dir / (base + extension);
  for (int n = 2; fs::exists(file); ++n) file = dir / fmt::format("{}-{}{}", base, n, extension);
  return file;
}

std::string hostname() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

int run(int argc, char** argv) {
  CLI::App app{"bolter-recorder: records DDS topics into one crash-safe SQLite file"};
  bolter::log::Program log_program{"bolter-recorder"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  popts.name = "recorder";
  bt::add_transport_options(app, popts);
  std::string out_file, out_dir;
  std::vector<std::string> topics_opt, exclude, expect, params_files, meta, arms;
  std::string deployment_file, commit_log;
  // READY waits 500 ms past the matches by default: a writer may learn of our reader later than
  // we of it, also within one vendor (seen under ASan: a replay's first valve command missed).
  int commit_ms = 50, ready_delay_ms = 500, drain_ms = 300;
  double duration_s = 0;
  bool overwrite = false, progress = false, reliable_control = false;
  std::string format;
  auto* out_opt = app.add_option("--out,-o", out_file, "The recording to create");
  auto* dir_opt = app.add_option("--out-dir", out_dir,
                                 "Directory for a new recording run-<UTC>.bag on every start (a "
                                 "restarted recorder never replaces an earlier one)");
  app.add_option("--format", format,
                 "bag (SQLite, the default) or mcap (default: mcap when --out ends in .mcap)")
      ->check(CLI::IsMember({"bag", "mcap"}));
  out_opt->excludes(dir_opt);
  dir_opt->excludes(out_opt);
  app.add_option("--topics", topics_opt,
                 "Topics to record (default: every catalogue topic; per-joint topics such as "
                 "bolter/joint_state/3 and view topics such as bolter/joint_state/view may be "
                 "named too)")
      ->delimiter(',');
  bt::add_arms_option(app, arms,
                      "The machine's booms, e.g. left,right: every per-arm topic is recorded once "
                      "per arm (bolter/ARM/...), with the machine's topics (default: this "
                      "process's --arm, or a one-boom machine's plain names)");
  app.add_option("--exclude", exclude, "Topics not to record")->delimiter(',');
  app.add_option("--expect", expect,
                 "TOPIC=N: print READY only once N writers of TOPIC are matched (repeatable)");
  app.add_option("--ready-delay-ms", ready_delay_ms,
                 "Wait this long after the matches before READY (cross-vendor discovery: the "
                 "writer's side may accept the match ~1 s after ours)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--commit-ms", commit_ms, "Commit period, ms (1..100; a crash loses at most this)")
      ->check(CLI::Range(1, 100));
  app.add_option("--drain-ms", drain_ms,
                 "After SIGTERM/SIGINT keep recording this long (samples still in flight)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration_s, "Stop after this many seconds (0 = until a signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--deployment", deployment_file, "Deployment file to store in the recording")
      ->check(CLI::ExistingFile);
  app.add_option("--params", params_files,
                 "Parameter file(s) to store; the first one's resolved tunings are stored too")
      ->check(CLI::ExistingFile);
  std::string geometry_file;
  app.add_option("--geometry", geometry_file,
                 "The boom geometry file to store (bolter-bag check replays with it)")
      ->check(CLI::ExistingFile);
  app.add_option("--meta", meta, "KEY=VALUE run metadata to store (repeatable)");
  app.add_option("--commit-log", commit_log,
                 "Append 'committed <samples>' after every commit to this file (tests)");
  app.add_option("--name", popts.name,
                 "This recorder's name: its heartbeat's service and its participant (two "
                 "recorders in one system tell apart in the console's status)");
  app.add_flag("--overwrite", overwrite, "Replace an existing file");
  app.add_flag("--reliable-control", reliable_control,
               "Read the control streams reliably (matches only reliable writers, e.g. "
               "--hot-qos reliable; then a slow recorder slows the writers instead of losing)");
  // The recorder's readers match every writer a profile may choose (recorder_qos); it
  // announces the profile it was given like every process, and its recording keeps every
  // process's announcement (bolter/transport_profile).
  bs::ProfileOptions profile_opts(app, {});
  app.add_flag("--progress", progress, "Print the recorded count every second (stderr)");
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  const bs::TransportProfile profile = profile_opts.resolve();
  if (out_file.empty() == out_dir.empty())
    throw br::BagError("where to record: give --out FILE or --out-dir DIR");

  bt::ShutdownSignal shutdown;
  popts.extra_topics = bs::service_topics();  // a view topic is recorded when named in --topics
  std::map<std::string, int> expected;
  for (const auto& e : expect) {
    const auto eq = e.find('=');
    if (eq == std::string::npos)
      throw br::BagError("--expect '" + e + "': expected TOPIC=N (e.g. bolter/joint_state=1)");
    const std::string count = e.substr(eq + 1);
    int n = -1;
    const auto [end, err] = std::from_chars(count.data(), count.data() + count.size(), n);
    if (err != std::errc{} || end != count.data() + count.size() || n < 0)
      throw br::BagError("--expect '" + e + "': N must be a whole number >= 0, not '" + count +
                         "'");
    expected[e.substr(0, eq)] = n;
  }
  std::vector<std::pair<std::string, std::string>> metadata;
  for (const auto& m : meta) {
    const auto eq = m.find('=');
    if (eq == std::string::npos) throw br::BagError("--meta '" + m + "': expected KEY=VALUE");
    metadata.emplace_back(m.substr(0, eq), m.substr(eq + 1));
  }

  // On Cyclone, a 4 MiB socket receive buffer on top of whatever network configuration the
  // process was given (the default, about 10 ms of the full system's best-effort traffic, lost
  // samples when the recorder was starved of CPU: README.md). Cyclone reads CYCLONEDDS_URI as a
  // comma-separated list of files and inline fragments, later ones overriding earlier ones, so
  // no second configuration file has to be shipped. An explicit --dds-config is used as it is.
  if (popts.config_file.empty() &&
      popts.vendor.value_or(bt::default_vendor()) == bt::Vendor::kCyclone) {
    const char* uri = std::getenv("CYCLONEDDS_URI");
    const std::string buffer =
        "<CycloneDDS><Domain id=\"any\"><Internal><SocketReceiveBufferSize min=\"4MiB\"/>"
        "</Internal></Domain></CycloneDDS>";
    const std::string merged = uri && *uri ? std::string(uri) + "," + buffer : buffer;
    ::setenv("CYCLONEDDS_URI", merged.c_str(), 1);
  }
  auto participant = bt::Participant::create(popts);
  const bs::ProfileAnnouncer announcer(participant, popts.name, profile);
  std::vector<bt::TopicInfo> chosen;
  if (const auto error = bt::arms_error(arms, popts.arm)) throw br::BagError(*error);
  // Under the names they have on the wire: an arm's copies of the per-arm topics.
  const auto add = [&](const std::string& name) {
    if (arms.empty()) return chosen.push_back(participant.topic_info(name));
    const bt::TopicInfo plain = participant.topic_info(name);
    if (!plain.per_arm || name != plain.name) return chosen.push_back(plain);
    for (const auto& arm : arms)
      chosen.push_back(participant.topic_info(bt::arm_topic(arm, plain)));
  };
  if (topics_opt.empty()) {
    for (const auto& t : bt::topics()) add(t.name);
  } else {
    for (const auto& name : topics_opt) add(name);
  }
  std::erase_if(chosen, [&](const bt::TopicInfo& t) {
    return std::find(exclude.begin(), exclude.end(), t.name) != exclude.end();
  });
  for (const auto& e : expected) {
    const std::string& topic = e.first;  // a plain reference: lambdas cannot capture bindings
    if (std::none_of(chosen.begin(), chosen.end(), [&](const auto& t) { return t.name == topic; }))
      throw br::BagError("--expect names '" + topic + "', which is not recorded");
  }

  // The file and its metadata first: a recording that fails later still says what it was.
  if (format.empty()) format = fs::path(out_file).extension() == ".mcap" ? "mcap" : "bag";
  if (!out_dir.empty()) out_file = new_recording_in(out_dir, "." + format).string();
  std::unique_ptr<br::SampleStore> store;
  if (format == "mcap")
    store = std::make_unique<br::McapStore>(out_file, overwrite);
  else
    store = std::make_unique<br::BagWriter>(out_file, overwrite);
  br::SampleStore& bag = *store;
  bag.set_metadata("software_version", std::string(bolter::msgs::software_version()));
  bag.set_metadata("recorder_vendor", std::string(bt::to_string(participant.vendor())));
  bag.set_metadata("dds_domain", std::to_string(participant.domain()));
  bag.set_metadata("host", hostname());
  bag.set_metadata("started_ns", std::to_string(bs::realtime_ns()));
  bag.set_metadata("command_line", stored_command_line(argc, argv));
  for (const auto& [k, v] : metadata) bag.set_metadata(k, v);
  if (!deployment_file.empty()) {
    bag.add_file("deployment", stored_path(deployment_file), slurp(deployment_file));
    bag.set_metadata("deployment", stored_path(deployment_file));
  }
  for (const auto& p : params_files) bag.add_file("params", stored_path(p), slurp(p));
  if (!geometry_file.empty())
    bag.add_file("geometry", stored_path(geometry_file), slurp(geometry_file));
  if (!profile_opts.file().empty()) {
    bag.add_file("transport_profile", stored_path(profile_opts.file()), slurp(profile_opts.file()));
    bag.set_metadata("transport_profile", profile.name);
  }
  if (!params_files.empty()) {
    try {
      bag.set_metadata("tunings", tunings_of(params_files.front()));
    } catch (const std::exception& e) {
      bag.set_metadata("tunings", std::string("unavailable: ") + e.what());
    }
  }

  std::ofstream commit_out;
  if (!commit_log.empty()) commit_out.open(commit_log, std::ios::app);
  br::RecordingSink sink(bag, {std::chrono::milliseconds(commit_ms)}, [&](const br::SinkStats& s) {
    if (commit_out) commit_out << "committed " << s.committed << std::endl;
  });
  std::vector<bt::RawReader> readers;
  std::vector<int> slots;
  for (const auto& t : chosen) {
    const auto qos = recorder_qos(t, reliable_control);
    slots.push_back(sink.add_topic(t.name, t.type_name, describe(qos)));
    readers.push_back(participant.create_raw_reader(t.name, {.qos = qos}));
  }
  sink.start();

  // Batches of samples per middleware call, pushed without an intermediate copy.
  auto drain = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < readers.size(); ++i)
      n += readers[i].take_each([&](std::span<const std::byte> cdr, const bt::RawSampleInfo& info) {
        sink.push(slots[i], info.writer_guid, info.source_timestamp_ns, bs::realtime_ns(), cdr);
      });
    return n;
  };

  // Health for the console and the launcher (bolter/heartbeat): WARN until the expected writers
  // are matched, then OK with what is recorded so far.
  bs::Heartbeat heartbeat(participant, popts.name, kHeartbeatPeriod.count());
  auto next_beat = std::chrono::steady_clock::now();

  // READY once the expected writers are matched (recording all the while).
  const auto t_start = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> matched_at;
  bool ready = false;
  auto next_progress = t_start + kProgressPeriod;
  std::uint64_t last_count = 0;
  while (!shutdown.requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (!ready) {
      if (!matched_at) {
        bool all = true;
        for (std::size_t i = 0; i < chosen.size(); ++i)
          if (auto it = expected.find(chosen[i].name);
              it != expected.end() && readers[i].status().matched < it->second)
            all = false;
        if (all) matched_at = now;
      }
      if (matched_at && now - *matched_at >= std::chrono::milliseconds(ready_delay_ms)) {
        ready = true;
        std::cout << fmt::format("READY recorder topics={} file={}", chosen.size(), out_file)
                  << std::endl;
        bolter::app::notify_ready();
      }
    }
    bolter::app::watchdog().kick();
    if (now >= next_beat) {
      const auto st = sink.stats();
      heartbeat.beat(ready ? bolter::msg::HEALTH_OK : bolter::msg::HEALTH_WARN,
                     fmt::format("{}{} samples, {} committed",
                                 ready ? "" : "waiting for writers: ", st.pushed, st.committed));
      next_beat +=
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(kHeartbeatPeriod);
    }
    if (duration_s > 0 && now - t_start >= std::chrono::duration<double>(duration_s)) break;
    if (const auto failure = sink.failure()) {
      // A full disk (or another storage error): what was committed stays in the file as after
      // a crash; the recorder says so, tells the system, and exits without writing more.
      const auto st = sink.stats();
      heartbeat.beat(bolter::msg::HEALTH_ERROR, "recording stopped: " + *failure);
      spdlog::error(
          "recording stopped: {}; {} keeps the {} samples committed before it (of {} received)",
          *failure, out_file, st.committed, st.pushed);
      try {
        sink.stop();
      } catch (const std::exception&) {  // the failure just reported
      }
      return 1;
    }
    if (progress && now >= next_progress) {
      const auto s = sink.stats();
      std::cerr << fmt::format("recorder: {} samples ({} /s), {} committed\n", s.pushed,
                               s.pushed - last_count, s.committed);
      last_count = s.pushed;
      next_progress += kProgressPeriod;
    }
    if (drain() == 0) shutdown.wait_for(kIdlePoll);
  }
  // Samples still in flight from writers that are stopping too.
  const auto drain_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(drain_ms);
  while (std::chrono::steady_clock::now() < drain_until)
    if (drain() == 0) std::this_thread::sleep_for(kIdlePoll);
  drain();
  sink.stop();
  bag.set_metadata("ended_ns", std::to_string(bs::realtime_ns()));
  bag.finish();
  const auto s = sink.stats();
  std::string per_topic;
  for (std::size_t i = 0; i < chosen.size(); ++i)
    per_topic += fmt::format(" {}={}", chosen[i].name, s.per_topic[static_cast<size_t>(slots[i])]);
  std::cout << fmt::format("SUMMARY recorder samples={} batches={} file={}{}", s.committed,
                           s.batches, out_file, per_topic)
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
