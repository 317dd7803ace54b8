// Inverse kinematics: round trips over the reachable workspace, a pose solved by hand, how the
// redundancy is resolved, and the refusals (unreachable, out of limits, singular).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "bolter/kinematics/boom.hpp"
#include "test_geometry.hpp"

namespace bk = bolter::kinematics;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bk::Extensions random_extensions(const bk::Boom& boom, std::mt19937& rng) {
  bk::Extensions s{};
  for (int i = 0; i < bk::kJointCount; ++i) {
    const bk::RodLimits& l = boom.limits()[i];
    s[i] = std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
  }
  return s;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

void expect_within_limits(const bk::Boom& boom, const bk::Extensions& s) {
  for (int i = 0; i < bk::kJointCount; ++i) {
    EXPECT_GE(s[i], boom.limits()[i].min_m) << bk::joint_name(i);
    EXPECT_LE(s[i], boom.limits()[i].max_m) << bk::joint_name(i);
  }
}

// Round trip: random rods -> FK -> IK -> FK; 0.1 mm and 0.05 deg.
void round_trips(const bk::Boom& boom, bk::Redundancy mode, int count, unsigned seed) {
  std::mt19937 rng(seed);
  int failures = 0;
  for (int n = 0; n < count; ++n) {
    bk::Extensions s = random_extensions(boom, rng);
    bk::IkOptions o;
    o.redundancy = mode;
    if (mode == bk::Redundancy::kFixedFeed) o.feed_extension_m = s[bk::kDrillFeed];
    const bk::ToolPose target = boom.forward(s);
    const bk::IkResult r = boom.inverse(target.position_m, target.direction, o);
    if (r.status != bk::IkStatus::kOk) {
      ++failures;
      ADD_FAILURE() << "sample " << n << ": " << r.reason;
      continue;
    }
    expect_within_limits(boom, r.extensions);
    const bk::ToolPose back = boom.forward(r.extensions);
    EXPECT_LT((back.position_m - target.position_m).norm(), 1e-4) << n;
    EXPECT_LT(angle_deg(back.direction, target.direction), 0.05) << n;
    if (mode == bk::Redundancy::kFixedFeed) {
      EXPECT_EQ(r.extensions[bk::kDrillFeed], s[bk::kDrillFeed]);
    }
    if (failures > 5) break;
  }
}

bk::Boom singular_boom() {
  // The hand geometry with the lift hinge on the swing axis and the lift and tilt references at
  // 80 deg: lift 90 deg needs gamma = 100 deg, L^2 = 1 - 0.96 cos(100 deg) = 1.16670, rod
  // 0.58014 m (inside the limits). With tilt 90 deg the feed is vertical and the bit on the
  // swing axis: turning the swing neither moves the bit nor turns the feed.
  std::string y = bk::test::hand_geometry_yaml();
  y = bk::test::replace(y, "lift_pivot_m: [0.5, 0, 0]", "lift_pivot_m: [0, 0, 0]");
  y = bk::test::replace(y, "angle_deg: 30", "angle_deg: 80");  // boom_lift
  y = bk::test::replace(y, "angle_deg: 30", "angle_deg: 80");  // drill_tilt
  return bk::Boom(bk::parse_geometry(y, "singular.yaml"), bk::test::hand_limits());
}

}  // namespace

TEST(InverseKinematics, RoundTripsOverTheShippedWorkspaceWithTheFeedFixed) {
  round_trips(bk::test::shipped_boom(), bk::Redundancy::kFixedFeed, 2000, 11);
}

TEST(InverseKinematics, RoundTripsOverTheHandWorkspaceWithTheFeedFixed) {
  round_trips(bk::test::hand_boom(), bk::Redundancy::kFixedFeed, 1000, 12);
}

TEST(InverseKinematics, RoundTripsWithTheLeastNormStep) {
  round_trips(bk::test::shipped_boom(), bk::Redundancy::kLeastNormStep, 1000, 13);
}

TEST(InverseKinematics, SolvesTheHandPose) {
  // Bit (0.5 + 2.4 cos 30, 0, 3.0), feed vertical, feed at 0.3 (the hand geometry's positioning
  // extension): y = 0 needs swing 0 (rod 0.5), a vertical feed needs tilt = lift, and
  // (0.5 + l cos(lift), 1 + l sin(lift) + 0.8) = (2.578461, 3.0) gives l = 2.4, lift = 30 deg:
  // every triangle at 3-4-5 (rods 0.5), boom_extend 0.4.
  const bk::Boom boom = bk::test::hand_boom();
  const bk::IkResult r = boom.inverse({0.5 + 1.2 * std::sqrt(3.0), 0.0, 3.0}, {0, 0, 2});
  ASSERT_EQ(r.status, bk::IkStatus::kOk) << r.reason;
  const bk::Extensions expected{0.5, 0.5, 0.4, 0.5, 0.5, 0.3};
  for (int i = 0; i < bk::kJointCount; ++i) {
    EXPECT_NEAR(r.extensions[i], expected[i], 1e-9) << bk::joint_name(i);
  }
  EXPECT_TRUE(r.reason.empty());
}

