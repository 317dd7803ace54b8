// How close two booms come: segment distances in closed-form cases, against a brute-force
// search over both segments, and under rigid motions; a boom's links against its forward
// kinematics; a boom against its mirror image.
#include "bolter/kinematics/clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_geometry.hpp"

namespace bk = bolter::kinematics;
using Eigen::Vector3d;

namespace {

bk::Segment seg(Vector3d a, Vector3d b) { return {std::move(a), std::move(b)}; }

// Independent of the closed form: the least distance over a grid of both parameters, refined
// around the best cell again and again (the squared distance is convex in (s, t), so the
// minimum stays inside the two cells around the best point). Eight rounds of 41 x 41 points
// shrink the cell from 1/40 to 1/40 * 0.1^7 = 2.5e-9 of the segments' parameters.
double brute_force(const bk::Segment& p, const bk::Segment& q) {
  constexpr int kHalf = 20;
  double best = std::numeric_limits<double>::infinity(), bs = 0.5, bt = 0.5, span = 0.5;
  for (int round = 0; round < 8; ++round) {
    const double s0 = bs, t0 = bt;
    for (int i = -kHalf; i <= kHalf; ++i)
      for (int j = -kHalf; j <= kHalf; ++j) {
        const double s = std::clamp(s0 + span * i / kHalf, 0.0, 1.0);
        const double t = std::clamp(t0 + span * j / kHalf, 0.0, 1.0);
        const double d = ((p.a + s * (p.b - p.a)) - (q.a + t * (q.b - q.a))).norm();
        if (d < best) best = d, bs = s, bt = t;
      }
    span = 2 * span / kHalf;  // two cells of this round's grid either side of the best point
  }
  return best;
}

}  // namespace

TEST(SegmentDistance, ClosedFormCases) {
  // Perpendicular, skew, crossing above each other's middles: the offset h.
  EXPECT_NEAR(bk::segment_distance(seg({-1, 0, 0}, {1, 0, 0}), seg({0, -1, 0.3}, {0, 1, 0.3})), 0.3,
              1e-15);
  // Parallel, overlapping along x, 0.4 apart in y: 0.4 (the parallel case has no unique pair).
  EXPECT_NEAR(bk::segment_distance(seg({0, 0, 0}, {2, 0, 0}), seg({1, 0.4, 0}, {3, 0.4, 0})), 0.4,
              1e-15);
  // Collinear with a gap of 0.5 between the ends.
  EXPECT_NEAR(bk::segment_distance(seg({0, 0, 0}, {1, 0, 0}), seg({1.5, 0, 0}, {3, 0, 0})), 0.5,
              1e-15);
  // Endpoint to endpoint: (1, 0, 0) to (2, 1, 0), sqrt 2.
  EXPECT_NEAR(bk::segment_distance(seg({0, 0, 0}, {1, 0, 0}), seg({2, 1, 0}, {3, 1, 0})),
              std::sqrt(2.0), 1e-15);
  // A point above a segment's middle, and two points.
  EXPECT_NEAR(bk::segment_distance(seg({0, 0, 0}, {2, 0, 0}), seg({1, 0, 0.7}, {1, 0, 0.7})), 0.7,
              1e-15);
  EXPECT_NEAR(bk::segment_distance(seg({0, 0, 0}, {0, 0, 0}), seg({3, 4, 0}, {3, 4, 0})), 5.0,
              1e-15);
  // Intersecting: 0.
  EXPECT_NEAR(bk::segment_distance(seg({-1, -1, 0}, {1, 1, 0}), seg({-1, 1, 0}, {1, -1, 0})), 0.0,
              1e-15);
}

