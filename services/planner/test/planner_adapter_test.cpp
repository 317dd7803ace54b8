// The planner service's adapter without DDS: the timing contract (state k -> setpoint k+1),
// start-up, re-sends, stale and invalid states, goal statuses, duplicates, e-stop, and no
// allocation on the per-tick path.
#include "bolter/planner_service/planner_adapter.hpp"

#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <cmath>
#include <vector>

namespace bolter::planner_service {
namespace {

// Plant stamps in a real-time run: an epoch plus tick * Ts.
constexpr std::int64_t kEpochNs = 1'700'000'000'000'000'000;

config::Params params() { return config::load_params(BOLTER_PARAMS_DIR "/joints.yaml"); }

msg::JointState state(int joint, std::uint64_t tick, double position) {
  msg::JointState s;
  s.joint(static_cast<std::uint8_t>(joint));
  s.header().tick(tick);
  s.header().stamp_ns(kEpochNs + static_cast<std::int64_t>(tick) * 1'000'000);
  s.position(position);
  return s;
}

// Feeds all six joints' states of `tick`; returns how many calls asked to publish. The goal
// states reported on the way are appended to `seen`.
int feed_tick(PlannerAdapter& a, std::uint64_t tick, double position = 0.5,
              std::vector<msg::GoalState>* seen = nullptr) {
  int published = 0;
  for (int j = 1; j <= 6; ++j) {
    published += a.on_joint_state(state(j, tick, position)) ? 1 : 0;
    if (seen) {
      for (const auto& st : a.statuses()) seen->push_back(st.state());
    }
  }
  return published;
}

msg::OperatorGoal move_goal(std::uint64_t id, double x, std::uint64_t tick = 0,
                            const char* source = "test") {
  msg::OperatorGoal g;
  g.goal_id(id);
  g.kind(msg::GOAL_MOVE_JOINTS);
  g.target({x, x, x, x, x, x});
  g.header().tick(tick);
  g.source(source);
  return g;
}

std::vector<msg::GoalState> states(const PlannerAdapter& a) {
  std::vector<msg::GoalState> s;
  for (const auto& st : a.statuses()) s.push_back(st.state());
  return s;
}

TEST(Timing, NothingIsPublishedBeforeAFullTickOfStates) {
  PlannerAdapter a(params());
  for (int j = 1; j <= 5; ++j) EXPECT_FALSE(a.on_joint_state(state(j, 10, 0.3)));
  EXPECT_FALSE(a.initialized());
  ASSERT_TRUE(a.on_joint_state(state(6, 10, 0.3)));
  EXPECT_TRUE(a.initialized());
  for (const auto& sp : a.setpoints()) {
    EXPECT_EQ(sp.header().tick(), 11u);  // one tick ahead of the state
    EXPECT_EQ(sp.position(), 0.3);       // holding where the arm is
    EXPECT_EQ(sp.velocity(), 0.0);
    EXPECT_EQ(sp.goal_id(), 0u);
  }
}

TEST(Timing, TheFirstStateOfEachTickTriggersTheNextTicksSetpoints) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  EXPECT_EQ(feed_tick(a, 11), 1);  // only the first joint's state of tick 11 publishes
  EXPECT_EQ(a.setpoint_tick(), 12u);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(a.setpoints()[static_cast<std::size_t>(j)].joint(), j + 1);
    EXPECT_EQ(a.setpoints()[static_cast<std::size_t>(j)].header().tick(), 12u);
  }
}

TEST(Timing, SetpointStampsAreThoseOfTheirTickOnThePlantsClock) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  // Tick 11 on the plant's clock: epoch + 11 ms.
  EXPECT_EQ(a.setpoints()[0].header().stamp_ns(), kEpochNs + 11'000'000);
}