TEST(InverseKinematics, FixedFeedHoldsTheFeedAtTheGeometrysPositioningExtension) {
  const bk::Boom boom = bk::test::shipped_boom();
  std::mt19937 rng(3);
  bk::Extensions s = random_extensions(boom, rng);
  s[bk::kDrillFeed] = 0.02;  // boom-geometry.yaml: positioning_extension_m
  const bk::ToolPose t = boom.forward(s);
  const bk::IkResult r = boom.inverse(t.position_m, t.direction);
  ASSERT_EQ(r.status, bk::IkStatus::kOk) << r.reason;
  EXPECT_EQ(r.extensions[bk::kDrillFeed], 0.02);
  // Five constraints, five joints: the solution is the rods the target came from.
  for (int i = 0; i < bk::kJointCount; ++i) EXPECT_NEAR(r.extensions[i], s[i], 1e-7) << i;
}

TEST(InverseKinematics, LeastNormStepStaysAtASeedThatAlreadyReachesTheTarget) {
  const bk::Boom boom = bk::test::shipped_boom();
  std::mt19937 rng(4);
  const bk::Extensions s = random_extensions(boom, rng);
  const bk::ToolPose t = boom.forward(s);
  bk::IkOptions o;
  o.redundancy = bk::Redundancy::kLeastNormStep;
  o.seed = s;
  const bk::IkResult r = boom.inverse(t.position_m, t.direction, o);
  ASSERT_EQ(r.status, bk::IkStatus::kOk) << r.reason;
  for (int i = 0; i < bk::kJointCount; ++i) EXPECT_NEAR(r.extensions[i], s[i], 1e-12) << i;
}

