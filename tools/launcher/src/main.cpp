// bolter-launch DEPLOYMENT.yaml [--scenario FILE] [--plot OUT.png] ...
//
// Starts every process of a deployment inside one private network namespace, waits until each
// printed READY, runs the scenario's timed goals, supervises, stops everything (SIGTERM, then
// SIGKILL after the timeout), and prints per-joint metrics from the plant emulator's recording.
// Exit status: 0 all well; 130 interrupted (Ctrl-C) and stopped cleanly; 1 the run failed (a
// process crashed or was killed, READY timed out, a goal was rejected unexpectedly or not answered,
// files left in /dev/shm); 2 bad usage or a malformed deployment/scenario/missing binary (nothing
// is started).
#include <arpa/inet.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/stat.h>
#include <unistd.h>
#include <bolter/log/log.hpp>

// CLI11 comes wrapped (GCC 12's false -Wnull-dereference in its string helpers).
#include <algorithm>
#include <atomic>
#include <bolter/app/paths.hpp>
#include <bolter/app/run_names.hpp>
#include <bolter/config/params.hpp>
#include <bolter/goals/goals.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bolter/launcher/deployment.hpp"
#include "bolter/launcher/host_config.hpp"
#include "bolter/launcher/metrics.hpp"
#include "bolter/launcher/netns.hpp"
#include "bolter/launcher/scenario.hpp"
#include "bolter/launcher/supervisor.hpp"

namespace fs = std::filesystem;
namespace bl = bolter::launcher;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal = sig; }

// say: the run's report on stdout ("bolter-launch: started ...", "... OK"), which scripts read;
// warn: what went wrong, through the log (stderr, time stamped, "bolter-launch: warning: ...").
void say(const std::string& s) { std::cout << "bolter-launch: " << s << std::endl; }
void warn(const std::string& s) { spdlog::warn("{}", s); }

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::set<std::string> shm_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) out.insert(e.path().filename());
  return out;
}

// What the launcher's own participant sees of the running system.
struct Observed {
  std::mutex m;
  std::condition_variable cv;
  std::optional<std::uint64_t> plant_tick;  // newest ArmState tick
  std::set<std::uint64_t> paused_at;        // RunState RUN_PAUSED ticks from the emulator
  std::map<std::uint64_t, msg::GoalStatus> goal_status;  // first decisive status per goal
};

struct Options {
  fs::path deployment;
  fs::path scenario;
  fs::path plot;
  fs::path run_dir;
  bool keep_run_dir = false;
  bool keep_going = false;  // a crash without a restart policy fails the run at its end
  std::vector<fs::path> bin_dirs;
  bool quiet = false;
  bool check_only = false;
  double duration_s = 0.0;
  double goal_timeout_s = 5.0;
  double stall_timeout_s = 15.0;  // above the emulator's 10 s wait for tick 0's commands
  std::string host;               // --host: start this host's share only
  fs::path pki;                   // --pki: the PKI directory of a secured deployment
  std::string netns;              // --netns: a named namespace that other tools can join
  bool no_netns = false;          // --no-netns: the host's network, loopback DDS files forced
  fs::path runs_dir = "runs";     // --runs-dir: where recordings go (one directory per run)
  bool no_record = false;         // --no-record: the deployment's recorder is not started
  fs::path record_dir;            // this run's recording directory ({record_dir}); empty: none
};

// The emulator publishes ArmState every this many ticks (its --arm-state-every default) and
// never the end tick itself: a host without the plant sees at most this close to the end.
constexpr std::uint64_t kArmStateEvery = 10;
// After that, a host without the plant ends when the plant has left (its ArmState writer
// unmatched), or after this long.
constexpr double kRemoteEndGraceS = 5.0;

// True when `address` is assigned to the interface `ifname` of this machine (network namespace).
bool address_on_interface(const std::string& address, const std::string& ifname) {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return false;
  bool found = false;
  for (auto* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET || ifname != a->ifa_name) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) && address == text) found = true;
  }
  ::freeifaddrs(list);
  return found;
}

msg::OperatorGoal make_goal(const bl::ScenarioStep& st, std::uint64_t id, std::uint64_t tick,
                            double ts, const std::string& source) {
  msg::OperatorGoal g = bolter::goals::to_message(st.goal);
  g.header().seq(id);
  g.header().tick(tick);
  g.header().stamp_ns(
      static_cast<std::int64_t>(std::llround(static_cast<double>(tick) * ts * 1e9)));
  g.goal_id(id);
  g.source(source.substr(0, 64));
  return g;
}

class Launch {
 public:
  Launch(Options opt, bl::Deployment dep, std::optional<bl::Scenario> sc, double ts, bool has_plant)
      : opt_(std::move(opt)),
        dep_(std::move(dep)),
        scenario_(std::move(sc)),
        ts_(ts),
        has_plant_(has_plant) {}

  int run();

 private:
  bool start_processes();
  bool wait_ready();
  bool run_scenario();
  void wait_until_end();
  void pump(std::chrono::milliseconds timeout);
  bool interrupted() const { return g_signal != 0; }
  // True (and reported) when the plant's tick has not advanced for stall_timeout_s.
  bool stalled() {
    std::optional<std::uint64_t> t;
    {
      std::lock_guard lk(seen_.m);
      t = seen_.plant_tick;
    }
    if (!has_plant_) return false;
    if (t != stall_tick_) {
      stall_tick_ = t;
      stall_since_ = Clock::now();
      return false;
    }
    if (seconds_since(stall_since_) < opt_.stall_timeout_s) return false;
    warn(fmt::format("the loop made no progress for {:.1f} s (plant tick {}): giving up",
                     opt_.stall_timeout_s, t ? std::to_string(*t) : "none"));
    failed_ = true;
    return true;
  }
  std::uint64_t to_tick(double t) const {
    return static_cast<std::uint64_t>(std::llround(t / ts_));
  }
  // A goal's tick: the planner needs the plant's first state (tick 0) before it can plan, so a
  // goal at t = 0 takes effect from tick 1 (its setpoint 1 is the hold of the initial position).
  std::uint64_t goal_tick(const bl::ScenarioStep& st) const {
    return std::max<std::uint64_t>(1, to_tick(st.time_s));
  }
  bool publish_goal_and_wait(const bl::ScenarioStep& st, std::uint64_t tick);
  void report_metrics();
  void report_recording();
  std::string live_hint() const;
  bool write_dds_files();
  // The launcher that publishes goals and run events: the only one, or the console host's.
  bool drives() const { return !host_ || host_->console; }
  // A host without the plant: has the remote plant reached the end (and left)?
  bool remote_plant_ended();