TEST(Timing, ARepeatedStateRepublishesTheSameSetpointsOncePerRound) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  feed_tick(a, 11);
  const auto before = a.setpoints()[0];
  // The emulator re-sends all six states of tick 11: one re-publication.
  EXPECT_EQ(feed_tick(a, 11), 1);
  EXPECT_EQ(a.counters().republished, 1u);
  const auto again = a.setpoints()[0];
  EXPECT_EQ(again.header().tick(), before.header().tick());
  EXPECT_EQ(again.position(), before.position());
  EXPECT_GT(again.header().seq(), before.header().seq());  // a new sample of the writer
  EXPECT_EQ(feed_tick(a, 11), 1);                          // a second round, a second one
  EXPECT_EQ(a.counters().ticks, 2u);                       // but nothing was stepped again
}

TEST(Timing, OlderTicksAreIgnored) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  feed_tick(a, 11);
  EXPECT_FALSE(a.on_joint_state(state(1, 9, 0.5)));
  EXPECT_EQ(a.counters().stale_states, 1u);
  EXPECT_EQ(a.setpoint_tick(), 12u);
}

TEST(Timing, InvalidStatesAreIgnored) {
  PlannerAdapter a(params());
  EXPECT_FALSE(a.on_joint_state(state(0, 10, 0.5)));
  EXPECT_FALSE(a.on_joint_state(state(7, 10, 0.5)));
  EXPECT_FALSE(a.on_joint_state(state(1, 10, std::nan(""))));
  EXPECT_EQ(a.counters().invalid_states, 3u);
  // Five valid joints plus a NaN one do not make a complete tick.
  for (int j = 2; j <= 6; ++j) a.on_joint_state(state(j, 10, 0.5));
  EXPECT_FALSE(a.initialized());
}

TEST(Goals, AnAcceptedGoalIsReportedAtOnceAndMovesTheSetpoints) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.6));
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_ACCEPTED, msg::GOAL_ACTIVE}));
  const auto& accepted = a.statuses()[0];
  EXPECT_EQ(accepted.goal_id(), 1u);
  EXPECT_EQ(accepted.header().tick(), 11u);  // anchored at the last published setpoint
  EXPECT_GT(accepted.planned_duration_s(), 0.0);
  EXPECT_EQ(accepted.reason().size(), 0u);
  feed_tick(a, 11);
  EXPECT_EQ(a.setpoints()[0].goal_id(), 1u);
  EXPECT_GT(a.setpoints()[0].position(), 0.5);
  EXPECT_GT(a.setpoints()[0].velocity(), 0.0);
}

TEST(Goals, ARejectedGoalCarriesItsReason) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 1.5));  // above position_max_m 1.08 of joints.yaml
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_REJECTED}));
  EXPECT_EQ(a.statuses()[0].reason().to_string(),
            "joint 1 (boom_lift) target 1.5 m is outside its position limits [0.02, 1.08] m");
  EXPECT_EQ(a.counters().goals_rejected, 1u);
}

TEST(Goals, UnknownGoalKindsAreRejectedWithTheirNumber) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  msg::OperatorGoal g = move_goal(1, 0.5);
  g.kind(static_cast<msg::GoalKind>(9));
  a.on_goal(g);
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_REJECTED}));
  EXPECT_EQ(a.statuses()[0].reason().to_string(), "unknown goal kind 9");
}

TEST(Goals, RepeatedGoalIdsOfOneSourceAreIgnored) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(5, 0.6));
  EXPECT_FALSE(a.statuses().empty());
  a.on_goal(move_goal(5, 0.6));  // re-delivered
  EXPECT_TRUE(a.statuses().empty());
  a.on_goal(move_goal(4, 0.7));  // older
  EXPECT_TRUE(a.statuses().empty());
  EXPECT_EQ(a.counters().duplicate_goals, 2u);
  a.on_goal(move_goal(5, 0.7, 0, "other-console"));  // the same id from another source
  EXPECT_FALSE(a.statuses().empty());
}

TEST(Goals, AGoalBeforeTheFirstStateIsDecidedWhenTheArmIsKnown) {
  PlannerAdapter a(params());
  a.on_goal(move_goal(1, 0.6));
  EXPECT_TRUE(a.statuses().empty());
  feed_tick(a, 10);
  EXPECT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_ACCEPTED, msg::GOAL_ACTIVE}));
}