TEST(InverseKinematics, LeastNormStepMovesLessThanHoldingTheFeed) {
  // From a seed near a solution, the least-norm steps end near the seed's projection onto the
  // solutions (a curve: roll about the feed axis is free), which is no farther in joint
  // coordinates than the solution with the seed's feed held.
  const bk::Boom boom = bk::test::shipped_boom();
  std::mt19937 rng(5);
  int compared = 0;
  for (int n = 0; n < 100; ++n) {
    const bk::Extensions s = random_extensions(boom, rng);
    bk::Extensions seed = s;
    for (int i = 0; i < bk::kJointCount; ++i) {
      seed[i] = std::clamp(s[i] + std::uniform_real_distribution<double>(-0.01, 0.01)(rng),
                           boom.limits()[i].min_m, boom.limits()[i].max_m);
    }
    const bk::ToolPose t = boom.forward(s);
    bk::IkOptions ln;
    ln.redundancy = bk::Redundancy::kLeastNormStep;
    ln.seed = seed;
    bk::IkOptions fixed;
    fixed.seed = seed;
    fixed.feed_extension_m = seed[bk::kDrillFeed];
    const bk::IkResult a = boom.inverse(t.position_m, t.direction, ln);
    const bk::IkResult b = boom.inverse(t.position_m, t.direction, fixed);
    ASSERT_EQ(a.status, bk::IkStatus::kOk) << a.reason;
    if (b.status != bk::IkStatus::kOk) continue;  // the seed's feed may leave no solution in limits
    const auto qs = boom.joint_coordinates(seed);
    const auto qa = boom.joint_coordinates(a.extensions);
    const auto qb = boom.joint_coordinates(b.extensions);
    double da = 0, db = 0;
    for (int i = 0; i < bk::kJointCount; ++i) {
      da += (qa[i] - qs[i]) * (qa[i] - qs[i]);
      db += (qb[i] - qs[i]) * (qb[i] - qs[i]);
    }
    EXPECT_LE(std::sqrt(da), std::sqrt(db) * (1.0 + 1e-3) + 1e-9) << n;
    EXPECT_NE(a.extensions[bk::kDrillFeed], seed[bk::kDrillFeed]) << n;
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(InverseKinematics, RefusesUnreachableTargets) {
  const bk::Boom boom = bk::test::shipped_boom();
  // 10 m ahead: the chain is at most |(0.25, 0, 0.15)| + 1.6 + 1.1 + 0.3 + 1.1 = 4.3915 m long.
  const bk::IkResult far = boom.inverse({10.3, -1.0, 2.5}, {0, 0, 1});
  EXPECT_EQ(far.status, bk::IkStatus::kUnreachable);
  EXPECT_NE(far.reason.find("unreachable"), std::string::npos) << far.reason;
  EXPECT_NE(far.reason.find("4.3915"), std::string::npos) << far.reason;
  // 4 m ahead, within that length but not reachable: the search decides.
  const bk::IkResult ahead = boom.inverse({4.3, -1.0, 1.2}, {0, 0, 1});
  EXPECT_EQ(ahead.status, bk::IkStatus::kUnreachable) << ahead.reason;
  EXPECT_NE(ahead.reason.find("closest"), std::string::npos) << ahead.reason;
  // Behind the machine: the swing turns at most 47 deg either way.
  const bk::IkResult behind = boom.inverse({-2.0, -1.0, 2.0}, {0, 0, 1});
  EXPECT_EQ(behind.status, bk::IkStatus::kUnreachable) << behind.reason;
  // Reachable position, but the feed pointing down: the tilt cannot turn it that far.
  const bk::ToolPose ok = boom.forward(boom.middle());
  const bk::IkResult down = boom.inverse(ok.position_m, {0, 0, -1});
  EXPECT_EQ(down.status, bk::IkStatus::kUnreachable) << down.reason;
}

TEST(InverseKinematics, RefusesTargetsOutsideTheLimitsNamingTheJoint) {
  const bk::Geometry g = bk::load_geometry(bk::test::params_dir() + "/boom-geometry.yaml");
  bk::Limits l = bk::load_joint_limits(bk::test::params_dir() + "/joints.yaml");
  const bk::Boom full(g, l);
  l[bk::kBoomExtend] = {0.02, 0.5};
  const bk::Boom short_telescope(g, l);
  // A pose with the telescope at 0.9 m: the telescope limited to 0.5 m cannot reach it, the
  // stroke (1.1 m) can.
  const bk::Extensions s{0.6, 0.4, 0.9, 0.5, 0.6, 0.02};
  const bk::ToolPose t = full.forward(s);
  ASSERT_EQ(full.inverse(t.position_m, t.direction).status, bk::IkStatus::kOk);
  const bk::IkResult r = short_telescope.inverse(t.position_m, t.direction);
  EXPECT_EQ(r.status, bk::IkStatus::kOutOfLimits);
  EXPECT_EQ(r.joint, bk::kBoomExtend);
  EXPECT_NEAR(r.extensions[bk::kBoomExtend], 0.9, 1e-6);
  EXPECT_NE(r.reason.find("boom_extend"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("0.9000"), std::string::npos) << r.reason;

  // joints.yaml's 20 mm margin: a lift at 1.095 m (stroke 1.1, limit 1.08).
  const bk::Extensions high{1.095, 0.55, 0.5, 0.6, 0.55, 0.02};
  const bk::ToolPose th = full.forward(high);
  const bk::IkResult rh = full.inverse(th.position_m, th.direction);
  EXPECT_EQ(rh.status, bk::IkStatus::kOutOfLimits) << rh.reason;
  EXPECT_EQ(rh.joint, bk::kBoomLift) << rh.reason;

  // A positioning extension outside the feed's limits.
  bk::IkOptions o;
  o.feed_extension_m = 1.09;
  const bk::IkResult rf = full.inverse(t.position_m, t.direction, o);
  EXPECT_EQ(rf.status, bk::IkStatus::kOutOfLimits);
  EXPECT_EQ(rf.joint, bk::kDrillFeed);
}

TEST(InverseKinematics, RefusesSingularTargetsNamingTheJoint) {
  const bk::Boom boom = singular_boom();
  // Boom vertical, 2.4 m (telescope 0.4): bit at (0, 0, 1 + 2.4 + 0.8) with the feed at 0.3.
  const bk::IkResult r = boom.inverse({0, 0, 4.2}, {0, 0, 1});
  EXPECT_EQ(r.status, bk::IkStatus::kSingular) << r.reason;
  EXPECT_EQ(r.joint, bk::kBoomSwing) << r.reason;
  EXPECT_NE(r.reason.find("boom_swing"), std::string::npos) << r.reason;
  // 0.1 mm off the axis is as bad (a 0.1 mm lever for the swing).
  const bk::IkResult near = boom.inverse({1e-4, 0, 4.2}, {0, 0, 1});
  EXPECT_EQ(near.status, bk::IkStatus::kSingular) << near.reason;
  // The same geometry 0.3 m off the axis is fine: the refusal is about the pose.
  const bk::IkResult off = boom.inverse({0.3, 0, 4.1}, {0, 0, 1});
  EXPECT_EQ(off.status, bk::IkStatus::kOk) << off.reason;
}

TEST(InverseKinematics, RefusesAnInvalidTarget) {
  const bk::Boom boom = bk::test::hand_boom();
  EXPECT_THROW((void)boom.inverse({1, 0, 2}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW((void)boom.inverse({std::numeric_limits<double>::quiet_NaN(), 0, 2}, {0, 0, 1}),
               std::invalid_argument);
}