  Options opt_;
  bl::Deployment dep_;
  std::optional<bl::Scenario> scenario_;
  double ts_;
  bool has_plant_;  // the deployment runs a plant emulator (on this host or another)
  std::optional<bl::Host> host_;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> dds_env_;
  std::optional<Clock::time_point> near_end_since_;
  std::unique_ptr<bl::Supervisor> sup_;
  Clock::time_point launched_;
  bool failed_ = false;
  bool plant_finished_ = false;
  size_t plant_index_ = SIZE_MAX;
  std::uint64_t end_tick_ = 0;
  std::vector<std::uint64_t> breakpoints_;
  std::optional<double> cpu_at_tick0_;  // CPU of all processes when tick 0 was released
  std::uint64_t next_goal_id_ = 1;
  std::uint64_t next_event_seq_ = 1;
  std::uint64_t next_run_command_seq_ = 1;
  std::set<size_t> stop_exit_reported_;
  std::vector<std::string> crashes_restarted_;  // processes that crashed and were restarted
  std::vector<std::string>
      crashes_kept_going_;  // crashed, not restarted, run went on (--keep-going)
  std::optional<std::uint64_t> stall_tick_;
  Clock::time_point stall_since_ = Clock::now();

  std::optional<bt::Participant> participant_;
  bt::Writer<msg::OperatorGoal> goal_writer_;
  bt::Writer<msg::RunEvent> event_writer_;
  bt::Writer<msg::RunCommand> run_command_writer_;
  bt::Reader<msg::GoalStatus> status_reader_;
  bt::Reader<msg::RunState> run_state_reader_;
  bt::Reader<msg::ArmState> arm_reader_;
  Observed seen_;
};

void Launch::pump(std::chrono::milliseconds timeout) {
  for (const auto& ev : sup_->poll(timeout)) {
    const auto& name = sup_->name(ev.index);
    if (ev.kind == bl::ChildEvent::Kind::kExited) {
      const bool is_plant = ev.index == plant_index_;
      if (is_plant && ev.exit_code == 0) {
        plant_finished_ = true;
        say(fmt::format("{} finished (exit 0)", name));
      } else {
        // A crash the restart policy answers is reported and the run goes on (the safe state
        // holds the joint meanwhile); any other ends the run as failed.
        if (ev.restarting) {
          crashes_restarted_.push_back(name);
        } else if (opt_.keep_going) {
          crashes_kept_going_.push_back(name);
          stop_exit_reported_.insert(ev.index);
        } else {
          failed_ = true;
          stop_exit_reported_.insert(ev.index);
        }
        warn(fmt::format("process '{}' (pid {}) ended unexpectedly: {}", name, ev.pid,
                         bl::describe_exit(ev.exit_code, ev.signaled, ev.signal)));
      }
    } else if (ev.kind == bl::ChildEvent::Kind::kRestarted) {
      warn(
          fmt::format("restarted '{}' (restart {} of its policy)", name, sup_->restarts(ev.index)));
    }
  }
}

bool Launch::start_processes() {
  std::map<std::string, std::string> values = {
      {"domain", std::to_string(dep_.domain)},
      {"mode", bl::to_string(dep_.mode)},
      {"params", dep_.params.string()},
      {"profile", dep_.transport_profile.string()},
      {"run_dir", opt_.run_dir.string()},
      {"record_dir", opt_.record_dir.string()},
      {"deployment", opt_.deployment.string()},
      {"duration_s", fmt::format("{:g}", static_cast<double>(end_tick_) * ts_)},
      {"ticks", std::to_string(end_tick_)},
  };
  // The plant holds before tick 0; every later pause is a RUN_STEP_TO_TICK (run_scenario).
  values["breakpoints"] = "0";

  sup_ = std::make_unique<bl::Supervisor>([this](const std::string& n, std::string_view line) {
    if (!opt_.quiet || line.substr(0, 5) == "READY" || line.substr(0, 7) == "SUMMARY" ||
        line.find("error") != std::string::npos || line.find("warning") != std::string::npos)
      std::cout << "[" << n << "] " << line << "\n";
  });
  launched_ = Clock::now();
  for (const auto& p : dep_.processes) {
    auto v = values;
    v["vendor"] = p.vendor;
    v["name"] = p.name;
    v["joint"] = p.joint ? std::to_string(*p.joint) : "";
    bl::ChildSpec c;
    c.name = p.name;
    c.binary = p.binary;
    c.wait_ready = p.wait_ready;
    c.restart = p.restart;
    c.env = {{"BOLTER_DDS_VENDOR", p.vendor}, {"BOLTER_DDS_DOMAIN", std::to_string(dep_.domain)}};
    if (auto it = dds_env_.find(bl::identity_of(p)); it != dds_env_.end())
      c.env.insert(c.env.end(), it->second.begin(), it->second.end());
    try {
      for (const auto& a : p.args) c.args.push_back(bl::expand(a, v));
    } catch (const bl::DeploymentError& e) {
      warn(fmt::format("{}: process '{}': {}", dep_.file.string(), p.name, e.what()));
      return false;
    }
    try {
      const auto i = sup_->start(std::move(c));
      if (p.service == "bolter-plant-emulator" || p.binary.filename() == "bolter-plant-emulator")
        plant_index_ = i;
    } catch (const std::exception& e) {
      warn(e.what());
      return false;
    }
  }
  std::string pids;
  for (size_t i = 0; i < sup_->size(); ++i)
    pids += fmt::format("{}{}={}", i ? " " : "", sup_->name(i), sup_->pid(i));
  say("started " + pids);
  return true;
}

