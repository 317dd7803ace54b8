// bolter-plant-emulator --params FILE [--mode lockstep|realtime] [--pace F] [--ticks N] ...
//
// Six emulated joints (per-joint models from the parameter file) that publish their state every
// tick and apply the six controllers' valve commands (services/README.md, timing contract):
//   lockstep  tick k+1 is computed once all six commands for tick k are in. Unpaced, the step
//             runs in the command reader's callback (no thread hop); paced (--pace F > 0) or at a
//             breakpoint, the main thread publishes the next tick at its wall-clock time.
//   realtime  the main thread advances at every deadline with the latest command of each joint
//             held, counting late and missing commands.
// Safe state: a joint whose commands stop for more than command_timeout_ticks, or are not
// finite / out of range, is held (valve centred, flags set).
#include <fmt/format.h>
#include <sys/resource.h>
#include <time.h>
#include <bolter/log/log.hpp>

#include <array>
#include <atomic>
#include <bolter/app/notify.hpp>
#include <bolter/msgs.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bolter/plant_emulator/engine.hpp"
#include "bolter/plant_emulator/round_timer.hpp"
#include "bolter/plant_emulator/run_control.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace pe = bolter::plant_emulator;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

// The engine's status bits are the IDL's (command_intake.hpp keeps a DDS-free copy).
static_assert(pe::kAtLowerStop == msg::JOINT_AT_LOWER_STOP);
static_assert(pe::kAtUpperStop == msg::JOINT_AT_UPPER_STOP);
static_assert(pe::kValveHeld == msg::JOINT_VALVE_HELD);
static_assert(pe::kCommandTimeout == msg::JOINT_COMMAND_TIMEOUT);
static_assert(pe::kCommandInvalid == msg::JOINT_COMMAND_INVALID);
static_assert(pe::kSpoolSaturated == msg::JOINT_SPOOL_SATURATED);
static_assert(pe::kEmergencyStop == msg::JOINT_EMERGENCY_STOP);
static_assert(static_cast<int>(pe::RunCommand::kResume) == msg::RUN_RESUME);
static_assert(static_cast<int>(pe::RunCommand::kPause) == msg::RUN_PAUSE);
static_assert(static_cast<int>(pe::RunCommand::kStepToTick) == msg::RUN_STEP_TO_TICK);
static_assert(static_cast<int>(pe::RunCommand::kStop) == msg::RUN_STOP);

