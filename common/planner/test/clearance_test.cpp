// Two booms along their planned paths (clearance.hpp), and the planner's path check: a goal
// whose path the check refuses is rejected with its reason before anything moves.
#include "bolter/planner/clearance.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "planner_test_support.hpp"

namespace bolter::planner {
namespace {

namespace bk = bolter::kinematics;
using ::testing::HasSubstr;

const std::string kDir = BOLTER_PARAMS_DIR;

bk::Boom shipped() {
  return {bk::load_geometry(kDir + "/boom-geometry.yaml"),
          bk::load_joint_limits(kDir + "/joints.yaml")};
}

TEST(ClosestApproach, OfTwoBoomsAtRestIsTheirSeparation) {
  // Straight ahead, every link of the right boom is in the plane y = -1.0 and its mirror's in
  // y = +1.0 (kinematics' clearance_test): 2.0 m, and nothing moves, so no margin comes off.
  const bk::Boom right = shipped();
  const bk::Boom left(bk::mirrored(right.geometry()), right.limits());
  const JointArray pose = {0.8, 0.55, 0.9, 0.4, 0.55, 0.3};
  const Approach a = closest_approach({&right, [&](std::uint64_t) { return pose; }},
                                      {&left, [&](std::uint64_t) { return pose; }}, 0, 1000, 10);
  EXPECT_NEAR(a.distance_m, 2.0, 1e-12);
}

TEST(ClosestApproach, SampledIsALowerBoundOfTheSeparationAtEveryTick) {
  // The right boom swings towards the left one over 2 s (boom_swing 0.55 -> 0.10 m: to the
  // left), the left boom at rest: every tick's separation, computed densely, is at least the
  // sampled figure, and that figure is within the margin of the dense minimum.
  const bk::Boom right = shipped();
  const bk::Boom left(bk::mirrored(right.geometry()), right.limits());
  const JointArray at_rest = {0.8, 0.55, 0.9, 0.4, 0.55, 0.3};
  const auto swinging = [&](std::uint64_t k) {
    JointArray q = at_rest;
    const double u = std::min(1.0, static_cast<double>(k) / 2000.0);
    q[1] = 0.55 - 0.45 * (3 * u * u - 2 * u * u * u);  // smooth, rest to rest
    return q;
  };
  const BoomPath a{&right, swinging}, b{&left, [&](std::uint64_t) { return at_rest; }};
  const Approach sampled = closest_approach(a, b, 0, 2000, 50);
  double dense = std::numeric_limits<double>::infinity();
  for (std::uint64_t k = 0; k <= 2000; ++k)
    dense = std::min(
        dense, bk::separation(bk::links(right, swinging(k)), bk::links(left, at_rest)).distance_m);
  EXPECT_LE(sampled.distance_m, dense);
  EXPECT_GT(sampled.distance_m, dense - 0.05);  // the margin: half of one 50 ms step's move
  EXPECT_LT(dense, 2.0);                        // it did come closer
}

TEST(PathCheck, AGoalWhosePathIsRefusedIsRejectedWithTheReasonAndNothingMoves) {
  test::Harness h;
  std::uint64_t checked_from = 0, checked_to = 0;
  JointArray checked_end{};
  // Refuses any path on which joint 1 goes above 0.7 m.
  h.planner.set_path_check([&](const std::function<JointArray(std::uint64_t)>& path,
                               std::uint64_t from, std::uint64_t to) -> std::optional<std::string> {
    checked_from = from;
    checked_to = to;
    checked_end = path(to);
    for (std::uint64_t k = from; k <= to; ++k)
      if (path(k)[0] > 0.7) return "joint 1 above 0.7 m at tick " + std::to_string(k);
    return std::nullopt;
  });
  h.submit(test::move_to(1, {0.9, 0.5, 0.5, 0.5, 0.5, 0.5}));
  h.run(5);
  EXPECT_THAT(h.states_of(1), ::testing::ElementsAre(GoalState::GOAL_REJECTED));
  EXPECT_THAT(std::string(h.events.back().reason_view()), HasSubstr("joint 1 above 0.7 m"));
  EXPECT_EQ(h.last[0].position, 0.5);  // still holding
  // A move that stays below is accepted; the path checked ends at its target, where the
  // planner's own setpoints end.
  h.submit(test::move_to(2, {0.6, 0.5, 0.5, 0.5, 0.5, 0.5}));
  h.run(1);
  EXPECT_THAT(h.states_of(2), ::testing::Contains(GoalState::GOAL_ACCEPTED));
  EXPECT_NEAR(checked_end[0], 0.6, 1e-12);
  EXPECT_EQ(checked_to, h.planner.planned_end_tick());
  EXPECT_LE(checked_from, h.planner.last_tick());
  const auto done = h.run_until_done(2);
  ASSERT_GT(done, 0u);
  EXPECT_NEAR(h.last[0].position, 0.6, 1e-12);
}

}  // namespace
}  // namespace bolter::planner