TEST(SegmentDistance, AgreesWithABruteForceSearchAndIsSymmetricAndRigid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const auto v = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int n = 0; n < 200; ++n) {
    // Every few, a nearly parallel or a very short segment: the formula's edge cases.
    bk::Segment p = seg(v(), v()), q = seg(v(), v());
    if (n % 5 == 1) q.b = q.a + (p.b - p.a) + Vector3d(1e-9, 0, 0);
    if (n % 5 == 2) q.b = q.a + Vector3d(1e-10, 0, 0);
    const double d = bk::segment_distance(p, q);
    // The search samples both segments: it finds no pair closer than the minimum (up to the
    // closed form's rounding, ~1e-9 m for nearly parallel segments), and one within its last
    // cell's reach of it.
    constexpr double kRounding = 1e-8;
    const double search = brute_force(p, q);
    EXPECT_LE(d, search + kRounding) << n;
    EXPECT_NEAR(d, search, 1e-6) << n;
    EXPECT_NEAR(bk::segment_distance(q, p), d, kRounding) << n;
    EXPECT_NEAR(bk::segment_distance(seg(p.b, p.a), seg(q.b, q.a)), d, kRounding) << n;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).matrix();
    const Vector3d t(0.3, -5, 2);
    EXPECT_NEAR(bk::segment_distance(seg(r * p.a + t, r * p.b + t), seg(r * q.a + t, r * q.b + t)),
                d, kRounding)
        << n;
  }
}

