// bolter-bag: look into, export, play back and replay-check recordings of bolter-recorder.
//
//   bolter-bag info RECORDING
//   bolter-bag export RECORDING --topic T [--fields a,b] [--key 3] [--out F.csv] [--plot F.png]
//   bolter-bag export RECORDING --format mcap --out F.mcap [--compression zstd|none]
//   bolter-bag play RECORDING [--rate F] [--start S] [--end S] [--topics a,b] [--loop] [--reliable]
//   bolter-bag check RECORDING [--tolerance X] [--params F] [--deployment F] [--work-dir D]
//
// Exit status: 0 ok / equal; 1 check diverged; 2 bad input (unreadable, foreign, truncated file;
// bad option); 3 the replay run failed. See tools/bag/README.md.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <bolter/log/log.hpp>

#include <bolter/app/paths.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/export_mcap.hpp"
#include "bolter/bag/replay_policy.hpp"
#include "bolter/config/params.hpp"
#include "bolter/recorder/bag_stats.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bb = bolter::bag;
namespace br = bolter::recorder;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

constexpr int kExitDiverged = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitReplayFailed = 3;
constexpr auto kResendPeriod = 100ms;  // one-component replay: re-send an unanswered tick

// Progress on stderr: rewritten in place on a terminal, one line per step otherwise.
bb::Progress progress_printer(const std::string& what, bool enabled) {
  if (!enabled) return {};
  const bool tty = ::isatty(2) != 0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [what, tty, last](std::uint64_t done, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    const bool end = total != 0 && done >= total;
    if (!end && now - *last < (tty ? 200ms : 1s)) return;
    *last = now;
    const std::string line =
        total ? fmt::format("{}: {}/{} ({:.0f} %)", what, done, total,
                            100.0 * static_cast<double>(done) / static_cast<double>(total))
              : fmt::format("{}: {}", what, done);
    std::cerr << (tty ? "\r" : "") << line << (tty && !end ? "" : "\n") << std::flush;
  };
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw br::BagError(p.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------- play (DDS)
struct PlayOptions {
  double rate = 1.0;
  double start_s = 0.0;
  double end_s = 0.0;  // 0 = to the end
  std::vector<std::string> topics;
  bool loop = false;
  bool reliable = false;  // every topic reliable, keep-all: a reliable reader misses nothing
  int wait_ms = 1500;
  bool progress = true;
};

int play(const br::BagReader& bag, bt::ParticipantOptions popts, const PlayOptions& o,
         const bt::ShutdownSignal& shutdown) {
  popts.extra_topics = bs::per_joint_topics();
  auto participant = bt::Participant::create(popts);
  std::map<std::int64_t, bt::RawWriter> writers;
  std::map<std::int64_t, const br::Codec*> codecs;  // only well-formed samples are published
  std::vector<std::int64_t> ids;
  for (const auto& t : bag.topics()) {
    if (!o.topics.empty() && std::find(o.topics.begin(), o.topics.end(), t.name) == o.topics.end())
      continue;
    // The recorded processes' transport profiles describe processes that are gone: played to a
    // live system they would be compared as if they were its peers. Only when asked for.
    if (o.topics.empty() && t.name == "bolter/transport_profile") continue;
    const auto* info = bt::find_topic(t.name);
    if (!info) {
      bool per_joint = false;
      for (const auto& pj : bs::per_joint_topics()) per_joint = per_joint || pj.name == t.name;
      if (!per_joint) {
        std::cerr << "bolter-bag play: skipping '" << bb::printable(t.name, 256)
                  << "' (not a topic of this build)\n";
        continue;
      }
    }
    if (participant.topic_info(t.name).type_name != t.type_name) {
      std::cerr << "bolter-bag play: skipping '" << bb::printable(t.name, 256) << "': recorded as "
                << bb::printable(t.type_name, 256) << ", this build's topic carries "
                << participant.topic_info(t.name).type_name << "\n";
      continue;
    }
    // The topic's profile without the deadline: a paused or slowed replay is not a fault.
    auto qos = bt::qos_profile(participant.topic_info(t.name).default_profile).with_deadline({});
    if (o.reliable) {  // still matches best-effort readers
      qos.reliability = bt::Reliability::kReliable;
      qos.history = bt::History::kKeepAll;
    }
    writers.emplace(t.id, participant.create_raw_writer(t.name, {.qos = qos}));
    codecs[t.id] = br::find_codec(t.type_name);
    ids.push_back(t.id);
  }
  for (const auto& name : o.topics)
    if (!bag.find_topic(name))
      throw br::BagError("--topics: '" + name + "' is not in the recording");
  if (writers.empty()) throw br::BagError("nothing to play (no known topic selected)");
  std::this_thread::sleep_for(std::chrono::milliseconds(o.wait_ms));  // discovery
  std::cout << fmt::format("READY bolter-bag play {} topics", writers.size()) << std::endl;

  std::int64_t t0 = 0;
  bag.for_each_sample({}, [&](const br::SampleView& v) {
    t0 = v.receive_ns;
    return false;
  });
  br::SampleFilter filter;
  filter.topic_ids = ids;
  filter.receive_from_ns = t0 + static_cast<std::int64_t>(o.start_s * 1e9);
  if (o.end_s > 0) filter.receive_to_ns = t0 + static_cast<std::int64_t>(o.end_s * 1e9);
  std::uint64_t total = 0;
  bag.for_each_sample(filter, [&](const br::SampleView&) {
    ++total;
    return true;
  });
  const auto show = progress_printer("played", o.progress);
  std::uint64_t played = 0, skipped = 0;
  do {
    std::optional<std::int64_t> first;
    timespec wall0{};
    ::clock_gettime(CLOCK_MONOTONIC, &wall0);
    const auto wall0_ns = static_cast<std::int64_t>(wall0.tv_sec) * 1000000000 + wall0.tv_nsec;
    std::uint64_t n = 0;
    bag.for_each_sample(filter, [&](const br::SampleView& v) {
      if (shutdown.requested()) return false;
      if (!first) first = v.receive_ns;
      // The recorded spacing, scaled by 1 / rate, on the monotonic clock.
      const auto due =
          wall0_ns + static_cast<std::int64_t>(static_cast<double>(v.receive_ns - *first) / o.rate);
      const timespec ts{static_cast<time_t>(due / 1000000000), static_cast<long>(due % 1000000000)};
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      const auto* codec = codecs.at(v.topic_id);
      if (!codec || !codec->valid(v.data)) {
        ++skipped;
        return true;
      }
      writers.at(v.topic_id).write(v.data);
      ++played;
      if (show) show(++n, total);
      return true;
    });
  } while (o.loop && !shutdown.requested());
  for (auto& [id, w] : writers)
    if (w.qos().reliability == bt::Reliability::kReliable) w.wait_for_acks(2s);
  if (skipped > 0)
    std::cerr << fmt::format(
        "bolter-bag play: skipped {} malformed sample(s) (not well-formed CDR of their type)\n",
        skipped);
  std::cout << fmt::format("SUMMARY bolter-bag play samples={}", played) << std::endl;
  return 0;
}

// ---------------------------------------------------------------- check
struct CheckOptions {
  double tolerance = 0.0;
  std::string params, deployment, work_dir, launcher;
  bool keep = false;
  bool progress = true;
};

std::string default_launcher() {
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // A build tree (build/tools/bag -> build/tools/launcher), or an installed bin/.
    for (const auto& sibling : {self.parent_path().parent_path() / "launcher" / "bolter-launch",
                                self.parent_path() / "bolter-launch"})
      if (fs::exists(sibling)) return sibling.string();
  }
  return "bolter-launch";  // from PATH
}

int check(const br::BagReader& bag, const CheckOptions& o) {
  const fs::path work = o.work_dir.empty() ? fs::temp_directory_path() /
                                                 fmt::format("bolter-bag-check-{}", ::getpid())
                                           : fs::path(o.work_dir);
  // Everything taken from the recording is validated here, before anything is written or run.
  bb::CheckInputs in;
  in.work = fs::absolute(work);
  in.params = o.params;
  in.deployment = o.deployment;
  if (const auto cfg = bolter::app::self().recorder_dds_config; fs::exists(cfg))
    in.recorder_dds_config = cfg;
  const auto plan = bb::plan_check(bag, in);
  bb::CompareOptions copt;
  copt.tolerance = o.tolerance;
  fs::remove_all(work / "run");
  fs::create_directories(work / "run");
  if (o.params.empty()) std::ofstream(plan.params_file) << plan.params_text;
  if (!plan.profile_file.empty()) std::ofstream(plan.profile_file) << plan.profile_text;
  std::ofstream(work / "scenario.txt") << plan.replay.scenario;
  std::ofstream(work / "deployment.yaml") << plan.deployment;
  std::cerr << fmt::format("bolter-bag check: replaying {} goal(s) over {} ticks in {}\n",
                           plan.replay.goals, plan.replay.ticks, work.string());
  const auto launcher = o.launcher.empty() ? default_launcher() : o.launcher;
  const std::string cmd = fmt::format("{} {} --scenario {} --run-dir {} --quiet 2>&1", launcher,
                                      (work / "deployment.yaml").string(),
                                      (work / "scenario.txt").string(), (work / "run").string());
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw br::BagError("cannot start " + launcher);
  std::string log;
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    log += line;
    if (o.progress && std::string_view(line).find("READY") == std::string_view::npos)
      std::cerr << "  " << line;
  }
  const int rc = ::pclose(p);
  std::ofstream(work / "launch.log") << log;
  if (rc != 0) {
    std::cerr << fmt::format(
        "bolter-bag check: the replay run failed (launcher status {}); see {}\n", rc,
        (work / "launch.log").string());
    return kExitReplayFailed;
  }
  const br::BagReader replay(work / "replay.bag");
  const auto result = bb::compare(bag, replay, copt, progress_printer("comparing", o.progress));
  std::cout << bb::format_compare(result, copt);
  if (!o.keep && o.work_dir.empty()) fs::remove_all(work);
  return result.equal() ? 0 : kExitDiverged;
}

