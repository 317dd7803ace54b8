#include "joint_node.hpp"
#include <spdlog/spdlog.h>
#include <bolter/services/parameter_change.hpp>

#include <fmt/format.h>

#include <cmath>
#include <iostream>

namespace bolter::joint_controller {

namespace bs = bolter::services;
namespace bt = bolter::transport;
using namespace std::chrono_literals;

JointNode::JointNode(const config::JointConfig& joint, int joint_id, bool force_unstable,
                     const NodeOptions& options)
    : joint_id_(joint_id),
      joint_key_(static_cast<std::uint8_t>(joint_id)),
      service_(fmt::format("joint_controller.{}", joint_id)),
      options_(options) {
  try {
    setup_ = bs::joint_setup(joint, bs::WithShaper::kNo);
  } catch (const bs::SetupError& e) {
    throw ConfigureError(e.what(), 2);
  }
  const auto report = bs::stability_of(setup_);
  const auto why = bs::instability_reason(setup_, report);
  const bool forced = force_unstable || joint.controller.force_unstable;
  if (!why.empty()) {
    if (!forced)
      throw ConfigureError(fmt::format("joint {}: refusing to activate: {} (use --force-unstable "
                                       "or controller.force_unstable: true to override)",
                                       joint_id, why),
                           3);
    spdlog::warn("joint {}: activating despite: {}", joint_id, why);
  }
  if (const auto r = controller_.configure(setup_.controller); !r)
    throw ConfigureError(fmt::format("joint {}: {}", joint_id, r.error), 2);
  law_.emplace(controller_, &handover_, setup_.feedforward, &ff_handover_);
  core_.emplace(*law_, options_.mode, setup_.timeouts.input_timeout_ticks);
  // Lockstep answers from the start (the plant waits for every match before tick 0 and resends
  // states until answered); real time only once start_delivering() is called.
  delivering_.store(options_.mode == loop::LoopMode::kLockstep);

  const auto& g = setup_.controller.gains;
  std::cout << fmt::format(
                   "{}: {} '{}' {} kp={:.6g} kd={:.6g} mu={:.6g} ({}), Ts={} s, "
                   "output [{}, {}], feed-forward {}, stable: {}{}",
                   service_, options_.mode == loop::LoopMode::kLockstep ? "lockstep" : "realtime",
                   setup_.name, controller::type_name(g.type), g.kp, g.kd, g.mu,
                   setup_.gains_source, setup_.ts_s, setup_.controller.output_min,
                   setup_.controller.output_max,
                   fmt::format("{} (1/Kv={:.6g} acc={:.6g} ramp {} ticks)",
                               controller::mode_name(setup_.feedforward.mode),
                               setup_.feedforward.velocity_gain,
                               setup_.feedforward.acceleration_gain, setup_.feedforward.ramp_ticks),
                   why.empty() ? "yes" : "NO (forced)",
                   report.margins.phase_margin_deg
                       ? fmt::format(", phase margin {:.1f} deg", *report.margins.phase_margin_deg)
                       : "")
            << std::endl;
  out_.joint(joint_key_);
  status_.joint(joint_key_);
  status_.controller_type(controller::type_name(g.type));
  status_.kp(g.kp);
  status_.kd(g.kd);
  status_.mu(g.mu);
}

void JointNode::emit(const std::optional<loop::Command>& c) {
  if (!c) return;
  out_.header().seq(++seq_);
  out_.header().tick(c->state_tick);
  out_.header().stamp_ns(static_cast<std::int64_t>(
      std::llround(static_cast<double>(c->state_tick) * setup_.ts_s * 1e9)));
  out_.state_tick(c->state_tick);
  out_.spool_command(c->spool);
  out_.hold(c->hold);
  command_writer_.write(out_);
  command_view_.write(out_);
  if (!c->repeated) {
    const auto& k = core_->counters();
    status_box_.store({c->state_tick, k.computed, k.missed_inputs, k.holds,
                       c->reference - c->measurement, c->spool, law_->saturated(), c->hold});
  }
}

void JointNode::connect(bt::Participant& participant) {
  state_topic_ = options_.per_joint_topics ? bs::joint_topic("bolter/joint_state", joint_id_)
                                           : "bolter/joint_state";
  reference_topic_ = options_.per_joint_topics ? bs::joint_topic("bolter/reference", joint_id_)
                                               : "bolter/reference";
  command_writer_ = participant.create_writer<msg::ValveCommand>(
      "bolter/valve_command", bt::WriterOptions{.qos = options_.command_qos});
  command_view_ = {participant, "bolter/valve_command", options_.view_period_ticks, 1};
  status_writer_ = participant.create_writer<msg::ControllerStatus>("bolter/controller_status");
  status_view_ = {participant, "bolter/controller_status",
                  bs::view_period_of("bolter/controller_status", options_.view_period_ticks), 1};
  change_reader_ = participant.create_reader<msg::ParameterChange>("bolter/parameter_change");
  heartbeat_ = std::make_unique<bs::Heartbeat>(participant, service_, 1.0);
  next_beat_ = std::chrono::steady_clock::now();
  state_reader_ = participant.create_reader<msg::JointState>(
      state_topic_,
      bt::ReaderOptions<msg::JointState>{
          .qos = options_.hot_qos, .on_sample = [this](const msg::JointState& s) {
            if (s.joint() != joint_key_ || !delivering_.load(std::memory_order_acquire)) return;
            core_lock_.lock();
            if (options_.hold_reference) {
              if (!held_) held_ = s.position();
              core_->on_reference(s.header().tick(), *held_);
            }
            const auto c = core_->on_state(s.header().tick(), s.position(),
                                           (s.status_flags() & msg::JOINT_COMMAND_TIMEOUT) != 0);
            emit(c);
            core_lock_.unlock();
          }});
  if (!options_.hold_reference)
    reference_reader_ = participant.create_reader<msg::ShapedReference>(
        reference_topic_,
        bt::ReaderOptions<msg::ShapedReference>{
            .qos = options_.hot_qos, .on_sample = [this](const msg::ShapedReference& r) {
              if (r.joint() != joint_key_) return;
              core_lock_.lock();
              const auto c = core_->on_reference(r.header().tick(),
                                                 {r.position(), r.velocity(), r.acceleration()});
              emit(c);
              core_lock_.unlock();
            }});
}

std::vector<bs::MatchRequirement> JointNode::requirements() const {
  std::vector<bs::MatchRequirement> reqs = {
      bs::requirement(state_reader_, 1, state_topic_ + " writers"),
      bs::requirement(command_writer_, 1, "bolter/valve_command readers")};
  if (!options_.hold_reference)
    reqs.push_back(bs::requirement(reference_reader_, 1, reference_topic_ + " writers"));
  return reqs;
}

void JointNode::publish_status() {
  StatusSnapshot snap;
  // By the state's tick, not the law's updates: a holding controller computes nothing and must
  // still say so.
  const auto every = static_cast<std::uint64_t>(options_.status_every);
  const bool computed = status_box_.load(snap);
  if (computed && snap.tick / every != last_status_block_) {
    last_status_block_ = snap.tick / every;
    status_.header().seq(++status_seq_);
    status_.header().tick(snap.tick);
    status_.header().stamp_ns(bs::realtime_ns());
    status_.mode(snap.hold ? msg::MODE_HOLD : msg::MODE_ACTIVE);
    status_.tracking_error(snap.error);
    status_.command(snap.command);
    status_.saturated(snap.saturated);
    status_.missed_inputs(snap.missed);
    status_.message(snap.hold ? "holding: valve centred (inputs stale or plant holding)" : "");
    write_status();
  }
  if (std::chrono::steady_clock::now() >= next_beat_) {
    next_beat_ += 1s;
    if (!computed) {
      // Configured and connected, not yet driving the valve: no command computed so far.
      status_.header().seq(++status_seq_);
      status_.header().stamp_ns(bs::realtime_ns());
      status_.mode(msg::MODE_INACTIVE);
      status_.message("configured; waiting for the first joint state and reference");
      write_status();
      heartbeat_->beat(msg::HEALTH_OK, "configured; waiting for the first joint state");
    } else if (snap.hold)
      heartbeat_->beat(msg::HEALTH_WARN,
                       fmt::format("holding: valve centred (tick {})", snap.tick));
    else
      heartbeat_->beat(msg::HEALTH_OK, fmt::format("tick {}", snap.tick));
  }
}

void JointNode::write_status() {
  status_writer_.write(status_);
  status_view_.write(status_);
}

void JointNode::answer_change(std::uint64_t id, msg::ChangeResult result, std::uint64_t tick,
                              const std::string& reason) {
  status_.change_id(id);
  status_.change_result(result);
  status_.change_tick(tick);
  status_.change_reason(reason.substr(0, 255));
  // At once, not with the next block of ticks: the console waits for it.
  status_.header().seq(++status_seq_);
  status_.header().stamp_ns(bs::realtime_ns());
  write_status();
}

void JointNode::poll_parameter_changes() {
  msg::ParameterChange m;
  while (change_reader_.take(m)) {
    // Shaper and load changes are the shaper's and the plant emulator's.
    if (m.joint() != joint_key_ || m.kind() == msg::CHANGE_SHAPER || m.kind() == msg::CHANGE_LOAD)
      continue;
    if (m.kind() == msg::CHANGE_FEEDFORWARD) {
      judge_feedforward(m);
      continue;
    }
    if (!book_.judge(m.request_id())) continue;  // a re-send of the request judged last
    bs::ChangeRequest req;
    const auto given = [](double v) { return std::isnan(v) ? std::nullopt : std::optional(v); };
    if (m.kind() == msg::CHANGE_TUNE) {
      req.kind = bs::ChangeKind::kTune;
      req.wcg_rad_s = m.wcg_rad_s();
      req.phase_margin_deg = m.phase_margin_deg();
    } else {
      req.kind = bs::ChangeKind::kSetGains;
      req.kp = given(m.kp());
      req.kd = given(m.kd());
      req.mu = given(m.mu());
    }
    auto decision = bs::evaluate_change(setup_, req);
    controller::DiscreteController::Prepared design;
    if (decision.accepted) {
      if (const auto r = controller::DiscreteController::prepare(decision.params, design); !r) {
        decision.accepted = false;
        decision.reason = r.error;
      }
    }
    if (!decision.accepted) {
      spdlog::warn("{}: parameter change {} from '{}' refused: {}", service_, m.request_id(),
                   m.source(), decision.reason);
      answer_change(m.request_id(), msg::CHANGE_REFUSED, 0, decision.reason);
      continue;
    }
    core_lock_.lock();
    const bool replaced = handover_.staged;
    std::swap(handover_.design, design);  // `design` now holds what was there: freed below
    handover_.staged = true;
    handover_.id = m.request_id();
    handover_.at_tick = m.at_tick();
    core_lock_.unlock();
    if (const auto superseded = book_.stage(m.request_id(), replaced))
      answer_change(superseded, msg::CHANGE_REFUSED, 0,
                    bs::ChangeBook::superseded_reason(m.request_id()));
    setup_.controller = decision.params;  // later changes are judged against this one
    std::cout << fmt::format("{}: parameter change {} from '{}' accepted: {}; takes effect at {}",
                             service_, m.request_id(), m.source(), decision.summary,
                             m.at_tick() ? fmt::format("tick {}", m.at_tick()) : "the next tick")
              << std::endl;
    answer_change(m.request_id(), msg::CHANGE_PENDING, m.at_tick(), "");
  }
  core_lock_.lock();
  const auto applied_id = handover_.applied_id, applied_tick = handover_.applied_tick;
  const auto gains = controller_.params().gains;
  const auto ff_id = ff_handover_.applied_id, ff_tick = ff_handover_.applied_tick;
  core_lock_.unlock();
  if (ff_book_.adopted(ff_id) != 0) {
    std::cout << fmt::format("{}: feed-forward change {} in effect from tick {}", service_, ff_id,
                             ff_tick)
              << std::endl;
    answer_change(ff_id, msg::CHANGE_ACCEPTED, ff_tick, "");
  }
  if (book_.adopted(applied_id) != 0) {
    status_.kp(gains.kp);
    status_.kd(gains.kd);
    status_.mu(gains.mu);
    std::cout << fmt::format("{}: parameter change {} in effect from tick {}", service_, applied_id,
                             applied_tick)
              << std::endl;
    answer_change(applied_id, msg::CHANGE_ACCEPTED, applied_tick, "");
  }
}

// CHANGE_FEEDFORWARD: judged here, staged for the law's before_update (its own handover and
// book: a gain change and a feed-forward switch may be staged at once).
void JointNode::judge_feedforward(const msg::ParameterChange& m) {
  if (!ff_book_.judge(m.request_id())) return;
  const auto d = bs::evaluate_feedforward_change(setup_, m.feedforward().to_string());
  if (!d.accepted) {
    spdlog::warn("{}: feed-forward change {} from '{}' refused: {}", service_, m.request_id(),
                 m.source(), d.reason);
    answer_change(m.request_id(), msg::CHANGE_REFUSED, 0, d.reason);
    return;
  }
  core_lock_.lock();
  const bool replaced = ff_handover_.staged;
  ff_handover_.mode = d.mode;
  ff_handover_.staged = true;
  ff_handover_.id = m.request_id();
  ff_handover_.at_tick = m.at_tick();
  core_lock_.unlock();
  if (const auto superseded = ff_book_.stage(m.request_id(), replaced))
    answer_change(superseded, msg::CHANGE_REFUSED, 0,
                  bs::ChangeBook::superseded_reason(m.request_id()));
  std::cout << fmt::format("{}: feed-forward change {} from '{}' accepted: {}; takes effect at {}",
                           service_, m.request_id(), m.source(), d.summary,
                           m.at_tick() ? fmt::format("tick {}", m.at_tick()) : "the next tick")
            << std::endl;
  answer_change(m.request_id(), msg::CHANGE_PENDING, m.at_tick(), "");
}

std::string JointNode::summary() {
  StatusSnapshot snap;
  status_box_.load(snap);
  core_lock_.lock();
  const auto k = core_->counters();
  core_lock_.unlock();
  return fmt::format(
      "SUMMARY {}: stopped at tick {}: {} updates, {} repeated commands, {} stale inputs, {} "
      "missed inputs, {} holds, {} saturated, {} takeovers",
      service_, snap.tick, k.computed, k.repeated, k.stale_inputs, k.missed_inputs, k.holds,
      k.saturated, k.takeovers);
}

}  // namespace bolter::joint_controller
