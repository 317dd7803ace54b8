// The cylinder's mounting triangle against its closed forms: the law of cosines, the lever arm as
// the pivot's distance from the cylinder's line of action, and the derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bolter/kinematics/cylinder_triangle.hpp"

namespace bk = bolter::kinematics;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// a = 0.6, b = 0.8, closed length 0.5 m: at 0.5 m extension, L = 1.0 m, the 3-4-5 triangle.
bk::CylinderTriangle triangle_345(double direction = 1.0) {
  bk::CylinderTriangle t;
  t.base_arm_m = 0.6;
  t.rod_arm_m = 0.8;
  t.closed_length_m = 0.5;
  t.stroke_m = 0.8;
  t.direction = direction;
  t.reference_extension_m = 0.5;
  t.reference_angle_rad = 30.0 * kDeg;
  return t;
}

}  // namespace

TEST(CylinderTriangle, AngleAtThePivotFollowsTheLawOfCosines) {
  const bk::CylinderTriangle t = triangle_345();
  // 0.6^2 + 0.8^2 = 1.0^2: a right angle.
  EXPECT_NEAR(t.triangle_angle(1.0), 90.0 * kDeg, 1e-12);
  // L^2 = 1 - 0.96 cos(60 deg) = 0.52 and L^2 = 1 - 0.96 cos(120 deg) = 1.48.
  EXPECT_NEAR(t.triangle_angle(std::sqrt(0.52)), 60.0 * kDeg, 1e-12);
  EXPECT_NEAR(t.triangle_angle(std::sqrt(1.48)), 120.0 * kDeg, 1e-12);
  EXPECT_NEAR(t.pin_length(60.0 * kDeg), std::sqrt(0.52), 1e-12);
  EXPECT_NEAR(t.pin_length(90.0 * kDeg), 1.0, 1e-12);
}

TEST(CylinderTriangle, JointAngleIsTheReferencePlusTheTriangleAngleChange) {
  const bk::CylinderTriangle up = triangle_345(1.0);
  const bk::CylinderTriangle down = triangle_345(-1.0);
  // At the reference the joint is at its reference angle; at L^2 = 0.52 (extension
  // sqrt(0.52) - 0.5 m) gamma is 60 deg, 30 deg less than at the reference.
  const double s60 = std::sqrt(0.52) - 0.5;
  EXPECT_NEAR(up.angle(0.5), 30.0 * kDeg, 1e-12);
  EXPECT_NEAR(up.angle(s60), 0.0, 1e-12);
  EXPECT_NEAR(down.angle(s60), 60.0 * kDeg, 1e-12);
  EXPECT_NEAR(up.extension(0.0), s60, 1e-12);
  EXPECT_NEAR(down.extension(60.0 * kDeg), s60, 1e-12);
}

TEST(CylinderTriangle, ExtensionInvertsAngleOverTheWholeStroke) {
  for (double dir : {1.0, -1.0}) {
    const bk::CylinderTriangle t = triangle_345(dir);
    for (int i = 0; i <= 80; ++i) {
      const double s = 0.01 * i;
      // The closed form, written out: gamma = acos((a^2 + b^2 - L^2) / (2ab)).
      const double len = 0.5 + s;
      const double gamma = std::acos((0.36 + 0.64 - len * len) / 0.96);
      EXPECT_NEAR(t.angle(s), 30.0 * kDeg + dir * (gamma - 90.0 * kDeg), 1e-12) << s;
      EXPECT_NEAR(t.extension(t.angle(s)), s, 1e-10) << s;
    }
  }
}

TEST(CylinderTriangle, AnAngleNoClosedTriangleGivesHasNoExtension) {
  const bk::CylinderTriangle t = triangle_345();
  // gamma = 90 + (q - 30): q = 120 deg needs gamma = 180 deg (a flat triangle), q = -60 needs 0.
  EXPECT_TRUE(std::isnan(t.extension(120.0 * kDeg)));
  EXPECT_TRUE(std::isnan(t.extension(-60.0 * kDeg)));
  EXPECT_FALSE(std::isnan(t.extension(119.0 * kDeg)));
}

TEST(CylinderTriangle, LeverArmIsThePivotsDistanceFromTheCylinderLine) {
  const bk::CylinderTriangle t = triangle_345();
  // Right triangle: the distance from the right angle's vertex to the hypotenuse is ab/c = 0.48.
  EXPECT_NEAR(t.lever_arm(0.5), 0.48, 1e-12);
  for (int i = 0; i <= 80; ++i) {
    const double s = 0.01 * i;
    const double gamma = t.triangle_angle(0.5 + s);
    // Pivot at the origin, base pin at (a, 0), rod pin at b (cos g, sin g): distance of the
    // origin from the line through the pins = |base x rod| / |rod - base|.
    const double bx = 0.6, by = 0.0;
    const double rx = 0.8 * std::cos(gamma), ry = 0.8 * std::sin(gamma);
    const double dist = std::abs(bx * ry - by * rx) / std::hypot(rx - bx, ry - by);
    EXPECT_NEAR(t.lever_arm(s), dist, 1e-12) << s;
  }
}

TEST(CylinderTriangle, LeverArmIsTheDerivativeOfLengthByAngle) {
  const bk::CylinderTriangle t = triangle_345();
  const double h = 1e-6;
  for (int i = 1; i < 80; ++i) {
    const double s = 0.01 * i;
    const double g = t.triangle_angle(0.5 + s);
    const double dl_dg = (t.pin_length(g + h) - t.pin_length(g - h)) / (2.0 * h);
    EXPECT_NEAR(t.lever_arm(s), dl_dg, 1e-8) << s;
  }
}

TEST(CylinderTriangle, AngleRateIsTheDirectionOverTheLeverArm) {
  for (double dir : {1.0, -1.0}) {
    const bk::CylinderTriangle t = triangle_345(dir);
    const double h = 1e-6;
    for (int i = 1; i < 80; ++i) {
      const double s = 0.01 * i;
      const double numeric = (t.angle(s + h) - t.angle(s - h)) / (2.0 * h);
      EXPECT_NEAR(t.angle_rate(s), numeric, 1e-6 * std::abs(numeric)) << s;
      EXPECT_NEAR(t.angle_rate(s) * t.lever_arm(s), dir, 1e-12) << s;
    }
  }
}