// ---------------------------------------------------------------- one component
// Feeds one joint controller process, in lockstep, the recorded inputs of its joint (the shaped
// reference and the joint state of every tick, tick 0 without a reference as in the system) and
// compares the valve command it answers for each tick with the recorded one.
struct ComponentOptions {
  int joint = 0;
  double tolerance = 0.0;
  std::string params, controller, work_dir;
  int tick_timeout_ms = 2000;
  bool progress = true;
};

std::string default_controller() {
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto p = self.parent_path().parent_path().parent_path() / "services" /
                   "joint_controller" / "bolter-joint-controller";
    if (fs::exists(p)) return p.string();
  }
  return "bolter-joint-controller";
}

// The first recorded sample of each tick of one joint on a keyed topic.
template <class T>
std::map<std::uint64_t, T> per_tick(const br::BagReader& bag, const std::string& topic, int joint) {
  std::map<std::uint64_t, T> out;
  const auto* t = bag.find_topic(topic);
  if (!t)
    throw br::BagError(bag.file().string() + ": no " + topic +
                       " recorded (a one-component replay of a controller needs its inputs)");
  br::SampleFilter f;
  f.topic_ids = {t->id};
  bag.for_each_sample(f, [&](const br::SampleView& v) {
    T s;
    if (!br::decode(v.data, s)) throw br::BagError(bag.file().string() + ": malformed " + topic);
    if (s.joint() == joint) out.try_emplace(s.header().tick(), s);
    return true;
  });
  return out;
}