TEST(Goals, AGoalForALaterTickIsDecidedWhenThatTicksStateArrives) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.6, 20));
  EXPECT_TRUE(a.statuses().empty());
  for (std::uint64_t t = 11; t < 20; ++t) {
    feed_tick(a, t);
    EXPECT_EQ(a.setpoints()[0].position(), 0.5) << t;
  }
  a.on_joint_state(state(1, 20, 0.5));  // the state of tick 20 -> setpoint 21, the first moving
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_ACCEPTED, msg::GOAL_ACTIVE}));
  EXPECT_EQ(a.statuses()[0].header().tick(), 20u);
  EXPECT_GT(a.setpoints()[0].position(), 0.5);
}

TEST(Goals, EmergencyStopStopsTheGoalAndFreezesTheSetpoints) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.9));
  for (std::uint64_t t = 11; t < 500; ++t) feed_tick(a, t);
  const double frozen = a.setpoints()[0].position();
  msg::EmergencyStop e;
  e.engaged(true);
  a.on_emergency_stop(e);
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_STOPPED}));
  EXPECT_EQ(a.statuses()[0].reason().to_string(), "emergency stop");
  feed_tick(a, 500);
  EXPECT_EQ(a.setpoints()[0].position(), frozen);
  EXPECT_EQ(a.setpoints()[0].velocity(), 0.0);
  a.on_goal(move_goal(2, 0.3));
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_REJECTED}));
}

TEST(Goals, CompletionIsReportedOnTheTickPath) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.51));
  std::vector<msg::GoalState> seen;
  for (std::uint64_t t = 11; t < 5000 && seen.empty(); ++t) feed_tick(a, t, 0.5, &seen);
  EXPECT_EQ(seen, (std::vector<msg::GoalState>{msg::GOAL_COMPLETED}));
  EXPECT_EQ(a.setpoints()[0].position(), 0.51);
}

TEST(RealTime, TheStatePathDoesNotAllocate) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.9));
  msg::OperatorGoal later = move_goal(2, 0.2, 800);
  a.on_goal(later);
  ASSERT_TRUE(bolter::testing::counter_counts());
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              // Includes the goal's activation and completion, and the lapse of the implicit
              // grant of goal 1 (setpoint tick 11 + 5000 ticks of the 5 s timeout at 1 ms).
              for (std::uint64_t t = 11; t < 6000; ++t) feed_tick(a, t);
            }),
            0);
  EXPECT_EQ(a.setpoints()[0].position(), 0.2);
  EXPECT_EQ(a.authority().last().decision, planner::AuthorityDecision::kLapsed);
}

kinematics::Boom shipped_boom() {
  return kinematics::Boom(kinematics::load_geometry(BOLTER_PARAMS_DIR "/boom-geometry.yaml"),
                          kinematics::load_joint_limits(BOLTER_PARAMS_DIR "/joints.yaml"));
}

// Six different rods per tick, inside every joint's limits, so that each tick's pose differs.
void feed_rods(PlannerAdapter& a, std::uint64_t tick, std::vector<msg::ToolState>* seen) {
  for (int j = 1; j <= 6; ++j) {
    a.on_joint_state(state(j, tick, 0.3 + 0.05 * j + 1e-4 * static_cast<double>(tick)));
    if (a.tool_state()) seen->push_back(*a.tool_state());
  }
}