namespace {

constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
constexpr std::size_t kRefRing = 8;

struct RefSample {
  std::uint64_t tick = kNone;
  double position = 0.0;
  double unshaped = 0.0;
};

struct Options {
  std::string params_file;
  std::string mode = "lockstep";
  double pace = 0.0;
  std::uint64_t ticks = 0;
  double duration_s = 0.0;
  std::string initial_pose;
  std::string record;
  std::size_t record_max_ticks = 120000;  // 2 min at 1 kHz, 36 MB (rows are reserved up front)
  std::vector<std::uint64_t> breakpoints;
  bool wait_start = false;
  double resend_ms = 20.0;
  double lockstep_timeout_ms = 2000.0;
  int arm_state_every = 10;
  int expect_readers = 1;
  bool observe_references = true;
  bool per_joint_topics = true;
  std::string hot_qos = "no-deadline";
  std::string command_qos = "no-deadline";  // as the controllers' default (their main.cpp)
  std::uint64_t warmup_ticks = 0;  // real time: ticks not counted in on-time share and latency
};

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = t_ns / 1000000000;
  ts.tv_nsec = t_ns % 1000000000;
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

class Emulator {
 public:
  Emulator(const Options& o, pe::Engine engine, bt::Participant& p,
           const bt::ShutdownSignal& shutdown)
      : o_(o),
        engine_(std::move(engine)),
        shutdown_(shutdown),
        control_(o.breakpoints),
        recorder_(o.record.empty() ? 0 : (o.ticks ? o.ticks + 1 : o.record_max_ticks)),
        ts_(engine_.ts_s()),
        lockstep_(o.mode == "lockstep"),
        round_timer_(o.warmup_ticks) {
    // The keyed topic is written only while someone reads it (the controllers read their own
    // per-joint topics): a write without readers still costs the middleware's bookkeeping.
    state_writer_ = p.create_writer<msg::JointState>(
        "bolter/joint_state", bt::WriterOptions{.on_status = [this](const bt::StatusEvent& e) {
          keyed_state_readers_.store(e.status.matched, std::memory_order_relaxed);
        }});
    keyed_state_readers_.store(state_writer_.status().matched);
    if (o.per_joint_topics)
      for (int j = 1; j <= pe::kJointCount; ++j)
        joint_writers_[static_cast<size_t>(j - 1)] =
            p.create_writer<msg::JointState>(bs::joint_topic("bolter/joint_state", j),
                                             bt::WriterOptions{.qos = bs::hot_path_qos(o.hot_qos)});
    arm_writer_ = p.create_writer<msg::ArmState>("bolter/arm_state");
    run_state_writer_ = p.create_writer<msg::RunState>("bolter/run_state");
    for (size_t j = 0; j < pe::kJointCount; ++j) {
      cb_box_.states[j].joint(static_cast<std::uint8_t>(j + 1));
      main_box_.states[j].joint(static_cast<std::uint8_t>(j + 1));
    }
    command_reader_ = p.create_reader<msg::ValveCommand>(
        "bolter/valve_command",
        bt::ReaderOptions<msg::ValveCommand>{
            .qos = bs::hot_path_qos(o.command_qos),
            .on_sample = [this](const msg::ValveCommand& c) { on_command(c); }});
    run_command_reader_ = p.create_reader<msg::RunCommand>(
        "bolter/run_command",
        bt::ReaderOptions<msg::RunCommand>{.on_sample = [this](const msg::RunCommand& c) {
          const auto kind = static_cast<std::size_t>(c.kind());
          const auto& names = bolter::msgs::EnumTraits<msg::RunCommandKind>::kNames;
          if (kind >= names.size()) {
            spdlog::warn("run command {} of unknown kind {}: ignored", c.header().seq(), kind);
            return;
          }
          if (control_.apply(c.header().seq(), static_cast<pe::RunCommand>(kind), c.tick()))
            std::cout << fmt::format("plant_emulator: run command {} {} tick {} from '{}'",
                                     c.header().seq(), names[kind], c.tick(),
                                     c.source().to_string())
                      << std::endl;
        }});
    // The networked emergency stop (supplementary: on a machine the category-0 stop is
    // hard-wired): every valve centred from the next tick on, until released.
    estop_reader_ = p.create_reader<msg::EmergencyStop>(
        "bolter/emergency_stop",
        bt::ReaderOptions<msg::EmergencyStop>{.on_sample = [this](const msg::EmergencyStop& e) {
          if (estop_.exchange(e.engaged()) != e.engaged())
            std::cout << "plant_emulator: emergency stop " << (e.engaged() ? "engaged" : "released")
                      << " by '" << e.source() << "'" << std::endl;
        }});
    if (o.observe_references)
      reference_reader_ = p.create_reader<msg::ShapedReference>(
          "bolter/reference", bt::ReaderOptions<msg::ShapedReference>{
                                  .qos = bs::hot_path_qos("no-deadline"),
                                  .on_sample = [this](const msg::ShapedReference& r) {
                                    const int j = r.joint();
                                    if (j < 1 || j > pe::kJointCount) return;
                                    const auto t = r.header().tick();
                                    refs_[static_cast<size_t>(j - 1)][t % kRefRing].store(
                                        {t, r.position(), r.unshaped_position()});
                                    latest_ref_[static_cast<size_t>(j - 1)].store(
                                        {t, r.position(), r.unshaped_position()});
                                  }});
  }

  bool wait_ready() {
    std::vector<bs::MatchRequirement> reqs = {
        bs::requirement(command_reader_, pe::kJointCount, "bolter/valve_command writers"),
        bs::requirement(state_writer_, o_.expect_readers, "bolter/joint_state readers")};
    if (o_.per_joint_topics)
      for (int j = 1; j <= pe::kJointCount; ++j)
        reqs.push_back(bs::requirement(joint_writers_[static_cast<size_t>(j - 1)], 1,
                                       bs::joint_topic("bolter/joint_state", j) + " readers"));
    return bs::wait_until_ready("plant_emulator", reqs, shutdown_);
  }

