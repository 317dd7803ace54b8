// bolter-joint-controller --joint N | --joint-name NAME --params FILE [--mode lockstep|realtime]
//
// One joint's position controller: configured from the parameter file (gains, or a tuning spec
// resolved by the tuner now), refuses to activate gains that the exact stability analysis finds
// unstable for its plant model (unless --force-unstable), then answers every joint state of its
// joint with a valve command, from the data-available callback (services/README.md, timing
// contract). Status and heartbeat go out from the main thread.
#include <fmt/format.h>

#include <atomic>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/joint_controller/controller_core.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace jc = bolter::joint_controller;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

namespace {

// The discrete controller as the core's law; activated at the first sample with the measured
// position and a zero output, exactly as simulation::JointLoop does at tick 0.
class DiscreteLaw final : public jc::ControlLaw {
 public:
  explicit DiscreteLaw(bolter::controller::DiscreteController& c) : c_(c) {}
  double update(double r, double y) noexcept override {
    if (!c_.active()) c_.activate(y, 0.0);
    return c_.update(r, y);
  }
  bool saturated() const noexcept override { return c_.status().saturated(); }

 private:
  bolter::controller::DiscreteController& c_;
};

// What the hot path exports for the status sample (trivially copyable for SeqLockBox).
struct StatusSnapshot {
  std::uint64_t tick = 0;
  std::uint64_t computed = 0;
  std::uint64_t missed = 0;
  std::uint64_t holds = 0;
  double error = 0.0;
  double command = 0.0;
  bool saturated = false;
  bool hold = false;
};

int run(int argc, char** argv) {
  CLI::App app{"bolter-joint-controller: one joint's FO-PD/PD/PID position loop"};
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  bs::RtOptions rt;
  bs::add_rt_options(app, rt);
  int joint_id = 0;
  std::string joint_name, params_file, mode_name = "lockstep";
  bool force_unstable = false;
  int status_every = 50;
  auto* opt_joint = app.add_option("--joint", joint_id, "Joint id 1..6")->check(CLI::Range(1, 6));
  app.add_option("--joint-name", joint_name, "Joint name from the parameter file")
      ->excludes(opt_joint);
  app.add_option("--params", params_file, "Per-joint parameter file (deploy/params/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode_name, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_flag("--force-unstable", force_unstable,
               "Activate gains even if the stability analysis finds the loop unstable");
  app.add_option("--status-every", status_every, "Publish ControllerStatus every N ticks")
      ->check(CLI::PositiveNumber);
  std::string layout_name = "per-joint";
  std::string reference_source = "topic";
  app.add_option("--reference", reference_source,
                 "topic: follow the shaped references (default); hold: no reference input, hold "
                 "the first measured position (for benchmarks of the plant + controllers shape)")
      ->check(CLI::IsMember({"topic", "hold"}));
  app.add_option("--topics", layout_name,
                 "per-joint: read bolter/joint_state/<j> and bolter/reference/<j> (default); "
                 "keyed: the catalogue topics, filtering this joint's samples")
      ->check(CLI::IsMember({"per-joint", "keyed"}));
  std::string qos_name = "no-deadline";
  // No deadline by default in both modes: nothing reads the deadline status, the plant counts
  // late and missing commands itself, and Fast DDS re-arms a timer per sample for it
  // (tools/launcher/README.md, Benchmark).
  std::string command_qos_name = "no-deadline";
  app.add_option("--hot-qos", qos_name,
                 "QoS of the hot-path endpoints: control (best-effort) | no-deadline | reliable | "
                 "reliable-no-deadline; the same in every process of a deployment")
      ->check(CLI::IsMember(bs::hot_path_qos_names()));
  app.add_option("--command-qos", command_qos_name,
                 "QoS of bolter/valve_command: control (the catalogue's: 3 ms deadline) | "
                 "no-deadline (default) | reliable | reliable-no-deadline; the same in the "
                 "emulator")
      ->check(CLI::IsMember(bs::hot_path_qos_names()));
  CLI11_PARSE(app, argc, argv);
  if (joint_id == 0 && joint_name.empty()) {
    std::cerr << "bolter-joint-controller: error: give --joint N (1..6) or --joint-name NAME"
              << std::endl;
    return 2;
  }

  bt::ShutdownSignal shutdown;
  // Configure: parameters, tuner, stability check. Nothing runs before this succeeded.
  bolter::config::Params params;
  try {
    params = bolter::config::load_params(params_file);
  } catch (const bolter::config::ConfigError& e) {
    std::cerr << "bolter-joint-controller: error: " << e.what() << std::endl;
    return 2;
  }
  if (!joint_name.empty()) {
    const auto id = params.find_joint(joint_name);
    if (!id) {
      std::string names;
      for (const auto& j : params.joints) names += (names.empty() ? "" : ", ") + j.name;
      std::cerr << fmt::format(
                       "bolter-joint-controller: error: no joint named '{}' in {} "
                       "(joints: {})",
                       joint_name, params_file, names)
                << std::endl;
      return 2;
    }
    joint_id = *id;
  }
  const auto& jcfg = params.joint(joint_id);
  const std::string service = fmt::format("joint_controller.{}", joint_id);
  bs::JointSetup setup;
  try {
    setup = bs::joint_setup(jcfg, bs::WithShaper::kNo);
  } catch (const bs::SetupError& e) {
    std::cerr << "bolter-joint-controller: error: " << e.what() << std::endl;
    return 2;
  }
  const auto report = bs::stability_of(setup);
  const auto why = bs::instability_reason(setup, report);
  const bool forced = force_unstable || jcfg.controller.force_unstable;
  if (!why.empty()) {
    if (!forced) {
      std::cerr << "bolter-joint-controller: error: refusing to activate: " << why
                << " (use --force-unstable or controller.force_unstable: true to override)"
                << std::endl;
      return 3;
    }
    std::cerr << "bolter-joint-controller: warning: activating despite: " << why << std::endl;
  }
  bolter::controller::DiscreteController controller;
  if (const auto r = controller.configure(setup.controller); !r) {
    std::cerr << "bolter-joint-controller: error: joint " << joint_id << ": " << r.error
              << std::endl;
    return 2;
  }
  const auto& g = setup.controller.gains;
  std::cout << fmt::format(
                   "{}: {} '{}' {} kp={:.6g} kd={:.6g} mu={:.6g} ({}), Ts={} s, "
                   "output [{}, {}], stable: {}{}",
                   service, mode_name, setup.name, bolter::controller::type_name(g.type), g.kp,
                   g.kd, g.mu, setup.gains_source, setup.ts_s, setup.controller.output_min,
                   setup.controller.output_max, why.empty() ? "yes" : "NO (forced)",
                   report.margins.phase_margin_deg
                       ? fmt::format(", phase margin {:.1f} deg", *report.margins.phase_margin_deg)
                       : "")
            << std::endl;
  std::cout << service << ": " << bs::describe(bs::apply_rt_options(rt)) << std::endl;

  DiscreteLaw law(controller);
  jc::ControllerCore core(
      law, mode_name == "lockstep" ? jc::LoopMode::kLockstep : jc::LoopMode::kRealtime,
      setup.timeouts.input_timeout_ticks);
  bs::SpinFlag core_lock;  // the state and reference callbacks may run on different threads
  bs::SeqLockBox<StatusSnapshot> status_box;
  const double ts = setup.ts_s;
  const auto joint_key = static_cast<std::uint8_t>(joint_id);

  try {
    popts.name = service;
    popts.extra_topics = bs::per_joint_topics();
    const bool per_joint = bs::parse_topic_layout(layout_name) == bs::TopicLayout::kPerJoint;
    const std::string state_topic =
        per_joint ? bs::joint_topic("bolter/joint_state", joint_id) : "bolter/joint_state";
    const std::string reference_topic =
        per_joint ? bs::joint_topic("bolter/reference", joint_id) : "bolter/reference";
    auto participant = bt::Participant::create(popts);
    const auto hot_qos = bs::hot_path_qos(qos_name);
    auto command_writer = participant.create_writer<msg::ValveCommand>(
        "bolter/valve_command", bt::WriterOptions{.qos = bs::hot_path_qos(command_qos_name)});
    auto status_writer =
        participant.create_writer<msg::ControllerStatus>("bolter/controller_status");
    bs::Heartbeat heartbeat(participant, service, 1.0);

    // Hot path: no allocation (the sample is a member of the closure), no blocking lock.
    std::uint64_t seq = 0;
    msg::ValveCommand out;
    out.joint(joint_key);
    auto emit = [&](const std::optional<jc::Command>& c) {
      if (!c) return;
      out.header().seq(++seq);
      out.header().tick(c->state_tick);
      out.header().stamp_ns(
          static_cast<std::int64_t>(std::llround(static_cast<double>(c->state_tick) * ts * 1e9)));
      out.state_tick(c->state_tick);
      out.spool_command(c->spool);
      out.hold(c->hold);
      command_writer.write(out);
      if (!c->repeated) {
        const auto& k = core.counters();
        status_box.store({c->state_tick, k.computed, k.missed_inputs, k.holds,
                          c->reference - c->measurement, c->spool, law.saturated(), c->hold});
      }
    };
    // Real time: the law is activated (bumplessly, from the held valve's command 0) only once
    // the command writer is matched, so that the activation output is the first command the
    // plant receives; before that, states are not answered. This is what makes a restarted
    // controller take over without a jump (README "Restart"). Lockstep answers from the start
    // (the plant waits for every match before tick 0 and resends states until answered).
    std::atomic<bool> delivering{mode_name == "lockstep"};
    const bool hold_reference = reference_source == "hold";
    std::optional<double> held;  // --reference hold: the first measured position
    auto state_reader = participant.create_reader<msg::JointState>(
        state_topic,
        bt::ReaderOptions<msg::JointState>{
            .qos = hot_qos, .on_sample = [&](const msg::JointState& s) {
              if (s.joint() != joint_key || !delivering.load(std::memory_order_acquire)) return;
              core_lock.lock();
              if (hold_reference) {
                if (!held) held = s.position();
                core.on_reference(s.header().tick(), *held);
              }
              const auto c = core.on_state(s.header().tick(), s.position(),
                                           (s.status_flags() & msg::JOINT_COMMAND_TIMEOUT) != 0);
              emit(c);
              core_lock.unlock();
            }});
    bt::Reader<msg::ShapedReference> reference_reader;
    if (!hold_reference)
      reference_reader = participant.create_reader<msg::ShapedReference>(
          reference_topic, bt::ReaderOptions<msg::ShapedReference>{
                               .qos = hot_qos, .on_sample = [&](const msg::ShapedReference& r) {
                                 if (r.joint() != joint_key) return;
                                 core_lock.lock();
                                 const auto c = core.on_reference(r.header().tick(), r.position());
                                 emit(c);
                                 core_lock.unlock();
                               }});

    std::vector<bs::MatchRequirement> reqs = {
        bs::requirement(state_reader, 1, state_topic + " writers"),
        bs::requirement(command_writer, 1, "bolter/valve_command readers")};
    if (!hold_reference)
      reqs.push_back(bs::requirement(reference_reader, 1, reference_topic + " writers"));
    if (!bs::wait_until_ready(service, reqs, shutdown)) return 0;
    delivering.store(true, std::memory_order_release);

    // Main thread: status every status_every ticks (polled every 10 ms: status is for people and
    // the console, and each wake-up of six controllers costs the hot path CPU on a 2-core
    // machine), heartbeat every second.
    std::uint64_t last_status_block = 0;
    std::uint64_t status_seq = 0;
    auto next_beat = std::chrono::steady_clock::now();
    msg::ControllerStatus st;
    st.joint(joint_key);
    st.controller_type(bolter::controller::type_name(g.type));
    st.kp(g.kp);
    st.kd(g.kd);
    st.mu(g.mu);
    while (!shutdown.wait_for(10ms)) {
      StatusSnapshot snap;
      // By the state's tick, not the law's updates: a holding controller computes nothing and
      // must still say so.
      if (status_box.load(snap) &&
          snap.tick / static_cast<std::uint64_t>(status_every) != last_status_block) {
        last_status_block = snap.tick / static_cast<std::uint64_t>(status_every);
        st.header().seq(++status_seq);
        st.header().tick(snap.tick);
        st.header().stamp_ns(bs::realtime_ns());
        st.mode(snap.hold ? msg::MODE_HOLD : msg::MODE_ACTIVE);
        st.tracking_error(snap.error);
        st.command(snap.command);
        st.saturated(snap.saturated);
        st.missed_inputs(snap.missed);
        st.message(snap.hold ? "holding: valve centred (inputs stale or plant holding)" : "");
        status_writer.write(st);
      }
      if (std::chrono::steady_clock::now() >= next_beat) {
        next_beat += 1s;
        if (snap.hold)
          heartbeat.beat(msg::HEALTH_WARN,
                         fmt::format("holding: valve centred (tick {})", snap.tick));
        else
          heartbeat.beat(msg::HEALTH_OK, fmt::format("tick {}", snap.tick));
      }
    }
    StatusSnapshot snap;
    status_box.load(snap);
    core_lock.lock();
    const auto k = core.counters();
    core_lock.unlock();
    std::cout << fmt::format(
                     "SUMMARY {}: stopped at tick {}: {} updates, {} repeated commands, {} stale "
                     "inputs, {} missed inputs, {} holds, {} saturated, {} takeovers",
                     service, snap.tick, k.computed, k.repeated, k.stale_inputs, k.missed_inputs,
                     k.holds, k.saturated, k.takeovers)
              << std::endl;
  } catch (const bt::Error& e) {
    std::cerr << "bolter-joint-controller: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bolter-joint-controller: error: " << e.what() << std::endl;
    return 1;
  }
}
