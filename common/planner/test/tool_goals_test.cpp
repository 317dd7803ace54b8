// Tool-space goals in the planner on the shipped boom (deploy/params): the straight line (the
// bit stays on it within a bound derived below, the joints within their limits), the fallback
// to joint space when the line leaves the workspace (reported), refusals before anything moves,
// approach/retract along the feed axis, and the bit's measured positioning error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "bolter/planner/planner.hpp"

namespace bolter::planner {
namespace {

using ::testing::HasSubstr;
namespace bk = bolter::kinematics;
const std::string kParams = BOLTER_PARAMS_DIR;

struct History {
  std::vector<ArmSetpoint> setpoints;  // from the tick after the goal on
  std::vector<GoalEvent> events;
};

class ToolGoals : public ::testing::Test {
 protected:
  ToolGoals()
      : params_(config::load_params(kParams + "/joints.yaml")),
        boom_(bk::load_geometry(kParams + "/boom-geometry.yaml"),
              bk::load_joint_limits(kParams + "/joints.yaml")),
        planner_(params_, boom_) {}

  // Rods that put the bit at p with the feed along d, the feed retracted (IK).
  bk::Extensions rods_at(const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
    const bk::IkResult r = boom_.inverse(p, d);
    EXPECT_EQ(r.status, bk::IkStatus::kOk) << r.reason;
    return r.extensions;
  }
  Goal drill_at(std::uint64_t id, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
    Goal g;
    g.id = id;
    g.kind = GoalKind::GOAL_TOOL_POSE;
    g.tool_position = {p.x(), p.y(), p.z()};
    g.tool_direction = {d.x(), d.y(), d.z()};
    return g;
  }
  Goal feed(std::uint64_t id, double d) {
    Goal g;
    g.id = id;
    g.kind = GoalKind::GOAL_FEED;
    g.feed_distance = d;
    return g;
  }
  // Submits at the last tick and steps until the goal completes (or `max_ticks`).
  History run(const Goal& g, std::uint64_t max_ticks = 60000) {
    History r;
    planner_.submit(g);
    for (const GoalEvent& e : planner_.events()) r.events.push_back(e);
    for (std::uint64_t k = 0; k < max_ticks; ++k) {
      if (!r.events.empty() && (r.events.back().state == GoalState::GOAL_COMPLETED ||
                                r.events.back().state == GoalState::GOAL_REJECTED))
        break;
      r.setpoints.push_back(planner_.step(planner_.last_tick() + 1));
      for (const GoalEvent& e : planner_.events()) r.events.push_back(e);
    }
    return r;
  }
  static std::string reason_of(const History& r, GoalState s) {
    for (const GoalEvent& e : r.events)
      if (e.state == s) return std::string(e.reason_view());
    return "(no such event)";
  }
  static JointArray rods(const ArmSetpoint& sp) {
    JointArray q{};
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = sp[i].position;
    return q;
  }