  int run() {
    t_start_ns_ = bs::monotonic_ns();  // moved to tick 0 by the run loops
    if (lockstep_)
      run_lockstep();
    else
      run_realtime();
    t_end_ns_ = bs::monotonic_ns();
    return finish();
  }

 private:
  // ------------------------------------------------------------------ shared
  bool limit_reached(std::uint64_t k) const {
    return (o_.ticks > 0 && k >= o_.ticks) || control_.stop_requested();
  }

  // Holds before tick k: tells the launcher (RunState RUN_PAUSED) and waits for its release.
  // Before announcing tick k > 0 it waits (up to 2 s) until it has observed the shaped
  // references of tick k for every joint: then the planner has published setpoint k, so a goal
  // the launcher sends now with header.tick = k is decided at once (services/planner/README.md).
  bool pause_at(std::uint64_t k) {
    if (k > 0 && o_.observe_references) {
      const auto give_up = bs::monotonic_ns() + 2'000'000'000;
      for (;;) {
        bool all = true;
        for (size_t j = 0; j < pe::kJointCount; ++j) {
          RefSample r;
          all &= refs_[j][k % kRefRing].load(r) && r.tick == k;
        }
        if (all) break;
        if (bs::monotonic_ns() > give_up) {
          spdlog::warn("pausing at tick {} without the references of that tick", k);
          break;
        }
        if (shutdown_.wait_for(200us)) return false;
      }
    }
    control_.enter_pause(k);
    publish_run_state(msg::RUN_PAUSED, k);
    while (!control_.released(k))
      if (shutdown_.wait_for(1ms)) return false;
    control_.leave_pause(k);
    if (control_.stop_requested()) return false;
    publish_run_state(msg::RUN_RUNNING, k);
    return true;
  }

  void publish_run_state(msg::RunPhase phase, std::uint64_t k) {
    msg::RunState s;
    s.header().seq(++run_state_seq_);
    s.header().tick(k);
    s.header().stamp_ns(
        static_cast<std::int64_t>(std::llround(static_cast<double>(k) * ts_ * 1e9)));
    s.phase(phase);
    s.command_seq(control_.newest_seq());
    const auto name = bolter::msgs::EnumTraits<msg::RunPhase>::kNames[static_cast<size_t>(phase)];
    s.text(fmt::format("plant emulator {} at tick {}", name, k));
    run_state_writer_.write(s);
    std::cout << "plant_emulator: " << s.text().to_string() << std::endl;
  }

  // Fills the sample messages from a copy of the readings and publishes them (any thread).
  // Samples are reused (no allocation per tick): one outbox per publishing thread.
  struct Outbox {
    std::array<msg::JointState, pe::kJointCount> states;
    msg::ArmState arm;
  };

  void publish(std::uint64_t k, const std::array<pe::JointReading, pe::kJointCount>& rd,
               Outbox& box) {
    auto& msgs = box.states;
    const auto stamp =
        lockstep_ ? static_cast<std::int64_t>(std::llround(static_cast<double>(k) * ts_ * 1e9))
                  : bs::realtime_ns();
    for (size_t j = 0; j < pe::kJointCount; ++j) {
      auto& m = msgs[j];
      m.header().seq(k + 1);
      m.header().tick(k);
      m.header().stamp_ns(stamp);
      m.position(rd[j].position);
      m.velocity(rd[j].velocity);
      m.pressure_a(rd[j].pressure_a);
      m.pressure_b(rd[j].pressure_b);
      m.spool_position(rd[j].spool);
      m.status_flags(rd[j].flags);
      if (joint_writers_[j]) joint_writers_[j].write(m);  // the controller's topic first
      if (keyed_state_readers_.load(std::memory_order_relaxed) > 0) state_writer_.write(m);
    }
    if (o_.arm_state_every > 0 && k % static_cast<std::uint64_t>(o_.arm_state_every) == 0) {
      auto& a = box.arm;
      a.header().seq(k / static_cast<std::uint64_t>(o_.arm_state_every) + 1);
      a.header().tick(k);
      a.header().stamp_ns(stamp);
      for (size_t j = 0; j < pe::kJointCount; ++j) {
        a.position()[j] = rd[j].position;
        a.velocity()[j] = rd[j].velocity;
        RefSample r;
        a.reference()[j] = latest_ref_[j].load(r) ? r.position : std::nan("");
        a.status_flags()[j] = rd[j].flags;
      }
      arm_writer_.write(a);
    }
  }