TEST(BoomLinks, RunFromTheSwingPivotToTheBitThroughTheBoomsLength) {
  // The hand geometry's reference pose (forward_test.cpp): the boom 2.0 + 0.4 m from the lift
  // pivot (0.5, 0, 1) at 30 deg, the feed from the tip to the bit 0.8 m above it.
  const bk::Boom boom = bk::test::hand_boom();
  const bk::Extensions s = {0.5, 0.5, 0.4, 0.5, 0.5, 0.3};
  const bk::Links l = bk::links(boom, s);
  EXPECT_NEAR((l[bk::kBracket].a - Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((l[bk::kBracket].b - Vector3d(0.5, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((l[bk::kBoomLink].b - l[bk::kBoomLink].a).norm(), 2.4, 1e-12);
  EXPECT_NEAR((l[bk::kBoomLink].b - Vector3d(0.5 + 1.2 * std::sqrt(3.0), 0, 2.2)).norm(), 0.0,
              1e-12);
  EXPECT_NEAR((l[bk::kFeedLink].b - boom.forward(s).position_m).norm(), 0.0, 1e-15);
  EXPECT_EQ(l[bk::kBoomLink].a, l[bk::kBracket].b);
  EXPECT_EQ(l[bk::kFeedLink].a, l[bk::kBoomLink].b);
}

TEST(Mirrored, TheMirrorBoomsPoseIsThePoseReflectedInTheCentrePlane) {
  const bk::Boom right = bk::test::shipped_boom();
  const bk::Boom left(bk::mirrored(right.geometry()), right.limits());
  std::mt19937 rng(3);
  const Vector3d flip(1, -1, 1);
  for (int n = 0; n < 50; ++n) {
    bk::Extensions s{};
    for (int j = 0; j < bk::kJointCount; ++j) {
      const auto& l = right.limits()[static_cast<std::size_t>(j)];
      s[static_cast<std::size_t>(j)] =
          std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
    }
    const bk::ToolPose r = right.forward(s), m = left.forward(s);
    EXPECT_NEAR((m.position_m - r.position_m.cwiseProduct(flip)).norm(), 0.0, 1e-12) << n;
    EXPECT_NEAR((m.direction - r.direction.cwiseProduct(flip)).norm(), 0.0, 1e-12) << n;
    const bk::Links lr = bk::links(right, s), lm = bk::links(left, s);
    for (int k = 0; k < bk::kLinkCount; ++k) {
      const auto i = static_cast<std::size_t>(k);
      EXPECT_NEAR((lm[i].b - lr[i].b.cwiseProduct(flip)).norm(), 0.0, 1e-12) << n;
    }
  }
}

TEST(Separation, ABoomAndItsMirrorStraightAheadAreTwicePivotsOffsetApart) {
  // The shipped right boom: swing pivot at y = -1.0 m, no lateral offset further along, and
  // boom_swing and drill_swing square at 0.55 m (boom-geometry.yaml): every link lies in the
  // plane y = -1.0, its mirror's in y = +1.0, so the booms are 2.0 m apart at any lift, tilt,
  // telescope and feed; the closest links are the first found among equals (the brackets).
  const bk::Boom right = bk::test::shipped_boom();
  const bk::Boom left(bk::mirrored(right.geometry()), right.limits());
  for (const bk::Extensions& s : {bk::Extensions{0.1, 0.55, 0.1, 0.55, 0.55, 0.1},
                                  bk::Extensions{0.8, 0.55, 0.9, 0.4, 0.55, 0.3}}) {
    const auto sep = bk::separation(bk::links(right, s), bk::links(left, s));
    EXPECT_NEAR(sep.distance_m, 2.0, 1e-12);
  }
  // Swung towards each other (the right boom's swing direction is -1: a shorter rod swings it
  // left; its mirror swings right), the booms close in. A point a of the right boom and b' (the
  // image of b) of the left one are at least |a_y + b_y| apart, which for a boom on its side
  // of the plane is least for a = b = its point nearest the plane, a link's end: 2 |y| of it.
  const bk::Extensions in = {0.8, 0.2, 0.9, 0.4, 0.55, 0.3};
  const auto closer = bk::separation(bk::links(right, in), bk::links(left, in));
  EXPECT_LT(closer.distance_m, 2.0);
  double nearest_y = -std::numeric_limits<double>::infinity();
  for (const auto& link : bk::links(right, in))
    nearest_y = std::max({nearest_y, link.a.y(), link.b.y()});
  ASSERT_LT(nearest_y, 0.0) << "the right boom stays right of the centre plane";
  EXPECT_NEAR(closer.distance_m, -2.0 * nearest_y, 1e-9);
}

TEST(BoomGeometry, EachBoomIsTheFilesBoomPlacedAsItsEntrySays) {
  // The shipped file has no booms: its right boom is the file's own, its left the mirror image.
  const bk::Boom file = bk::test::shipped_boom();
  const bk::Geometry& g = file.geometry();
  const bk::Extensions s = file.middle();
  const bk::Boom right(bk::boom_geometry(g, "right"), file.limits());
  const bk::Boom left(bk::boom_geometry(g, "left"), file.limits());
  const bk::Boom first(bk::boom_geometry(g, ""), file.limits());  // a one-boom machine's
  const Vector3d p = file.forward(s).position_m;
  EXPECT_EQ(right.forward(s).position_m, p);
  EXPECT_EQ(first.forward(s).position_m, p);
  EXPECT_LT((left.forward(s).position_m - Vector3d(p.x(), -p.y(), p.z())).norm(), 1e-12);
  EXPECT_TRUE(bk::boom_geometry(g, "left").booms.empty());
  try {
    (void)bk::boom_geometry(g, "centre");
    ADD_FAILURE() << "a boom the file does not have";
  } catch (const bk::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("no boom 'centre' (booms: right, left)"),
              std::string::npos)
        << e.what();
  }
}

TEST(BoomGeometry, ABoomsOwnSwingPivotMovesItsWholeChainByTheOffset) {
  // A machine whose left boom is mounted 0.4 m further back and 0.1 m higher than the right's
  // mirror image: the chain from the swing pivot on is the same rigid chain, so every pose of
  // the left boom is the mirror image's translated by that offset, and the feed direction is
  // the mirror image's.
  bk::Geometry g = bk::test::shipped_boom().geometry();
  const Vector3d mirror_pivot(g.swing_pivot_m.x(), -g.swing_pivot_m.y(), g.swing_pivot_m.z());
  const Vector3d offset(-0.4, 0.0, 0.1);
  g.booms = {{"right", false, std::nullopt}, {"left", true, mirror_pivot + offset}};
  const bk::Limits limits = bk::test::shipped_boom().limits();
  const bk::Boom mirror(bk::mirrored(g), limits), left(bk::boom_geometry(g, "left"), limits);
  std::mt19937 rng(11);
  for (int n = 0; n < 20; ++n) {
    bk::Extensions s{};
    for (int j = 0; j < bk::kJointCount; ++j) {
      const auto& l = limits[static_cast<std::size_t>(j)];
      s[static_cast<std::size_t>(j)] =
          std::uniform_real_distribution<double>(l.min_m, l.max_m)(rng);
    }
    const bk::ToolPose m = mirror.forward(s), q = left.forward(s);
    EXPECT_LT((q.position_m - (m.position_m + offset)).norm(), 1e-12) << n;
    EXPECT_LT((q.direction - m.direction).norm(), 1e-12) << n;
  }
}
