// bolter-planner: the setpoint planner service. Wiring only: parameters, transport endpoints,
// the PlannerAdapter (planner_adapter.hpp) and the heartbeat. See README.md for topics, options
// and the timing contract.
#include <bolter/log/log.hpp>

// GCC 12 reports a false -Wnull-dereference inside CLI11's inline string helpers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <fmt/ranges.h>
#include <algorithm>
#include <atomic>
#include <bolter/app/notify.hpp>
#include <bolter/config/params.hpp>
#include <bolter/goals/goals.hpp>
#include <bolter/planner/clearance.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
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
  std::vector<std::string> arms;     // several booms in this one process (--arms)
  double clearance_m = 0.0;          // 0: no check between the booms
  double tool_state_rate_hz = 50.0;  // bolter/tool_state with --geometry; 0: none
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
  bt::add_arms_option(app, opt.arms,
                      "Plan for the machine's two booms in this one process, e.g. right,left "
                      "(each on its arm's topics bolter/ARM/...), so that every goal is decided "
                      "knowing both booms' planned paths; each arm's boom is the --geometry "
                      "file's boom of its name");
  app.add_option("--clearance", opt.clearance_m,
                 "With --arms and --geometry: refuse a goal whose path would bring the booms' "
                 "links (their axes) closer than this, m (covers the links' half-widths and a "
                 "margin; default 0: no check)")
      ->check(CLI::Range(0.0, 5.0));
  app.add_option("--tool-state-rate", opt.tool_state_rate_hz,
                 "With --geometry: publish the drill bit's pose (bolter/tool_state, from the "
                 "measured joint positions) at this rate, Hz (0: not at all)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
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
  std::uint64_t view_period = 0;  // bolter/setpoint/view
  try {
    view_period = bolter::services::view_period_ticks(profile, params.sample_time_s());
  } catch (const bolter::services::ProfileError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  // The machine's geometry file: each boom planned for is its boom of the arm's name.
  std::optional<bolter::kinematics::Geometry> geometry;
  bolter::kinematics::Limits limits{};
  if (!opt.geometry.empty()) {
    try {
      geometry = bolter::kinematics::load_geometry(opt.geometry);
      limits = bolter::kinematics::load_joint_limits(opt.params);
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

  // One boom (the plain topics, or its arm's with --arm), or the machine's booms (--arms): one
  // planner each, on its arm's topics, all decided under one lock.
  if (const auto error = bt::arms_error(opt.arms, opt.transport.arm)) {
    spdlog::error("{}", *error);
    return 2;
  }
  if (opt.clearance_m > 0.0 && (opt.arms.size() != 2 || !geometry)) {
    spdlog::error("--clearance needs --arms with the two booms' names and --geometry");
    return 2;
  }
  if (opt.self_clock && !opt.arms.empty()) {
    spdlog::error("--self-clock plans for one boom (no --arms)");
    return 2;
  }
  std::vector<std::string> arms = opt.arms;
  if (arms.empty()) arms.emplace_back();  // the participant's own (plain names, or --arm's)
  std::vector<std::optional<bolter::kinematics::Boom>> booms(arms.size());
  for (std::size_t i = 0; geometry && i < arms.size(); ++i) {
    const std::string& name = arms[i].empty() ? opt.transport.arm : arms[i];
    try {
      booms[i].emplace(bolter::kinematics::boom_geometry(*geometry, name), limits);
    } catch (const std::exception& e) {
      spdlog::error("--geometry {}: {}", opt.geometry, e.what());
      return 2;
    }
  }

  bt::ShutdownSignal shutdown;  // before any thread
  spdlog::info("{}", bolter::services::describe(bolter::services::apply_rt_options(opt.rt)));

  try {
    if (opt.transport.name == "bolter") opt.transport.name = "planner";
    opt.transport.extra_topics = bolter::services::service_topics();
    bt::Participant participant = bt::Participant::create(opt.transport);
    bolter::services::ProfileAnnouncer announcer(participant, "planner", profile);
    const bool log = !opt.quiet;
    // One lock serializes every adapter between the state, goal and e-stop callbacks. It is
    // contended only while a goal or an e-stop is being decided (microseconds, rarely).
    std::mutex mutex;

    // One boom's planner and its endpoints (callbacks run with the lock held).
    struct ArmPlanner {
      std::string arm;
      bolter::planner_service::PlannerAdapter adapter;
      bt::Writer<msg::JointSetpoint> setpoint_writer;
      bt::Writer<msg::GoalStatus> status_writer;
      bt::Writer<msg::AuthorityState> authority_writer;
      std::optional<bt::Writer<msg::ToolState>> tool_writer;  // with a boom
      std::optional<bolter::services::Heartbeat> heartbeat;
      bt::Reader<msg::OperatorGoal> goal_reader;
      bt::Reader<msg::AuthorityRequest> authority_reader;
      bt::Reader<msg::JointState> state_reader;
      bolter::services::ViewWriter<msg::JointSetpoint> setpoint_view;  // for live views
      std::string topic(const char* plain) const { return bt::arm_topic(arm, plain); }
      // Statuses are few (a goal's life is about four of them).
      void publish_statuses(bool log) {
        for (const msg::GoalStatus& st : adapter.statuses()) {
          status_writer.write(st);
          if (log)
            spdlog::info("{}goal {} {} at tick {}{}{}", arm.empty() ? "" : arm + ": ", st.goal_id(),
                         bolter::goals::state_name(st.state()), st.header().tick(),
                         st.reason().size() ? ": " : "", st.reason().c_str());
        }
      }
      // After each call into the adapter (a decision is rare).
      void publish_authority(bool log) {
        if (!adapter.authority_changed()) return;
        const msg::AuthorityState& a = adapter.authority_state();
        authority_writer.write(a);
        if (log)
          spdlog::info("{}command authority at tick {}: {} ({}); holder {}",
                       arm.empty() ? "" : arm + ": ", a.header().tick(),
                       bolter::planner::to_string(adapter.authority().last().decision),
                       a.reason().c_str(), a.holder().size() ? a.holder().c_str() : "none");
      }
      void publish_setpoints() {
        for (const msg::JointSetpoint& sp : adapter.setpoints()) {
          setpoint_writer.write(sp);
          setpoint_view.write(sp);
        }
        if (tool_writer && adapter.tool_state()) tool_writer->write(*adapter.tool_state());
      }
    };
    std::vector<std::unique_ptr<ArmPlanner>> planners;
    for (std::size_t i = 0; i < arms.size(); ++i) {
      auto a = std::make_unique<ArmPlanner>(
          ArmPlanner{arms[i],
                     bolter::planner_service::PlannerAdapter(params, booms[i]),
                     {},
                     {},
                     {},
                     std::nullopt,
                     std::nullopt,
                     {},
                     {},
                     {},
                     {}});
      a->setpoint_writer =
          participant.create_writer<msg::JointSetpoint>(a->topic("bolter/setpoint"));
      a->setpoint_view = {participant, a->topic("bolter/setpoint"), view_period,
                          static_cast<int>(a->adapter.setpoints().size())};
      a->status_writer = participant.create_writer<msg::GoalStatus>(a->topic("bolter/goal_status"));
      a->authority_writer =
          participant.create_writer<msg::AuthorityState>(a->topic("bolter/authority_state"));
      if (booms[i] && opt.tool_state_rate_hz > 0.0) {
        a->tool_writer = participant.create_writer<msg::ToolState>(a->topic("bolter/tool_state"));
        a->adapter.set_tool_state_period(std::max<std::uint64_t>(
            1, static_cast<std::uint64_t>(
                   std::llround(1.0 / (opt.tool_state_rate_hz * params.sample_time_s())))));
      }
      a->heartbeat.emplace(participant, bolter::services::arm_qualified(a->arm, "planner"),
                           opt.heartbeat_period_s);
      planners.push_back(std::move(a));
    }
    // The booms' clearance: each goal's path against the other boom's planned path, sampled
    // every 10 ms over both until the later one is at rest.
    if (opt.clearance_m > 0.0) {
      for (std::size_t i = 0; i < 2; ++i) {
        ArmPlanner& self = *planners[i];
        const ArmPlanner& other = *planners[1 - i];
        const auto* own_boom = &*booms[i];
        const auto* other_boom = &*booms[1 - i];
        const double ts = params.sample_time_s();
        self.adapter.set_path_check(
            [&self, &other, own_boom, other_boom, clearance = opt.clearance_m, ts](
                const std::function<bolter::planner::JointArray(std::uint64_t)>& path,
                std::uint64_t from, std::uint64_t to) -> std::optional<std::string> {
              const auto& op = other.adapter.planner();
              const std::uint64_t until = std::max(to, op.planned_end_tick());
              const auto a = bolter::planner::closest_approach(
                  {own_boom, path},
                  {other_boom, [&op](std::uint64_t k) { return op.planned_at(k); }}, from, until,
                  10);
              if (a.distance_m >= clearance) return std::nullopt;
              return fmt::format(
                  "the booms would come {:.3f} m apart (clearance {:.3f} m) {:.2f} s after the "
                  "goal's start: the {} boom's {} and the {} boom's {}",
                  std::max(0.0, a.distance_m), clearance, static_cast<double>(a.tick - from) * ts,
                  self.arm, bolter::kinematics::link_name(a.link_a), other.arm,
                  bolter::kinematics::link_name(a.link_b));
            });
      }
    }
    for (auto& a : planners) a->authority_writer.write(a->adapter.authority_state());

    for (auto& a : planners) {
      ArmPlanner& p = *a;  // owned by `planners`, which outlives every reader below
      bt::ReaderOptions<msg::OperatorGoal> goal_opts;
      goal_opts.on_sample = [&mutex, &p, log](const msg::OperatorGoal& g) {
        std::lock_guard lock(mutex);
        p.adapter.on_goal(g);
        p.publish_authority(log);  // an implicit grant before the goal's status
        p.publish_statuses(log);
      };
      p.goal_reader =
          participant.create_reader<msg::OperatorGoal>(p.topic("bolter/goal"), goal_opts);
      bt::ReaderOptions<msg::AuthorityRequest> authority_opts;
      authority_opts.on_sample = [&mutex, &p, log](const msg::AuthorityRequest& r) {
        std::lock_guard lock(mutex);
        p.adapter.on_authority_request(r);
        p.publish_authority(log);
      };
      p.authority_reader = participant.create_reader<msg::AuthorityRequest>(
          p.topic("bolter/authority_request"), authority_opts);
      if (!opt.self_clock) {
        bt::ReaderOptions<msg::JointState> state_opts;
        // The update path: no allocation (statuses_ is reserved), no I/O unless a goal changes
        // state at this tick.
        state_opts.on_sample = [&mutex, &p, log](const msg::JointState& st) {
          std::lock_guard lock(mutex);
          if (p.adapter.on_joint_state(st)) p.publish_setpoints();
          p.publish_authority(log);  // a lapse
          if (!p.adapter.statuses().empty()) p.publish_statuses(log);
        };
        p.state_reader =
            participant.create_reader<msg::JointState>(p.topic("bolter/joint_state"), state_opts);
      }
    }

    // The emergency stop is the machine's: every boom's planner obeys it.
    bt::ReaderOptions<msg::EmergencyStop> estop_opts;
    estop_opts.on_sample = [&](const msg::EmergencyStop& e) {
      std::lock_guard lock(mutex);
      for (auto& a : planners) {
        a->adapter.on_emergency_stop(e);
        a->publish_statuses(log);
      }
      if (log) {
        spdlog::warn("emergency stop {} by {}", e.engaged() ? "engaged" : "released",
                     e.source().c_str());
      }
    };
    auto estop_reader =
        participant.create_reader<msg::EmergencyStop>("bolter/emergency_stop", estop_opts);

    std::thread clock_thread;
    std::atomic<bool> clock_run{true};
    if (opt.self_clock) {
      ArmPlanner& p = *planners.front();
      {
        std::lock_guard lock(mutex);
        p.adapter.start_self_clocked(start, realtime_ns());
      }
      clock_thread = std::thread([&] {
        const auto period = std::chrono::nanoseconds(std::llround(params.sample_time_s() * 1e9));
        auto next = std::chrono::steady_clock::now();
        for (std::uint64_t tick = 1; clock_run.load(); ++tick) {
          next += period;
          std::this_thread::sleep_until(next);
          std::lock_guard lock(mutex);
          if (p.adapter.on_self_tick(tick, realtime_ns())) p.publish_setpoints();
          p.publish_authority(log);
          if (!p.adapter.statuses().empty()) p.publish_statuses(log);
        }
      });
    }

    // READY once the peers this service cannot work without are matched: each boom's plant
    // states in and a consumer of its setpoints (its shaper). Self-clocked, there are none. It
    // beats its heartbeat (health WARN) while it waits.
    std::vector<bolter::services::MatchRequirement> needs;
    if (!opt.self_clock)
      for (const auto& a : planners) {
        needs.push_back(bolter::services::requirement(a->state_reader, 1,
                                                      a->topic("bolter/joint_state") + " writers"));
        needs.push_back(bolter::services::requirement(a->setpoint_writer, 1,
                                                      a->topic("bolter/setpoint") + " readers"));
      }
    bolter::services::ReadyGate ready(
        "planner", std::move(needs),
        fmt::format("{} domain {}{}{}", bt::to_string(participant.vendor()), participant.domain(),
                    opt.self_clock ? " self-clocked" : "",
                    opt.arms.empty() ? "" : fmt::format(" arms {}", fmt::join(opt.arms, ","))));
    auto next_hb = std::chrono::steady_clock::now();
    const auto hb_period = std::chrono::duration<double>(opt.heartbeat_period_s);

    while (!shutdown.wait_for(20ms)) {
      bolter::app::watchdog().kick();
      ready.poll();
      if (std::chrono::steady_clock::now() < next_hb) continue;
      next_hb += std::chrono::duration_cast<std::chrono::steady_clock::duration>(hb_period);
      for (auto& a : planners) {
        std::string message;
        msg::HealthLevel level = msg::HEALTH_OK;
        std::uint64_t tick = 0;
        {
          std::lock_guard lock(mutex);
          const auto& p = a->adapter.planner();
          const auto& c = a->adapter.counters();
          if (a->adapter.emergency_stop()) {
            level = msg::HEALTH_WARN;
            message = "emergency stop engaged";
          } else if (!a->adapter.initialized()) {
            level = msg::HEALTH_WARN;
            message = "waiting for the plant's first complete state";
          } else {
            message = std::string(bolter::planner::to_string(p.mode())) + " tick " +
                      std::to_string(a->adapter.setpoint_tick()) + " goal " +
                      std::to_string(p.active_goal_id()) + " accepted " +
                      std::to_string(c.goals_accepted) + " rejected " +
                      std::to_string(c.goals_rejected);
          }
          tick = a->adapter.setpoint_tick();
        }
        a->heartbeat->beat(level, message, tick);
      }
    }

    clock_run = false;
    if (clock_thread.joinable()) clock_thread.join();
    for (const auto& a : planners) {
      const auto c = a->adapter.counters();
      std::fprintf(stderr,
                   "bolter-planner: %sshutting down (signal %d): %llu ticks, %llu re-published, "
                   "%llu stale and %llu invalid states, goals %llu accepted / %llu rejected / "
                   "%llu duplicate\n",
                   a->arm.empty() ? "" : (a->arm + ": ").c_str(), shutdown.signal_number(),
                   static_cast<unsigned long long>(c.ticks),
                   static_cast<unsigned long long>(c.republished),
                   static_cast<unsigned long long>(c.stale_states),
                   static_cast<unsigned long long>(c.invalid_states),
                   static_cast<unsigned long long>(c.goals_accepted),
                   static_cast<unsigned long long>(c.goals_rejected),
                   static_cast<unsigned long long>(c.duplicate_goals));
    }
    // Readers first, so no callback runs while the writers and the adapters go away.
    estop_reader = {};
    for (auto& a : planners) {
      a->state_reader = {};
      a->goal_reader = {};
      a->authority_reader = {};
    }
  } catch (const bt::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
