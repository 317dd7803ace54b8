// The scenario's side of a run: the start gate, breakpoints (lockstep), goals and their status.
#include <fmt/format.h>

#include <bolter/goals/goals.hpp>
#include <bolter/log/log.hpp>
#include <cmath>

#include "launch.hpp"

namespace bolter::launch_cli {

using namespace std::chrono_literals;

namespace {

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

}  // namespace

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

}  // namespace bolter::launch_cli