bool Launch::wait_ready() {
  const auto deadline = launched_ + std::chrono::duration<double>(dep_.ready_timeout_s);
  while (!sup_->all_ready()) {
    if (interrupted() || failed_) return false;
    if (Clock::now() > deadline) {
      std::string missing;
      for (size_t i = 0; i < sup_->size(); ++i)
        if (!sup_->ready(i)) missing += (missing.empty() ? "" : ", ") + sup_->name(i);
      warn(fmt::format("not ready after {:.1f} s (ready_timeout_s): {}", dep_.ready_timeout_s,
                       missing));
      return false;
    }
    pump(20ms);
  }
  double last = 0.0;
  for (size_t i = 0; i < sup_->size(); ++i)
    if (auto r = sup_->ready_at(i))
      last = std::max(last, std::chrono::duration<double>(*r - launched_).count());
  say(fmt::format("all {} processes ready {:.3f} s after launch (every participant matched)",
                  sup_->size(), last));
  return true;
}

bool Launch::publish_goal_and_wait(const bl::ScenarioStep& st, std::uint64_t tick) {
  const auto id = next_goal_id_++;
  const auto source = fmt::format("bolter-launch:{}", opt_.scenario.filename().string());
  goal_writer_.write(make_goal(st, id, tick, ts_, source));
  const auto deadline = Clock::now() + std::chrono::duration<double>(opt_.goal_timeout_s);
  std::optional<msg::GoalStatus> status;
  while (!status && Clock::now() < deadline && !interrupted()) {
    {
      std::lock_guard lk(seen_.m);
      if (auto it = seen_.goal_status.find(id); it != seen_.goal_status.end()) status = it->second;
    }
    if (!status) pump(2ms);
  }
  if (!status) {
    warn(
        fmt::format("scenario line {}: no goal status for goal {} within {:.1f} s (is the planner "
                    "running? bolter/goal readers {}, bolter/goal_status writers {}): {}",
                    st.line, id, opt_.goal_timeout_s, goal_writer_.status().matched,
                    status_reader_.status().matched, st.text));
    failed_ = true;
    return false;
  }
  const bool rejected = status->state() == msg::GOAL_REJECTED;
  say(fmt::format("t={:.3f} s goal {} '{}': {}{}", static_cast<double>(tick) * ts_, id, st.text,
                  bolter::goals::state_name(status->state()),
                  status->reason().size() == 0 ? "" : " (" + status->reason().to_string() + ")"));
  if (rejected != st.expect_reject) {
    warn(fmt::format("scenario line {}: goal {} was {} but the scenario expected it to be {}",
                     st.line, id, rejected ? "rejected" : "accepted",
                     st.expect_reject ? "rejected" : "accepted"));
    failed_ = true;
  }
  return true;
}

bool Launch::run_scenario() {
  // Releases the pause before `from`: to run freely (RUN_RESUME) or to pause again before `to`.
  auto release = [&](std::uint64_t from, std::optional<std::uint64_t> to) {
    if (from == 0) {  // the run proper starts: what was used before is start-up
      double used = 0.0;
      for (size_t i = 0; i < sup_->size(); ++i) used += sup_->cpu_seconds_so_far(i);
      cpu_at_tick0_ = used;
      msg::RunEvent e;  // the recording's marker
      e.header().seq(next_event_seq_++);
      e.header().tick(0);
      e.kind("run_start");
      e.text("run starts at tick 0");
      event_writer_.write(e);
    }
    msg::RunCommand c;
    c.header().seq(next_run_command_seq_++);
    c.header().tick(from);
    c.header().stamp_ns(
        static_cast<std::int64_t>(std::llround(static_cast<double>(from) * ts_ * 1e9)));
    c.kind(to ? msg::RUN_STEP_TO_TICK : msg::RUN_RESUME);
    c.tick(to ? *to : from);
    c.source("bolter-launch");
    run_command_writer_.write(c);
  };
  // Waits until the plant holds before `tick`; a hold anywhere else after `after` is a failure.
  auto wait_paused = [&](std::uint64_t tick, std::optional<std::uint64_t> after) {
    while (!interrupted() && !failed_ && !plant_finished_) {
      {
        std::lock_guard lk(seen_.m);
        if (seen_.paused_at.count(tick)) return true;
        const auto it = after ? seen_.paused_at.upper_bound(*after) : seen_.paused_at.begin();
        if (it != seen_.paused_at.end()) {
          warn(fmt::format("the plant emulator paused before tick {}, not before tick {}", *it,
                           tick));
          failed_ = true;
          return false;
        }
      }
      if (stalled()) return false;
      pump(2ms);
    }
    return false;
  };
  auto wait_tick = [&](std::uint64_t tick) {
    while (!interrupted() && !failed_ && !plant_finished_) {
      {
        std::lock_guard lk(seen_.m);
        if (seen_.plant_tick && *seen_.plant_tick >= tick) return true;
      }
      pump(2ms);
    }
    return false;
  };

  std::vector<bl::ScenarioStep> steps =
      scenario_ ? scenario_->steps : std::vector<bl::ScenarioStep>{};
  size_t next = 0;
  // Goals need the planner's side matched with ours (its READY only covers its loop topics).
  if (!steps.empty()) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(dep_.ready_timeout_s);
    while (goal_writer_.status().matched < 1 || status_reader_.status().matched < 1) {
      if (interrupted() || failed_) return false;
      if (Clock::now() > deadline) {
        warn(fmt::format(
            "no planner matched on bolter/goal ({} readers) and bolter/goal_status "
            "({} writers) within {:.1f} s",
            goal_writer_.status().matched, status_reader_.status().matched, dep_.ready_timeout_s));
        failed_ = true;
        return false;
      }
      pump(5ms);
    }
  }
  if (dep_.mode == bl::Mode::kLockstep && has_plant_) {
    // The emulator holds before each breakpoint tick: goals for that tick reach the planner
    // before it sees the tick, so lockstep scenarios are deterministic.
    for (size_t i = 0; i < breakpoints_.size(); ++i) {
      const auto b = breakpoints_[i];
      if (!wait_paused(b, i ? std::optional(breakpoints_[i - 1]) : std::nullopt)) return false;
      while (next < steps.size() && goal_tick(steps[next]) == b)
        if (!publish_goal_and_wait(steps[next++], b)) return false;
      release(b, i + 1 < breakpoints_.size() ? std::optional(breakpoints_[i + 1]) : std::nullopt);
    }
  } else {
    release(0, std::nullopt);
    for (; next < steps.size(); ++next) {
      if (!wait_tick(goal_tick(steps[next]))) return false;
      if (!publish_goal_and_wait(steps[next], goal_tick(steps[next]))) return false;
    }
  }
  return true;
}