  // Records tick k's row from its readings and the decisions just applied.
  void record(std::uint64_t k, const std::array<pe::JointReading, pe::kJointCount>& before) {
    if (o_.record.empty()) return;
    pe::Recorder::Row row{};
    row.tick = k;
    row.t_s = static_cast<double>(k) * ts_;
    for (size_t j = 0; j < pe::kJointCount; ++j) {
      RefSample r;
      const bool have = refs_[j][k % kRefRing].load(r) && r.tick == k;
      row.joints[j] = {before[j].position,
                       before[j].velocity,
                       engine_.decisions()[j].spool,
                       have ? r.position : std::nan(""),
                       have ? r.unshaped : std::nan(""),
                       before[j].flags | engine_.decisions()[j].flags};
    }
    recorder_.add(row);
  }

  // ------------------------------------------------------------------ lockstep
  // Steps with what the collector holds (missing joints = nullopt); caller holds lock_.
  void step_locked() {
    std::array<std::optional<pe::ValveInput>, pe::kJointCount> fresh{};
    for (int j = 1; j <= pe::kJointCount; ++j)
      if (collector_.has(j)) fresh[static_cast<size_t>(j - 1)] = collector_.input(j);
    const auto k = engine_.tick();
    const auto before = engine_.readings();
    engine_.set_emergency_stop(estop_.load(std::memory_order_acquire));
    engine_.advance(fresh);
    record(k, before);
    progress_.fetch_add(1, std::memory_order_release);
  }

