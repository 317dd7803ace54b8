#include "emulator.hpp"

#include <fmt/format.h>
#include <bolter/log/log.hpp>

#include <bolter/app/notify.hpp>
#include <bolter/msgs.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>

#include "bolter/services/joint_setup.hpp"
#include "bolter/services/parameter_change.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bolter::plant_emulator {

namespace bs = bolter::services;
namespace bt = bolter::transport;
using namespace std::chrono_literals;

// The engine's status bits and the run control's values are the IDL's (the library keeps
// DDS-free copies).
static_assert(kAtLowerStop == msg::JOINT_AT_LOWER_STOP);
static_assert(kAtUpperStop == msg::JOINT_AT_UPPER_STOP);
static_assert(kValveHeld == msg::JOINT_VALVE_HELD);
static_assert(kCommandTimeout == msg::JOINT_COMMAND_TIMEOUT);
static_assert(kCommandInvalid == msg::JOINT_COMMAND_INVALID);
static_assert(kSpoolSaturated == msg::JOINT_SPOOL_SATURATED);
static_assert(kEmergencyStop == msg::JOINT_EMERGENCY_STOP);
static_assert(static_cast<int>(RunCommand::kResume) == msg::RUN_RESUME);
static_assert(static_cast<int>(RunCommand::kPause) == msg::RUN_PAUSE);
static_assert(static_cast<int>(RunCommand::kStepToTick) == msg::RUN_STEP_TO_TICK);
static_assert(static_cast<int>(RunCommand::kStop) == msg::RUN_STOP);
static_assert(static_cast<int>(RunPhase::kPaused) == msg::RUN_PAUSED);
static_assert(static_cast<int>(RunPhase::kRunning) == msg::RUN_RUNNING);
static_assert(static_cast<int>(RunPhase::kEnded) == msg::RUN_ENDED);

Emulator::Emulator(const Options& o, Engine engine, bt::Participant& p,
                   const bt::ShutdownSignal& shutdown)
    : o_(o),
      engine_(std::move(engine)),
      shutdown_(shutdown),
      control_(o.breakpoints),
      recorder_(o.record.empty() ? 0 : (o.ticks ? o.ticks + 1 : o.record_max_ticks)),
      ts_(engine_.ts_s()),
      lockstep_(o.mode == "lockstep") {
  const SchedulerOptions so{.ticks = o.ticks,
                            .pace = o.pace,
                            .resend_ms = o.resend_ms,
                            .lockstep_timeout_ms = o.lockstep_timeout_ms,
                            .warmup_ticks = o.warmup_ticks};
  if (lockstep_)
    scheduler_ = std::make_unique<LockstepScheduler>(engine_, control_, *this, so);
  else
    scheduler_ = std::make_unique<RealtimeScheduler>(engine_, control_, *this, so);
  for (size_t j = 0; j < kJointCount; ++j) {
    cb_box_.states[j].joint(static_cast<std::uint8_t>(j + 1));
    main_box_.states[j].joint(static_cast<std::uint8_t>(j + 1));
    plant_status_[j].joint(static_cast<std::uint8_t>(j + 1));
    plant_status_[j].force_n(engine_.joints_force_n(static_cast<int>(j + 1)));
    plant_status_[j].payload_mass_kg(engine_.joints_payload_kg(static_cast<int>(j + 1)));
    plant_status_[j].bit_mass_kg(engine_.bit_mass_kg());
  }
  create_endpoints(p);
}