bool Launch::remote_plant_ended() {
  if (plant_index_ != SIZE_MAX || !has_plant_ || end_tick_ == 0) return false;
  {
    std::lock_guard lk(seen_.m);
    if (!seen_.plant_tick || *seen_.plant_tick + kArmStateEvery < end_tick_) return false;
  }
  if (!near_end_since_) near_end_since_ = Clock::now();
  if (arm_reader_.status().matched == 0) {
    say("the plant emulator reached the end and left");
    return true;
  }
  if (seconds_since(*near_end_since_) > kRemoteEndGraceS) {
    say(fmt::format("the plant emulator reached the end; still matched after {:.0f} s: stopping",
                    kRemoteEndGraceS));
    return true;
  }
  return false;
}

std::string Launch::live_hint() const {
  std::string how;
  if (const char* ns = std::getenv("BOLTER_NETNS"); ns && *ns)
    how =
        fmt::format("join it from another terminal: bolter-launch attach {} -- bolter-console", ns);
  else if (opt_.no_netns)
    how = "it is on this host's loopback: bolter-launch attach --no-netns -- bolter-console";
  else if (host_)
    how = fmt::format("host {}'s share, on this computer's network", host_->name);
  else
    how = "in a private network namespace nothing else can join (--netns NAME makes it joinable)";
  return fmt::format("live system: running until Ctrl-C or SIGTERM; {}", how);
}

void Launch::report_recording() {
  if (opt_.record_dir.empty()) return;
  std::vector<fs::path> bags;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(opt_.record_dir, ec))
    if (e.path().extension() == ".bag") bags.push_back(e.path());
  std::sort(bags.begin(), bags.end());
  if (bags.empty()) {
    warn(fmt::format("no recording in {} (did the recorder start?)", opt_.record_dir.string()));
    return;
  }
  for (const auto& b : bags)
    say(fmt::format("recording kept: {} ({} bytes); look into it: bolter-bag info {}", b.string(),
                    fs::file_size(b, ec), b.string()));
}

bool Launch::write_dds_files() {
  // A host's share, or a secured deployment: this run's own DDS files (unicast to the host
  // list, or loopback; identities), for the launcher's participant and every process.
  if (!host_ && !dep_.security) return true;
  try {
    const auto dir = opt_.run_dir / "dds";
    fs::create_directories(dir);
    auto cfg =
        bl::host_dds(dep_, host_ ? &*host_ : nullptr, dir,
                     opt_.pki.empty() ? std::nullopt : std::optional<fs::path>(opt_.pki), true);
    for (const auto& [path, text] : cfg.files) {
      std::ofstream out(path);
      out << text;
      if (!out) throw std::runtime_error("cannot write " + path.string());
    }
    dds_env_ = std::move(cfg.env);
    const auto self = host_ ? bl::launcher_identity(*host_) : std::string("console");
    for (const auto& [k, v] : dds_env_.at(self)) ::setenv(k.c_str(), v.c_str(), 1);
  } catch (const std::exception& e) {
    warn(fmt::format("DDS configuration: {}", e.what()));
    return false;
  }
  return true;
}

void Launch::wait_until_end() {
  while (!interrupted() && !failed_ && !plant_finished_ && !stalled()) {
    if (remote_plant_ended()) break;
    if (end_tick_ > 0) {
      std::lock_guard lk(seen_.m);
      if (seen_.plant_tick && *seen_.plant_tick >= end_tick_) break;
    }
    pump(5ms);
  }
}

void Launch::report_metrics() {
  const auto csv = opt_.run_dir / "plant.csv";
  std::error_code ec;
  if (!fs::exists(csv, ec)) {
    say("no recording (the plant emulator was not given --record {run_dir}/plant.csv): no metrics");
    return;
  }
  try {
    const auto rec = bl::read_recording(csv);
    std::vector<double> starts;
    std::vector<std::string> labels;
    if (scenario_) {
      for (const auto& st : scenario_->steps) {
        // The command without its time (the table has a time column).
        auto cmd = st.text.substr(st.text.find_first_not_of(" \t"));
        cmd = cmd.substr(cmd.find_first_of(" \t"));
        cmd = cmd.substr(cmd.find_first_not_of(" \t"));
        if (!starts.empty() && std::abs(starts.back() - st.time_s) < 0.5 * ts_) {
          labels.back() += "; " + cmd;
          continue;
        }
        starts.push_back(st.time_s);
        labels.push_back(cmd);
      }
    }
    if (starts.empty()) {
      starts.push_back(0.0);
      labels.push_back("whole run");
    }
    say(
        fmt::format("per-joint metrics ({} ticks recorded; target = the planner's final setpoint "
                    "of each segment, settling band 2 %):",
                    rec.rows));
    std::cout << bl::format_metrics(bl::segment_metrics(rec, starts, labels)) << std::flush;
    if (!opt_.plot.empty()) {
      fs::create_directories(fs::absolute(opt_.plot).parent_path());
      bl::plot_recording(csv, opt_.plot,
                         fmt::format("bolter: {} ({})", dep_.name, bl::to_string(dep_.mode)));
      say(fmt::format("plot written to {}", opt_.plot.string()));
    }
  } catch (const std::exception& e) {
    warn(fmt::format("metrics: {}", e.what()));
    failed_ = true;
  }
}