int check_component(const br::BagReader& bag, const ComponentOptions& o) {
  const auto meta = bag.metadata();
  if (!meta.count("mode") || meta.at("mode") != "lockstep")
    throw br::BagError(bag.file().string() + ": a one-component replay needs a lockstep recording");
  const auto states = per_tick<bolter::msg::JointState>(bag, "bolter/joint_state", o.joint);
  const auto refs = per_tick<bolter::msg::ShapedReference>(bag, "bolter/reference", o.joint);
  if (states.empty())
    throw br::BagError(fmt::format("no joint state of joint {} recorded", o.joint));
  const auto changes = bb::recorded_changes(bag, o.joint);
  const fs::path work = o.work_dir.empty() ? fs::temp_directory_path() /
                                                 fmt::format("bolter-bag-component-{}", ::getpid())
                                           : fs::path(o.work_dir);
  const std::string recorded_params =
      o.params.empty() ? bb::checked_recorded_params(bag) : std::string();
  fs::create_directories(work);
  struct RemoveTemporary {  // on every way out; a given --work-dir is kept
    fs::path dir;
    ~RemoveTemporary() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } cleanup{o.work_dir.empty() ? work : fs::path()};
  fs::path params = o.params;
  if (params.empty()) {
    params = work / "params.yaml";
    std::ofstream(params) << recorded_params;
  }
  // The controller under test, reliable on both sides so that no input or output is lost.
  const std::string controller = o.controller.empty() ? default_controller() : o.controller;
  const auto log = work / "controller.log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const std::string j = std::to_string(o.joint), p = params.string();
    ::execl(controller.c_str(), controller.c_str(), "--joint", j.c_str(), "--mode", "lockstep",
            "--params", p.c_str(), "--hot-qos", "reliable", "--command-qos", "reliable", nullptr);
    ::_exit(127);
  }
  struct Reap {
    pid_t pid;
    ~Reap() {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  } reap{pid};
  bt::ParticipantOptions popts;
  popts.name = "bolter-bag-component";
  popts.extra_topics = bs::per_joint_topics();
  auto participant = bt::Participant::create(popts);
  const auto qos = bs::hot_path_qos("reliable");
  auto state_writer = participant.create_writer<bolter::msg::JointState>(
      bs::joint_topic("bolter/joint_state", o.joint), {.qos = qos});
  auto ref_writer = participant.create_writer<bolter::msg::ShapedReference>(
      bs::joint_topic("bolter/reference", o.joint), {.qos = qos});
  std::mutex m;
  std::condition_variable cv;
  std::map<std::uint64_t, bolter::msg::ValveCommand> answers;
  auto command_reader = participant.create_reader<bolter::msg::ValveCommand>(
      "bolter/valve_command", bt::ReaderOptions<bolter::msg::ValveCommand>{
                                  .qos = qos, .on_sample = [&](const bolter::msg::ValveCommand& c) {
                                    if (c.joint() != o.joint) return;
                                    std::lock_guard lock(m);
                                    answers.try_emplace(c.state_tick(), c);
                                    cv.notify_all();
                                  }});
  // Parameter changes: the recorded requests, and the replayed controller's answers.
  auto change_writer =
      participant.create_writer<bolter::msg::ParameterChange>("bolter/parameter_change");
  std::map<std::uint64_t, bolter::msg::ControllerStatus> change_answers;  // by change_id
  auto status_reader = participant.create_reader<bolter::msg::ControllerStatus>(
      "bolter/controller_status", bt::ReaderOptions<bolter::msg::ControllerStatus>{
                                      .on_sample = [&](const bolter::msg::ControllerStatus& s) {
                                        if (s.joint() != o.joint || s.change_id() == 0) return;
                                        std::lock_guard lock(m);
                                        change_answers[s.change_id()] = s;
                                        cv.notify_all();
                                      }});
  const auto ready_until = std::chrono::steady_clock::now() + 20s;
  while (slurp(log).find("READY") == std::string::npos) {
    if (std::chrono::steady_clock::now() > ready_until || ::waitpid(pid, nullptr, WNOHANG) == pid)
      throw br::BagError("the controller did not get ready: " + slurp(log));
    std::this_thread::sleep_for(10ms);
  }
  // Our side of the matches too: a volatile sample written before its reader is matched is lost.
  if (!state_writer.wait_for_matched(1, 10s) || !ref_writer.wait_for_matched(1, 10s) ||
      !command_reader.wait_for_matched(1, 10s) ||
      (!changes.empty() &&
       (!change_writer.wait_for_matched(1, 10s) || !status_reader.wait_for_matched(1, 10s))))
    throw br::BagError("the controller's endpoints did not match: " + slurp(log));
  const auto show = progress_printer("replayed ticks", o.progress);
  br::BagWriter out(work / "component.bag", true);
  out.set_metadata("mode", "lockstep");
  const auto topic = out.add_topic("bolter/valve_command", "bolter::msg::ValveCommand", "", "");
  out.begin();
  const auto writer = out.add_writer(topic, "component");
  std::vector<std::vector<std::byte>> keep;
  std::uint64_t n = 0;
  for (const auto& [tick, state] : states) {
    if (const auto c = changes.find(tick); c != changes.end()) {
      // Fed before the inputs of the tick it took effect at; the controller stages it (its
      // CHANGE_PENDING answer) and adopts it at that tick boundary.
      change_writer.write(c->second);
      const auto id = c->second.request_id();
      std::unique_lock lock(m);
      if (!cv.wait_for(lock, std::chrono::milliseconds(o.tick_timeout_ms),
                       [&] { return change_answers.count(id) > 0; }))
        throw br::BagError(
            fmt::format("the controller did not answer parameter change {} within "
                        "{} ms",
                        id, o.tick_timeout_ms));
      if (change_answers.at(id).change_result() == bolter::msg::CHANGE_REFUSED) {
        std::cout << fmt::format(
            "DIVERGED: parameter change {} took effect at tick {} in the recording; the replayed "
            "controller refused it: {}\n",
            id, tick, change_answers.at(id).change_reason().to_string());
        return kExitDiverged;
      }
    }
    // Re-sent like the plant emulator does (a controller answers a repeated state with the same
    // command, without a second update).
    const auto give_up =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(o.tick_timeout_ms);
    std::unique_lock lock(m);
    for (;;) {
      lock.unlock();
      if (const auto r = refs.find(tick); r != refs.end()) ref_writer.write(r->second);
      state_writer.write(state);
      lock.lock();
      if (cv.wait_for(lock, kResendPeriod, [&, t = tick] { return answers.count(t) > 0; })) break;
      if (std::chrono::steady_clock::now() > give_up)
        throw br::BagError(fmt::format("the controller did not answer tick {} within {} ms", tick,
                                       o.tick_timeout_ms));
    }
    const auto& c = answers.at(tick);
    keep.push_back(br::encode(c));
    out.add_sample({topic, writer, 0, 0, c.header().seq(), c.header().tick(), keep.back()});
    if (show) show(++n, states.size());
  }
  out.commit();
  out.finish();
  bb::CompareOptions copt;
  copt.topics = {"bolter/valve_command"};
  copt.key = std::to_string(o.joint);
  copt.tolerance = o.tolerance;
  const br::BagReader actual(work / "component.bag");
  const auto result = bb::compare(bag, actual, copt);
  std::cout << fmt::format(
                   "joint_controller.{} fed {} recorded ticks of its inputs and {} "
                   "parameter change(s)\n",
                   o.joint, states.size(), changes.size())
            << bb::format_compare(result, copt);
  return result.equal() ? 0 : kExitDiverged;
}