void Emulator::create_endpoints(bt::Participant& p) {
  // The keyed topic is written only while someone reads it (the controllers read their own
  // per-joint topics): a write without readers still costs the middleware's bookkeeping.
  state_writer_ = p.create_writer<msg::JointState>(
      "bolter/joint_state", bt::WriterOptions{.on_status = [this](const bt::StatusEvent& e) {
        keyed_state_readers_.store(e.status.matched, std::memory_order_relaxed);
      }});
  keyed_state_readers_.store(state_writer_.status().matched);
  state_view_ = {p, "bolter/joint_state", o_.view_period_ticks, kJointCount};
  if (o_.per_joint_topics)
    for (int j = 1; j <= kJointCount; ++j)
      joint_writers_[static_cast<size_t>(j - 1)] =
          p.create_writer<msg::JointState>(bs::joint_topic("bolter/joint_state", j),
                                           bt::WriterOptions{.qos = bs::hot_path_qos(o_.hot_qos)});
  arm_writer_ = p.create_writer<msg::ArmState>("bolter/arm_state");
  change_reader_ = p.create_reader<msg::ParameterChange>("bolter/parameter_change");
  plant_status_writer_ = p.create_writer<msg::PlantStatus>("bolter/plant_status");
  run_state_writer_ = p.create_writer<msg::RunState>("bolter/run_state");
  command_reader_ = p.create_reader<msg::ValveCommand>(
      "bolter/valve_command",
      bt::ReaderOptions<msg::ValveCommand>{
          .qos = bs::hot_path_qos(o_.command_qos), .on_sample = [this](const msg::ValveCommand& c) {
            scheduler_->on_command(c.joint(), {c.state_tick(), c.spool_command(), c.hold()});
          }});
  run_command_reader_ = p.create_reader<msg::RunCommand>(
      "bolter/run_command",
      bt::ReaderOptions<msg::RunCommand>{.on_sample = [this](const msg::RunCommand& c) {
        const auto kind = static_cast<std::size_t>(c.kind());
        const auto& names = bolter::msgs::EnumTraits<msg::RunCommandKind>::kNames;
        if (kind >= names.size()) {
          spdlog::warn("run command {} of unknown kind {}: ignored", c.header().seq(), kind);
          return;
        }
        if (control_.apply(c.header().seq(), static_cast<RunCommand>(kind), c.tick()))
          std::cout << fmt::format("plant_emulator: run command {} {} tick {} from '{}'",
                                   c.header().seq(), names[kind], c.tick(), c.source().to_string())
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
  if (o_.observe_references)
    reference_reader_ = p.create_reader<msg::ShapedReference>(
        "bolter/reference", bt::ReaderOptions<msg::ShapedReference>{
                                .qos = bs::hot_path_qos("no-deadline"),
                                .on_sample = [this](const msg::ShapedReference& r) {
                                  const int j = r.joint();
                                  if (j < 1 || j > kJointCount) return;
                                  const auto t = r.header().tick();
                                  const RefSample s{t, r.position(), r.unshaped_position()};
                                  refs_[static_cast<size_t>(j - 1)][t % kRefRing].store(s);
                                  latest_ref_[static_cast<size_t>(j - 1)].store(s);
                                }});
}

bool Emulator::wait_ready() {
  std::vector<bs::MatchRequirement> reqs = {
      bs::requirement(command_reader_, kJointCount, "bolter/valve_command writers"),
      bs::requirement(state_writer_, o_.expect_readers, "bolter/joint_state readers")};
  if (o_.per_joint_topics)
    for (int j = 1; j <= kJointCount; ++j)
      reqs.push_back(bs::requirement(joint_writers_[static_cast<size_t>(j - 1)], 1,
                                     bs::joint_topic("bolter/joint_state", j) + " readers"));
  return bs::wait_until_ready("plant_emulator", reqs, shutdown_);
}

int Emulator::run() {
  const auto t_begin = bs::monotonic_ns();
  scheduler_->run();
  const auto t_end = bs::monotonic_ns();
  // wall_s / ticks_per_s: from publishing tick 0 (after the launcher's release of the hold
  // before it, which is start-up, not stepping; the floor loops measure from tick 0 too).
  const auto t_start = scheduler_->start_ns() ? scheduler_->start_ns() : t_begin;
  return finish(t_end - t_start);
}

void Emulator::answer_load(int joint, std::uint64_t id, msg::ChangeResult result,
                           std::uint64_t tick, const std::string& reason) {
  auto& s = plant_status_[static_cast<size_t>(joint - 1)];
  s.header().seq(++plant_status_seq_);
  s.header().tick(tick);
  s.header().stamp_ns(bs::realtime_ns());
  s.change_id(id);
  s.change_result(result);
  s.change_tick(tick);
  s.change_reason(reason.substr(0, 255));
  plant_status_writer_.write(s);
}

void Emulator::poll_load_changes() {
  msg::ParameterChange m;
  while (change_reader_.take(m)) {
    if (m.kind() != msg::CHANGE_LOAD) continue;  // the controllers' and the shaper's
    const int j = m.joint();
    if (j < 1 || j > kJointCount) {
      spdlog::warn("load change {} from '{}' for joint {}: ignored (joints are 1..6)",
                   m.request_id(), m.source(), j);
      continue;
    }
    auto& book = load_books_[static_cast<size_t>(j - 1)];
    auto& status = plant_status_[static_cast<size_t>(j - 1)];
    if (!book.judge(m.request_id())) {
      // A re-send of the request judged last: its sender may have missed the answer (the topic
      // is volatile and answers are written once), so it is written again.
      if (status.change_id() == m.request_id()) {
        status.header().seq(++plant_status_seq_);
        plant_status_writer_.write(status);
      }
      continue;
    }
    auto d = bs::evaluate_load_change(m.force_n(), m.payload_mass_kg(), m.bit_mass_kg());
    if (d.accepted && !engine_.takes_load(j)) {
      d.accepted = false;
      d.reason = fmt::format(
          "joint {}'s linear model has no load path (give plant.load.moving_mass_kg)", j);
    }
    if (d.accepted && d.bit_mass_kg && !engine_.has_gravity()) {
      d.accepted = false;
      d.reason =
          "a mass at the bit needs the boom's geometry: this emulator runs without "
          "--geometry";
    }
    if (!d.accepted) {
      spdlog::warn("plant_emulator: load change {} from '{}' for joint {} refused: {}",
                   m.request_id(), m.source(), j, d.reason);
      answer_load(j, m.request_id(), msg::CHANGE_REFUSED, 0, d.reason);
      continue;
    }
    const auto replaced =
        engine_.stage_load(j, {m.request_id(), d.force_n, m.at_tick(),
                               d.payload_kg.value_or(std::numeric_limits<double>::quiet_NaN()),
                               d.bit_mass_kg.value_or(std::numeric_limits<double>::quiet_NaN())});
    if (const auto superseded = book.stage(m.request_id(), replaced != 0))
      answer_load(j, superseded, msg::CHANGE_REFUSED, 0,
                  bs::ChangeBook::superseded_reason(m.request_id()));
    std::cout << fmt::format(
                     "plant_emulator: load change {} from '{}' for joint {} accepted: {}; takes "
                     "effect at {}",
                     m.request_id(), m.source(), j, d.summary,
                     m.at_tick() ? fmt::format("tick {}", m.at_tick()) : "the next tick")
              << std::endl;
    answer_load(j, m.request_id(), msg::CHANGE_PENDING, m.at_tick(), "");
  }
  for (int j = 1; j <= kJointCount; ++j) {
    const auto a = engine_.applied_load(j);
    if (load_books_[static_cast<size_t>(j - 1)].adopted(a.id) == 0) continue;
    plant_status_[static_cast<size_t>(j - 1)].force_n(a.force_n);
    plant_status_[static_cast<size_t>(j - 1)].payload_mass_kg(a.payload_kg);
    for (auto& s : plant_status_) s.bit_mass_kg(a.bit_mass_kg);  // the whole boom's
    std::cout << fmt::format("plant_emulator: load change {} for joint {} in effect from tick {}",
                             a.id, j, a.tick)
              << std::endl;
    answer_load(j, a.id, msg::CHANGE_ACCEPTED, a.tick, "");
  }
}

std::int64_t Emulator::lockstep_stamp(std::uint64_t k) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(k) * ts_ * 1e9));
}