TEST(ToolState, TheBitsPoseOfEveryPeriodsTickIsTheForwardKinematicsOfItsSixStates) {
  const kinematics::Boom boom = shipped_boom();
  PlannerAdapter a(params(), boom);
  a.set_tool_state_period(20);
  std::vector<msg::ToolState> seen;
  for (std::uint64_t t = 0; t <= 45; ++t) feed_rods(a, t, &seen);
  // Ticks 0, 20 and 40, each published on the first state of the tick after it (when its six
  // states are in), stamped on the plant's clock; 45 has no successor yet, 60 is not reached.
  ASSERT_EQ(seen.size(), 3u);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const std::uint64_t tick = 20 * i;
    EXPECT_EQ(seen[i].header().tick(), tick);
    EXPECT_EQ(seen[i].header().stamp_ns(), kEpochNs + static_cast<std::int64_t>(tick) * 1'000'000);
    EXPECT_EQ(seen[i].header().seq(), i + 1);
    kinematics::Extensions rods{};
    for (int j = 1; j <= 6; ++j)
      rods[static_cast<std::size_t>(j - 1)] = 0.3 + 0.05 * j + 1e-4 * static_cast<double>(tick);
    const kinematics::ToolPose expected = boom.forward(rods);
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(seen[i].position()[static_cast<std::size_t>(k)], expected.position_m[k]);
      EXPECT_DOUBLE_EQ(seen[i].direction()[static_cast<std::size_t>(k)], expected.direction[k]);
    }
  }
}

TEST(ToolState, NoneWithoutABoomOrAPeriodOrForATickFollowedByAGap) {
  std::vector<msg::ToolState> seen;
  PlannerAdapter no_boom(params());
  no_boom.set_tool_state_period(1);
  for (std::uint64_t t = 0; t < 10; ++t) feed_rods(no_boom, t, &seen);
  PlannerAdapter no_period(params(), shipped_boom());
  for (std::uint64_t t = 0; t < 10; ++t) feed_rods(no_period, t, &seen);
  EXPECT_TRUE(seen.empty());
  // Real time: tick 21 never arrives, so tick 20's six states are not known to be complete
  // when tick 22 comes; no pose for it.
  PlannerAdapter gap(params(), shipped_boom());
  gap.set_tool_state_period(20);
  for (std::uint64_t t = 0; t <= 20; ++t) feed_rods(gap, t, &seen);
  for (std::uint64_t t = 22; t <= 25; ++t) feed_rods(gap, t, &seen);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].header().tick(), 0u);
}

TEST(ToolState, ThePoseOnTheStatePathDoesNotAllocate) {
  PlannerAdapter a(params(), shipped_boom());
  a.set_tool_state_period(1);
  std::vector<msg::ToolState> seen;
  seen.reserve(1000);
  feed_rods(a, 0, &seen);
  ASSERT_TRUE(bolter::testing::counter_counts());
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (std::uint64_t t = 1; t < 500; ++t) feed_rods(a, t, &seen);
            }),
            0);
  EXPECT_EQ(seen.size(), 499u);
}

// Authority: the adapter's use of bolter::planner::CommandAuthority (tested on its own in
// common/planner), at the planner's tick: the setpoint tick (state k -> k + 1).
msg::AuthorityRequest authority_request(const char* station, msg::AuthorityAction action,
                                        std::uint64_t id) {
  msg::AuthorityRequest r;
  r.station(station);
  r.action(action);
  r.request_id(id);
  return r;
}

TEST(Authority, TheFirstStateSaysNobodyHoldsIt) {
  PlannerAdapter a(params());
  EXPECT_EQ(a.authority_state().holder().to_string(), "");
  EXPECT_EQ(a.authority_state().decision(), msg::AUTHORITY_NO_DECISION);
  // joints.yaml: Ts = 1 ms, planner.authority_timeout_s the schema's 5 s: 5 / 0.001 ticks.
  EXPECT_EQ(a.authority_state().timeout_ticks(), 5000u);
}