int Launch::run() {
  // Breakpoints: tick 0 (start gate) and, in lockstep, every tick a scenario goal is due.
  breakpoints_.push_back(0);
  if (scenario_) {
    end_tick_ = to_tick(scenario_->end_time_s);
    if (dep_.mode == bl::Mode::kLockstep)
      for (const auto& st : scenario_->steps) breakpoints_.push_back(goal_tick(st));
  } else if (opt_.duration_s > 0) {
    end_tick_ = to_tick(opt_.duration_s);
  }
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  while (!breakpoints_.empty() && end_tick_ > 0 && breakpoints_.back() >= end_tick_)
    breakpoints_.pop_back();
  if (breakpoints_.empty()) breakpoints_.push_back(0);

  if (!opt_.host.empty()) host_ = bl::find_host(dep_, opt_.host);
  if (!write_dds_files()) return 1;
  const auto shm_before = shm_entries();
  say(fmt::format(
      "deployment '{}'{} ({}, domain {}, {} processes){}", dep_.name,
      host_ ? fmt::format(" host {} ({} on {}{})", host_->name, host_->address, host_->interface,
                          host_->console ? ", console" : "")
            : "",
      bl::to_string(dep_.mode), dep_.domain, dep_.processes.size(),
      scenario_ ? fmt::format(", scenario {} ({} goals, end at {:.3f} s)", opt_.scenario.string(),
                              scenario_->steps.size(), scenario_->end_time_s)
                : ""));
  try {
    bt::ParticipantOptions po;
    po.vendor = bt::parse_vendor(host_ ? host_->vendor : dep_.vendor);
    po.domain = dep_.domain;
    po.name = "bolter-launch";
    participant_ = bt::Participant::create(po);
    arm_reader_ = participant_->create_reader<msg::ArmState>(
        "bolter/arm_state",
        bt::ReaderOptions<msg::ArmState>{.on_sample = [this](const msg::ArmState& a) {
          std::lock_guard lk(seen_.m);
          if (!seen_.plant_tick || a.header().tick() > *seen_.plant_tick)
            seen_.plant_tick = a.header().tick();
        }});
    // Another host's launcher only watches (its identity may not publish).
    if (drives()) {
      goal_writer_ = participant_->create_writer<msg::OperatorGoal>("bolter/goal");
      event_writer_ = participant_->create_writer<msg::RunEvent>("bolter/run_event");
      run_command_writer_ = participant_->create_writer<msg::RunCommand>("bolter/run_command");
      status_reader_ = participant_->create_reader<msg::GoalStatus>(
          "bolter/goal_status",
          bt::ReaderOptions<msg::GoalStatus>{.on_sample = [this](const msg::GoalStatus& s) {
            if (s.state() != msg::GOAL_ACCEPTED && s.state() != msg::GOAL_REJECTED &&
                s.state() != msg::GOAL_ACTIVE)
              return;
            std::lock_guard lk(seen_.m);
            seen_.goal_status.emplace(s.goal_id(), s);
          }});
      run_state_reader_ = participant_->create_reader<msg::RunState>(
          "bolter/run_state",
          bt::ReaderOptions<msg::RunState>{.on_sample = [this](const msg::RunState& s) {
            if (s.phase() != msg::RUN_PAUSED) return;
            std::lock_guard lk(seen_.m);
            seen_.paused_at.insert(s.header().tick());
          }});
    }
  } catch (const std::exception& e) {
    warn(fmt::format("cannot start the launcher's DDS participant: {}", e.what()));
    return 1;
  }

  if (!opt_.record_dir.empty()) say(fmt::format("recording into {}/", opt_.record_dir.string()));
  bool ok = start_processes() && wait_ready() && (!drives() || run_scenario());
  if (ok && !scenario_ && end_tick_ == 0) say(live_hint());
  if (ok) wait_until_end();
  if (interrupted())
    say(fmt::format("interrupted (signal {}): stopping", g_signal.load()));
  else if (ok && !failed_)
    say(fmt::format("run ended at tick {}: stopping", end_tick_));

  const auto t_stop = Clock::now();
  const auto killed =
      sup_
          ? sup_->stop(std::chrono::milliseconds(static_cast<long>(dep_.shutdown_timeout_s * 1000)))
          : std::vector<std::string>{};
  // Exits during stop() are expected (SIGTERM): only SIGKILLed ones are a failure.
  if (!killed.empty()) {
    const std::string names = fmt::format("{}", fmt::join(killed, ", "));
    warn(fmt::format("killed after {:.1f} s without exiting on SIGTERM: {}",
                     dep_.shutdown_timeout_s, names));
    failed_ = true;
  }
  if (sup_) {
    // A process that exited non-zero on SIGTERM did not shut down cleanly.
    for (size_t i = 0; i < sup_->size(); ++i) {
      const auto code = sup_->exit_code(i);
      if (code && *code != 0 && *code != 128 + SIGTERM &&
          std::find(killed.begin(), killed.end(), sup_->name(i)) == killed.end() &&
          stop_exit_reported_.insert(i).second) {
        warn(fmt::format("process '{}' exited with status {} when stopped", sup_->name(i), *code));
        failed_ = true;
      }
    }
    say(fmt::format("stopped {} processes in {:.3f} s", sup_->size(), seconds_since(t_stop)));
    double cpu = 0.0;
    std::string per;
    for (size_t i = 0; i < sup_->size(); ++i) {
      cpu += sup_->cpu_seconds(i);
      per += fmt::format("{}{} {:.2f}", i ? ", " : "", sup_->name(i), sup_->cpu_seconds(i));
    }
    say(fmt::format("CPU (user+sys) of all processes: {:.3f} s ({})", cpu, per));
    if (cpu_at_tick0_)
      say(fmt::format("CPU from tick 0 to the end: {:.3f} s (start-up before it: {:.3f} s)",
                      cpu - *cpu_at_tick0_, *cpu_at_tick0_));
    if (!crashes_restarted_.empty()) {
      const std::string names = fmt::format("{}", fmt::join(crashes_restarted_, ", "));
      warn(fmt::format("{} crash(es) during the run, restarted by policy: {}",
                       crashes_restarted_.size(), names));
    }
    if (!crashes_kept_going_.empty()) {
      const std::string names = fmt::format("{}", fmt::join(crashes_kept_going_, ", "));
      warn(fmt::format("{} crash(es) during the run, not restarted (--keep-going): {}",
                       crashes_kept_going_.size(), names));
      failed_ = true;
    }
  }
  arm_reader_ = {};
  run_state_reader_ = {};
  status_reader_ = {};
  goal_writer_ = {};
  event_writer_ = {};
  run_command_writer_ = {};
  participant_.reset();

  // Nothing of ours may stay in /dev/shm.
  std::vector<std::string> left;
  for (const auto& e : shm_entries())
    if (!shm_before.count(e)) left.push_back(e);
  if (!left.empty()) {
    const std::string names = fmt::format("{}", fmt::join(left, ", "));
    warn(fmt::format("new files in /dev/shm after the run: {}", names));
    failed_ = true;
  }
  if (sup_) report_metrics();
  report_recording();
  if (!opt_.keep_run_dir && opt_.run_dir.string().find("/bolter-run-") != std::string::npos)
    fs::remove_all(opt_.run_dir);
  else
    say(fmt::format("run directory kept: {}", opt_.run_dir.string()));
  if (interrupted() && !failed_) {
    say("interrupted; everything stopped cleanly");
    return 130;
  }
  const bool success = ok && !failed_;
  say(success ? "OK" : "FAILED");
  return success ? 0 : 1;
}