// Before announcing a hold at tick k > 0 waits (up to 2 s) until it has observed the shaped
// references of tick k for every joint: then the planner has published setpoint k, so a goal
// the launcher sends now with header.tick = k is decided at once (services/planner/README.md).
bool Emulator::prepare_hold(std::uint64_t k) {
  if (k == 0 || !o_.observe_references) return true;
  const auto give_up = bs::monotonic_ns() + 2'000'000'000;
  for (;;) {
    if (references_seen(k)) return true;
    if (bs::monotonic_ns() > give_up) {
      spdlog::warn("pausing at tick {} without the references of that tick", k);
      return true;
    }
    if (shutdown_.wait_for(200us)) return false;
  }
}

// Whether a shaper's references reach this process: asked once every process is READY.
bool Emulator::observes_references() {
  return o_.observe_references && reference_reader_.status().matched > 0;
}

bool Emulator::first_references_seen() { return references_seen(1); }

// Whether the shaped reference of tick k has been observed for every joint (loads only).
bool Emulator::references_seen(std::uint64_t k) const {
  for (size_t j = 0; j < kJointCount; ++j) {
    RefSample r;
    if (!refs_[j][k % kRefRing].load(r) || r.tick != k) return false;
  }
  return true;
}

void Emulator::run_state(RunPhase phase, std::uint64_t k) {
  msg::RunState s;
  s.header().seq(++run_state_seq_);
  s.header().tick(k);
  s.header().stamp_ns(lockstep_stamp(k));
  s.phase(static_cast<msg::RunPhase>(phase));
  s.command_seq(control_.newest_seq());
  const auto name = bolter::msgs::EnumTraits<msg::RunPhase>::kNames[static_cast<size_t>(phase)];
  s.text(fmt::format("plant emulator {} at tick {}", name, k));
  run_state_writer_.write(s);
  std::cout << "plant_emulator: " << s.text().to_string() << std::endl;
}

