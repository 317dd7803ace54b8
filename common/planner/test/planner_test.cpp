// The six-joint planner: synchronized moves within every joint's limits (property tests over
// random goals with a fixed seed), stops, jogs, timing of goals, rejections with reasons, and
// no allocation per tick.
#include "bolter/planner/planner.hpp"

#include <bolter/goals/goals.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

// Counts heap allocations so that the per-tick path can be shown not to allocate.
namespace {
std::atomic<long> g_allocations{0};
}
// noinline: GCC would otherwise see new/free pairs after inlining and warn about a mismatch.
__attribute__((noinline)) void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace bolter::planner {
namespace {

using ::testing::HasSubstr;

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

config::Params test_params() {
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
Limits limits_of(int joint) {
  return joint == 2 ? Limits{kV2, kA2, kJmax, kStopDecel} : Limits{kVmax, kAmax, kJmax, kStopDecel};
}

Goal move_to(std::uint64_t id, JointArray target, double duration = 0.0) {
  Goal g;
  g.id = id;
  g.kind = GoalKind::GOAL_MOVE_JOINTS;
  g.target = target;
  g.duration_s = duration;
  return g;
}

Goal jog(std::uint64_t id, int joint, double velocity, double duration = 0.0) {
  Goal g;
  g.id = id;
  g.kind = GoalKind::GOAL_JOG;
  g.jog_joint = joint;
  g.jog_velocity = velocity;
  g.jog_duration_s = duration;
  return g;
}

Goal stop(std::uint64_t id) {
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
void expect_within_limits(const std::vector<Recorded>& h, bool allow_stop_decel = false) {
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

JointArray positions(const ArmSetpoint& sp) {
  JointArray x{};
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = sp[i].position;
  return x;
}

// ------------------------------------------------------------------ moves

TEST(Move, AcceptedMoveReachesTheTargetAtRest) {
  Harness h;
  const JointArray target{0.7, 0.6, 0.3, 0.5, 0.9, 0.1};
  ASSERT_TRUE(h.submit(move_to(1, target)).queued);
  const auto done = h.run_until_done(1);
  ASSERT_NE(done, 0u);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  for (std::size_t i = 0; i < target.size(); ++i) {
    EXPECT_EQ(h.last[i].position, target[i]);  // exactly, not approximately
    EXPECT_EQ(h.last[i].velocity, 0.0);
    EXPECT_EQ(h.last[i].acceleration, 0.0);
  }
  // Completed at the first tick at or after the planned duration.
  const double planned = h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s;
  const auto accepted_tick = h.event(1, GoalState::GOAL_ACCEPTED).tick;
  EXPECT_EQ(done, accepted_tick + static_cast<std::uint64_t>(std::ceil(planned / kTs - 1e-9)));
  expect_within_limits(h.history);
}

TEST(Move, StartsAtRestFromTheHeldPosition) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.7, 0.6, 0.3, 0.5, 0.9, 0.1})).queued);
  // Due now: anchored at the last published tick (0), whose setpoint is the start at rest.
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACTIVE).tick, 0u);
  for (const auto& s : h.planner.setpoint()) {
    EXPECT_EQ(s.position, 0.5);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  h.tick();  // tick 1 is the first to move
  EXPECT_GT(h.last[0].position, 0.5);
  EXPECT_GT(h.last[0].velocity, 0.0);
}

TEST(Move, AllJointsFinishAtTheSameTick) {
  Harness h;
  const JointArray target{0.9, 0.45, 0.1, 0.52, 0.5, 0.2};  // joint 5 does not move
  ASSERT_TRUE(h.submit(move_to(1, target)).queued);
  const auto done = h.run_until_done(1);
  ASSERT_GE(h.history.size(), 2u);
  const auto& before = h.history[h.history.size() - 2].sp;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (i == 4) {
      EXPECT_EQ(before[i].position, 0.5);
      continue;
    }
    // Every moving joint is still short of its target one tick before completion.
    EXPECT_NE(before[i].position, target[i]) << "joint " << i + 1;
    EXPECT_GT(std::abs(before[i].velocity) + std::abs(before[i].acceleration), 0.0);
  }
  EXPECT_EQ(h.history.back().tick, done);
}

