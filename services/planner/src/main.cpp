// bolter-planner: the setpoint planner service. Wiring only: parameters, transport endpoints,
// the PlannerAdapter (planner_adapter.hpp) and the heartbeat. See README.md for topics, options
// and the timing contract.
#include <bolter/log/log.hpp>

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <atomic>
#include <bolter/app/notify.hpp>
#include <bolter/config/params.hpp>
#include <bolter/goals/goals.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bolter/planner_service/planner_adapter.hpp"
#include "bolter/services/profile_options.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace {

namespace bt = bolter::transport;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

using bolter::services::realtime_ns;

struct Options {
  std::string params;
  std::string geometry;
  bt::ParticipantOptions transport;
  bool self_clock = false;
  std::string initial_pose;
  std::vector<double> initial_positions;
  double heartbeat_period_s = 0.2;
  bool quiet = false;
  bolter::services::RtOptions rt;
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "bolter-planner: plans synchronized, jerk-limited setpoints for the six joints from "
      "operator goals (bolter/goal), one tick ahead of the plant (bolter/joint_state tick k -> "
      "bolter/setpoint tick k+1)."};
  bolter::log::Program log_program{"bolter-planner"};
  bolter::log::add_options(app, log_program);
  app.add_option("--params", opt.params, "Parameter file (deploy/params/joints.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--geometry", opt.geometry,
                 "Boom geometry file (deploy/params/boom-geometry.yaml): enables tool-space goals "
                 "(drill-at, approach, retract)")
      ->check(CLI::ExistingFile);
  bt::add_transport_options(app, opt.transport);
  app.add_flag("--self-clock", opt.self_clock,
               "Tick on the wall clock at the parameter file's sample time instead of following "
               "the plant's states (for consoles and tests without a plant)");
  app.add_option("--initial-pose", opt.initial_pose,
                 "With --self-clock: start holding this pose of the parameter file");
  app.add_option("--initial-positions", opt.initial_positions,
                 "With --self-clock: start holding these six positions, m (six values)")
      ->expected(6);
  app.add_option("--heartbeat-period", opt.heartbeat_period_s, "Heartbeat period, s")
      ->check(CLI::Range(0.01, 10.0));
  app.add_flag("--quiet", opt.quiet, "Do not log goal statuses on stderr");
  bolter::services::ProfileOptions profile_opts(app, {});
  bolter::services::add_rt_options(app, opt.rt);
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  bolter::services::TransportProfile profile;
  try {
    profile = profile_opts.resolve();
  } catch (const bolter::services::ProfileError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  bolter::config::Params params;
  try {
    params = bolter::config::load_params(opt.params);
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("invalid parameter file:\n{}", e.what());
    return 2;
  }
  std::optional<bolter::kinematics::Boom> boom;
  if (!opt.geometry.empty()) {
    try {
      boom.emplace(bolter::kinematics::load_geometry(opt.geometry),
                   bolter::kinematics::load_joint_limits(opt.params));
    } catch (const std::exception& e) {
      spdlog::error("--geometry {}: {}", opt.geometry, e.what());
      return 2;
    }
  }
  bolter::planner::JointArray start{};
  if (opt.self_clock) {
    if (!opt.initial_pose.empty() && !opt.initial_positions.empty()) {
      spdlog::error("give --initial-pose or --initial-positions, not both");
      return 2;
    }
    if (!opt.initial_pose.empty()) {
      const auto* pose = params.find_pose(opt.initial_pose);
      if (!pose) {
        spdlog::error("--initial-pose {}: no such pose in {}", opt.initial_pose, opt.params);
        return 2;
      }
      start = pose->position_m;
    } else if (!opt.initial_positions.empty()) {
      for (std::size_t i = 0; i < start.size(); ++i) start[i] = opt.initial_positions[i];
    } else {
      // Mid-stroke of every joint: inside the limits whatever they are.
      for (std::size_t i = 0; i < start.size(); ++i) {
        const auto& l = params.joints[i].limits;
        start[i] = 0.5 * (l.position_min_m + l.position_max_m);
      }
    }
  } else if (!opt.initial_pose.empty() || !opt.initial_positions.empty()) {
    spdlog::error(
        "--initial-pose/--initial-positions need --self-clock (with a plant, the planner starts "
        "where the plant says the arm is)");
    return 2;
  }

  bt::ShutdownSignal shutdown;  // before any thread
  spdlog::info("{}", bolter::services::describe(bolter::services::apply_rt_options(opt.rt)));

  try {
    if (opt.transport.name == "bolter") opt.transport.name = "planner";
    bt::Participant participant = bt::Participant::create(opt.transport);
    bolter::services::ProfileAnnouncer announcer(participant, "planner", profile);
    auto setpoint_writer = participant.create_writer<msg::JointSetpoint>("bolter/setpoint");
    auto status_writer = participant.create_writer<msg::GoalStatus>("bolter/goal_status");
    auto authority_writer =
        participant.create_writer<msg::AuthorityState>("bolter/authority_state");
    bolter::services::Heartbeat heartbeat(participant, "planner", opt.heartbeat_period_s);

    // One lock serializes the adapter between the state, goal and e-stop callbacks. It is
    // contended only while a goal or an e-stop is being decided (microseconds, rarely).
    std::mutex mutex;
    bolter::planner_service::PlannerAdapter adapter(params, std::move(boom));
    const bool log = !opt.quiet;

    // Called with the lock held. Statuses are few (a goal's life is about four of them).
    auto publish_statuses = [&] {
      for (const msg::GoalStatus& s : adapter.statuses()) {
        status_writer.write(s);
        if (log) {
          spdlog::info("goal {} {} at tick {}{}{}", s.goal_id(),
                       bolter::goals::state_name(s.state()), s.header().tick(),
                       s.reason().size() ? ": " : "", s.reason().c_str());
        }
      }
    };
    // Called with the lock held, after each call into the adapter (a decision is rare).
    auto publish_authority = [&] {
      if (!adapter.authority_changed()) return;
      const msg::AuthorityState& a = adapter.authority_state();
      authority_writer.write(a);
      if (log) {
        spdlog::info("command authority at tick {}: {} ({}); holder {}", a.header().tick(),
                     bolter::planner::to_string(adapter.authority().last().decision),
                     a.reason().c_str(), a.holder().size() ? a.holder().c_str() : "none");
      }
    };
    authority_writer.write(adapter.authority_state());  // transient-local: nobody holds it yet
    auto publish_setpoints = [&] {
      for (const msg::JointSetpoint& sp : adapter.setpoints()) setpoint_writer.write(sp);
    };

    bt::ReaderOptions<msg::OperatorGoal> goal_opts;
    goal_opts.on_sample = [&](const msg::OperatorGoal& g) {
      std::lock_guard lock(mutex);
      adapter.on_goal(g);
      publish_authority();  // an implicit grant before the goal's status
      publish_statuses();
    };
    auto goal_reader = participant.create_reader<msg::OperatorGoal>("bolter/goal", goal_opts);

    bt::ReaderOptions<msg::EmergencyStop> estop_opts;
    estop_opts.on_sample = [&](const msg::EmergencyStop& e) {
      std::lock_guard lock(mutex);
      adapter.on_emergency_stop(e);
      publish_statuses();
      if (log) {
        spdlog::warn("emergency stop {} by {}", e.engaged() ? "engaged" : "released",
                     e.source().c_str());
      }
    };
    auto estop_reader =
        participant.create_reader<msg::EmergencyStop>("bolter/emergency_stop", estop_opts);

    bt::ReaderOptions<msg::AuthorityRequest> authority_opts;
    authority_opts.on_sample = [&](const msg::AuthorityRequest& r) {
      std::lock_guard lock(mutex);
      adapter.on_authority_request(r);
      publish_authority();
    };
    auto authority_reader = participant.create_reader<msg::AuthorityRequest>(
        "bolter/authority_request", authority_opts);

    bt::Reader<msg::JointState> state_reader;
    if (!opt.self_clock) {
      bt::ReaderOptions<msg::JointState> state_opts;
      // The update path: no allocation (statuses_ is reserved), no I/O unless a goal changes
      // state at this tick.
      state_opts.on_sample = [&](const msg::JointState& s) {
        std::lock_guard lock(mutex);
        if (adapter.on_joint_state(s)) publish_setpoints();
        publish_authority();  // a lapse
        if (!adapter.statuses().empty()) publish_statuses();
      };
      state_reader = participant.create_reader<msg::JointState>("bolter/joint_state", state_opts);
    }

    std::thread clock_thread;
    std::atomic<bool> clock_run{true};
    if (opt.self_clock) {
      {
        std::lock_guard lock(mutex);
        adapter.start_self_clocked(start, realtime_ns());
      }
      clock_thread = std::thread([&] {
        const auto period = std::chrono::nanoseconds(std::llround(params.sample_time_s() * 1e9));
        auto next = std::chrono::steady_clock::now();
        for (std::uint64_t tick = 1; clock_run.load(); ++tick) {
          next += period;
          std::this_thread::sleep_until(next);
          std::lock_guard lock(mutex);
          if (adapter.on_self_tick(tick, realtime_ns())) publish_setpoints();
          publish_authority();
          if (!adapter.statuses().empty()) publish_statuses();
        }
      });
    }

    // READY once the peers this service cannot work without are matched: the plant's states
    // in and a consumer of the setpoints (the shaper). Self-clocked, there are none. It beats
    // its heartbeat (health WARN) while it waits.
    std::vector<bolter::services::MatchRequirement> needs;
    if (!opt.self_clock) {
      needs.push_back(bolter::services::requirement(state_reader, 1, "bolter/joint_state writers"));
      needs.push_back(bolter::services::requirement(setpoint_writer, 1, "bolter/setpoint readers"));
    }
    bolter::services::ReadyGate ready(
        "planner", std::move(needs),
        fmt::format("{} domain {}{}", bt::to_string(participant.vendor()), participant.domain(),
                    opt.self_clock ? " self-clocked" : ""));
    auto next_hb = std::chrono::steady_clock::now();
    const auto hb_period = std::chrono::duration<double>(opt.heartbeat_period_s);

    while (!shutdown.wait_for(20ms)) {
      bolter::app::watchdog().kick();
      ready.poll();
      if (std::chrono::steady_clock::now() < next_hb) continue;
      next_hb += std::chrono::duration_cast<std::chrono::steady_clock::duration>(hb_period);
      std::string message;
      msg::HealthLevel level = msg::HEALTH_OK;
      std::uint64_t tick = 0;
      {
        std::lock_guard lock(mutex);
        const auto& p = adapter.planner();
        const auto& c = adapter.counters();
        if (adapter.emergency_stop()) {
          level = msg::HEALTH_WARN;
          message = "emergency stop engaged";
        } else if (!adapter.initialized()) {
          level = msg::HEALTH_WARN;
          message = "waiting for the plant's first complete state";
        } else {
          message = std::string(bolter::planner::to_string(p.mode())) + " tick " +
                    std::to_string(adapter.setpoint_tick()) + " goal " +
                    std::to_string(p.active_goal_id()) + " accepted " +
                    std::to_string(c.goals_accepted) + " rejected " +
                    std::to_string(c.goals_rejected);
        }
        tick = adapter.setpoint_tick();
      }
      heartbeat.beat(level, message, tick);
    }

    clock_run = false;
    if (clock_thread.joinable()) clock_thread.join();
    const auto c = adapter.counters();
    std::fprintf(stderr,
                 "bolter-planner: shutting down (signal %d): %llu ticks, %llu re-published, %llu "
                 "stale and %llu invalid states, goals %llu accepted / %llu rejected / %llu "
                 "duplicate\n",
                 shutdown.signal_number(), static_cast<unsigned long long>(c.ticks),
                 static_cast<unsigned long long>(c.republished),
                 static_cast<unsigned long long>(c.stale_states),
                 static_cast<unsigned long long>(c.invalid_states),
                 static_cast<unsigned long long>(c.goals_accepted),
                 static_cast<unsigned long long>(c.goals_rejected),
                 static_cast<unsigned long long>(c.duplicate_goals));
    // Readers first, so no callback runs while the writers and the adapter go away.
    state_reader = {};
    goal_reader = {};
    estop_reader = {};
    authority_reader = {};
  } catch (const bt::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