  // After a step to tick k1 (lock held): publish from here, or hand over to the main thread.
  // Returns true if the caller must publish k1 (after unlocking) from `copy`.
  bool after_step_locked(std::array<pe::JointReading, pe::kJointCount>& copy) {
    const auto k1 = engine_.tick();
    if (limit_reached(k1)) {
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

  void on_command(const msg::ValveCommand& c) {
    const int j = c.joint();
    const pe::ValveInput in{c.state_tick(), c.spool_command(), c.hold()};
    if (!lockstep_) {
      if (j >= 1 && j <= pe::kJointCount) mailboxes_[static_cast<size_t>(j - 1)].store(in);
      round_timer_.on_command(j, in.state_tick, bs::monotonic_ns());
      return;
    }
    lock_.lock();
    const auto r = collector_.offer(j, in);
    if (r == pe::LockstepCollector::Offer::kDuplicate) ++duplicates_;
    if (r == pe::LockstepCollector::Offer::kOtherTick) ++other_tick_;
    bool publish_now = false;
    if (r == pe::LockstepCollector::Offer::kAccepted && collector_.complete() && !done_.load() &&
        handoff_.load() == kNone) {
      step_locked();
      publish_now = after_step_locked(cb_copy_);
    }
    const auto k1 = engine_.tick();
    lock_.unlock();
    if (publish_now) publish(k1, cb_copy_, cb_box_);
  }

  void run_lockstep() {
    std::array<pe::JointReading, pe::kJointCount> copy{};
    const auto pace_ns = o_.pace > 0 ? ts_ * 1e9 / o_.pace : 0.0;
    std::int64_t t0 = 0;  // wall time of tick 0 (pacing)
    auto begin_and_publish = [&](std::uint64_t k) {
      lock_.lock();
      collector_.begin(k);
      handoff_.store(kNone);
      copy = engine_.readings();
      lock_.unlock();
      publish(k, copy, main_box_);
    };
    if (control_.pause_before(0) && !pause_at(0)) return;
    t0 = t_start_ns_ = bs::monotonic_ns();
    begin_and_publish(0);
    auto last_progress = progress_.load();
    auto last_change_ns = bs::monotonic_ns();
    std::int64_t last_resend_ns = last_change_ns;
    while (!shutdown_.requested() && !done_.load() && !control_.stop_requested()) {
      bolter::app::watchdog().kick();
      const auto h = handoff_.load(std::memory_order_acquire);
      if (h != kNone) {
        if (control_.pause_before(h)) {
          if (!pause_at(h)) return;
          t0 = bs::monotonic_ns() - static_cast<std::int64_t>(static_cast<double>(h) * pace_ns);
        } else if (o_.pace > 0) {
          sleep_until_ns(t0 + static_cast<std::int64_t>(static_cast<double>(h) * pace_ns));
        }
        begin_and_publish(h);
        last_change_ns = last_resend_ns = bs::monotonic_ns();
        continue;
      }
      std::this_thread::sleep_for(o_.pace > 0 ? 50us : 1ms);
      const auto p = progress_.load(std::memory_order_acquire);
      const auto now = bs::monotonic_ns();
      if (p != last_progress) {
        last_progress = p;
        last_change_ns = last_resend_ns = now;
        continue;
      }
      // At tick 0 nothing has moved yet: waiting longer for a slow peer costs nothing and keeps
      // the run deterministic (the launcher's stall detection still bounds it).
      const double timeout_ms =
          engine_.tick() == 0 ? std::max(o_.lockstep_timeout_ms, 10000.0) : o_.lockstep_timeout_ms;
      if (static_cast<double>(now - last_change_ns) > timeout_ms * 1e6) {
        // Commands missing for too long: advance with those joints held (counted by the guard).
        lock_.lock();
        bool publish_now = false;
        std::uint64_t k1 = 0;
        if (progress_.load() == p && handoff_.load() == kNone && !done_.load()) {
          ++lockstep_timeouts_;
          std::string missing;
          for (int j = 1; j <= pe::kJointCount; ++j)
            if (!collector_.has(j)) missing += fmt::format(" {}", j);
          std::cerr << fmt::format(
                           "plant_emulator: warning: tick {}: no command from joint(s){} "
                           "within {} ms: advancing with their valves held",
                           engine_.tick(), missing, timeout_ms)
                    << std::endl;
          step_locked();
          publish_now = after_step_locked(copy);
          k1 = engine_.tick();
        }
        lock_.unlock();
        if (publish_now) publish(k1, copy, main_box_);
        continue;
      }
      if (static_cast<double>(now - last_resend_ns) > o_.resend_ms * 1e6) {
        // Re-send the current tick (a lost state or command): the controllers repeat their
        // command for it, which the collector takes only once.
        lock_.lock();
        const bool same = progress_.load() == p && handoff_.load() == kNone;
        const auto k = engine_.tick();
        copy = engine_.readings();
        lock_.unlock();
        if (same) {
          ++resends_;
          publish(k, copy, main_box_);
        }
        last_resend_ns = now;
      }
    }
  }

  // ------------------------------------------------------------------ real time
  void run_realtime() {
    // Real time pauses only before tick 0: a pause later would be a missed deadline.
    if (control_.pause_before(0) && !pause_at(0)) return;
    t_start_ns_ = bs::monotonic_ns();
    const auto period_ns = static_cast<std::int64_t>(std::llround(ts_ * 1e9));
    std::array<std::uint64_t, pe::kJointCount> seen{};
    auto copy = engine_.readings();
    round_timer_.begin(0, bs::monotonic_ns());
    publish(0, copy, main_box_);
    std::int64_t next = bs::monotonic_ns();
    while (!shutdown_.requested()) {
      bolter::app::watchdog().kick();
      next += period_ns;
      sleep_until_ns(next);
      const auto k = engine_.tick();
      std::array<std::optional<pe::ValveInput>, pe::kJointCount> fresh{};
      bool all_on_time = true;
      for (size_t j = 0; j < pe::kJointCount; ++j) {
        const auto s = mailboxes_[j].load();
        if (s && s->version != seen[j]) {
          seen[j] = s->version;
          fresh[j] = s->input;
          if (s->input.state_tick < k) {
            ++late_[j];
            all_on_time = false;
          }
        } else {
          ++missing_[j];
          all_on_time = false;
        }
      }
      if (all_on_time && k >= o_.warmup_ticks) ++on_time_ticks_;
      const auto before = engine_.readings();
      engine_.set_emergency_stop(estop_.load(std::memory_order_acquire));
      engine_.advance(fresh);
      record(k, before);
      if (limit_reached(engine_.tick())) break;
      copy = engine_.readings();
      round_timer_.begin(engine_.tick(), bs::monotonic_ns());
      publish(engine_.tick(), copy, main_box_);
      const auto now = bs::monotonic_ns();
      if (now > next + period_ns) {
        ++overruns_;
        next = now;  // do not try to catch up a burst of ticks
      }
    }
    // Commands of the last ticks may still be on their way: give them 50 ms, then close.
    shutdown_.wait_for(50ms);
    round_timer_.finish();
  }

  // ------------------------------------------------------------------ end
  int finish() {
    // Let the callback finish any step in flight before reading the counters.
    lock_.lock();
    const auto ticks = engine_.tick();
    lock_.unlock();
    publish_run_state(msg::RUN_ENDED, ticks);
    const double wall = static_cast<double>(t_end_ns_ - t_start_ns_) * 1e-9;
    std::string per_joint;
    std::uint64_t invalid = 0, timeouts = 0, missing = 0, late = 0;
    for (int j = 1; j <= pe::kJointCount; ++j) {
      const auto& g = engine_.guard(j).counters();
      const auto idx = static_cast<size_t>(j - 1);
      const auto miss = lockstep_ ? g.missing : missing_[idx];
      per_joint += fmt::format(" j{}:late={},missing={},invalid={},timeout_ticks={}", j,
                               lockstep_ ? 0 : late_[idx], miss, g.invalid, g.timeouts);
      invalid += g.invalid;
      timeouts += g.timeouts;
      missing += miss;
      late += lockstep_ ? 0 : late_[idx];
    }
    std::cout << fmt::format(
                     "SUMMARY plant_emulator mode={} ticks={} wall_s={:.6f} ticks_per_s={:.1f} "
                     "resends={} lockstep_timeouts={} duplicates={} other_tick={} late={} "
                     "missing={} invalid={} timeout_ticks={} on_time_ticks={} overruns={} "
                     "estop_ticks={} recorded={} record_dropped={}",
                     o_.mode, ticks, wall, wall > 0 ? static_cast<double>(ticks) / wall : 0.0,
                     resends_, lockstep_timeouts_, duplicates_, other_tick_, late, missing, invalid,
                     timeouts, lockstep_ ? ticks : on_time_ticks_, overruns_,
                     engine_.emergency_stop_ticks(), recorder_.size(), recorder_.dropped())
              << std::endl;
    std::cout << "plant_emulator: per joint:" << per_joint << std::endl;
    if (!lockstep_) {
      // The real-time figures: the share of ticks with all six commands on time and the
      // latency from publishing a tick's states to holding all six commands computed from them.
      const auto r = round_timer_.summary();
      const auto measured = ticks > o_.warmup_ticks ? ticks - o_.warmup_ticks : 0;
      std::cout << fmt::format(
                       "SUMMARY plant_emulator realtime: measured_ticks={} on_time_ticks={} "
                       "on_time_pct={:.3f} rounds_timed={} rounds_incomplete={} "
                       "latency_p50_us={:.1f} latency_p99_us={:.1f} latency_max_us={:.1f}",
                       measured, on_time_ticks_,
                       measured ? 100.0 * static_cast<double>(on_time_ticks_) /
                                      static_cast<double>(measured)
                                : 0.0,
                       r.timed, r.incomplete, r.p50_us, r.p99_us, r.max_us)
                << std::endl;
    }
    if (!o_.record.empty()) {
      if (const auto err = recorder_.write_csv(o_.record); !err.empty()) {
        spdlog::error("{}", err);
        return 1;
      }
      std::cout << "plant_emulator: wrote " << recorder_.size() << " ticks to " << o_.record
                << std::endl;
    }
    return 0;
  }

  const Options& o_;
  pe::Engine engine_;
  const bt::ShutdownSignal& shutdown_;
  pe::RunControl control_;
  pe::Recorder recorder_;
  double ts_;
  bool lockstep_;

  bt::Writer<msg::JointState> state_writer_;
  std::array<bt::Writer<msg::JointState>, pe::kJointCount> joint_writers_;
  bt::Writer<msg::ArmState> arm_writer_;
  bt::Writer<msg::RunState> run_state_writer_;
  bt::Reader<msg::ValveCommand> command_reader_;
  bt::Reader<msg::RunCommand> run_command_reader_;
  bt::Reader<msg::EmergencyStop> estop_reader_;
  bt::Reader<msg::ShapedReference> reference_reader_;

  bs::SpinFlag lock_;
  pe::LockstepCollector collector_;
  std::array<pe::CommandMailbox, pe::kJointCount> mailboxes_;
  std::array<std::array<bs::SeqLockBox<RefSample>, kRefRing>, pe::kJointCount> refs_;
  std::array<bs::SeqLockBox<RefSample>, pe::kJointCount> latest_ref_;
  std::atomic<std::uint64_t> progress_{0};
  std::atomic<std::uint64_t> handoff_{kNone};
  std::atomic<bool> done_{false};
  std::atomic<bool> estop_{false};  // bolter/emergency_stop: every valve centred while set
  std::atomic<int> keyed_state_readers_{0};
  Outbox cb_box_, main_box_;
  std::array<pe::JointReading, pe::kJointCount> cb_copy_{};
  std::uint64_t run_state_seq_ = 0;

  std::uint64_t resends_ = 0, lockstep_timeouts_ = 0, duplicates_ = 0, other_tick_ = 0;
  std::uint64_t on_time_ticks_ = 0, overruns_ = 0;
  pe::RoundTimer round_timer_;
  std::array<std::uint64_t, pe::kJointCount> late_{}, missing_{};
  // wall_s / ticks_per_s: from publishing tick 0 (after the launcher's resume at a tick-0
  // breakpoint, which is start-up, not stepping; the floor loops measure from tick 0 too).
  std::int64_t t_start_ns_ = 0, t_end_ns_ = 0;
};

int run(int argc, char** argv) {
  CLI::App app{"bolter-plant-emulator: six emulated joints, lockstep or real time"};
  bolter::log::Program log_program{"bolter-plant-emulator"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  bs::RtOptions rt;
  bs::add_rt_options(app, rt);
  Options o;
  std::string breakpoints;
  app.add_option("--params", o.params_file, "Per-joint parameter file (deploy/params/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mode", o.mode, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--pace", o.pace, "Lockstep pacing: 1.0 = real time, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  auto* ticks = app.add_option("--ticks", o.ticks, "Stop after this many ticks (0 = never)");
  app.add_option("--duration", o.duration_s, "Stop after this much simulated time, s")
      ->check(CLI::NonNegativeNumber)
      ->excludes(ticks);
  app.add_option("--initial-pose", o.initial_pose,
                 "Start at this named pose of the parameter file (default: 'home' if it exists, "
                 "else mid-range)");
  app.add_option("--record", o.record, "Write a per-tick CSV here at exit (%.17g)");
  app.add_option("--record-max-ticks", o.record_max_ticks,
                 "Recording capacity when --ticks is not given")
      ->check(CLI::PositiveNumber);
  app.add_option("--breakpoints", breakpoints,
                 "Comma-separated ticks to pause before (bolter/run_command releases), e.g. 0,1500");
  app.add_option("--warmup-ticks", o.warmup_ticks,
                 "Real time: leave the first N ticks out of the on-time share and the latency");
  app.add_flag("--wait-start", o.wait_start, "Pause before tick 0 until a RUN_RESUME run command");
  app.add_option("--resend-ms", o.resend_ms, "Lockstep: re-send the state after this wait, ms")
      ->check(CLI::PositiveNumber);
  app.add_option("--lockstep-timeout-ms", o.lockstep_timeout_ms,
                 "Lockstep: advance with missing joints held after this wait, ms")
      ->check(CLI::PositiveNumber);
  app.add_option("--arm-state-every", o.arm_state_every,
                 "Publish ArmState every N ticks (0 = never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--expect-readers", o.expect_readers,
                 "bolter/joint_state (keyed) readers to wait for before READY (default 1: the "
                 "planner; with --topics keyed add the six controllers)")
      ->check(CLI::NonNegativeNumber);
  std::string layout_name = "per-joint";
  app.add_option("--topics", layout_name,
                 "per-joint: also publish bolter/joint_state/<j> for the controllers (default); "
                 "keyed: only the catalogue topic")
      ->check(CLI::IsMember({"per-joint", "keyed"}));
  app.add_flag("!--no-observe-references", o.observe_references,
               "Do not subscribe to bolter/reference (no r/sp columns, ArmState.reference NaN)");
  app.add_option(
         "--command-qos", o.command_qos,
         "QoS of bolter/valve_command: control (the catalogue's: 3 ms deadline) | no-deadline "
         "(default) | reliable | reliable-no-deadline; the same in the controllers")
      ->check(CLI::IsMember(bs::hot_path_qos_names()));
  app.add_option("--hot-qos", o.hot_qos,
                 "QoS of the hot-path endpoints: control (best-effort) | no-deadline | reliable | "
                 "reliable-no-deadline; the same in every process of a deployment")
      ->check(CLI::IsMember(bs::hot_path_qos_names()));
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  o.per_joint_topics = layout_name == "per-joint";

  for (size_t pos = 0; pos < breakpoints.size();) {
    const auto comma = breakpoints.find(',', pos);
    const auto tok =
        breakpoints.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? breakpoints.size() : comma + 1;
    if (tok.empty()) continue;
    try {
      size_t used = 0;
      const auto v = std::stoull(tok, &used);
      if (used != tok.size()) throw std::invalid_argument(tok);
      o.breakpoints.push_back(v);
    } catch (const std::exception&) {
      std::cerr << "bolter-plant-emulator: error: --breakpoints: '" << tok
                << "' is not a tick number" << std::endl;
      return 2;
    }
  }

  if (o.wait_start) o.breakpoints.push_back(0);

  bt::ShutdownSignal shutdown;
  bolter::config::Params params;
  std::optional<pe::Engine> engine;
  double ts = 0.0;
  try {
    params = bolter::config::load_params(o.params_file);
    ts = params.sample_time_s();
    if (o.duration_s > 0) o.ticks = static_cast<std::uint64_t>(std::llround(o.duration_s / ts));
    if (o.initial_pose.empty() && params.find_pose("home")) o.initial_pose = "home";
    const auto x0 = bs::initial_positions(params, o.initial_pose);
    std::array<std::optional<pe::JointModel>, pe::kJointCount> models;
    std::array<int, pe::kJointCount> timeout_ticks{};  // each joint's own
    for (int j = 1; j <= pe::kJointCount; ++j) {
      const auto setup = bs::joint_setup(params.joint(j), bs::WithShaper::kNo);
      const auto idx = static_cast<size_t>(j - 1);
      timeout_ticks[idx] = setup.timeouts.command_timeout_ticks;
      if (setup.cylinder)
        models[idx] = pe::JointModel::nonlinear(*setup.cylinder, ts, x0[idx]);
      else
        models[idx] = pe::JointModel::linear(setup.design_plant, ts, x0[idx]);
      std::cout << fmt::format("plant_emulator: joint {} ({}): {} model, x0 = {} m", j, setup.name,
                               setup.cylinder ? "nonlinear cylinder" : "linear eq. 1", x0[idx])
                << std::endl;
    }
    engine.emplace(std::array<pe::JointModel, pe::kJointCount>{*models[0], *models[1], *models[2],
                                                               *models[3], *models[4], *models[5]},
                   timeout_ticks, ts);
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::cout << fmt::format("plant_emulator: {} mode, Ts = {} s{}{}", o.mode, ts,
                           o.pace > 0 ? fmt::format(", paced x{}", o.pace) : "",
                           o.ticks ? fmt::format(", {} ticks", o.ticks) : "")
            << std::endl;
  std::cout << "plant_emulator: " << bs::describe(bs::apply_rt_options(rt)) << std::endl;

  try {
    popts.name = "plant_emulator";
    popts.extra_topics = bs::per_joint_topics();
    auto participant = bt::Participant::create(popts);
    bs::Heartbeat heartbeat(participant, "plant_emulator", 1.0);
    Emulator emu(o, std::move(*engine), participant, shutdown);
    std::atomic<bool> stop_beat{false};
    std::thread beat([&] {
      while (!stop_beat.load() && !shutdown.wait_for(1s)) heartbeat.beat(msg::HEALTH_OK, "");
    });
    int rc = 0;
    if (emu.wait_ready()) rc = emu.run();
    stop_beat = true;
    beat.join();
    return rc;
  } catch (const bt::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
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