TEST(Move, OtherJointsAreTimeScaledCopiesOfTheSlowest) {
  // Joint 1 moves 0.4 m, joint 3 moves -0.2 m: x3 - x3(0) = -(1/2) (x1 - x1(0)) at every tick
  // (straight line in joint space).
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.3, 0.5, 0.5, 0.5})).queued);
  h.run_until_done(1);
  for (const auto& r : h.history) {
    EXPECT_NEAR(r.sp[2].position - 0.5, -0.5 * (r.sp[0].position - 0.5), 1e-15);
    EXPECT_NEAR(r.sp[2].velocity, -0.5 * r.sp[0].velocity, 1e-15);
  }
}

TEST(Move, TheSlowestJointSetsTheDuration) {
  // Joint 1 alone, 0.4 m with V = 0.2, A = 1, J = 10: Tj = 0.1 s, Ta = V/A + Tj = 0.3 s,
  // cruise 0.4/0.2 - 0.3 = 1.7 s, T = 2.3 s. Adding joint 3 with a shorter move leaves it.
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.3, 0.5, 0.5, 0.5})).queued);
  h.tick();
  EXPECT_NEAR(h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 2.3, 1e-12);
  // Joint 2 (V = 0.1, A = 0.5) moving 0.4 m: Tj = 0.05, Ta = 0.25, cruise 4 - 0.25 = 3.75,
  // T = 4.25 s; joint 1 moving as far is time-scaled to it.
  Harness h2;
  ASSERT_TRUE(h2.submit(move_to(1, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5})).queued);
  h2.tick();
  EXPECT_NEAR(h2.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 4.25, 1e-12);
  int slowest = 0;
  EXPECT_NEAR(h2.planner.minimum_move_duration({0.5, 0.5, 0.5, 0.5, 0.5, 0.5},
                                               {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, &slowest),
              4.25, 1e-12);
  EXPECT_EQ(slowest, 2);
}

TEST(Move, ARequestedDurationStretchesTheMotion) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}, 5.0)).queued);
  const auto done = h.run_until_done(1);
  // Anchored at tick 0, 5 s = 5000 ticks later it is there.
  EXPECT_EQ(done, 5000u);
  EXPECT_NEAR(h.event(1, GoalState::GOAL_ACCEPTED).planned_duration_s, 5.0, 1e-12);
  expect_within_limits(h.history);
}

TEST(Move, ANamedPoseMovesToItsPositions) {
  Harness h;
  Goal g;
  g.id = 4;
  g.kind = GoalKind::GOAL_NAMED_POSE;
  g.pose_name = "far";
  ASSERT_TRUE(h.submit(g).queued);
  ASSERT_NE(h.run_until_done(4), 0u);
  EXPECT_EQ(positions(h.last), (JointArray{0.9, 0.8, 0.7, 0.6, 0.5, 0.4}));
}

TEST(Move, AMoveToWhereTheArmIsCompletesAtOnce) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.tick();
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
}

TEST(Move, RandomGoalsNeverExceedTheLimits) {
  // Property: 60 random targets in a row, each run to completion (fixed seed).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(kPosMin, kPosMax);
  std::uniform_int_distribution<int> slow(0, 3);
  Harness h;
  for (std::uint64_t id = 1; id <= 60; ++id) {
    JointArray t{};
    for (auto& x : t) x = pos(rng);
    const double duration = slow(rng) == 0 ? 12.0 : 0.0;  // sometimes stretched
    ASSERT_TRUE(h.submit(move_to(id, t, duration)).queued);
    ASSERT_NE(h.run_until_done(id), 0u);
    ASSERT_EQ(positions(h.last), t);
  }
  expect_within_limits(h.history);
}

