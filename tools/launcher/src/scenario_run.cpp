// The scenario's side of a run: the start gate, breakpoints (lockstep), goals and their status.
#include <fmt/format.h>

#include <bolter/bolting/runner.hpp>
#include <bolter/goals/goals.hpp>
#include <bolter/log/log.hpp>
#include <cmath>
#include <limits>

#include "bolter/planner/planner.hpp"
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
  for (ArmLink& arm : arms_)
    if (st.arm.empty() || st.arm == arm.arm)
      if (!publish_one_goal_and_wait(st, tick, arm)) return false;
  return true;
}

bool Launch::publish_one_goal_and_wait(const bl::ScenarioStep& st, std::uint64_t tick,
                                       ArmLink& arm) {
  const auto id = next_goal_id_++;
  const auto source = fmt::format("bolter-launch:{}", opt_.scenario.filename().string());
  arm.goal_writer.write(make_goal(st, id, tick, ts_, source));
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
                    "running? {} readers {}, {} writers {}): {}",
                    st.line, id, opt_.goal_timeout_s, arm.topic("bolter/goal"),
                    arm.goal_writer.status().matched, arm.topic("bolter/goal_status"),
                    arm.status_reader.status().matched, st.text));
    failed_ = true;
    return false;
  }
  const bool rejected = status->state() == msg::GOAL_REJECTED;
  say(fmt::format("t={:.3f} s goal {}{} '{}': {}{}", static_cast<double>(tick) * ts_, id,
                  arm.arm.empty() || !st.arm.empty() ? "" : " (" + arm.arm + ")", st.text,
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

void Launch::write_event(const std::string& kind, const std::string& text, std::uint64_t tick) {
  msg::RunEvent e;
  e.header().seq(next_event_seq_++);
  e.header().tick(tick);
  e.header().stamp_ns(
      static_cast<std::int64_t>(std::llround(static_cast<double>(tick) * ts_ * 1e9)));
  e.kind(kind.substr(0, 32));
  e.text(text.substr(0, 256));
  event_writer_.write(e);
}

bool Launch::run_scenario() {
  // Releases the pause before `from`: to run freely (RUN_RESUME) or to pause again before `to`.
  auto release = [&](std::uint64_t from, std::optional<std::uint64_t> to) {
    if (from == 0) {  // the run proper starts: what was used before is start-up
      cpu_at_tick0_.clear();
      for (size_t i = 0; i < sup_->size(); ++i)
        cpu_at_tick0_.push_back(sup_->cpu_seconds_so_far(i));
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

  // Pauses the plant before `to` (from the pause before `from`).
  auto step_to = [&](std::uint64_t from, std::uint64_t to) {
    release(from, to);
    if (wait_paused(to, from)) return true;
    if (plant_finished_)
      warn(
          fmt::format("the run ended (its end line) before the plan reached tick {}: move the "
                      "end line later",
                      to));
    failed_ = true;
    return false;
  };
  // The scenario's bolting plans from the pause before `tick`, each hole by hole on its boom
  // (bolting/runner.hpp), the booms' plans side by side: each goal sent at the tick the plant
  // pauses at, its end awaited by stepping the plant to the earliest tick any plan acts at next
  // (deterministic: the steps follow from the planned durations), each confirmation from that
  // boom's next confirm line. The pause the plans end at, or nullopt (failed).
  auto run_plans = [&](std::uint64_t tick) -> std::optional<std::uint64_t> {
    struct Lane {
      Lane(const bl::ScenarioStep* plan_line, ArmLink* link, const bolter::bolting::Plan& plan,
           std::uint64_t start_tick)
          : line(plan_line), arm(link), runner(plan), start(start_tick) {}
      const bl::ScenarioStep* line = nullptr;  // the plan line
      ArmLink* arm = nullptr;
      bolter::bolting::PlanRunner runner;
      std::vector<const bl::ScenarioStep*> confirms;  // this boom's confirm lines, in order
      std::size_t next_confirm = 0;
      std::uint64_t start = 0;                  // the plan line's tick
      std::optional<std::uint64_t> confirm_at;  // the pending confirmation's tick
      std::uint64_t goal = 0;                   // the goal awaited (kWaitGoal)
      std::uint64_t until = 0;                  // the pause its end is looked for at
      int rounds = 0;
      bool started = false, reported = false;
      std::string name() const { return arm->arm.empty() ? "" : arm->arm + " "; }
    };
    std::vector<Lane> lanes;
    for (const auto& st : scenario_->steps) {
      if (st.plan.empty()) continue;
      ArmLink* link = &arms_.front();
      for (ArmLink& a : arms_)
        if (a.arm == st.arm) link = &a;
      Lane l(&st, link, plans_.at(st.arm), goal_tick(st));
      for (const auto& c : scenario_->steps)
        if (c.confirm && c.arm == st.arm) l.confirms.push_back(&c);
      lanes.push_back(std::move(l));
    }
    using Phase = bolter::bolting::PlanRunner::Phase;
    const auto settle = to_tick(bolter::planner::Planner::kSettleS);
    for (;;) {
      bool acted = false, all_done = true;
      for (Lane& l : lanes) {
        auto& runner = l.runner;
        if (runner.phase() == Phase::kFailed) {
          warn(fmt::format("{}plan (scenario line {}): {}", l.name(), l.line->line,
                           runner.describe()));
          failed_ = true;
          return std::nullopt;
        }
        if (runner.phase() == Phase::kDone) {
          if (!l.reported)
            say(fmt::format("plan {}: {} holes drilled", l.line->plan.string(),
                            runner.results().size()));
          l.reported = true;
          continue;
        }
        all_done = false;
        if (tick < l.start) continue;
        if (!l.started)
          say(fmt::format("plan {}: {} holes, boom {}, every hole inside the workspace",
                          l.line->plan.string(), runner.plan().holes.size(), runner.plan().boom));
        l.started = true;
        if (runner.phase() == Phase::kWaitConfirm) {
          if (!l.confirm_at) {
            if (l.next_confirm == l.confirms.size()) {
              warn(fmt::format("scenario line {}: {}{}, but no confirm line is left", l.line->line,
                               l.name(), runner.describe()));
              failed_ = true;
              return std::nullopt;
            }
            l.confirm_at = std::max(tick, to_tick(l.confirms[l.next_confirm]->time_s));
          }
          if (*l.confirm_at != tick) continue;
          say(fmt::format("t={:.3f} s {}confirm (line {}): {}", static_cast<double>(tick) * ts_,
                          l.name(), l.confirms[l.next_confirm]->line, runner.describe()));
          write_event("plan_confirm", l.name() + runner.describe(), tick);
          runner.confirm();
          l.confirm_at.reset();
          ++l.next_confirm;
          acted = true;
          continue;
        }
        if (runner.phase() == Phase::kSend) {
          bl::ScenarioStep g;
          g.goal = runner.goal();
          g.line = l.line->line;
          g.text = runner.describe();
          if (!publish_one_goal_and_wait(g, tick, *l.arm)) return std::nullopt;
          l.goal = last_goal_id();
          msg::GoalStatus decided;
          {
            std::lock_guard lk(seen_.m);
            decided = seen_.goal_status.at(l.goal);
          }
          runner.sent();
          acted = true;
          if (decided.state() == msg::GOAL_REJECTED) {
            runner.finished(false, decided.reason().to_string());
            continue;
          }
          // Completed kSettleS after the motion (planner.hpp); the status may trail the pause.
          l.until =
              tick +
              static_cast<std::uint64_t>(std::ceil(decided.planned_duration_s() / ts_ - 1e-6)) +
              settle + 1;
          l.rounds = 0;
          continue;
        }
        if (tick != l.until) continue;  // kWaitGoal: looked for at the planned pause
        std::optional<msg::GoalStatus> end;
        const auto deadline = Clock::now() + std::chrono::duration<double>(opt_.goal_timeout_s);
        while (!end && !interrupted()) {
          {
            std::lock_guard lk(seen_.m);
            if (auto it = seen_.goal_end.find(l.goal); it != seen_.goal_end.end()) end = it->second;
          }
          // The first pause is planned to see it: wait for it; later ones look once.
          if (end || l.rounds > 0 || Clock::now() > deadline) break;
          pump(2ms);
        }
        if (!end) {
          if (l.rounds == 0)
            warn(
                fmt::format("goal {} had not ended by tick {} (its planned duration plus the "
                            "planner's settle time): stepping on",
                            l.goal, tick));
          if (++l.rounds == 200) {
            warn(fmt::format("scenario line {}: goal {} did not end: {}{}", l.line->line, l.goal,
                             l.name(), runner.describe()));
            failed_ = true;
            return std::nullopt;
          }
          l.until = tick + 50;
          continue;
        }
        const std::string reason = end->reason().to_string();
        say(fmt::format("t={:.3f} s goal {} {} ({})",
                        static_cast<double>(end->header().tick()) * ts_, l.goal,
                        bolter::goals::state_name(end->state()), reason));
        const bool was_positioning = runner.goal().kind == bolter::goals::Kind::kToolPose;
        runner.finished(end->state() == msg::GOAL_COMPLETED, reason);
        acted = true;
        if (was_positioning && !runner.results().empty() && runner.phase() == Phase::kWaitConfirm) {
          const auto& r = runner.results().back();
          const auto text = fmt::format("{}hole {} ({}): {}", l.name(), r.number, r.label, reason);
          say(fmt::format("plan {}", text));
          write_event("plan_hole", text, tick);
        }
      }
      if (all_done) return tick;
      if (acted) continue;  // a plan moved on at this tick: every plan acts here again
      std::uint64_t next = std::numeric_limits<std::uint64_t>::max();
      for (const Lane& l : lanes) {
        if (l.runner.phase() == Phase::kDone) continue;
        if (tick < l.start)
          next = std::min(next, l.start);
        else if (l.runner.phase() == Phase::kWaitConfirm && l.confirm_at)
          next = std::min(next, *l.confirm_at);
        else if (l.runner.phase() == Phase::kWaitGoal)
          next = std::min(next, l.until);
      }
      if (!step_to(tick, next)) return std::nullopt;
      tick = next;
    }
  };

  std::vector<bl::ScenarioStep> steps =
      scenario_ ? scenario_->steps : std::vector<bl::ScenarioStep>{};
  size_t next = 0;
  // Goals need the planner's side matched with ours (its READY only covers its loop topics).
  if (!steps.empty()) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(dep_.ready_timeout_s);
    for (const ArmLink& arm : arms_)
      while (arm.goal_writer.status().matched < 1 || arm.status_reader.status().matched < 1) {
        if (interrupted() || failed_) return false;
        if (Clock::now() > deadline) {
          warn(
              fmt::format("no planner matched on {} ({} readers) and {} ({} writers) within "
                          "{:.1f} s",
                          arm.topic("bolter/goal"), arm.goal_writer.status().matched,
                          arm.topic("bolter/goal_status"), arm.status_reader.status().matched,
                          dep_.ready_timeout_s));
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
      while (next < steps.size() && goal_tick(steps[next]) == b) {
        if (!steps[next].plan.empty()) {  // only plan, confirm and end lines follow
          const auto done = run_plans(b);
          if (!done) return false;
          release(*done, std::nullopt);
          return true;
        }
        if (!publish_goal_and_wait(steps[next++], b)) return false;
      }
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