  config::Params params_;
  bk::Boom boom_;
  Planner planner_;
};

const Eigen::Vector3d kUp(0, 0, 1);

TEST_F(ToolGoals, TheBitFollowsTheStraightLineWithinTheInterpolationBound) {
  // Two standoff points of the example plan (deploy/plans/roof-3x3.yaml), z = 3.0 m.
  const Eigen::Vector3d a(1.95, -1.25, 3.0), b(2.65, -0.5, 3.0);
  planner_.initialize(0, rods_at(a, kUp));
  const History r = run(drill_at(1, b, kUp));
  ASSERT_THAT(reason_of(r, GoalState::GOAL_ACCEPTED), HasSubstr("straight line: 1.026 m"));
  ASSERT_EQ(r.events.back().state, GoalState::GOAL_COMPLETED);

  // The bound. Between two grid points (tool_path.hpp, N = 1000 steps of u) the rods move on a
  // chord; along it (t in [0, 1]) the bit's second derivative is at most
  //   M = R (sum w_j)^2 + 2 (sum w_j)(sum v_j),
  // w_j = the revolute joints' angle change over the chord, v_j = the prismatic rods', R = the
  // chain's reach from any joint to the bit (< 3.5 m: the bit's distance from the swing pivot
  // plus the lift pivot's offset), and a function with |f''| <= M leaves its chord by at most
  // M / 8. w_j <= (rod travel / N) x max dq/ds (cylinder_triangle: 1 / lever arm).
  const JointArray q0 = rods(r.setpoints.front()), q1 = rods(r.setpoints.back());
  double w = 0.0, v = 0.0;
  for (int j = 0; j < 6; ++j) {
    const double step =
        std::abs(q1[static_cast<std::size_t>(j)] - q0[static_cast<std::size_t>(j)]) /
        ToolPath::kGridPoints;
    if (bk::is_revolute(j)) {
      double rate = 0.0;
      const auto& tri = boom_.geometry().joints[static_cast<std::size_t>(j)];
      for (double s = 0.0; s <= tri.stroke_m; s += 0.01)
        rate = std::max(rate, std::abs(tri.angle_rate(s)));
      w += 3.0 * step * rate;  // 3x: the rods' travel per grid step is not uniform along the line
    } else {
      v += 3.0 * step;
    }
  }
  const double bound = (3.5 * w * w + 2.0 * w * v) / 8.0 + 1e-8;
  ASSERT_LT(bound, 1e-4);  // the bound itself is small: 0.1 mm at most

  const Eigen::Vector3d axis = (b - a).normalized();
  double worst = 0.0, worst_angle = 0.0;
  for (const ArmSetpoint& sp : r.setpoints) {
    const bk::ToolPose t = boom_.forward(rods(sp));
    const Eigen::Vector3d off = t.position_m - a;
    worst = std::max(worst, (off - off.dot(axis) * axis).norm());
    worst_angle = std::max(worst_angle, std::acos(std::clamp(t.direction.dot(kUp), -1.0, 1.0)));
  }
  EXPECT_LT(worst, bound);
  RecordProperty("worst_deviation_m", std::to_string(worst));
  RecordProperty("bound_m", std::to_string(bound));
  EXPECT_LT(worst_angle, bound / 0.3);  // the same bound over the bit's 0.3 m offset from the head
  EXPECT_LT((boom_.forward(q1).position_m - b).norm(), 1e-6);
}

TEST_F(ToolGoals, TheStraightLineKeepsEveryJointWithinItsVelocityAndAccelerationLimits) {
  const Eigen::Vector3d a(1.95, -2.0, 3.0), b(2.65, -0.5, 3.0);
  planner_.initialize(0, rods_at(a, kUp));
  const History r = run(drill_at(1, b, kUp));
  ASSERT_THAT(reason_of(r, GoalState::GOAL_ACCEPTED), HasSubstr("straight line"));
  const double ts = planner_.sample_time_s();
  for (std::size_t k = 1; k < r.setpoints.size(); ++k) {
    for (std::size_t j = 0; j < 6; ++j) {
      const auto& lim = params_.joints[j].limits;
      // The differences of the published positions (not the planner's own velocity): the
      // grid's interpolation error adds at most 1% (tool_path.hpp: each term <= half the limit).
      const double vel = (r.setpoints[k][j].position - r.setpoints[k - 1][j].position) / ts;
      EXPECT_LE(std::abs(vel), lim.velocity_max_m_s * 1.01) << "joint " << j + 1 << " tick " << k;
      EXPECT_LE(std::abs(r.setpoints[k][j].acceleration), lim.acceleration_max_m_s2 * 1.01)
          << "joint " << j + 1 << " tick " << k;
    }
  }
}

TEST_F(ToolGoals, ALineThroughTheWorkspacesGapFallsBackToJointSpaceAndSaysSo) {
  // At x = 1.8 m, z = 3.0 m with the feed vertical the boom reaches y = -2.2 and y = -0.4 but
  // not the points between near y = -1.3 (checked here first).
  const Eigen::Vector3d a(1.8, -2.2, 3.0), b(1.8, -0.4, 3.0);
  ASSERT_NE(boom_.inverse((a + b) / 2, kUp).status, bk::IkStatus::kOk);
  planner_.initialize(0, rods_at(a, kUp));
  const History r = run(drill_at(1, b, kUp));
  EXPECT_THAT(reason_of(r, GoalState::GOAL_ACCEPTED),
              HasSubstr("joint space: the line leaves the workspace at"));
  ASSERT_EQ(r.events.back().state, GoalState::GOAL_COMPLETED);
  EXPECT_LT((boom_.forward(rods(r.setpoints.back())).position_m - b).norm(), 1e-6);
}

TEST_F(ToolGoals, AnUnreachableTargetIsRejectedWithTheIksReasonBeforeAnythingMoves) {
  const JointArray q0 = rods_at({2.3, -1.0, 3.0}, kUp);
  planner_.initialize(0, q0);
  const History r = run(drill_at(1, {6.0, -1.0, 3.0}, kUp), 10);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].state, GoalState::GOAL_REJECTED);
  EXPECT_THAT(reason_of(r, GoalState::GOAL_REJECTED), HasSubstr("drill-at 6 -1 3: unreachable"));
  for (int k = 0; k < 10; ++k) EXPECT_EQ(rods(planner_.step(planner_.last_tick() + 1)), q0);
}

