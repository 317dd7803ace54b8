// The console's DDS session: its writers (goals, parameter changes, emergency stops), the
// readers of everything it shows, and the commands run against them. session.cpp sends and
// waits for answers; status_display.cpp prints the live state (status, --watch lines).
#pragma once

#include <array>
#include <atomic>
#include <bolter/config/params.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bolter/bolting/runner.hpp"
#include "bolter/console/commands.hpp"

namespace bolter::console_cli {

namespace bt = bolter::transport;
namespace msg = bolter::msg;
namespace bc = bolter::console;
using Clock = std::chrono::steady_clock;

inline constexpr int kExitOk = 0;
inline constexpr int kExitRejected = 1;
inline constexpr int kExitUsage = 2;
// No planner, decision, completion or heartbeat in time, or a DDS error (its message printed).
inline constexpr int kExitNoAnswer = 3;
inline constexpr int kExitNoReader = 4;  // an emergency stop nobody was matched to receive

// The wall clock (CLOCK_REALTIME) in ns: the stamp of what the console sends.
std::int64_t realtime_ns();

struct Options {
  std::string file;
  std::string params;
  std::string geometry;  // the boom's geometry: bolting plans are checked through its IK
  bt::ParticipantOptions transport;
  double timeout_s = 5.0;         // planner match and goal decision
  double done_timeout_s = 120.0;  // wait-done without its own timeout
  bool watch = false;
  bool quiet = false;
  std::string source;
};

// Everything seen on the topics, written by middleware threads, read by the main thread.
struct Observed {
  std::mutex m;
  std::condition_variable cv;
  std::map<std::uint64_t, std::vector<msg::GoalStatus>> statuses;  // by goal id
  std::array<std::optional<msg::JointState>, 6> state;
  std::array<std::optional<msg::ShapedReference>, 6> reference;
  std::array<std::optional<msg::JointSetpoint>, 6> setpoint;
  std::array<std::optional<msg::ControllerStatus>, 6> controller;
  struct Beat {
    msg::Heartbeat hb;
    Clock::time_point at;
  };
  std::map<std::string, Beat> heartbeats;
  // The newest answer to each parameter change (ControllerStatus / ShaperStatus change_id).
  struct ChangeAnswer {
    msg::ChangeResult result = msg::CHANGE_NONE;
    std::uint64_t tick = 0;
    std::string reason;
    double kp = 0, kd = 0, mu = 0;
    double force_n = 0;  // a load change's (PlantStatus)
  };
  std::map<std::uint64_t, ChangeAnswer> changes;
  std::optional<msg::AuthorityState> authority;  // the newest bolter/authority_state
  // Each answer to a request, by (station, request id): a newer decision may follow at once.
  std::map<std::pair<std::string, std::uint64_t>, msg::AuthorityState> authority_answers;
};

template <class T>
inline void store_keyed(Observed& o, std::array<std::optional<T>, 6>& slot, const T& s) {
  if (s.joint() < 1 || s.joint() > 6) return;
  std::lock_guard lock(o.m);
  slot[static_cast<std::size_t>(s.joint() - 1)] = s;
}

class Session {
 public:
  Session(const Options& opt, std::optional<bolter::config::Params> params);

  ~Session();

  // Runs one command; returns an exit status (kExitOk to go on).
  int run(const bc::Command& c);

 private:
  static bt::Participant make_participant(const Options& opt);
  int send_estop(bool engage);
  void say(const std::string& line) const;
  bool ensure_planner();
  int send_goal(const bc::Command& c);
  // set / tune / shaper: published, then the answer of the joint's controller (ControllerStatus)
  // or of the shaper (ShaperStatus): accepted from tick N, or refused with the reason. With at=TICK
  // the validated change (pending) is the answer: it takes effect when the run reaches that tick.
  int send_change(const bc::Command& c);
  // Until a heartbeat of every named service has arrived since this console started (a
  // heartbeat is volatile: a newcomer hears each service within one of its periods).
  int wait_services(const std::vector<std::string>& names, double timeout_s);
  int wait_done(double timeout_s);
  // Bolting plans (plan.cpp): read and check the plan, then drive it to its next confirmation
  // point (or its end); confirm drives it on.
  int start_plan(const std::string& file);
  int confirm_plan();
  int drive_plan();
  void pause(std::chrono::duration<double> d);

  // Command authority (authority.cpp). request/release: sent (re-sent with the same id) until
  // the planner's AuthorityState answers that id; status: the holder and the newest decision.
  int authority(bc::AuthorityOp op);
  // Sends one AuthorityRequest; returns its id.
  std::uint64_t send_authority(msg::AuthorityAction action);
  // Waits for the answer to request `id` (re-sending `action` every 0.5 s).
  std::optional<msg::AuthorityState> await_authority(msg::AuthorityAction action, std::uint64_t id,
                                                     double timeout_s);
  std::string describe_authority() const;  // with seen_.m held
  // While this console holds authority: a KEEPALIVE every fifth of the planner's timeout.
  void keepalive_loop();
  // At exit: a hold this console has is released (else it would last until its timeout).
  void release_on_exit();
  // Display (status_display.cpp).
  std::string joint_name(int j) const;
  // One compact line: positions (or setpoints when no plant runs) and the largest error.
  void watch_line();
  std::string state_tick() const;  // with seen_.m held
  void print_status();

  Options opt_;
  std::optional<bolter::config::Params> params_;
  bt::Participant participant_;
  bt::Writer<msg::OperatorGoal> goal_writer_;
  bt::Writer<msg::ParameterChange> change_writer_;
  bt::Writer<msg::EmergencyStop> estop_writer_;
  bt::Writer<msg::AuthorityRequest> authority_writer_;
  bt::Reader<msg::AuthorityState> authority_reader_;
  std::mutex authority_write_m_;  // the main thread and the keep-alive thread write
  std::atomic<std::uint64_t> authority_id_{0};
  std::uint64_t authority_seq_ = 0;  // with authority_write_m_
  std::atomic<bool> keepalive_run_{true};
  std::thread keepalive_thread_;
  bt::Reader<msg::GoalStatus> status_reader_;
  bt::Reader<msg::JointState> state_reader_;
  bt::Reader<msg::ShapedReference> reference_reader_;
  bt::Reader<msg::JointSetpoint> setpoint_reader_;
  bt::Reader<msg::ShaperStatus> shaper_reader_;
  bt::Reader<msg::PlantStatus> plant_reader_;
  bt::Reader<msg::ControllerStatus> controller_reader_;
  bt::Reader<msg::Heartbeat> heartbeat_reader_;
  Observed seen_;
  std::optional<bolter::bolting::PlanRunner> plan_;
  std::string source_;
  std::uint64_t next_goal_id_ = 0;
  std::uint64_t change_seq_ = 0;
  std::uint64_t goal_seq_ = 0;
  std::uint64_t estop_seq_ = 0;
  std::uint64_t last_goal_ = 0;
  int goals_sent_ = 0;
  int last_goal_number_ = 0;
  bool planner_matched_ = false;
  bool goal_accepted_ = false;  // a goal of ours was accepted: it may have granted us authority
  Clock::time_point sent_at_{};
};

}  // namespace bolter::console_cli