// Where bolter-isolated is (it brings up loopback and selects the loopback DDS files); empty
// when this binary is neither installed nor in a build tree (the caller says so).
fs::path isolated_script() {
  try {
    return bolter::app::self().isolated();
  } catch (const bolter::app::LayoutError& e) {
    spdlog::error("{}", e.what());
    return {};
  }
}

// Installed: the services beside this launcher (PREFIX/bin); else its build tree.
std::vector<fs::path> default_bin_dirs() {
  try {
    return {bolter::app::self().bin_dir};
  } catch (const bolter::app::LayoutError&) {
    return {fs::read_symlink("/proc/self/exe").parent_path()};
  }
}

[[noreturn]] void exec_or_die(const std::vector<std::string>& argv) {
  std::vector<char*> cargs;
  for (const auto& a : argv) cargs.push_back(const_cast<char*>(a.c_str()));
  cargs.push_back(nullptr);
  ::execv(cargs[0], cargs.data());
  spdlog::error("cannot execute {}: {}", argv[0], std::strerror(errno));
  std::exit(2);
}

// bolter-launch attach NAME [--] CMD [ARGS...]   (or attach --no-netns [--] CMD ...):
// runs CMD in the named network namespace of a running `bolter-launch --netns NAME`, with the
// same loopback DDS configuration as the system there. A bolter-* CMD is found in the build
// tree or install prefix this launcher belongs to, anything else on PATH.
int attach_main(int argc, char** argv) {
  bolter::log::init({"bolter-launch"});
  const char* usage =
      "usage: bolter-launch attach NAME [--] CMD [ARGS...]\n"
      "       bolter-launch attach --no-netns [--] CMD [ARGS...]\n"
      "       bolter-launch attach --private [--] CMD [ARGS...]\n"
      "Runs CMD in the network namespace NAME of a running `bolter-launch ... --netns NAME`\n"
      "(--no-netns: on this host's loopback with the loopback DDS configuration, as a\n"
      "`bolter-launch --no-netns` system runs; --private: in a fresh namespace of its own).";
  std::vector<std::string> a(argv + 2, argv + argc);
  if (a.empty() || a[0] == "-h" || a[0] == "--help") {
    std::cout << usage << std::endl;
    return a.empty() ? 2 : 0;
  }
  const bool loopback = a[0] == "--no-netns";
  const bool fresh = a[0] == "--private";
  const std::string name = loopback || fresh ? "" : a[0];
  size_t i = 1;
  if (i < a.size() && a[i] == "--") ++i;
  if (i >= a.size()) {
    spdlog::error("attach: no command given\n{}", usage);
    return 2;
  }
  std::vector<std::string> cmd(a.begin() + static_cast<long>(i), a.end());
  if (cmd[0].find('/') == std::string::npos)
    if (auto found = bl::find_binary(cmd[0], default_bin_dirs())) cmd[0] = found->string();
  const auto isolated = isolated_script();
  if (::access(isolated.c_str(), X_OK) != 0) {
    spdlog::error("cannot find bolter-isolated ('{}')", isolated.string());
    return 2;
  }
  if (loopback || fresh) {
    std::vector<std::string> argv2 = {isolated.string()};
    if (loopback) argv2.emplace_back("--loopback");
    argv2.insert(argv2.end(), cmd.begin(), cmd.end());
    exec_or_die(argv2);
  }
  try {
    bl::check_netns_name(name);
    if (!bl::netns_exists(name)) {
      std::string known;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator("/run/netns", ec))
        known += (known.empty() ? "" : ", ") + e.path().filename().string();
      spdlog::error(
          "attach: no network namespace '{}' (start the system with `bolter-launch DEPLOYMENT "
          "--netns {}`; namespaces here: {})",
          name, name, known.empty() ? "none" : known);
      return 2;
    }
    ::setenv("BOLTER_NETNS", name.c_str(), 1);
    exec_or_die(bl::netns_exec_argv(name, isolated, cmd));
  } catch (const bl::NetnsError& e) {
    spdlog::error("attach: {}", e.what());
    return 2;
  }
}