TEST_F(ToolGoals, WithoutTheBoomsGeometryToolGoalsAreRejected) {
  Planner bare(params_);
  bare.initialize(0, boom_.middle());
  EXPECT_THAT(bare.submit(drill_at(1, {2.3, -1.0, 3.0}, kUp)).reason,
              HasSubstr("tool-space goals need the boom's geometry"));
}

TEST_F(ToolGoals, ApproachAndRetractMoveTheBitAlongTheFeedAxis) {
  const JointArray q0 = rods_at({2.3, -1.0, 3.0}, {0.0, -0.2, 1.0});
  planner_.initialize(0, q0);
  const bk::ToolPose start = boom_.forward(q0);
  History r = run(feed(1, 0.3));
  EXPECT_THAT(reason_of(r, GoalState::GOAL_ACCEPTED), HasSubstr("along the feed axis"));
  // drill_feed moves the bit along the feed direction one to one (kinematics README).
  const bk::ToolPose in = boom_.forward(rods(r.setpoints.back()));
  EXPECT_LT((in.position_m - (start.position_m + 0.3 * start.direction)).norm(), 1e-9);
  EXPECT_LT((in.direction - start.direction).norm(), 1e-12);
  r = run(feed(2, -0.3));
  EXPECT_LT((boom_.forward(rods(r.setpoints.back())).position_m - start.position_m).norm(), 1e-9);
  // joints.yaml: drill_feed 0.02 ... 1.08 m; retracting from 0.02 m leaves it.
  EXPECT_THAT(
      planner_.submit(feed(3, -0.1)).reason,
      HasSubstr("retract 0.1 m: the feed would go to -0.0800 m, outside its position limits"));
}

TEST_F(ToolGoals, CompletesOnceSettledWithTheMeasuredBitError) {
  const Eigen::Vector3d a(2.3, -1.0, 3.0), b(2.3, -0.8, 3.0);
  planner_.initialize(0, rods_at(a, kUp));
  planner_.submit(drill_at(1, b, kUp));
  // The measured rods: the setpoints with drill_feed 1 mm further out, which moves the bit 1 mm
  // along the (vertical) feed axis: 1 mm, 0 deg.
  std::uint64_t completed_at = 0, motion_end = 0;
  std::string reason;
  for (int k = 0; k < 20000 && completed_at == 0; ++k) {
    JointArray measured = rods(planner_.setpoint());
    measured[5] += 0.001;
    planner_.observe(measured);
    planner_.step(planner_.last_tick() + 1);
    if (planner_.mode() == PlannerMode::kHolding && motion_end == 0)
      motion_end = planner_.last_tick();
    for (const GoalEvent& e : planner_.events())
      if (e.state == GoalState::GOAL_COMPLETED) {
        completed_at = e.tick;
        reason = e.reason_view();
      }
  }
  EXPECT_EQ(reason, "bit error 1.000 mm 0.0000 deg");
  // kSettleS (1.5 s = 1500 ticks of 1 ms) after the motion's end tick, the first tick the
  // planner holds (its setpoint is the target).
  EXPECT_EQ(completed_at, motion_end + 1500);
}

}  // namespace
}  // namespace bolter::planner