// ------------------------------------------------------------------ stops and interruptions

TEST(Stop, AStopDeceleratesWithinTheStopDecelerationAndHolds) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.0, 0.5, 0.5, 0.5})).queued);
  h.run(1200);  // cruising: joint 1 at vmax
  ASSERT_NEAR(h.last[0].velocity, kVmax, 1e-12);
  const std::size_t from = h.history.size();
  ASSERT_TRUE(h.submit(stop(2)).queued);
  const auto done = h.run_until_done(2);
  ASSERT_NE(done, 0u);
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_STOPPED));
  EXPECT_THAT(h.event(1, GoalState::GOAL_STOPPED).reason_view(),
              HasSubstr("interrupted by goal 2"));
  EXPECT_THAT(h.states_of(2),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  double peak_decel = 0.0;
  for (std::size_t k = from; k < h.history.size(); ++k) {
    for (int j = 0; j < kJoints; ++j) {
      peak_decel =
          std::max(peak_decel, std::abs(h.history[k].sp[static_cast<std::size_t>(j)].acceleration));
    }
    // Stays on the line: joint 3 mirrors joint 1 (D3 = -D1).
    EXPECT_NEAR(h.history[k].sp[2].position - 0.5, -(h.history[k].sp[0].position - 0.5), 1e-15);
  }
  EXPECT_LE(peak_decel, kStopDecel * (1 + 1e-12));
  // Ramping the deceleration to Ad and back at J alone sheds Ad^2 / J = 0.144 m/s < 0.2 m/s,
  // so the stop holds the full stop deceleration for a while (the mutation-proof part: the
  // bound is reached, not just respected).
  EXPECT_NEAR(peak_decel, kStopDecel, 1e-9);
  // Then it holds still.
  const JointArray rest = positions(h.last);
  h.run(500);
  EXPECT_EQ(positions(h.last), rest);
  for (const auto& s : h.last) EXPECT_EQ(s.velocity, 0.0);
  expect_within_limits(h.history, /*allow_stop_decel=*/true);
}

TEST(Stop, StopDistanceMatchesTheClosedForm) {
  // Joint 1 only, cruising at v0 = 0.2 m/s; the stop limits in joint units: Ad = 1.2, J = 10.
  // Ramps of Ad/J = 0.12 s each, a plateau of t2 = (v0 - Ad^2/J)/Ad = 0.056/1.2 s, so
  // T = 0.24 + 0.056/1.2 s and the symmetric braking covers v0 T / 2.
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(1000);
  ASSERT_NEAR(h.last[0].velocity, kVmax, 1e-12);
  const double x0 = h.last[0].position;
  ASSERT_TRUE(h.submit(stop(2)).queued);
  h.run_until_done(2);
  const double stop_time =
      2.0 * kStopDecel / kJmax + (kVmax - kStopDecel * kStopDecel / kJmax) / kStopDecel;
  const double expected_distance = kVmax * stop_time / 2.0;
  // The stop is anchored at the last published setpoint (x0).
  EXPECT_NEAR(h.last[0].position - x0, expected_distance, 1e-12);
}

TEST(Stop, AStopWhileHoldingCompletesAtOnce) {
  Harness h;
  ASSERT_TRUE(h.submit(stop(9)).queued);
  h.tick();
  EXPECT_THAT(h.states_of(9),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
}

TEST(Stop, HoldIsAControlledStopToo) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(800);
  Goal hold;
  hold.id = 2;
  hold.kind = GoalKind::GOAL_HOLD;
  ASSERT_TRUE(h.submit(hold).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  expect_within_limits(h.history, true);
  EXPECT_EQ(h.last[0].velocity, 0.0);
}

TEST(Stop, ANewGoalDuringAMotionStopsItThenRunsFromTheStop) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {1.0, 0.9, 0.1, 0.5, 0.5, 0.5})).queued);
  h.run(700);
  const JointArray second{0.2, 0.3, 0.8, 0.6, 0.4, 0.5};
  ASSERT_TRUE(h.submit(move_to(2, second)).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_THAT(h.states_of(1),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_STOPPED));
  EXPECT_THAT(h.states_of(2),
              ::testing::ElementsAre(GoalState::GOAL_ACCEPTED, GoalState::GOAL_ACTIVE,
                                     GoalState::GOAL_COMPLETED));
  // Active only after the stop: later than accepted.
  EXPECT_GT(h.event(2, GoalState::GOAL_ACTIVE).tick, h.event(2, GoalState::GOAL_ACCEPTED).tick);
  EXPECT_EQ(positions(h.last), second);
  expect_within_limits(h.history, true);
}

