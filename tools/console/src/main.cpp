// bolter-console: the operator console. Publishes goals (bolter/goal) from its command line, a
// command file or an interactive prompt, waits for the planner's decision on each
// (bolter/goal_status), and shows the live joint states, references, tracking errors and
// controller health. Exit status: 0 ok, 1 a goal was rejected (the reason is printed),
// 2 a malformed command or option, 3 no planner / no answer in time.
#include <unistd.h>
#include <bolter/app/paths.hpp>
#include <bolter/log/log.hpp>

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <bolter/config/params.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bolter/console/commands.hpp"
#include "bolter/goals/goals.hpp"

namespace {

namespace bt = bolter::transport;
namespace msg = bolter::msg;
namespace bc = bolter::console;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kExitOk = 0;
constexpr int kExitRejected = 1;
constexpr int kExitUsage = 2;
// No planner, decision, completion or heartbeat in time, or a DDS error (its message printed).
constexpr int kExitNoAnswer = 3;
constexpr int kExitNoReader = 4;  // an emergency stop nobody was matched to receive

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

struct Options {
  std::string file;
  std::string params;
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
  };
  std::map<std::uint64_t, ChangeAnswer> changes;
};

template <class T>
void store_keyed(Observed& o, std::array<std::optional<T>, 6>& slot, const T& s) {
  if (s.joint() < 1 || s.joint() > 6) return;
  std::lock_guard lock(o.m);
  slot[static_cast<std::size_t>(s.joint() - 1)] = s;
}

class Session {
 public:
  Session(const Options& opt, std::optional<bolter::config::Params> params)
      : opt_(opt), params_(std::move(params)), participant_(make_participant(opt)) {
    goal_writer_ = participant_.create_writer<msg::OperatorGoal>("bolter/goal");
    change_writer_ = participant_.create_writer<msg::ParameterChange>("bolter/parameter_change");
    estop_writer_ = participant_.create_writer<msg::EmergencyStop>("bolter/emergency_stop");
    bt::ReaderOptions<msg::GoalStatus> so;
    so.on_sample = [this](const msg::GoalStatus& s) {
      {
        std::lock_guard lock(seen_.m);
        seen_.statuses[s.goal_id()].push_back(s);
      }
      seen_.cv.notify_all();
    };
    status_reader_ = participant_.create_reader<msg::GoalStatus>("bolter/goal_status", so);
    bt::ReaderOptions<msg::JointState> js;
    js.on_sample = [this](const msg::JointState& s) { store_keyed(seen_, seen_.state, s); };
    state_reader_ = participant_.create_reader<msg::JointState>("bolter/joint_state", js);
    bt::ReaderOptions<msg::ShapedReference> rs;
    rs.on_sample = [this](const msg::ShapedReference& s) {
      store_keyed(seen_, seen_.reference, s);
    };
    reference_reader_ = participant_.create_reader<msg::ShapedReference>("bolter/reference", rs);
    bt::ReaderOptions<msg::JointSetpoint> sp;
    sp.on_sample = [this](const msg::JointSetpoint& s) { store_keyed(seen_, seen_.setpoint, s); };
    setpoint_reader_ = participant_.create_reader<msg::JointSetpoint>("bolter/setpoint", sp);
    bt::ReaderOptions<msg::ControllerStatus> cs;
    cs.on_sample = [this](const msg::ControllerStatus& s) {
      store_keyed(seen_, seen_.controller, s);
      if (s.change_id() == 0) return;
      {
        std::lock_guard lock(seen_.m);
        seen_.changes[s.change_id()] = {s.change_result(),
                                        s.change_tick(),
                                        s.change_reason().to_string(),
                                        s.kp(),
                                        s.kd(),
                                        s.mu()};
      }
      seen_.cv.notify_all();
    };
    controller_reader_ =
        participant_.create_reader<msg::ControllerStatus>("bolter/controller_status", cs);
    bt::ReaderOptions<msg::ShaperStatus> ss;
    ss.on_sample = [this](const msg::ShaperStatus& s) {
      if (s.change_id() == 0) return;
      {
        std::lock_guard lock(seen_.m);
        seen_.changes[s.change_id()] = {s.change_result(), s.change_tick(),
                                        s.change_reason().to_string()};
      }
      seen_.cv.notify_all();
    };
    shaper_reader_ = participant_.create_reader<msg::ShaperStatus>("bolter/shaper_status", ss);
    bt::ReaderOptions<msg::Heartbeat> hs;
    hs.on_sample = [this](const msg::Heartbeat& h) {
      {
        std::lock_guard lock(seen_.m);
        seen_.heartbeats[h.service().to_string()] = {h, Clock::now()};
      }
      seen_.cv.notify_all();
    };
    heartbeat_reader_ = participant_.create_reader<msg::Heartbeat>("bolter/heartbeat", hs);
    // Ids above every earlier session's (the planner ignores ids it has seen from a source,
    // and status history of other sessions must not match ours).
    next_goal_id_ = static_cast<std::uint64_t>(realtime_ns() / 1000);
    source_ = opt.source.empty() ? fmt::format("bolter-console:{}", getpid()) : opt.source;
  }

