// bolter-joint-controller --joint N | --joint-name NAME --params FILE [--mode lockstep|realtime]
//
// One joint's position controller: configured from the parameter file (gains, or a tuning spec
// resolved by the tuner now), refuses to activate gains that the exact stability analysis finds
// unstable for its plant model (unless --force-unstable), then answers every joint state of its
// joint with a valve command, from the data-available callback (services/README.md, timing
// contract). Status and heartbeat go out from the main thread. Several joints (--joint 1,2,3)
// run composed in one process on one participant (README "Composition"); one joint per process
// stays the default.
#include <fmt/format.h>
#include <bolter/log/log.hpp>

#include <bolter/app/notify.hpp>

#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "bolter/services/profile_options.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"
#include "joint_node.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace jc = bolter::joint_controller;
using namespace std::chrono_literals;

namespace {

// One joint: "joint_controller.3"; composed: "joint_controller.1+2+3".
std::string service_name(const std::vector<int>& joint_ids) {
  std::string service = "joint_controller.";
  for (size_t i = 0; i < joint_ids.size(); ++i) {
    if (i) service += '+';
    service += std::to_string(joint_ids[i]);
  }
  return service;
}

// A controller whose configuration is refused says so before it exits: a FAULT status per joint
// it was to run (with the reason) and a FATAL heartbeat, for the consoles and the recorder. It
// waits at most 0.5 s for a status reader; nothing else depends on it being heard.
void report_fault(bt::ParticipantOptions popts, const std::vector<int>& joint_ids,
                  const std::string& reason) {
  const std::string service = service_name(joint_ids);
  try {
    popts.name = service;
    auto participant = bt::Participant::create(popts);
    auto writer =
        participant.create_writer<bolter::msg::ControllerStatus>("bolter/controller_status");
    bs::Heartbeat heartbeat(participant, service, 1.0);
    writer.wait_for_matched(1, 500ms);
    // The message field holds 128 characters; the log line above has the whole reason.
    const std::string text = reason.substr(0, reason.find('\n')).substr(0, 127);
    bolter::msg::ControllerStatus status;
    status.mode(bolter::msg::MODE_FAULT);
    status.header().stamp_ns(bs::realtime_ns());
    status.message(text);
    for (const int id : joint_ids) {
      status.joint(static_cast<std::uint8_t>(id));
      writer.write(status);
    }
    heartbeat.beat(bolter::msg::HEALTH_FATAL, text);
    writer.wait_for_acks(300ms);
  } catch (const std::exception& e) {
    spdlog::warn("could not report the fault on DDS: {}", e.what());
  }
}

int run(int argc, char** argv) {
  CLI::App app{"bolter-joint-controller: one joint's FO-PD/PD/PID position loop"};
  bolter::log::Program log_program{"bolter-joint-controller"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  bs::RtOptions rt;
  bs::add_rt_options(app, rt);
  std::vector<int> joint_ids;
  std::vector<std::string> joint_names;
  std::string params_file, mode_name = "lockstep";
  bool force_unstable = false;
  jc::NodeOptions nopts;
  auto* opt_joint = app.add_option("--joint", joint_ids,
                                   "Joint id 1..6; several (1,2,3) run composed in this process")
                        ->delimiter(',')
                        ->check(CLI::Range(1, 6));
  app.add_option("--joint-name", joint_names, "Joint name(s) from the parameter file")
      ->delimiter(',')
      ->excludes(opt_joint);
  app.add_option("--params", params_file, "Per-joint parameter file (deploy/params/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode_name, "lockstep | realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_flag("--force-unstable", force_unstable,
               "Activate gains even if the stability analysis finds the loop unstable");
  app.add_option("--status-every", nopts.status_every, "Publish ControllerStatus every N ticks")
      ->check(CLI::PositiveNumber);
  std::string reference_source = "topic";
  app.add_option("--reference", reference_source,
                 "topic: follow the shaped references (default); hold: no reference input, hold "
                 "the first measured position (for benchmarks of the plant + controllers shape)")
      ->check(CLI::IsMember({"topic", "hold"}));
  // No deadline by default in both modes: nothing reads the deadline status, the plant counts
  // late and missing commands itself, and Fast DDS re-arms a timer per sample for it
  // (tools/launcher/README.md, Benchmark).
  bs::ProfileOptions profile_opts(app, {.topics = true, .hot_qos = true, .command_qos = true});
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  bs::TransportProfile profile;
  try {
    profile = profile_opts.resolve();
  } catch (const bs::ProfileError& e) {
    std::cerr << "bolter-joint-controller: error: " << e.what() << std::endl;
    return 2;
  }
  if (joint_ids.empty() && joint_names.empty()) {
    std::cerr << "bolter-joint-controller: error: give --joint N (1..6) or --joint-name NAME"
              << std::endl;
    return 2;
  }

  bt::ShutdownSignal shutdown;
  // Configure: parameters, tuner, stability check of every joint. Nothing runs before all
  // succeeded.
  bolter::config::Params params;
  try {
    params = bolter::config::load_params(params_file);
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    report_fault(popts, joint_ids, e.what());
    return 2;
  }
  for (const auto& name : joint_names) {
    const auto id = params.find_joint(name);
    if (!id) {
      std::string names;
      for (const auto& j : params.joints) names += (names.empty() ? "" : ", ") + j.name;
      std::cerr << fmt::format(
                       "bolter-joint-controller: error: no joint named '{}' in {} "
                       "(joints: {})",
                       name, params_file, names)
                << std::endl;
      return 2;
    }
    joint_ids.push_back(*id);
  }
  if (std::set<int>(joint_ids.begin(), joint_ids.end()).size() != joint_ids.size()) {
    std::cerr << "bolter-joint-controller: error: a joint is given twice" << std::endl;
    return 2;
  }
  nopts.mode = mode_name == "lockstep" ? bolter::loop::LoopMode::kLockstep
                                       : bolter::loop::LoopMode::kRealtime;
  nopts.hold_reference = reference_source == "hold";
  nopts.per_joint_topics = profile.layout == bs::TopicLayout::kPerJoint;
  nopts.hot_qos = bs::hot_path_qos(profile.hot_qos);
  nopts.command_qos = bs::hot_path_qos(profile.command_qos);
  try {
    nopts.view_period_ticks = bs::view_period_ticks(profile, params.sample_time_s());
  } catch (const bs::ProfileError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::vector<std::unique_ptr<jc::JointNode>> nodes;
  try {
    for (const int id : joint_ids)
      nodes.push_back(std::make_unique<jc::JointNode>(params.joint(id), id, force_unstable, nopts));
  } catch (const jc::ConfigureError& e) {
    spdlog::error("{}", e.what());
    report_fault(popts, joint_ids, e.what());
    return e.exit_code();
  }
  const std::string service = service_name(joint_ids);
  std::cout << service << ": " << bs::describe(bs::apply_rt_options(rt)) << std::endl;

  try {
    popts.name = service;
    popts.extra_topics = bs::service_topics();
    auto participant = bt::Participant::create(popts);
    bs::ProfileAnnouncer announcer(participant, service, profile);
    std::vector<bs::MatchRequirement> reqs;
    for (auto& n : nodes) {
      n->connect(participant);
      for (auto& r : n->requirements()) reqs.push_back(std::move(r));
    }
    if (!bs::wait_until_ready(service, reqs, shutdown)) return 0;
    for (auto& n : nodes) n->start_delivering();

    // Main thread: status every --status-every ticks (polled every 10 ms: status is for people
    // and the console, and each wake-up of six controllers costs the hot path CPU on a 2-core
    // machine), heartbeat every second.
    while (!shutdown.wait_for(10ms)) {
      bolter::app::watchdog().kick();
      for (auto& n : nodes) {
        n->poll_parameter_changes();
        n->publish_status();
      }
    }
    for (auto& n : nodes) std::cout << n->summary() << std::endl;
  } catch (const bt::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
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
