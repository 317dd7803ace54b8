// One run of a deployment on this host: the launcher's DDS participant, the supervised
// processes, the scenario's goals, the stop, and the report. Its parts: launch.cpp (the run
// from start to stop, its DDS files), supervision.cpp (starting, READY, child events, the end),
// scenario_run.cpp (goals and run commands), run_report.cpp (metrics, recording, hints).
#pragma once

#include <fmt/format.h>

#include <atomic>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bolter/bolting/plan.hpp"
#include "bolter/launcher/deployment.hpp"
#include "bolter/launcher/scenario.hpp"
#include "bolter/launcher/supervisor.hpp"
#include "options.hpp"

namespace bolter::launch_cli {

namespace bl = bolter::launcher;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using Clock = std::chrono::steady_clock;

// The signal (SIGINT, SIGTERM) that interrupts the run; 0 while none came.
extern std::atomic<int> g_signal;
extern "C" void on_signal(int sig);

// say: the run's report on stdout ("bolter-launch: started ...", "... OK"), which scripts read;
// warn: what went wrong, through the log (stderr, time stamped, "bolter-launch: warning: ...").
void say(const std::string& s);
void warn(const std::string& s);

double seconds_since(Clock::time_point t0);

// What the launcher's own participant sees of the running system. With several booms (each
// with its own plant emulator), the plant's tick is the slowest arm's and a pause counts once
// every arm's plant holds there.
struct Observed {
  std::mutex m;
  std::condition_variable cv;
  std::size_t arms = 1;
  std::optional<std::uint64_t> plant_tick;       // newest ArmState tick (the least over the arms)
  std::set<std::uint64_t> paused_at;             // RunState RUN_PAUSED ticks, every arm's plant
  std::map<std::string, std::uint64_t> tick_of;  // per arm
  std::map<std::uint64_t, std::set<std::string>> paused_by;    // tick -> arms paused there
  void saw_tick(const std::string& arm, std::uint64_t tick);   // with m held
  void saw_pause(const std::string& arm, std::uint64_t tick);  // with m held
  std::map<std::uint64_t, msg::GoalStatus> goal_status;        // first decisive status per goal
  std::map<std::uint64_t, msg::GoalStatus> goal_end;           // completed or stopped, per goal
};

// One boom's endpoints (its per-arm topics; a one-boom machine's under the plain names): its
// goals and their status, its plant's pauses and ticks.
struct ArmLink {
  std::string arm;  // empty: a one-boom machine
  bt::Writer<msg::OperatorGoal> goal_writer;
  bt::Reader<msg::GoalStatus> status_reader;
  bt::Reader<msg::RunState> run_state_reader;
  bt::Reader<msg::ArmState> arm_reader;
  std::string topic(const std::string& plain) const { return bt::arm_topic(arm, plain); }
};

class Launch {
 public:
  Launch(Options opt, bl::Deployment dep, std::optional<bl::Scenario> sc, double ts, bool has_plant)
      : opt_(std::move(opt)),
        dep_(std::move(dep)),
        scenario_(std::move(sc)),
        ts_(ts),
        has_plant_(has_plant) {}

  int run();
  void set_plans(std::map<std::string, bolter::bolting::Plan> plans) { plans_ = std::move(plans); }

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
  // The step's goal to its arm, or to every arm when it names none; each one's status awaited.
  bool publish_goal_and_wait(const bl::ScenarioStep& st, std::uint64_t tick);
  bool publish_one_goal_and_wait(const bl::ScenarioStep& st, std::uint64_t tick, ArmLink& arm);
  // The goal id publish_goal_and_wait used last.
  std::uint64_t last_goal_id() const { return next_goal_id_ - 1; }
  void write_event(const std::string& kind, const std::string& text, std::uint64_t tick);
  void report_metrics();
  void report_metrics_of(const std::string& arm, const std::filesystem::path& csv,
                         const std::filesystem::path& plot);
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
  std::map<std::string, bolter::bolting::Plan> plans_;  // by arm ("": the one boom's)
  double ts_;
  bool has_plant_;  // the deployment runs a plant emulator (on this host or another)
  std::optional<bl::Host> host_;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> dds_env_;
  std::optional<Clock::time_point> near_end_since_;
  std::unique_ptr<bl::Supervisor> sup_;
  Clock::time_point launched_;
  bool failed_ = false;
  bool plant_finished_ = false;
  std::set<size_t> plant_indices_;  // the plant emulators (one per arm, or one)
  std::size_t plants_finished_ = 0;
  std::uint64_t end_tick_ = 0;
  std::vector<std::uint64_t> breakpoints_;
  // Each process's CPU when tick 0 was released (empty until then), in the supervisor's order.
  std::vector<double> cpu_at_tick0_;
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
  bt::Writer<msg::RunEvent> event_writer_;
  bt::Writer<msg::RunCommand> run_command_writer_;
  std::vector<ArmLink> arms_;
  Observed seen_;
};

}  // namespace bolter::launch_cli
