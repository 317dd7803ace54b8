// bolter-plant-emulator --params FILE [--mode lockstep|realtime] [--pace F] [--ticks N] ...
//
// Six emulated joints (per-joint models from the parameter file) that publish their state every
// tick and apply the six controllers' valve commands (services/README.md, timing contract). The
// schedulers (lockstep, real time) and the run control are library classes
// (bolter/plant_emulator/scheduler.hpp, run_control.hpp); emulator.cpp is their DDS adapter.
// This file parses the options, builds the engine from the parameter file and wires them.
// Safe state: a joint whose commands stop for more than command_timeout_ticks, or are not
// finite / out of range, is held (valve centred, flags set).
#include <fmt/format.h>
#include <bolter/log/log.hpp>

#include <array>
#include <atomic>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bolter/plant_emulator/engine.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/profile_options.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"
#include "emulator.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace pe = bolter::plant_emulator;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"bolter-plant-emulator: six emulated joints, lockstep or real time"};
  bolter::log::Program log_program{"bolter-plant-emulator"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  bs::RtOptions rt;
  bs::add_rt_options(app, rt);
  pe::Options o;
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
  app.add_option(
      "--breakpoints", breakpoints,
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
  app.add_flag("!--no-observe-references", o.observe_references,
               "Do not subscribe to bolter/reference (no r/sp columns, ArmState.reference NaN)");
  std::string geometry_file;
  app.add_option("--geometry", geometry_file,
                 "Boom geometry file (deploy/params/boom-geometry.yaml): the parameter file's "
                 "gravity.bit_mass_kg (kg at the drill bit) then loads every joint by its pose")
      ->check(CLI::ExistingFile);
  bs::ProfileOptions profile_opts(app, {.topics = true, .hot_qos = true, .command_qos = true});
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  bs::TransportProfile profile;
  try {
    profile = profile_opts.resolve();
  } catch (const bs::ProfileError& e) {
    std::cerr << "bolter-plant-emulator: error: " << e.what() << std::endl;
    return 2;
  }
  o.per_joint_topics = profile.layout == bs::TopicLayout::kPerJoint;
  o.hot_qos = profile.hot_qos;
  o.command_qos = profile.command_qos;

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
    o.view_period_ticks = bs::view_period_ticks(profile, ts);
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
        models[idx] = pe::JointModel::nonlinear(*setup.cylinder, ts, x0[idx], setup.load);
      else if (setup.load_moving_mass_kg > 0.0)  // with the load path (CHANGE_LOAD acts)
        models[idx] = pe::JointModel::linear(setup.design_plant, ts, x0[idx], setup.load,
                                             setup.load_moving_mass_kg);
      else
        models[idx] = pe::JointModel::linear(setup.design_plant, ts, x0[idx]);
      std::cout << fmt::format("plant_emulator: joint {} ({}): {} model, x0 = {} m", j, setup.name,
                               setup.cylinder ? "nonlinear cylinder" : "linear eq. 1", x0[idx])
                << std::endl;
      if (setup.load.any()) {
        const auto& l = setup.load;
        std::cout << fmt::format(
                         "plant_emulator: joint {} load: force {} N, step {} N at {} s, payload "
                         "{} kg",
                         j, l.force_n, l.step_force_n, l.step_time_s, l.payload_mass_kg)
                  << std::endl;
      }
    }
    engine.emplace(std::array<pe::JointModel, pe::kJointCount>{*models[0], *models[1], *models[2],
                                                               *models[3], *models[4], *models[5]},
                   timeout_ticks, ts);
    const auto& gravity = params.gravity;
    if (gravity.bit_mass_kg > 0.0 && geometry_file.empty()) {
      spdlog::error(
          "{}: gravity.bit_mass_kg = {} kg needs the boom's geometry file (--geometry FILE)",
          params.source, gravity.bit_mass_kg);
      return 2;
    }
    // With the geometry the engine carries gravity even at 0 kg, so that a load change can
    // put a mass at the bit on a running system.
    if (!geometry_file.empty()) {
      bolter::kinematics::Limits limits{};
      for (int j = 1; j <= pe::kJointCount; ++j) {
        const auto& l = params.joint(j).limits;
        limits[static_cast<size_t>(j - 1)] = {l.position_min_m, l.position_max_m};
      }
      engine->set_gravity({bolter::kinematics::Boom(
                               bolter::kinematics::boom_geometry(
                                   bolter::kinematics::load_geometry(geometry_file), popts.arm),
                               limits),
                           gravity.bit_mass_kg, gravity.acceleration_m_s2});
      std::cout << fmt::format(
                       "plant_emulator: gravity of {} kg at the bit (g = {} m/s^2) through {}",
                       gravity.bit_mass_kg, gravity.acceleration_m_s2, geometry_file)
                << std::endl;
    }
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
    popts.extra_topics = bs::service_topics();
    auto participant = bt::Participant::create(popts);
    bs::ProfileAnnouncer announcer(participant, "plant_emulator", profile);
    bs::Heartbeat heartbeat(participant, "plant_emulator", 1.0);
    pe::Emulator emu(o, std::move(*engine), participant, shutdown);
    std::atomic<bool> stop_beat{false};
    // The heartbeat once a second; the load changes every 10 ms.
    std::thread beat([&] {
      auto next_beat = std::chrono::steady_clock::now() + 1s;
      while (!stop_beat.load() && !shutdown.wait_for(10ms)) {
        emu.poll_load_changes();
        if (std::chrono::steady_clock::now() < next_beat) continue;
        next_beat += 1s;
        heartbeat.beat(msg::HEALTH_OK, "");
      }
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