  ~Session() {
    // Readers first: no callback may run into a half-destroyed session.
    status_reader_ = {};
    state_reader_ = {};
    reference_reader_ = {};
    setpoint_reader_ = {};
    controller_reader_ = {};
    shaper_reader_ = {};
    heartbeat_reader_ = {};
  }

  // Runs one command; returns an exit status (kExitOk to go on).
  int run(const bc::Command& c) {
    switch (c.kind) {
      case bc::CommandKind::kGoal:
        return c.goal.kind == bolter::goals::Kind::kEstop ? send_estop(c.goal.engage)
                                                          : send_goal(c);
      case bc::CommandKind::kParameterChange:
        return send_change(c);
      case bc::CommandKind::kStatus:
        print_status();
        return kExitOk;
      case bc::CommandKind::kWait:
        pause(std::chrono::duration<double>(c.seconds));
        return kExitOk;
      case bc::CommandKind::kWaitDone:
        return wait_done(c.has_seconds ? c.seconds : opt_.done_timeout_s);
      case bc::CommandKind::kWaitServices:
        return wait_services(c.services, c.has_seconds ? c.seconds : opt_.timeout_s);
      case bc::CommandKind::kHelp:
        std::cout << bc::help_text();
        return kExitOk;
      case bc::CommandKind::kQuit:
        return kExitOk;
    }
    return kExitOk;
  }

 private:
  static bt::Participant make_participant(const Options& opt) {
    bt::ParticipantOptions popt = opt.transport;
    if (popt.name == "bolter") popt.name = "console";
    return bt::Participant::create(popt);
  }