int run(int argc, char** argv) {
  CLI::App app{"bolter-bag: inspect, export, play and replay-check bolter recordings"};
  bolter::log::Program log_program{"bolter-bag"};
  bolter::log::add_options(app, log_program);
  app.require_subcommand(1);
  std::string file;
  bool no_progress = false;
  app.add_flag("--no-progress", no_progress, "No progress display on stderr");

  auto* info = app.add_subcommand("info", "Topics, types, counts, duration, rates, missed samples");
  info->add_option("recording", file, "The recording")->required();

  auto* exp = app.add_subcommand(
      "export", "CSV of one topic, every field flattened; --plot; or every topic as MCAP");
  exp->add_option("recording", file, "The recording")->required();
  std::string topic, out_csv, plot_png, key, format = "csv", compression = "zstd";
  std::vector<std::string> fields, plot_fields;
  exp->add_option("--format", format, "csv (one topic) or mcap (every topic, --out required)")
      ->check(CLI::IsMember({"csv", "mcap"}));
  exp->add_option("--compression", compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}));
  exp->add_option("--topic,-t", topic, "The topic (CSV)");
  exp->add_option("--fields", fields, "Only these flat fields (e.g. position,header.tick)")
      ->delimiter(',');
  exp->add_option("--key", key, "Only this instance (joint id, service name)");
  exp->add_option("--out,-o", out_csv, "CSV file (default: stdout)");
  exp->add_option("--plot", plot_png, "Also plot --plot-fields (or --fields) into this PNG");
  exp->add_option("--plot-fields", plot_fields, "Fields to plot")->delimiter(',');

  auto* pl = app.add_subcommand("play", "Republish with the recorded timing (either vendor)");
  pl->add_option("recording", file, "The recording")->required();
  bt::ParticipantOptions popts;
  popts.name = "bolter-bag-play";
  bt::add_transport_options(*pl, popts);
  PlayOptions po;
  pl->add_option("--rate", po.rate, "Speed factor (2 = twice as fast)")->check(CLI::PositiveNumber);
  pl->add_option("--start", po.start_s, "Start at this many seconds into the recording")
      ->check(CLI::NonNegativeNumber);
  pl->add_option("--end", po.end_s, "Stop at this many seconds into the recording (0 = end)")
      ->check(CLI::NonNegativeNumber);
  pl->add_option("--topics", po.topics, "Only these topics")->delimiter(',');
  pl->add_flag("--loop", po.loop, "Start over at the end (until Ctrl-C)");
  pl->add_flag("--reliable", po.reliable,
               "Publish every topic reliably with keep-all history (the control streams too), "
               "so that a reliable reader, e.g. bolter-recorder --reliable-control, gets every "
               "sample; best-effort readers still match");
  pl->add_option("--wait-ms", po.wait_ms, "Discovery time before the first sample")
      ->check(CLI::NonNegativeNumber);
  std::string play_netns;
  pl->add_option("--netns", play_netns,
                 "Play into this named network namespace, where a `bolter-launch --netns NAME` "
                 "system runs (default: the current one when isolated, else a private one)");

  auto* ck = app.add_subcommand(
      "check", "Replay the recorded goals into a fresh lockstep system and compare");
  ck->add_option("recording", file, "The recording (lockstep)")->required();
  CheckOptions co;
  ck->add_option("--tolerance", co.tolerance, "Largest accepted |difference| (0 = exact)")
      ->check(CLI::NonNegativeNumber);
  ck->add_option("--params", co.params, "Parameter file instead of the recorded one")
      ->check(CLI::ExistingFile);
  ck->add_option("--deployment", co.deployment, "Deployment instead of the recorded one")
      ->check(CLI::ExistingFile);
  ck->add_option("--work-dir", co.work_dir, "Keep the replay (deployment, scenario, bag) here");
  ck->add_option("--launcher", co.launcher, "bolter-launch binary");
  ck->add_flag("--keep", co.keep, "Keep the temporary work directory");
  auto* cc = app.add_subcommand(
      "check-component",
      "Feed one joint controller its recorded inputs in lockstep and compare its commands");
  cc->add_option("recording", file, "The recording (lockstep, with bolter/reference)")->required();
  ComponentOptions cco;
  cc->add_option("--joint", cco.joint, "The controller's joint")
      ->required()
      ->check(CLI::Range(1, 6));
  cc->add_option("--tolerance", cco.tolerance, "Largest accepted |difference| (0 = exact)")
      ->check(CLI::NonNegativeNumber);
  cc->add_option("--params", cco.params, "Parameter file instead of the recorded one")
      ->check(CLI::ExistingFile);
  cc->add_option("--controller", cco.controller, "bolter-joint-controller binary");
  cc->add_option("--work-dir", cco.work_dir, "Keep the controller log and its commands here");
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);

  const bool show = !no_progress;
  try {
    const br::BagReader bag(file);
    if (info->parsed()) {
      const auto stats = br::analyze(bag, progress_printer("reading", show));
      std::cout << bb::format_info(bag, stats);
      return 0;
    }
    if (exp->parsed() && format == "mcap") {
      if (out_csv.empty()) throw br::BagError("--format mcap needs --out FILE.mcap");
      if (!topic.empty() || !fields.empty() || !key.empty() || !plot_png.empty())
        throw br::BagError(
            "--format mcap exports every topic whole: drop --topic, --fields, "
            "--key and --plot");
      bb::McapExportOptions mo;
      mo.compression = compression == "none" ? bolter::mcap::Compression::kNone
                                             : bolter::mcap::Compression::kZstd;
      const auto n = bb::export_mcap(bag, out_csv, mo, progress_printer("exported", show));
      std::cerr << fmt::format("bolter-bag: {} messages -> {}\n", n, out_csv);
      return 0;
    }
    if (exp->parsed()) {
      if (topic.empty()) throw br::BagError("export needs --topic (or --format mcap)");
      bb::ExportOptions eo;
      eo.fields = fields;
      if (!key.empty()) eo.key = key;
      if (!plot_png.empty() && out_csv.empty())
        throw br::BagError("--plot needs --out (the CSV gnuplot reads)");
      std::uint64_t rows = 0;
      if (out_csv.empty()) {
        rows = bb::export_csv(bag, topic, std::cout, eo, progress_printer("exported", show));
      } else {
        std::ofstream out(out_csv);
        if (!out) throw br::BagError(out_csv + ": cannot write");
        rows = bb::export_csv(bag, topic, out, eo, progress_printer("exported", show));
        std::cerr << fmt::format("bolter-bag: {} rows of {} -> {}\n", rows, topic, out_csv);
      }
      if (!plot_png.empty()) {
        const auto pf = plot_fields.empty() ? fields : plot_fields;
        if (pf.empty()) throw br::BagError("--plot needs --plot-fields or --fields");
        if (!plot_fields.empty()) {  // the CSV must hold exactly the plotted fields
          eo.fields = plot_fields;
          std::ofstream out(out_csv);
          bb::export_csv(bag, topic, out, eo);
        }
        bb::plot_csv(out_csv, pf, plot_png, fmt::format("{}: {}", file, topic));
        std::cerr << "bolter-bag: plot -> " << plot_png << "\n";
      }
      return 0;
    }
    if (pl->parsed()) {
      // DDS traffic stays in a network namespace: the named one asked for, the isolated one
      // this runs in, or a fresh private one (then nobody else sees the samples: a dry run).
      const char* inside = std::getenv("BOLTER_ISOLATED_NETNS");
      const char* in_named = std::getenv("BOLTER_NETNS");
      const bool joined =
          play_netns.empty() ? inside && *inside : in_named && play_netns == in_named;
      if (!joined) {
        std::vector<std::string> args = {default_launcher(), "attach",
                                         play_netns.empty() ? "--private" : play_netns, "--",
                                         fs::read_symlink("/proc/self/exe").string()};
        for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
        if (play_netns.empty())
          std::cerr << "bolter-bag play: into a private network namespace of its own (nobody "
                       "else sees the samples; --netns NAME plays into a running system's)\n";
        std::vector<char*> cargs;
        for (auto& a : args) cargs.push_back(a.data());
        cargs.push_back(nullptr);
        ::execvp(cargs[0], cargs.data());
        throw br::BagError("cannot run " + args[0] + ": " + std::strerror(errno));
      }
      bt::ShutdownSignal shutdown;
      po.progress = show;
      if (po.end_s > 0 && po.end_s <= po.start_s) throw br::BagError("--end must be after --start");
      return play(bag, popts, po, shutdown);
    }
    if (cc->parsed()) {
      cco.progress = show;
      return check_component(bag, cco);
    }
    co.progress = show;
    return check(bag, co);
  } catch (const br::BagError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}