TEST(Stop, RandomInterruptionsKeepEverySampleWithinLimitsAndContinuous) {
  // Property: goals of every kind arriving at random ticks, mostly in the middle of motions.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(kPosMin, kPosMax);
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> wait(1, 1500);
  std::uniform_int_distribution<int> joint(1, 6);
  std::uniform_real_distribution<double> vel(-0.1, 0.1);
  Harness h;
  for (std::uint64_t id = 1; id <= 150; ++id) {
    const int k = kind(rng);
    if (k < 6) {
      JointArray t{};
      for (auto& x : t) x = pos(rng);
      h.submit(move_to(id, t));
    } else if (k < 8) {
      const double v = vel(rng);
      h.submit(jog(id, joint(rng), v == 0.0 ? 0.05 : v));
    } else {
      h.submit(stop(id));
    }
    h.run(wait(rng));
  }
  h.submit(stop(1000));
  h.run_until_done(1000);
  expect_within_limits(h.history, true);
  // Every accepted goal ended in exactly one of completed / stopped (or is the last one).
  for (std::uint64_t id = 1; id <= 150; ++id) {
    const auto s = h.states_of(id);
    if (s.empty() || s.front() == GoalState::GOAL_REJECTED) continue;
    const auto ends = std::count_if(s.begin(), s.end(), [](GoalState x) {
      return x == GoalState::GOAL_COMPLETED || x == GoalState::GOAL_STOPPED;
    });
    EXPECT_EQ(ends, 1) << "goal " << id;
  }
}

// ------------------------------------------------------------------ jog

TEST(Jog, JogsAtTheRequestedVelocityAndStopsAtTheLimit) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 3, 0.15)).queued);
  h.run(2000);
  EXPECT_NEAR(h.last[2].velocity, 0.15, 1e-12);  // cruising at the jog velocity
  ASSERT_NE(h.run_until_done(1), 0u);
  EXPECT_EQ(h.last[2].position, kPosMax);
  EXPECT_EQ(h.last[2].velocity, 0.0);
  for (int j : {0, 1, 3, 4, 5}) EXPECT_EQ(h.last[static_cast<std::size_t>(j)].position, 0.5);
  expect_within_limits(h.history);
}

TEST(Jog, AJogWithADurationCoversVelocityTimesDuration) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 1, -0.1, 2.0)).queued);
  ASSERT_NE(h.run_until_done(1), 0u);
  EXPECT_NEAR(h.last[0].position, 0.5 - 0.1 * 2.0, 1e-15);
}

TEST(Jog, AJogIntoTheLimitItIsAtIsRejected) {
  Harness h({1.0, 0.5, 0.5, 0.5, 0.5, 0.5});
  const SubmitResult r = h.submit(jog(1, 1, 0.1));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason,
            "joint 1 (lift) is at its upper position limit 1 m: it cannot jog further up");
  ASSERT_TRUE(h.has(1, GoalState::GOAL_REJECTED));
  EXPECT_EQ(h.event(1, GoalState::GOAL_REJECTED).reason_view(), r.reason);
  ASSERT_TRUE(h.submit(jog(2, 1, -0.1, 1.0)).queued);  // the other way is fine
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_FALSE(h.has(2, GoalState::GOAL_REJECTED));
}