  int send_estop(bool engage) {
    msg::EmergencyStop e;
    e.header().seq(++estop_seq_);
    e.header().stamp_ns(realtime_ns());
    e.engaged(engage);
    e.source(source_);
    // A stop sent to nobody is worse than none: wait until a reader (the plant's valve
    // driver, the planner) is matched, and say so when none is.
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(opt_.timeout_s));
    const bool heard = estop_writer_.wait_for_matched(1, timeout);
    estop_writer_.write(e);  // transient-local: a reader that joins later still gets it
    if (!heard) {
      std::cerr << fmt::format(
          "bolter-console: emergency stop {} but no reader of bolter/emergency_stop matched "
          "within {:g} s (is the plant emulator running with the same "
          "--dds-vendor/--dds-domain?)\n",
          engage ? "sent" : "release sent", opt_.timeout_s);
      return kExitNoReader;
    }
    say(fmt::format("emergency stop {}", engage ? "engaged" : "released"));
    return kExitOk;
  }

  void say(const std::string& line) const {
    if (!opt_.quiet) std::cout << line << std::endl;
  }

  bool ensure_planner() {
    if (planner_matched_) return true;
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(opt_.timeout_s));
    planner_matched_ =
        goal_writer_.wait_for_matched(1, timeout) && status_reader_.wait_for_matched(1, timeout);
    if (!planner_matched_) {
      std::cerr << fmt::format(
          "bolter-console: no planner matched bolter/goal and bolter/goal_status within {:g} s "
          "(is bolter-planner running with the same --dds-vendor/--dds-domain?)\n",
          opt_.timeout_s);
    }
    return planner_matched_;
  }

  int send_goal(const bc::Command& c) {
    if (!ensure_planner()) return kExitNoAnswer;
    msg::OperatorGoal g = bolter::goals::to_message(c.goal);
    g.header().seq(++goal_seq_);
    g.header().stamp_ns(realtime_ns());
    g.header().tick(0);  // now
    const std::uint64_t id = ++next_goal_id_;
    const int number = ++goals_sent_;
    g.goal_id(id);
    g.source(source_);
    goal_writer_.write(g);
    last_goal_ = id;
    last_goal_number_ = number;
    sent_at_ = Clock::now();

    std::unique_lock lock(seen_.m);
    const Clock::time_point deadline =
        Clock::now() +
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt_.timeout_s));
    std::optional<msg::GoalStatus> decision;
    seen_.cv.wait_until(lock, deadline, [&] {
      auto it = seen_.statuses.find(id);
      if (it == seen_.statuses.end()) return false;
      for (const auto& s : it->second) {
        if (s.state() == msg::GOAL_ACCEPTED || s.state() == msg::GOAL_REJECTED) {
          decision = s;
          return true;
        }
      }
      return false;
    });
    lock.unlock();
    if (!decision) {
      std::cerr << fmt::format(
          "bolter-console: goal {} ({}): no answer from the planner within "
          "{:g} s\n",
          number, c.text, opt_.timeout_s);
      return kExitNoAnswer;
    }
    if (decision->state() == msg::GOAL_REJECTED) {
      // Always printed (also with --quiet): this is why the console exits non-zero.
      std::cout << fmt::format("goal {} rejected: {}", number, decision->reason().to_string())
                << std::endl;
      return kExitRejected;
    }
    say(fmt::format("goal {} accepted: {} (planned {:.3f} s)", number, c.text,
                    decision->planned_duration_s()));
    return kExitOk;
  }

  // set / tune / shaper: published, then the answer of the joint's controller (ControllerStatus)
  // or of the shaper (ShaperStatus): accepted from tick N, or refused with the reason. With at=TICK
  // the validated change (pending) is the answer: it takes effect when the run reaches that tick.
  int send_change(const bc::Command& c) {
    const bool shaper = c.change.kind == bc::ParameterChange::Kind::kShaper;
    const char* who = shaper ? "shaper" : "joint controller";
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(opt_.timeout_s));
    if (!change_writer_.wait_for_matched(1, timeout) ||
        !(shaper ? shaper_reader_.wait_for_matched(1, timeout)
                 : controller_reader_.wait_for_matched(1, timeout))) {
      std::cerr << fmt::format(
          "bolter-console: no {} matched bolter/parameter_change and {} within {:g} s\n", who,
          shaper ? "bolter/shaper_status" : "bolter/controller_status", opt_.timeout_s);
      return kExitNoAnswer;
    }
    msg::ParameterChange m = bc::to_message(c.change);
    const std::uint64_t id = ++next_goal_id_;  // the same id space: unique per session
    m.header().seq(++change_seq_);
    m.header().stamp_ns(realtime_ns());
    m.request_id(id);
    m.source(source_);
    std::unique_lock lock(seen_.m);
    const Clock::time_point deadline =
        Clock::now() +
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt_.timeout_s));
    std::optional<Observed::ChangeAnswer> answer;
    // Re-sent (same request id: the services act on an id once) until the first answer: the
    // topic is volatile, and the first reader matched may be another joint's controller.
    while (!answer && Clock::now() < deadline) {
      if (!seen_.changes.count(id)) {
        lock.unlock();
        change_writer_.write(m);
        lock.lock();
      }
      seen_.cv.wait_until(lock, std::min(deadline, Clock::now() + 500ms), [&] {
        const auto it = seen_.changes.find(id);
        if (it == seen_.changes.end()) return false;
        const auto r = it->second.result;
        if (r == msg::CHANGE_ACCEPTED || r == msg::CHANGE_REFUSED ||
            (r == msg::CHANGE_PENDING && c.change.at_tick != 0)) {
          answer = it->second;
          return true;
        }
        return false;
      });
    }
    lock.unlock();
    if (!answer) {
      std::cerr << fmt::format(
          "bolter-console: {}: no answer from the {} of joint {} within {:g} s\n", c.text, who,
          c.change.joint, opt_.timeout_s);
      return kExitNoAnswer;
    }
    if (answer->result == msg::CHANGE_REFUSED) {
      std::cout << fmt::format("{}: refused: {}", c.text, answer->reason) << std::endl;
      return kExitRejected;
    }
    if (answer->result == msg::CHANGE_PENDING)
      say(fmt::format("{}: accepted, takes effect at tick {}", c.text, answer->tick));
    else if (shaper)
      say(fmt::format("{}: accepted, in effect from tick {}", c.text, answer->tick));
    else
      say(fmt::format("{}: accepted, in effect from tick {} (kp={} kd={} mu={})", c.text,
                      answer->tick, answer->kp, answer->kd, answer->mu));
    return kExitOk;
  }

  // Until a heartbeat of every named service has arrived since this console started (a
  // heartbeat is volatile: a newcomer hears each service within one of its periods).
  int wait_services(const std::vector<std::string>& names, double timeout_s) {
    const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                          std::chrono::duration<double>(timeout_s));
    std::vector<std::string> missing;
    std::unique_lock lock(seen_.m);
    seen_.cv.wait_until(lock, deadline, [&] {
      missing.clear();
      for (const auto& n : names) {
        if (!seen_.heartbeats.contains(n)) missing.push_back(n);
      }
      return missing.empty();
    });
    if (!missing.empty()) {
      std::cerr << fmt::format("bolter-console: no heartbeat of {} within {:g} s\n",
                               fmt::join(missing, ", "), timeout_s);
      return kExitNoAnswer;
    }
    lock.unlock();
    say(fmt::format("services heard: {}", fmt::join(names, ", ")));
    return kExitOk;
  }

  int wait_done(double timeout_s) {
    if (last_goal_ == 0) {
      say("wait-done: no goal sent yet");
      return kExitOk;
    }
    const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                          std::chrono::duration<double>(timeout_s));
    auto next_watch = Clock::now();
    while (true) {
      std::optional<msg::GoalStatus> end;
      {
        std::unique_lock lock(seen_.m);
        seen_.cv.wait_until(lock, std::min(deadline, Clock::now() + 100ms), [&] {
          auto it = seen_.statuses.find(last_goal_);
          if (it == seen_.statuses.end()) return false;
          for (const auto& s : it->second) {
            if (s.state() == msg::GOAL_COMPLETED || s.state() == msg::GOAL_STOPPED ||
                s.state() == msg::GOAL_REJECTED) {
              end = s;
              return true;
            }
          }
          return false;
        });
      }
      if (end) {
        const double t = std::chrono::duration<double>(Clock::now() - sent_at_).count();
        say(fmt::format("goal {} {} at tick {} ({:.2f} s after it was sent){}", last_goal_number_,
                        bolter::goals::state_name(end->state()), end->header().tick(), t,
                        end->reason().size() ? ": " + end->reason().to_string() : ""));
        return kExitOk;
      }
      if (Clock::now() >= deadline) {
        std::cerr << fmt::format("bolter-console: goal {} not completed within {:g} s\n",
                                 last_goal_number_, timeout_s);
        return kExitNoAnswer;
      }
      if (opt_.watch && Clock::now() >= next_watch) {
        watch_line();
        next_watch = Clock::now() + 500ms;
      }
    }
  }

  void pause(std::chrono::duration<double> d) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(d);
    while (Clock::now() < end) {
      if (opt_.watch) watch_line();
      std::this_thread::sleep_for(std::min<Clock::duration>(end - Clock::now(), 500ms));
    }
  }

  std::string joint_name(int j) const {
    if (params_) return params_->joints[static_cast<std::size_t>(j)].name;
    return "joint" + std::to_string(j + 1);
  }

  // One compact line: positions (or setpoints when no plant runs) and the largest error.
  void watch_line() {
    std::lock_guard lock(seen_.m);
    std::string pos;
    double worst = 0.0;
    int worst_joint = 0;
    for (int j = 0; j < 6; ++j) {
      const auto& s = seen_.state[static_cast<std::size_t>(j)];
      const auto& sp = seen_.setpoint[static_cast<std::size_t>(j)];
      const auto& r = seen_.reference[static_cast<std::size_t>(j)];
      pos += s ? fmt::format(" {:.4f}", s->position())
               : (sp ? fmt::format(" {:.4f}*", sp->position()) : std::string(" -"));
      if (s && r && std::abs(r->position() - s->position()) > std::abs(worst)) {
        worst = r->position() - s->position();
        worst_joint = j + 1;
      }
    }
    std::cout << fmt::format("  [{}] x(m):{}{}", state_tick(), pos,
                             worst_joint ? fmt::format(" | max |ref-x| {:.2f} mm (joint {})",
                                                       std::abs(worst) * 1e3, worst_joint)
                                         : std::string())
              << std::endl;
  }

  std::string state_tick() const {  // with seen_.m held
    for (const auto& s : seen_.state) {
      if (s) return fmt::format("tick {}", s->header().tick());
    }
    for (const auto& s : seen_.setpoint) {
      if (s) return fmt::format("setpoint tick {}", s->header().tick());
    }
    return "no data";
  }

  void print_status() {
    // Give the streams a moment to deliver if nothing has arrived yet.
    const auto deadline = Clock::now() + 500ms;
    while (Clock::now() < deadline) {
      {
        std::lock_guard lock(seen_.m);
        bool any = false;
        for (const auto& s : seen_.state) any |= s.has_value();
        for (const auto& s : seen_.setpoint) any |= s.has_value();
        if (any && !seen_.heartbeats.empty()) break;
      }
      std::this_thread::sleep_for(20ms);
    }
    std::lock_guard lock(seen_.m);
    auto num = [](const auto& o, auto get, const char* f) {
      return o ? fmt::format(fmt::runtime(f), get(*o)) : std::string("-");
    };
    std::cout << fmt::format("status ({}):\n", state_tick());
    std::cout << fmt::format("  {:<2} {:<14} {:>10} {:>10} {:>10} {:>10} {:>9}  {}\n", "j", "name",
                             "position", "velocity", "setpoint", "reference", "ref-x mm",
                             "controller");
    for (int j = 0; j < 6; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const auto& s = seen_.state[i];
      const auto& sp = seen_.setpoint[i];
      const auto& r = seen_.reference[i];
      const auto& c = seen_.controller[i];
      std::string err = "-";
      if (c) {
        err = fmt::format("{:+.3f}", c->tracking_error() * 1e3);
      } else if (s && r) {
        err = fmt::format("{:+.3f}", (r->position() - s->position()) * 1e3);
      }
      std::string ctrl = "-";
      if (c) {
        ctrl = fmt::format("{} {}{}{}", bolter::msgs::enum_short_name(c->mode()),
                           c->controller_type().to_string(), c->saturated() ? " SATURATED" : "",
                           c->message().size() ? " (" + c->message().to_string() + ")" : "");
      }
      std::cout << fmt::format(
          "  {:<2} {:<14} {:>10} {:>10} {:>10} {:>10} {:>9}  {}\n", j + 1, joint_name(j),
          num(
              s, [](const msg::JointState& x) { return x.position(); }, "{:.5f}"),
          num(
              s, [](const msg::JointState& x) { return x.velocity(); }, "{:+.4f}"),
          num(
              sp, [](const msg::JointSetpoint& x) { return x.position(); }, "{:.5f}"),
          num(
              r, [](const msg::ShapedReference& x) { return x.position(); }, "{:.5f}"),
          err, ctrl);
    }
    if (seen_.heartbeats.empty()) {
      std::cout << "  services: no heartbeats\n";
    } else {
      std::cout << "  services:\n";
      const auto now = Clock::now();
      for (const auto& [name, beat] : seen_.heartbeats) {
        const double age = std::chrono::duration<double>(now - beat.at).count();
        const bool lost = age > 3.0 * beat.hb.period_s();
        std::cout << fmt::format("    {:<22} {:<5} {:<8} {:.1f} s ago{}  {}\n", name,
                                 lost ? "LOST" : bolter::msgs::enum_short_name(beat.hb.health()),
                                 beat.hb.vendor().to_string(), age, lost ? "" : "",
                                 beat.hb.message().to_string());
      }
    }
    if (last_goal_ != 0) {
      auto it = seen_.statuses.find(last_goal_);
      if (it != seen_.statuses.end() && !it->second.empty()) {
        std::cout << fmt::format("  last goal {}: {}\n", last_goal_number_,
                                 bolter::goals::state_name(it->second.back().state()));
      }
    }
    std::cout << std::flush;
  }

  Options opt_;
  std::optional<bolter::config::Params> params_;
  bt::Participant participant_;
  bt::Writer<msg::OperatorGoal> goal_writer_;
  bt::Writer<msg::ParameterChange> change_writer_;
  bt::Writer<msg::EmergencyStop> estop_writer_;
  bt::Reader<msg::GoalStatus> status_reader_;
  bt::Reader<msg::JointState> state_reader_;
  bt::Reader<msg::ShapedReference> reference_reader_;
  bt::Reader<msg::JointSetpoint> setpoint_reader_;
  bt::Reader<msg::ShaperStatus> shaper_reader_;
  bt::Reader<msg::ControllerStatus> controller_reader_;
  bt::Reader<msg::Heartbeat> heartbeat_reader_;
  Observed seen_;
  std::string source_;
  std::uint64_t next_goal_id_ = 0;
  std::uint64_t change_seq_ = 0;
  std::uint64_t goal_seq_ = 0;
  std::uint64_t estop_seq_ = 0;
  std::uint64_t last_goal_ = 0;
  int goals_sent_ = 0;
  int last_goal_number_ = 0;
  bool planner_matched_ = false;
  Clock::time_point sent_at_{};
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  std::vector<std::string> words;
  CLI::App app{
      "bolter-console: operator console of the bolter arm.\n"
      "  bolter-console [OPTIONS] COMMAND...      one command, e.g. move 0.1 0.2 0.3 0.4 0.5 0.6\n"
      "  bolter-console [OPTIONS] --file FILE     a command file (one command per line)\n"
      "  bolter-console [OPTIONS]                 interactive (commands from stdin)\n"
      "Exit status: 0 ok, 1 a goal was rejected, 2 malformed command or option, 3 no planner."};
  bolter::log::Program log_program{"bolter-console"};
  bolter::log::add_options(app, log_program);
  app.add_option("--file,-f", opt.file, "Command file (scenario), one command per line")
      ->check(CLI::ExistingFile);
  // The shipped parameter file (installed share/bolter/params, or the source tree's deploy/),
  // for joint names when --params is not given.
  try {
    opt.params = (bolter::app::self().data_dir / "params" / "joints.yaml").string();
  } catch (const bolter::app::LayoutError&) {
    opt.params.clear();  // neither installed nor in a build tree: no names unless --params
  }
  app.add_option("--params", opt.params,
                 "Parameter file, for joint names (jog by name, status table)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  bt::add_transport_options(app, opt.transport);
  app.add_option("--timeout", opt.timeout_s,
                 "Seconds to wait for the planner to match and to decide each goal")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--done-timeout", opt.done_timeout_s, "Default timeout of wait-done (s)")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_flag("--watch", opt.watch, "Print a live line every 0.5 s while waiting");
  app.add_flag("--quiet,-q", opt.quiet, "Print only rejections and errors");
  app.add_option("--source", opt.source, "Name sent as OperatorGoal.source");
  app.add_option("command", words, "A command and its arguments (see 'help')");
  app.prefix_command();  // everything after the command word is its arguments (e.g. -0.05)
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  bolter::log::init(log_program);
  for (const auto& w : app.remaining()) words.push_back(w);

  std::optional<bolter::config::Params> params;
  if (!opt.params.empty()) {
    try {
      params = bolter::config::load_params(opt.params);
    } catch (const bolter::config::ConfigError& e) {
      std::cerr << "bolter-console: invalid parameter file:\n" << e.what() << "\n";
      return kExitUsage;
    }
  }

  // Jog by name: the parameter file's joint names in id order.
  std::vector<std::string> joint_names;
  if (params)
    for (const auto& j : params->joints) joint_names.push_back(j.name);

  // The commands to run, all parsed before anything is sent.
  std::vector<bc::Command> commands;
  const bool interactive = words.empty() && opt.file.empty();
  if (!words.empty() && !opt.file.empty()) {
    std::cerr << "bolter-console: give a command or --file, not both\n";
    return kExitUsage;
  }
  if (!words.empty()) {
    std::string line;
    for (const auto& w : words) line += (line.empty() ? "" : " ") + w;
    bc::ParseResult r = bc::parse_command(line, joint_names);
    if (!r.error.empty()) {
      std::cerr << "bolter-console: " << r.error << "\n";
      return kExitUsage;
    }
    if (r.command) commands.push_back(*r.command);
  } else if (!opt.file.empty()) {
    std::ifstream in(opt.file);
    std::stringstream text;
    text << in.rdbuf();
    bc::ParsedFile f = bc::parse_commands(text.str(), opt.file, joint_names);
    if (!f.errors.empty()) {
      for (const auto& e : f.errors) std::cerr << e << "\n";
      std::cerr << "bolter-console: " << f.errors.size()
                << " malformed line(s); nothing was sent\n";
      return kExitUsage;
    }
    commands = std::move(f.commands);
  }

  try {
    bt::ShutdownSignal shutdown;
    Session session(opt, std::move(params));
    if (!interactive) {
      for (const auto& c : commands) {
        if (shutdown.requested()) return kExitUsage;
        const int code = session.run(c);
        if (code != kExitOk) {
          if (c.line)
            std::cerr << fmt::format("bolter-console: stopped at {}:{}\n", opt.file, c.line);
          return code;
        }
      }
      return kExitOk;
    }
    // Interactive (or piped): a prompt on a terminal; piped input stops at the first failure
    // like a file, a terminal session goes on.
    const bool tty = isatty(STDIN_FILENO) == 1;
    int line_no = 0;
    for (std::string line;;) {
      if (tty) std::cout << "bolter> " << std::flush;
      if (!std::getline(std::cin, line) || shutdown.requested()) break;
      ++line_no;
      bc::ParseResult r = bc::parse_command(line, joint_names);
      int code = kExitOk;
      if (!r.error.empty()) {
        std::cerr << (tty ? "" : fmt::format("stdin:{}: ", line_no)) << r.error << "\n";
        code = kExitUsage;
      } else if (r.command) {
        if (r.command->kind == bc::CommandKind::kQuit) break;
        code = session.run(*r.command);
      }
      if (code != kExitOk && !tty) return code;
    }
    return kExitOk;
  } catch (const bt::Error& e) {
    std::cerr << "bolter-console: " << e.what() << "\n";
    return kExitNoAnswer;
  }
}