// runs/<deployment>-<UTC>/ (a -N suffix if two runs start within a second), and runs/latest
// pointing at it.
fs::path make_record_dir(const fs::path& runs, const std::string& deployment_name) {
  fs::create_directories(runs);
  const auto base = fmt::format("{}-{}", deployment_name,
                                bolter::app::utc_stamp(std::chrono::system_clock::now(),
                                                       bolter::app::StampResolution::kSeconds));
  fs::path dir = runs / base;
  for (int n = 2; !fs::create_directory(dir); ++n) dir = runs / fmt::format("{}-{}", base, n);
  const auto latest = runs / "latest";
  const auto tmp = runs / fmt::format(".latest-{}", ::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_directory_symlink(dir.filename(), tmp);
  fs::rename(tmp, latest);  // atomic: a reader sees the old or the new run, never none
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "attach") return attach_main(argc, argv);
  CLI::App app{
      "bolter-launch: run a bolter deployment on this host in a private network namespace"};
  bolter::log::Program log_program{"bolter-launch"};
  bolter::log::add_options(app, log_program);
  Options opt;
  std::string deployment;
  app.add_option("deployment", deployment, "Deployment file (deploy/deployments/*.yaml)")
      ->required();
  app.add_option("--scenario", opt.scenario, "Scenario file of timed operator goals");
  app.add_option("--plot", opt.plot, "Write a plot of the run (PNG, gnuplot pngcairo)");
  app.add_option("--run-dir", opt.run_dir, "Directory for recordings (default: a temporary one)");
  app.add_flag("--keep-run-dir", opt.keep_run_dir, "Keep the temporary run directory");
  app.add_flag("--keep-going", opt.keep_going,
               "A process that crashes (and has no restart policy) is reported and the run goes "
               "on to its end, which then fails (fault tests: what do the others do?)");
  app.add_option("--bin-dir", opt.bin_dirs,
                 "Where to look for service binaries (repeatable; "
                 "default: the build tree this launcher belongs to)");
  app.add_option("--duration", opt.duration_s, "Without a scenario: run this long (simulated s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--goal-timeout", opt.goal_timeout_s, "Seconds to wait for a goal's status")
      ->check(CLI::PositiveNumber);
  app.add_option("--stall-timeout", opt.stall_timeout_s,
                 "Fail when the plant's tick does not advance for this many seconds")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", opt.quiet,
               "Show only the READY, SUMMARY, warning and error lines of the processes");
  app.add_flag("--check", opt.check_only, "Validate the deployment and scenario, start nothing");
  app.add_option("--host", opt.host,
                 "Start only this host's share of a multi-host deployment (its 'hosts' entry), "
                 "in this network namespace, with unicast DDS configurations for that host");
  app.add_option("--pki", opt.pki,
                 "PKI directory of a secured deployment (tools/security/bolter-pki.sh; default: "
                 "the deployment's security: pki)");
  app.add_option("--netns", opt.netns,
                 "Run in a named network namespace (ip netns) that other tools can join with "
                 "`bolter-launch attach NAME -- CMD`; deleted when the run ends");
  app.add_flag("--no-netns", opt.no_netns,
               "Run on this host's network with the loopback DDS configuration (all traffic on "
               "127.0.0.1); other tools join with `bolter-launch attach --no-netns -- CMD`");
  app.add_option("--runs-dir", opt.runs_dir,
                 "Where the deployment's recorder writes: DIR/<deployment>-<UTC time>/, and "
                 "DIR/latest points at the newest")
      ->capture_default_str();
  app.add_flag("--no-record", opt.no_record, "Do not start the deployment's recorder");
  app.footer(
      "Subcommand: bolter-launch attach NAME [--] CMD [ARGS...] runs CMD in the namespace of a "
      "running --netns NAME system (attach --help).");
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  opt.deployment = deployment;
  if (!opt.netns.empty() && (opt.no_netns || !opt.host.empty())) {
    spdlog::error("--netns cannot be combined with {}", opt.no_netns ? "--no-netns" : "--host");
    return 2;
  }
  if (!opt.netns.empty() && !bl::valid_netns_name(opt.netns)) {
    spdlog::error("--netns '{}': use 1 to 32 letters, digits, '_', '-' or '.'", opt.netns);
    return 2;
  }

  // Validate everything before any process (or namespace) exists.
  bl::Deployment dep;
  std::optional<bl::Scenario> scenario;
  double ts = 0.001;
  bool has_plant = false;
  try {
    dep = bl::parse_deployment_file(opt.deployment);
    has_plant = std::any_of(dep.processes.begin(), dep.processes.end(), [](const auto& p) {
      return fs::path(p.service).filename() == "bolter-plant-emulator";
    });
    if (!opt.host.empty()) {
      dep = bl::for_host(dep, opt.host);
      const auto& h = bl::find_host(dep, opt.host);
      // The host's address must be here: guards against starting B's share on the wrong
      // computer (or in a namespace where its traffic could go anywhere).
      if (!address_on_interface(h.address, h.interface))
        throw bl::DeploymentError(fmt::format(
            "{}: host '{}': address {} is not assigned to interface '{}' here (is this computer "
            "{}?)",
            opt.deployment.string(), h.name, h.address, h.interface, h.name));
    }
    if (!opt.pki.empty() && !dep.security)
      throw bl::DeploymentError(fmt::format(
          "{}: --pki given but the deployment has no 'security' section", opt.deployment.string()));
    if (dep.security) {
      // Every identity's files must exist before anything starts.
      const bl::Host* h = opt.host.empty() ? nullptr : &bl::find_host(dep, opt.host);
      bl::host_dds(dep, h, "/nonexistent",
                   opt.pki.empty() ? std::nullopt : std::optional<fs::path>(fs::absolute(opt.pki)),
                   true);
      if (!opt.pki.empty()) opt.pki = fs::absolute(opt.pki);
    }
    std::vector<std::string> joint_names;  // jog by name in the scenario
    if (!dep.params.empty()) {
      const auto params = bolter::config::load_params(dep.params.string());
      ts = params.sample_time_s();
      for (const auto& j : params.joints) joint_names.push_back(j.name);
    }
    if (!opt.scenario.empty()) scenario = bl::parse_scenario_file(opt.scenario, joint_names);
    if (opt.no_record)
      std::erase_if(dep.processes, [](const bl::ProcessSpec& p) {
        return fs::path(p.service).filename() == "bolter-recorder";
      });
    if (opt.bin_dirs.empty()) opt.bin_dirs = default_bin_dirs();
    bl::resolve_binaries(dep, opt.bin_dirs);
  } catch (const bl::DeploymentError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const bl::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("parameter file {}:\n{}", dep.params.string(), e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (opt.check_only) {
    std::cout << "bolter-launch: " << opt.deployment.string() << ": "
              << (opt.host.empty() ? "" : "host " + opt.host + ": ") << dep.processes.size()
              << " processes, all binaries found" << (scenario ? ", scenario valid" : "")
              << std::endl;
    return 0;
  }

  // Every process of the run shares one network namespace: a private one (re-exec through
  // bolter-isolated unless already inside one), a named one others can join (--netns), or the
  // host's own with the loopback DDS files (--no-netns). A host's share runs where its address
  // is (checked above), with its own DDS files.
  const std::string isolated = isolated_script().string();
  const char* inside = std::getenv("BOLTER_ISOLATED_NETNS");
  const char* in_named = std::getenv("BOLTER_NETNS");
  const bool isolated_here = inside && *inside;
  const bool needs_exec = (!opt.netns.empty() && (!in_named || opt.netns != in_named)) ||
                          (opt.host.empty() && !isolated_here);
  if (needs_exec && (isolated.empty() || ::access(isolated.c_str(), X_OK) != 0)) {
    spdlog::error("cannot find bolter-isolated ('{}')", isolated);
    return 2;
  }
  std::vector<std::string> self_args = {fs::read_symlink("/proc/self/exe").string()};
  for (int i = 1; i < argc; ++i) self_args.emplace_back(argv[i]);
  if (!opt.netns.empty() && (!in_named || opt.netns != in_named)) {
    // This process stays outside: it creates the namespace, runs the launcher inside it, and
    // deletes it when that one has stopped everything (also after Ctrl-C or SIGTERM).
    try {
      const bool created = bl::create_netns(opt.netns);
      std::cout << "bolter-launch: network namespace '" << opt.netns << "' "
                << (created ? "created" : "reused (left by an earlier run, empty)") << std::endl;
      const int rc = bl::run_child_forwarding_signals(
          bl::netns_exec_argv(opt.netns, isolated, self_args), {{"BOLTER_NETNS", opt.netns}});
      const auto left = bl::netns_pids(opt.netns);
      std::string err;
      if (!left.empty())
        spdlog::error("processes still in network namespace '{}' after the run: {}", opt.netns,
                      fmt::join(left, " "));
      if (!bl::delete_netns(opt.netns, &err)) {
        spdlog::error("cannot delete network namespace '{}': {}", opt.netns, err);
        return rc == 0 ? 1 : rc;
      }
      std::cout << "bolter-launch: network namespace '" << opt.netns << "' deleted" << std::endl;
      return left.empty() || rc != 0 ? rc : 1;
    } catch (const bl::NetnsError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  if (opt.no_netns && (!inside || std::string(inside) != "loopback")) {
    self_args.insert(self_args.begin(), {isolated, "--loopback"});
    exec_or_die(self_args);
  }
  if (opt.host.empty() && !isolated_here) {
    self_args.insert(self_args.begin(), isolated);
    exec_or_die(self_args);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  if (opt.run_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "bolter-run-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) {
      spdlog::error("cannot create a run directory in {}", fs::temp_directory_path().string());
      return 2;
    }
    opt.run_dir = tmpl;
  } else {
    std::error_code ec;
    fs::create_directories(opt.run_dir, ec);
    if (ec) {
      spdlog::error("--run-dir '{}': cannot create it: {}", opt.run_dir.string(), ec.message());
      return 2;
    }
    opt.run_dir = fs::absolute(opt.run_dir);
    opt.keep_run_dir = true;
  }
  const bool records = std::any_of(dep.processes.begin(), dep.processes.end(), [](const auto& p) {
    return std::any_of(p.args.begin(), p.args.end(), [](const std::string& a) {
      return a.find("{record_dir}") != std::string::npos;
    });
  });
  if (records) {
    try {
      opt.record_dir = make_record_dir(opt.runs_dir, dep.name);
    } catch (const std::exception& e) {
      spdlog::error("--runs-dir '{}': cannot create the run's recording directory: {}",
                    opt.runs_dir.string(), e.what());
      return 2;
    }
  }
  Launch launch(opt, std::move(dep), std::move(scenario), ts, has_plant);
  return launch.run();
}
