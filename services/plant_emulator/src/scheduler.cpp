#include "bolter/plant_emulator/scheduler.hpp"

#include <fmt/format.h>

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <optional>
#include <string>

namespace bolter::plant_emulator {

namespace {

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = t_ns / 1000000000;
  ts.tv_nsec = t_ns % 1000000000;
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

std::int64_t monotonic_now_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

bool Scheduler::hold(std::uint64_t k) {
  if (!port_.prepare_hold(k)) return false;
  control_.enter_pause(k);
  port_.run_state(RunPhase::kPaused, k);
  while (!control_.released(k))
    if (port_.wait_ns(1'000'000)) return false;
  control_.leave_pause(k);
  if (control_.stop_requested()) return false;
  port_.run_state(RunPhase::kRunning, k);
  return true;
}

// ------------------------------------------------------------------ lockstep

// Every command of the tick is held (and, leaving tick 0, tick 1's references were seen:
// PlantPort::first_references_seen); caller holds lock_.
bool LockstepScheduler::ready_locked() {
  return collector_.complete() &&
         (engine_.tick() != 0 || !wait_first_references_.load(std::memory_order_relaxed) ||
          port_.first_references_seen());
}

// Steps with what the collector holds (missing joints = nullopt); caller holds lock_.
void LockstepScheduler::step_locked() {
  std::array<std::optional<ValveInput>, kJointCount> fresh{};
  for (int j = 1; j <= kJointCount; ++j)
    if (collector_.has(j)) fresh[static_cast<std::size_t>(j - 1)] = collector_.input(j);
  const auto k = engine_.tick();
  const auto before = engine_.readings();
  engine_.set_emergency_stop(port_.emergency_stop());
  engine_.advance(fresh);
  port_.stepped(k, before);
  progress_.fetch_add(1, std::memory_order_release);
}

// After a step to tick k1 (lock held): publish from here, or hand over to run()'s thread.
// Returns true if the caller must publish k1 (after unlocking) from `copy`.
bool LockstepScheduler::after_step_locked(Readings& copy) {
  const auto k1 = engine_.tick();
  if (end_reached(k1)) {
    done_.store(true);
    return false;
  }
  if (o_.pace > 0 || control_.pause_before(k1)) {
    handoff_.store(k1, std::memory_order_release);
    return false;
  }
  collector_.begin(k1);
  copy = engine_.readings();
  return true;
}

void LockstepScheduler::on_command(int joint, const ValveInput& in) {
  lock_.lock();
  const auto r = collector_.offer(joint, in);
  if (r == LockstepCollector::Offer::kDuplicate) ++c_.duplicates;
  if (r == LockstepCollector::Offer::kOtherTick) ++c_.other_tick;
  bool publish_now = false;
  if (r == LockstepCollector::Offer::kAccepted && ready_locked() && !done_.load() &&
      handoff_.load() == kNone) {
    step_locked();
    publish_now = after_step_locked(cb_copy_);
  }
  const auto k1 = engine_.tick();
  lock_.unlock();
  if (publish_now) port_.publish(k1, cb_copy_, Publisher::kCallback);
}

std::uint64_t LockstepScheduler::settled_tick() {
  lock_.lock();
  const auto k = engine_.tick();
  lock_.unlock();
  return k;
}

void LockstepScheduler::begin_and_publish(std::uint64_t k) {
  lock_.lock();
  collector_.begin(k);
  handoff_.store(kNone);
  main_copy_ = engine_.readings();
  lock_.unlock();
  port_.publish(k, main_copy_, Publisher::kMain);
}

// Tick 0's commands may all be held before tick 1's references are seen: then run()'s thread
// steps once they are (a later tick is stepped by the command that completes it).
void LockstepScheduler::step_when_ready() {
  lock_.lock();
  bool publish_now = false;
  if (engine_.tick() == 0 && ready_locked() && handoff_.load() == kNone && !done_.load()) {
    step_locked();
    publish_now = after_step_locked(main_copy_);
  }
  const auto k1 = engine_.tick();
  lock_.unlock();
  if (publish_now) port_.publish(k1, main_copy_, Publisher::kMain);
}

// Commands missing for too long: advance with those joints held (counted by the guard).
void LockstepScheduler::advance_missing(std::uint64_t progress, double timeout_ms) {
  lock_.lock();
  bool publish_now = false;
  std::uint64_t k1 = 0;
  if (progress_.load() == progress && handoff_.load() == kNone && !done_.load()) {
    ++c_.lockstep_timeouts;
    std::string missing;
    for (int j = 1; j <= kJointCount; ++j)
      if (!collector_.has(j)) missing += fmt::format(" {}", j);
    // fmt, not a std::string + chain: GCC 12 at -O3 warns falsely on those (-Wrestrict).
    if (missing.empty())  // every command held: tick 0 without tick 1's references
      port_.warn(fmt::format("tick 0: the references of tick 1 not seen within {} ms: advancing",
                             static_cast<long long>(timeout_ms)));
    else
      port_.warn(fmt::format(
          "tick {}: no command from joint(s){} within {} ms: advancing with their valves held",
          engine_.tick(), missing, static_cast<long long>(timeout_ms)));
    step_locked();
    publish_now = after_step_locked(main_copy_);
    k1 = engine_.tick();
  }
  lock_.unlock();
  if (publish_now) port_.publish(k1, main_copy_, Publisher::kMain);
}

void LockstepScheduler::run() {
  const double pace_ns = o_.pace > 0 ? engine_.ts_s() * 1e9 / o_.pace : 0.0;
  if (control_.pause_before(0) && !hold(0)) return;
  std::int64_t t0 = start_ns_ = monotonic_now_ns();  // wall time of tick 0 (pacing)
  wait_first_references_ = port_.observes_references();
  begin_and_publish(0);
  auto last_progress = progress_.load();
  auto last_change_ns = monotonic_now_ns();
  std::int64_t last_resend_ns = last_change_ns;
  while (!port_.shutdown_requested() && !done_.load() && !control_.stop_requested()) {
    port_.kick();
    const auto h = handoff_.load(std::memory_order_acquire);
    if (h != kNone) {
      if (control_.pause_before(h)) {
        if (!hold(h)) return;
        t0 = monotonic_now_ns() - static_cast<std::int64_t>(static_cast<double>(h) * pace_ns);
      } else if (o_.pace > 0) {
        sleep_until_ns(t0 + static_cast<std::int64_t>(static_cast<double>(h) * pace_ns));
      }
      begin_and_publish(h);
      last_change_ns = last_resend_ns = monotonic_now_ns();
      continue;
    }
    port_.wait_ns(o_.pace > 0 ? 50'000 : 1'000'000);
    step_when_ready();
    const auto p = progress_.load(std::memory_order_acquire);
    const auto now = monotonic_now_ns();
    if (p != last_progress) {
      last_progress = p;
      last_change_ns = last_resend_ns = now;
      continue;
    }
    // At tick 0 nothing has moved yet: waiting longer for a slow peer costs nothing and keeps
    // the run deterministic (the launcher's stall detection still bounds it).
    const double timeout_ms =
        settled_tick() == 0 ? std::max(o_.lockstep_timeout_ms, 10000.0) : o_.lockstep_timeout_ms;
    if (static_cast<double>(now - last_change_ns) > timeout_ms * 1e6) {
      advance_missing(p, timeout_ms);
      continue;
    }
    if (static_cast<double>(now - last_resend_ns) > o_.resend_ms * 1e6) {
      // Re-send the current tick (a lost state or command): the controllers repeat their
      // command for it, which the collector takes only once.
      lock_.lock();
      const bool same = progress_.load() == p && handoff_.load() == kNone;
      const auto k = engine_.tick();
      main_copy_ = engine_.readings();
      lock_.unlock();
      if (same) {
        ++c_.resends;
        port_.publish(k, main_copy_, Publisher::kMain);
      }
      last_resend_ns = now;
    }
  }
}

// ------------------------------------------------------------------ real time

void RealtimeScheduler::on_command(int joint, const ValveInput& in) {
  if (joint >= 1 && joint <= kJointCount) mailboxes_[static_cast<std::size_t>(joint - 1)].store(in);
  round_timer_.on_command(joint, in.state_tick, monotonic_now_ns());
}

void RealtimeScheduler::run() {
  if (control_.pause_before(0) && !hold(0)) return;
  start_ns_ = monotonic_now_ns();
  const auto period_ns = static_cast<std::int64_t>(std::llround(engine_.ts_s() * 1e9));
  std::array<std::uint64_t, kJointCount> seen{};
  Readings copy = engine_.readings();
  round_timer_.begin(0, monotonic_now_ns());
  port_.publish(0, copy, Publisher::kMain);
  std::int64_t next = monotonic_now_ns();
  while (!port_.shutdown_requested()) {
    port_.kick();
    next += period_ns;
    sleep_until_ns(next);
    const auto k = engine_.tick();
    std::array<std::optional<ValveInput>, kJointCount> fresh{};
    bool all_on_time = true;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto s = mailboxes_[j].load();
      if (s && s->version != seen[j]) {
        seen[j] = s->version;
        fresh[j] = s->input;
        if (s->input.state_tick < k) {
          ++c_.late[j];
          all_on_time = false;
        }
      } else {
        ++c_.missing[j];
        all_on_time = false;
      }
    }
    if (all_on_time && k >= o_.warmup_ticks) ++c_.on_time_ticks;
    const auto before = engine_.readings();
    engine_.set_emergency_stop(port_.emergency_stop());
    engine_.advance(fresh);
    port_.stepped(k, before);
    if (end_reached(engine_.tick())) break;
    copy = engine_.readings();
    round_timer_.begin(engine_.tick(), monotonic_now_ns());
    port_.publish(engine_.tick(), copy, Publisher::kMain);
    const auto now = monotonic_now_ns();
    if (now > next + period_ns) {
      ++c_.overruns;
      next = now;  // do not try to catch up a burst of ticks
    }
  }
  // Commands of the last ticks may still be on their way: give them 50 ms, then close.
  port_.wait_ns(50'000'000);
  round_timer_.finish();
}

}  // namespace bolter::plant_emulator
