// The console's session: publishing goals, parameter changes and emergency stops, and waiting
// for the planner's, the controllers' and the shaper's answers.
#include "session.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <time.h>
#include <unistd.h>

#include <bolter/goals/goals.hpp>
#include <iostream>
#include <thread>

namespace bolter::console_cli {

using namespace std::chrono_literals;

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

Session::Session(const Options& opt, std::optional<bolter::config::Params> params)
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
  rs.on_sample = [this](const msg::ShapedReference& s) { store_keyed(seen_, seen_.reference, s); };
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
  bt::ReaderOptions<msg::PlantStatus> ps;
  ps.on_sample = [this](const msg::PlantStatus& s) {
    if (s.change_id() == 0) return;
    {
      std::lock_guard lock(seen_.m);
      seen_.changes[s.change_id()] = {s.change_result(), s.change_tick(),
                                      s.change_reason().to_string()};
      seen_.changes[s.change_id()].force_n = s.force_n();
    }
    seen_.cv.notify_all();
  };
  plant_reader_ = participant_.create_reader<msg::PlantStatus>("bolter/plant_status", ps);
  bt::ReaderOptions<msg::Heartbeat> hs;
  hs.on_sample = [this](const msg::Heartbeat& h) {
    {
      std::lock_guard lock(seen_.m);
      seen_.heartbeats[h.service().to_string()] = {h, Clock::now()};
    }
    seen_.cv.notify_all();
  };
  heartbeat_reader_ = participant_.create_reader<msg::Heartbeat>("bolter/heartbeat", hs);
  authority_writer_ = participant_.create_writer<msg::AuthorityRequest>("bolter/authority_request");
  bt::ReaderOptions<msg::AuthorityState> as;
  as.on_sample = [this](const msg::AuthorityState& a) {
    {
      std::lock_guard lock(seen_.m);
      seen_.authority = a;
      if (a.decision_request_id() != 0)
        seen_.authority_answers[{a.decision_station().to_string(), a.decision_request_id()}] = a;
    }
    seen_.cv.notify_all();
  };
  authority_reader_ = participant_.create_reader<msg::AuthorityState>("bolter/authority_state", as);
  // Ids above every earlier session's (the planner ignores ids it has seen from a source,
  // and status history of other sessions must not match ours).
  next_goal_id_ = static_cast<std::uint64_t>(realtime_ns() / 1000);
  authority_id_ = next_goal_id_;  // increasing across sessions of one station name, too
  source_ = opt.source.empty() ? fmt::format("bolter-console:{}", getpid()) : opt.source;
  keepalive_thread_ = std::thread([this] { keepalive_loop(); });
}

Session::~Session() {
  release_on_exit();
  keepalive_run_ = false;
  seen_.cv.notify_all();
  if (keepalive_thread_.joinable()) keepalive_thread_.join();
  // Readers first: no callback may run into a half-destroyed session.
  authority_reader_ = {};
  status_reader_ = {};
  state_reader_ = {};
  reference_reader_ = {};
  setpoint_reader_ = {};
  controller_reader_ = {};
  shaper_reader_ = {};
  plant_reader_ = {};
  heartbeat_reader_ = {};
}

int Session::run(const bc::Command& c) {
  switch (c.kind) {
    case bc::CommandKind::kGoal:
      return c.goal.kind == bolter::goals::Kind::kEstop ? send_estop(c.goal.engage) : send_goal(c);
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
    case bc::CommandKind::kAuthority:
      return authority(c.authority);
    case bc::CommandKind::kPlan:
      return start_plan(c.file);
    case bc::CommandKind::kConfirm:
      return confirm_plan();
    case bc::CommandKind::kHelp:
      std::cout << bc::help_text();
      return kExitOk;
    case bc::CommandKind::kQuit:
      return kExitOk;
  }
  return kExitOk;
}

bt::Participant Session::make_participant(const Options& opt) {
  bt::ParticipantOptions popt = opt.transport;
  if (popt.name == "bolter") popt.name = "console";
  return bt::Participant::create(popt);
}

int Session::send_estop(bool engage) {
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

void Session::say(const std::string& line) const {
  if (!opt_.quiet) std::cout << line << std::endl;
}

bool Session::ensure_planner() {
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

int Session::send_goal(const bc::Command& c) {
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
  goal_accepted_ = true;
  // A tool-space goal's accepted reason is the path the planner chose (straight or joint space).
  say(fmt::format("goal {} accepted: {} (planned {:.3f} s){}", number, c.text,
                  decision->planned_duration_s(),
                  decision->reason().size() ? ": " + decision->reason().to_string() : ""));
  return kExitOk;
}

int Session::send_change(const bc::Command& c) {
  using Kind = bc::ParameterChange::Kind;
  const bool shaper = c.change.kind == Kind::kShaper;
  const bool plant = c.change.kind == Kind::kLoad;
  const char* who = shaper ? "shaper" : plant ? "plant emulator" : "joint controller";
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(opt_.timeout_s));
  if (!change_writer_.wait_for_matched(1, timeout) ||
      !(shaper  ? shaper_reader_.wait_for_matched(1, timeout)
        : plant ? plant_reader_.wait_for_matched(1, timeout)
                : controller_reader_.wait_for_matched(1, timeout))) {
    std::cerr << fmt::format(
        "bolter-console: no {} matched bolter/parameter_change and {} within {:g} s\n", who,
        shaper  ? "bolter/shaper_status"
        : plant ? "bolter/plant_status"
                : "bolter/controller_status",
        opt_.timeout_s);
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
  else if (shaper || c.change.kind == Kind::kFeedForward)
    say(fmt::format("{}: accepted, in effect from tick {}", c.text, answer->tick));
  else if (plant)
    say(fmt::format("{}: accepted, in effect from tick {} (force {} N)", c.text, answer->tick,
                    answer->force_n));
  else
    say(fmt::format("{}: accepted, in effect from tick {} (kp={} kd={} mu={})", c.text,
                    answer->tick, answer->kp, answer->kd, answer->mu));
  return kExitOk;
}

int Session::wait_services(const std::vector<std::string>& names, double timeout_s) {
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

int Session::wait_done(double timeout_s) {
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

void Session::pause(std::chrono::duration<double> d) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(d);
  while (Clock::now() < end) {
    if (opt_.watch) watch_line();
    std::this_thread::sleep_for(std::min<Clock::duration>(end - Clock::now(), 500ms));
  }
}

}  // namespace bolter::console_cli
