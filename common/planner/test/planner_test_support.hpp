#pragma once
// What the planner's tests share: a six-joint parameter set with hand-picked limits, goal
// builders, a harness that steps the planner and records every setpoint and event, and the
// limit check every recorded history must pass.
#include <bolter/goals/goals.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/planner/planner.hpp"

namespace bolter::planner::test {

constexpr double kTs = 0.001;
// Joint limits of the test arm (joint 2 is slower: half the velocity and acceleration).
constexpr double kPosMin = 0.0;
constexpr double kPosMax = 1.0;
constexpr double kVmax = 0.2;
constexpr double kAmax = 1.0;
constexpr double kJmax = 10.0;
constexpr double kStopDecel = 1.2;
constexpr double kV2 = 0.1;
constexpr double kA2 = 0.5;

inline config::Params test_params() {
  return config::parse_params(R"(
defaults:
  controller: {type: fopd, gains: {kp: 0.2, kd: 0.1, mu: 0.5}}
  limits:
    position_min_m: 0.0
    position_max_m: 1.0
    velocity_max_m_s: 0.2
    acceleration_max_m_s2: 1.0
    jerk_max_m_s3: 10.0
    stop_deceleration_m_s2: 1.2
joints:
  1: {name: lift}
  2: {name: swing, limits: {velocity_max_m_s: 0.1, acceleration_max_m_s2: 0.5}}
poses:
  home: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
  far: [0.9, 0.8, 0.7, 0.6, 0.5, 0.4]
)",
                              "test.yaml");
}

struct Limits {
  double vmax, amax, jmax, stop;
};
inline Limits limits_of(int joint) {
  return joint == 2 ? Limits{kV2, kA2, kJmax, kStopDecel} : Limits{kVmax, kAmax, kJmax, kStopDecel};
}

inline Goal move_to(std::uint64_t id, JointArray target, double duration = 0.0) {
  Goal g;
  g.id = id;
  g.kind = GoalKind::GOAL_MOVE_JOINTS;
  g.target = target;
  g.duration_s = duration;
  return g;
}

inline Goal jog(std::uint64_t id, int joint, double velocity, double duration = 0.0) {
  Goal g;
  g.id = id;
  g.kind = GoalKind::GOAL_JOG;
  g.jog_joint = joint;
  g.jog_velocity = velocity;
  g.jog_duration_s = duration;
  return g;
}

inline Goal stop(std::uint64_t id) {
  Goal g;
  g.id = id;
  g.kind = GoalKind::GOAL_STOP;
  return g;
}

struct Recorded {
  std::uint64_t tick;
  ArmSetpoint sp;
};

// Drives a planner tick by tick, recording setpoints and events.
class Harness {
 public:
  explicit Harness(JointArray start = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5}) : planner(test_params()) {
    planner.initialize(0, start);
    last = planner.setpoint();
  }
  SubmitResult submit(const Goal& g) {
    SubmitResult r = planner.submit(g);
    for (const auto& e : planner.events()) events.push_back(e);
    return r;
  }
  void estop(bool engaged) {
    planner.set_emergency_stop(engaged);
    for (const auto& e : planner.events()) events.push_back(e);
  }
  const ArmSetpoint& tick() {
    ++now;
    const ArmSetpoint& sp = planner.step(now);
    for (const auto& e : planner.events()) events.push_back(e);
    history.push_back({now, sp});
    last = sp;
    return sp;
  }
  void run(int ticks) {
    for (int i = 0; i < ticks; ++i) tick();
  }
  // Runs until the goal completes or is stopped; returns the completion tick (0 if never).
  std::uint64_t run_until_done(std::uint64_t goal, int max_ticks = 200000) {
    for (const auto& e : events) {
      if (e.goal_id == goal &&
          (e.state == GoalState::GOAL_COMPLETED || e.state == GoalState::GOAL_STOPPED ||
           e.state == GoalState::GOAL_REJECTED)) {
        return e.tick;
      }
    }
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      for (const auto& e : planner.events()) {
        if (e.goal_id == goal &&
            (e.state == GoalState::GOAL_COMPLETED || e.state == GoalState::GOAL_STOPPED ||
             e.state == GoalState::GOAL_REJECTED)) {
          return now;
        }
      }
    }
    return 0;
  }
  std::vector<GoalState> states_of(std::uint64_t goal) const {
    std::vector<GoalState> s;
    for (const auto& e : events) {
      if (e.goal_id == goal) s.push_back(e.state);
    }
    return s;
  }
  bool has(std::uint64_t goal, GoalState state) const {
    return std::any_of(events.begin(), events.end(),
                       [&](const GoalEvent& e) { return e.goal_id == goal && e.state == state; });
  }
  // The first event of `goal` in `state`; throws (failing the test) when there is none.
  const GoalEvent& event(std::uint64_t goal, GoalState state) const {
    for (const auto& e : events) {
      if (e.goal_id == goal && e.state == state) return e;
    }
    throw std::runtime_error("goal " + std::to_string(goal) + " has no event " +
                             std::string(bolter::goals::state_name(state)));
  }

  Planner planner;
  std::uint64_t now = 0;
  ArmSetpoint last{};
  std::vector<GoalEvent> events;
  std::vector<Recorded> history;
};

// Checks every recorded tick against every joint's limits and the continuity of the samples:
// between ticks the position moves at most vmax Ts, the velocity at most amax Ts and the
// acceleration at most jmax Ts (with the stop deceleration as the acceleration bound when
// `allow_stop_decel`).
inline void expect_within_limits(const std::vector<Recorded>& h, bool allow_stop_decel = false) {
  constexpr double kRel = 1e-9;
  for (std::size_t k = 0; k < h.size(); ++k) {
    for (int j = 1; j <= kJoints; ++j) {
      const Limits l = limits_of(j);
      const double amax = allow_stop_decel ? std::max(l.amax, l.stop) : l.amax;
      const auto& s = h[k].sp[static_cast<std::size_t>(j - 1)];
      ASSERT_LE(std::abs(s.velocity), l.vmax * (1 + kRel))
          << "joint " << j << " tick " << h[k].tick;
      ASSERT_LE(std::abs(s.acceleration), amax * (1 + kRel))
          << "joint " << j << " tick " << h[k].tick;
      ASSERT_GE(s.position, kPosMin - 1e-12) << "joint " << j << " tick " << h[k].tick;
      ASSERT_LE(s.position, kPosMax + 1e-12) << "joint " << j << " tick " << h[k].tick;
      if (k == 0) continue;
      const auto& p = h[k - 1].sp[static_cast<std::size_t>(j - 1)];
      ASSERT_LE(std::abs(s.position - p.position), l.vmax * kTs * (1 + kRel) + 1e-15)
          << "joint " << j << " tick " << h[k].tick;
      ASSERT_LE(std::abs(s.velocity - p.velocity), amax * kTs * (1 + kRel) + 1e-15)
          << "joint " << j << " tick " << h[k].tick;
      ASSERT_LE(std::abs(s.acceleration - p.acceleration), l.jmax * kTs * (1 + kRel) + 1e-15)
          << "joint " << j << " tick " << h[k].tick;
    }
  }
}

inline JointArray positions(const ArmSetpoint& sp) {
  JointArray x{};
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = sp[i].position;
  return x;
}

}  // namespace bolter::planner::test