TEST(Authority, AGoalFromAStationWithoutAuthorityIsRejectedNamingTheHolder) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_authority_request(authority_request("console-a", msg::AUTHORITY_REQUEST, 1));
  ASSERT_TRUE(a.authority_changed());
  EXPECT_EQ(a.authority_state().holder().to_string(), "console-a");
  EXPECT_EQ(a.authority_state().decision(), msg::AUTHORITY_GRANTED);
  EXPECT_EQ(a.authority_state().decision_request_id(), 1u);
  EXPECT_EQ(a.authority_state().since_tick(), 11u);  // the setpoint tick of state 10
  a.on_goal(move_goal(1, 0.7, 0, "console-b"));
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_REJECTED}));
  EXPECT_EQ(a.statuses()[0].reason().to_string(),
            "station 'console-b' has no command authority; 'console-a' holds it");
  EXPECT_FALSE(a.authority_changed());
  EXPECT_EQ(a.counters().goals_without_authority, 1u);
  a.on_goal(move_goal(1, 0.7, 0, "console-a"));
  EXPECT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_ACCEPTED, msg::GOAL_ACTIVE}));
}

TEST(Authority, AGoalWhenNobodyHoldsItGrantsItsStationAuthority) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.7, 0, "bolter-launch:demo.txt"));
  EXPECT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_ACCEPTED, msg::GOAL_ACTIVE}));
  ASSERT_TRUE(a.authority_changed());
  EXPECT_EQ(a.authority_state().holder().to_string(), "bolter-launch:demo.txt");
  EXPECT_EQ(a.authority_state().decision_request_id(), 0u);
}

// Any station's emergency stop, although another holds authority: the holder's motion stops
// and the setpoints freeze, and authority stays where it was.
TEST(Authority, EveryStationsEmergencyStopIsObeyed) {
  PlannerAdapter a(params());
  feed_tick(a, 10);
  a.on_goal(move_goal(1, 0.9, 0, "console-a"));
  for (std::uint64_t t = 11; t < 300; ++t) feed_tick(a, t);
  const double frozen = a.setpoints()[0].position();
  ASSERT_GT(std::abs(a.setpoints()[0].velocity()), 0.0);  // moving
  msg::EmergencyStop e;
  e.engaged(true);
  e.source("console-b");
  a.on_emergency_stop(e);
  ASSERT_EQ(states(a), (std::vector<msg::GoalState>{msg::GOAL_STOPPED}));
  feed_tick(a, 300);
  EXPECT_EQ(a.setpoints()[0].position(), frozen);
  EXPECT_EQ(a.setpoints()[0].velocity(), 0.0);
  EXPECT_EQ(a.authority_state().holder().to_string(), "console-a");
}

// planner.authority_timeout_s = 0.2 at Ts = 1 ms: N = 200 ticks. Granted at setpoint tick 11
// (state 10), the hold lapses on the tick path at setpoint tick 11 + 200 = 211, i.e. on state 210.
TEST(Authority, ALapseIsPublishedOnTheTickPathAtTheTimeout) {
  config::Params p = params();
  ASSERT_EQ(p.sample_time_s(), 1e-3);
  p.planner.authority_timeout_s = 0.2;
  PlannerAdapter a(p);
  feed_tick(a, 10);
  a.on_authority_request(authority_request("console-a", msg::AUTHORITY_REQUEST, 1));
  for (std::uint64_t t = 11; t < 210; ++t) {
    feed_tick(a, t);
    ASSERT_FALSE(a.authority_changed()) << t;
  }
  ASSERT_TRUE(a.on_joint_state(state(1, 210, 0.5)));
  ASSERT_TRUE(a.authority_changed());
  EXPECT_EQ(a.authority_state().decision(), msg::AUTHORITY_LAPSED);
  EXPECT_EQ(a.authority_state().header().tick(), 211u);
  EXPECT_EQ(a.authority_state().holder().to_string(), "");
}

TEST(SelfClock, TicksFromTheGivenPositions) {
  PlannerAdapter a(params());
  a.start_self_clocked({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, kEpochNs);
  ASSERT_TRUE(a.on_self_tick(1, kEpochNs + 1'000'000));
  EXPECT_EQ(a.setpoints()[2].position(), 0.3);
  EXPECT_EQ(a.setpoints()[2].header().tick(), 2u);
  EXPECT_FALSE(a.on_self_tick(1, kEpochNs + 1'000'000));
}

}  // namespace
}  // namespace bolter::planner_service
