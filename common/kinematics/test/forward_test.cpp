// Forward kinematics: poses computed by hand from the triangle law and the link lengths, and the
// Jacobian against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "bolter/kinematics/boom.hpp"
#include "test_geometry.hpp"

namespace bk = bolter::kinematics;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// In the hand geometry (test_geometry.hpp) a rod at 0.5 m makes a 3-4-5 triangle (gamma = 90 deg,
// the joint at its reference); at sqrt(0.52) - 0.5 m, L^2 = 0.52 = 0.6^2 + 0.8^2 - 2 0.6 0.8
// cos(60 deg): gamma = 60 deg, the joint 30 deg below its reference.
const double kS60 = std::sqrt(0.52) - 0.5;

void expect_pose(const bk::ToolPose& p, const Eigen::Vector3d& pos, const Eigen::Vector3d& dir) {
  EXPECT_NEAR((p.position_m - pos).norm(), 0.0, 1e-12) << p.position_m.transpose();
  EXPECT_NEAR((p.direction - dir).norm(), 0.0, 1e-12) << p.direction.transpose();
}

}  // namespace

TEST(ForwardKinematics, ReferencePoseFollowsFromTheLinkLengths) {
  // Lift 30 deg, swing 0, tilt 30 deg (feed pitch 30 - 30 = 0: vertical), feed swing 0; boom
  // 2.0 + 0.4 = 2.4 m; bit 0.5 + 0.3 = 0.8 m up the feed from the tip.
  // x = 0.5 + 2.4 cos 30 = 2.578461, z = 1 + 2.4 sin 30 + 0.8 = 3.0.
  const bk::Boom boom = bk::test::hand_boom();
  expect_pose(boom.forward({0.5, 0.5, 0.4, 0.5, 0.5, 0.3}), {0.5 + 1.2 * std::sqrt(3.0), 0.0, 3.0},
              {0, 0, 1});
}

TEST(ForwardKinematics, SwingTurnsThePoseAboutTheVerticalAxis) {
  // Swing at gamma = 60 deg: -30 deg about z through the swing pivot (0, 0, 1):
  // (2.578461 cos 30, -2.578461 sin 30, 3.0), feed still vertical.
  const bk::Boom boom = bk::test::hand_boom();
  const double r = 0.5 + 1.2 * std::sqrt(3.0);
  expect_pose(boom.forward({0.5, kS60, 0.4, 0.5, 0.5, 0.3}), {r * std::sqrt(3.0) / 2, -r / 2, 3.0},
              {0, 0, 1});
}

TEST(ForwardKinematics, LiftAndTiltPitchTheFeed) {
  // Lift at gamma = 60 deg: 0 deg, boom horizontal, tip at (0.5 + 2.4, 0, 1); tilt still 30 deg:
  // feed pitched 30 deg forward, direction (sin 30, 0, cos 30); bit = tip + 0.8 direction
  // = (2.9 + 0.4, 0, 1 + 0.4 sqrt 3).
  const bk::Boom boom = bk::test::hand_boom();
  expect_pose(boom.forward({kS60, 0.5, 0.4, 0.5, 0.5, 0.3}), {3.3, 0.0, 1.0 + 0.4 * std::sqrt(3.0)},
              {0.5, 0, std::sqrt(3.0) / 2});
  // Tilt at gamma = 60 deg as well: 0 deg, the feed square to the horizontal boom: vertical.
  expect_pose(boom.forward({kS60, 0.5, 0.4, kS60, 0.5, 0.3}), {2.9, 0.0, 1.8}, {0, 0, 1});
}

TEST(ForwardKinematics, FeedSwingLeansTheFeedSideways) {
  // Feed swing at gamma = 60 deg: -30 deg about the boom axis; with the feed vertical the tilted
  // boom axis is x: Rx(-30) z = (0, sin 30, cos 30). Tip (2.578461, 0, 2.2), bit 0.8 along it.
  const bk::Boom boom = bk::test::hand_boom();
  expect_pose(boom.forward({0.5, 0.5, 0.4, 0.5, kS60, 0.3}),
              {0.5 + 1.2 * std::sqrt(3.0), 0.4, 2.2 + 0.4 * std::sqrt(3.0)},
              {0, 0.5, std::sqrt(3.0) / 2});
}

TEST(ForwardKinematics, FeedMovesTheBitAlongTheFeedDirection) {
  const bk::Boom boom = bk::test::hand_boom();
  const bk::Extensions s{0.3, 0.2, 0.6, 0.7, 0.1, 0.05};
  bk::Extensions t = s;
  t[bk::kDrillFeed] += 0.5;
  const bk::ToolPose a = boom.forward(s);
  const bk::ToolPose b = boom.forward(t);
  EXPECT_NEAR((b.position_m - a.position_m - 0.5 * a.direction).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.direction - a.direction).norm(), 0.0, 1e-15);
  EXPECT_NEAR(a.direction.norm(), 1.0, 1e-15);
}

TEST(ForwardKinematics, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(7);
  for (const bk::Boom& boom : {bk::test::hand_boom(), bk::test::shipped_boom()}) {
    for (int n = 0; n < 200; ++n) {
      bk::Extensions s{};
      for (int i = 0; i < bk::kJointCount; ++i) {
        const bk::RodLimits& l = boom.limits()[i];
        s[i] = std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
      }
      const bk::ForwardResult f = boom.forward_with_jacobian(s);
      const double h = 1e-6;
      for (int j = 0; j < bk::kJointCount; ++j) {
        bk::Extensions up = s, down = s;
        up[j] += h;
        down[j] -= h;
        const bk::ToolPose a = boom.forward(up);
        const bk::ToolPose b = boom.forward(down);
        Eigen::Matrix<double, 6, 1> numeric;
        numeric << (a.position_m - b.position_m) / (2 * h), (a.direction - b.direction) / (2 * h);
        EXPECT_LT((f.jacobian.col(j) - numeric).norm(), 1e-7 * (1.0 + numeric.norm()))
            << "joint " << bk::joint_name(j) << " sample " << n;
      }
    }
  }
}

TEST(ForwardKinematics, JointCoordinatesAreAnglesAndExtensions) {
  const bk::Boom boom = bk::test::hand_boom();
  const auto q = boom.joint_coordinates({0.5, kS60, 0.4, 0.5, 0.5, 0.3});
  EXPECT_NEAR(q[bk::kBoomLift], 30 * kDeg, 1e-12);
  EXPECT_NEAR(q[bk::kBoomSwing], -30 * kDeg, 1e-12);
  EXPECT_EQ(q[bk::kBoomExtend], 0.4);
  EXPECT_NEAR(q[bk::kDrillTilt], 30 * kDeg, 1e-12);
  EXPECT_NEAR(q[bk::kDrillSwing], 0.0, 1e-12);
  EXPECT_EQ(q[bk::kDrillFeed], 0.3);
}