TEST(Jog, AStopEndsAJog) {
  Harness h;
  ASSERT_TRUE(h.submit(jog(1, 4, 0.2)).queued);
  h.run(1000);
  ASSERT_TRUE(h.submit(stop(2)).queued);
  ASSERT_NE(h.run_until_done(2), 0u);
  EXPECT_LT(h.last[3].position, kPosMax);
  EXPECT_EQ(h.last[3].velocity, 0.0);
  expect_within_limits(h.history, true);
}

// ------------------------------------------------------------------ timing

TEST(Timing, AGoalTakesEffectAtItsTick) {
  Harness h;
  Goal g = move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5});
  g.effect_tick = 100;
  ASSERT_TRUE(h.submit(g).queued);
  h.run(100);  // tick 100 is the motion's origin: still the start
  EXPECT_TRUE(h.events.empty());
  EXPECT_EQ(h.last[0].position, 0.5);
  h.tick();  // tick 101: the first setpoint it changes
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACCEPTED).tick, 100u);
  EXPECT_EQ(h.event(1, GoalState::GOAL_ACTIVE).tick, 100u);
  EXPECT_GT(h.last[0].position, 0.5);
}

TEST(Timing, SetpointsDependOnlyOnTicksNotOnWhenStepIsCalled) {
  // Three planners given the same goal for tick 50 at different times (long before, a little
  // before, and at tick 50 itself, decided at once) produce the same setpoints bit for bit
  // (deterministic lockstep replays).
  Harness a;
  Harness b;
  Harness c;
  Goal g = move_to(1, {0.9, 0.2, 0.5, 0.7, 0.5, 0.5});
  g.effect_tick = 50;
  a.submit(g);
  b.run(30);
  b.submit(g);
  c.run(50);
  ASSERT_TRUE(c.submit(g).queued);
  EXPECT_TRUE(c.has(1, GoalState::GOAL_ACCEPTED));  // decided before tick 51 is asked for
  a.run(4000);
  b.run(4000 - 30);
  c.run(4000 - 50);
  ASSERT_EQ(a.history.size(), b.history.size());
  ASSERT_EQ(a.history.size(), c.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    ASSERT_EQ(positions(a.history[k].sp), positions(b.history[k].sp)) << "tick " << k + 1;
    ASSERT_EQ(positions(a.history[k].sp), positions(c.history[k].sp)) << "tick " << k + 1;
  }
}

TEST(Timing, ARepeatedTickReturnsTheSameSetpointWithoutEvents) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  h.run(10);
  const ArmSetpoint before = h.last;
  const ArmSetpoint& again = h.planner.step(h.now);
  EXPECT_TRUE(h.planner.events().empty());
  EXPECT_EQ(again[0].position, before[0].position);
  h.planner.step(h.now - 3);  // older: ignored too
  EXPECT_EQ(h.planner.setpoint()[0].position, before[0].position);
}

TEST(Timing, SkippedTicksAreEvaluatedAtTheirTime) {
  // Real-time runs can miss states: the setpoint for tick k is the profile at k Ts regardless.
  Harness a;
  Harness b;
  a.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}));
  b.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}));
  a.run(600);
  b.tick();
  b.planner.step(600);
  EXPECT_EQ(a.last[0].position, b.planner.setpoint()[0].position);
}

// ------------------------------------------------------------------ emergency stop