bool Emulator::wait_ns(std::int64_t ns) { return shutdown_.wait_for(std::chrono::nanoseconds(ns)); }

void Emulator::kick() { bolter::app::watchdog().kick(); }

void Emulator::warn(const std::string& message) {
  std::cerr << "plant_emulator: warning: " << message << std::endl;
}

// Fills the sample messages from a copy of the readings and publishes them (any thread).
void Emulator::publish(std::uint64_t k, const Readings& rd, Publisher from) {
  Outbox& box = from == Publisher::kCallback ? cb_box_ : main_box_;
  auto& msgs = box.states;
  const auto stamp = lockstep_ ? lockstep_stamp(k) : bs::realtime_ns();
  for (size_t j = 0; j < kJointCount; ++j) {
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
    state_view_.write(m);
  }
  if (o_.arm_state_every > 0 && k % static_cast<std::uint64_t>(o_.arm_state_every) == 0) {
    auto& a = box.arm;
    a.header().seq(k / static_cast<std::uint64_t>(o_.arm_state_every) + 1);
    a.header().tick(k);
    a.header().stamp_ns(stamp);
    for (size_t j = 0; j < kJointCount; ++j) {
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
void Emulator::stepped(std::uint64_t k, const Readings& before) {
  if (o_.record.empty()) return;
  Recorder::Row row{};
  row.tick = k;
  row.t_s = static_cast<double>(k) * ts_;
  for (size_t j = 0; j < kJointCount; ++j) {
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

int Emulator::finish(std::int64_t wall_ns) {
  // Let the callback finish any step in flight before reading the counters.
  const auto ticks = scheduler_->settled_tick();
  run_state(RunPhase::kEnded, ticks);
  const auto& c = scheduler_->counters();
  const double wall = static_cast<double>(wall_ns) * 1e-9;
  std::string per_joint;
  std::uint64_t invalid = 0, timeouts = 0, missing = 0, late = 0;
  for (int j = 1; j <= kJointCount; ++j) {
    const auto& g = engine_.guard(j).counters();
    const auto idx = static_cast<size_t>(j - 1);
    const auto miss = lockstep_ ? g.missing : c.missing[idx];
    per_joint += fmt::format(" j{}:late={},missing={},invalid={},timeout_ticks={}", j,
                             lockstep_ ? 0 : c.late[idx], miss, g.invalid, g.timeouts);
    invalid += g.invalid;
    timeouts += g.timeouts;
    missing += miss;
    late += lockstep_ ? 0 : c.late[idx];
  }
  std::cout << fmt::format(
                   "SUMMARY plant_emulator mode={} ticks={} wall_s={:.6f} ticks_per_s={:.1f} "
                   "resends={} lockstep_timeouts={} duplicates={} other_tick={} late={} "
                   "missing={} invalid={} timeout_ticks={} on_time_ticks={} overruns={} "
                   "estop_ticks={} recorded={} record_dropped={}",
                   o_.mode, ticks, wall, wall > 0 ? static_cast<double>(ticks) / wall : 0.0,
                   c.resends, c.lockstep_timeouts, c.duplicates, c.other_tick, late, missing,
                   invalid, timeouts, lockstep_ ? ticks : c.on_time_ticks, c.overruns,
                   engine_.emergency_stop_ticks(), recorder_.size(), recorder_.dropped())
            << std::endl;
  std::cout << "plant_emulator: per joint:" << per_joint << std::endl;
  if (engine_.has_gravity()) {
    std::string forces;
    for (int j = 1; j <= kJointCount; ++j)
      forces += fmt::format(" j{}={:.17g}", j, engine_.gravity_force_n(j));
    std::cout << "plant_emulator: gravity rod forces over the last tick, N:" << forces << std::endl;
  }
  if (!lockstep_) {
    // The real-time figures: the share of ticks with all six commands on time and the
    // latency from publishing a tick's states to holding all six commands computed from them.
    const auto r = static_cast<RealtimeScheduler&>(*scheduler_).round_summary();
    const auto measured = ticks > o_.warmup_ticks ? ticks - o_.warmup_ticks : 0;
    std::cout << fmt::format(
                     "SUMMARY plant_emulator realtime: measured_ticks={} on_time_ticks={} "
                     "on_time_pct={:.3f} rounds_timed={} rounds_incomplete={} "
                     "latency_p50_us={:.1f} latency_p99_us={:.1f} latency_max_us={:.1f}",
                     measured, c.on_time_ticks,
                     measured ? 100.0 * static_cast<double>(c.on_time_ticks) /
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

}  // namespace bolter::plant_emulator