TEST(EmergencyStop, FreezesTheSetpointsAndStopsEveryGoal) {
  Harness h;
  ASSERT_TRUE(h.submit(move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  Goal later = move_to(2, {0.1, 0.5, 0.5, 0.5, 0.5, 0.5});
  later.effect_tick = 5000;
  ASSERT_TRUE(h.submit(later).queued);
  h.run(1000);
  const double frozen = h.last[0].position;
  h.estop(true);
  h.tick();
  EXPECT_EQ(h.planner.mode(), PlannerMode::kEmergencyHold);
  EXPECT_EQ(h.last[0].position, frozen);
  EXPECT_EQ(h.last[0].velocity, 0.0);
  EXPECT_THAT(h.event(1, GoalState::GOAL_STOPPED).reason_view(), HasSubstr("emergency stop"));
  EXPECT_TRUE(h.has(2, GoalState::GOAL_REJECTED));
  const SubmitResult r = h.submit(move_to(3, {0.2, 0.5, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_THAT(r.reason, HasSubstr("emergency stop engaged"));
  h.run(100);
  EXPECT_EQ(h.last[0].position, frozen);
  // Released: still holding; new goals start from the frozen point.
  h.estop(false);
  h.tick();
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);
  ASSERT_TRUE(h.submit(move_to(4, {0.2, 0.5, 0.5, 0.5, 0.5, 0.5})).queued);
  ASSERT_NE(h.run_until_done(4), 0u);
  EXPECT_EQ(h.last[0].position, 0.2);
}

// ------------------------------------------------------------------ rejections

SubmitResult submit_to_fresh(const Goal& g) {
  Planner p(test_params());
  p.initialize(0, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  return p.submit(g);
}

TEST(Rejection, NonFiniteTargets) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto r = submit_to_fresh(move_to(1, {0.5, 0.5, nan, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "joint 3 (joint3) target is not a finite number (nan)");
  r = submit_to_fresh(move_to(1, {0.5, inf, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(r.reason, "joint 2 (swing) target is not a finite number (inf)");
}

TEST(Rejection, TargetsOutsideThePositionLimits) {
  auto r = submit_to_fresh(move_to(1, {1.2, 0.5, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "joint 1 (lift) target 1.2 m is outside its position limits [0, 1] m");
  r = submit_to_fresh(move_to(1, {0.5, 0.5, 0.5, 0.5, 0.5, -0.01}));
  EXPECT_EQ(r.reason, "joint 6 (joint6) target -0.01 m is outside its position limits [0, 1] m");
  // The limits themselves are reachable.
  EXPECT_TRUE(submit_to_fresh(move_to(1, {0.0, 1.0, 0.5, 0.5, 0.5, 0.5})).queued);
}

TEST(Rejection, UnknownPoseListsTheKnownOnes) {
  Goal g;
  g.id = 1;
  g.kind = GoalKind::GOAL_NAMED_POSE;
  g.pose_name = "hom";
  const auto r = submit_to_fresh(g);
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason, "unknown pose 'hom' (known: home, far)");
}

TEST(Rejection, BadJogJointVelocityOrDuration) {
  EXPECT_EQ(submit_to_fresh(jog(1, 0, 0.1)).reason, "jog joint 0 is not a joint id 1..6");
  EXPECT_EQ(submit_to_fresh(jog(1, 7, 0.1)).reason, "jog joint 7 is not a joint id 1..6");
  EXPECT_EQ(submit_to_fresh(jog(1, 2, 0.15)).reason,
            "jog velocity 0.15 m/s of joint 2 (swing) exceeds its velocity limit 0.1 m/s");
  EXPECT_THAT(submit_to_fresh(jog(1, 2, 0.0)).reason, HasSubstr("must be a non-zero finite"));
  EXPECT_THAT(submit_to_fresh(jog(1, 2, std::nan(""))).reason, HasSubstr("non-zero finite"));
  EXPECT_THAT(submit_to_fresh(jog(1, 2, 0.05, -1.0)).reason,
              HasSubstr("jog duration -1 s must be a finite number >= 0"));
}

TEST(Rejection, NegativeOrNonFiniteDuration) {
  EXPECT_THAT(submit_to_fresh(move_to(1, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5}, -2.0)).reason,
              HasSubstr("requested duration -2 s must be a finite number >= 0"));
  EXPECT_THAT(submit_to_fresh(move_to(1, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5}, std::nan(""))).reason,
              HasSubstr("requested duration nan s"));
}

TEST(Rejection, RequestedDurationTooShortForTheLimits) {
  // Joint 2 moving 0.4 m needs 4.25 s (see TheSlowestJointSetsTheDuration); 2 s is too short.
  Harness h;
  const SubmitResult r = h.submit(move_to(1, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, 2.0));
  EXPECT_FALSE(r.queued);
  EXPECT_EQ(r.reason,
            "requested duration 2 s is shorter than the 4.25 s the limits allow (joint 2 (swing) "
            "is the slowest)");
  EXPECT_EQ(h.event(1, GoalState::GOAL_REJECTED).reason_view(), r.reason);
  // Exactly the minimum is fine.
  ASSERT_TRUE(h.submit(move_to(2, {0.9, 0.9, 0.5, 0.5, 0.5, 0.5}, 4.25)).queued);
  h.tick();
  EXPECT_TRUE(h.has(2, GoalState::GOAL_ACCEPTED));
}

TEST(Rejection, ARejectedGoalDoesNotDisturbTheRunningMotion) {
  Harness a;
  Harness b;
  const JointArray target{0.9, 0.7, 0.5, 0.5, 0.5, 0.5};
  a.submit(move_to(1, target));
  b.submit(move_to(1, target));
  a.run(500);
  b.run(500);
  b.submit(move_to(2, {0.1, 0.1, 0.5, 0.5, 0.5, 0.5}, 0.01));  // too short: rejected
  a.run_until_done(1);
  b.run_until_done(1);
  ASSERT_TRUE(b.has(2, GoalState::GOAL_REJECTED));
  EXPECT_EQ(b.states_of(1).back(), GoalState::GOAL_COMPLETED);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    ASSERT_EQ(positions(a.history[k].sp), positions(b.history[k].sp)) << "tick " << k;
  }
}

TEST(Rejection, GoalIdZeroAndAFullQueue) {
  EXPECT_THAT(submit_to_fresh(move_to(0, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5})).reason,
              HasSubstr("goal id 0 is reserved"));
  Planner p(test_params());
  p.initialize(0, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  for (std::uint64_t id = 1; id <= Planner::kMaxPending; ++id) {
    Goal g = stop(id);
    g.effect_tick = 1000;
    ASSERT_TRUE(p.submit(g).queued);
  }
  Goal g = stop(99);
  g.effect_tick = 1000;
  EXPECT_THAT(p.submit(g).reason, HasSubstr("too many goals waiting"));
  EXPECT_TRUE(p.submit(stop(100)).queued);  // one due now needs no room in the queue
}

TEST(Rejection, UnknownGoalKind) {
  Goal g;
  g.id = 1;
  g.kind = static_cast<GoalKind>(42);
  EXPECT_EQ(submit_to_fresh(g).reason, "unknown goal kind 42");
}

// ------------------------------------------------------------------ real-time habits

TEST(RealTime, StepDoesNotAllocate) {
  Harness h;
  h.history.reserve(100000);
  h.events.reserve(1000);
  // A move, a preempting move, a stop and a jog, all activated inside step().
  h.submit(move_to(1, {0.9, 0.1, 0.5, 0.8, 0.2, 0.5}));
  Goal g2 = move_to(2, {0.2, 0.8, 0.5, 0.2, 0.8, 0.5});
  g2.effect_tick = 800;
  h.submit(g2);
  Goal g3 = stop(3);
  g3.effect_tick = 2500;
  h.submit(g3);
  Goal g4 = jog(4, 3, 0.1);
  g4.effect_tick = 4000;
  h.submit(g4);
  const long before = g_allocations.load();
  for (std::uint64_t k = 1; k <= 12000; ++k) h.planner.step(k);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(h.planner.mode(), PlannerMode::kHolding);  // the jog reached the limit
}

TEST(Lifecycle, StepBeforeInitializeIsAnError) {
  Planner p(test_params());
  EXPECT_FALSE(p.initialized());
  EXPECT_THROW(p.step(1), std::logic_error);
  EXPECT_THROW(p.initialize(0, {0, 0, std::nan(""), 0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace bolter::planner
