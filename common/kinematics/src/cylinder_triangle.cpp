#include "bolter/kinematics/cylinder_triangle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace bolter::kinematics {

double CylinderTriangle::pin_length(double gamma) const {
  const double a = base_arm_m;
  const double b = rod_arm_m;
  return std::sqrt(a * a + b * b - 2.0 * a * b * std::cos(gamma));
}

double CylinderTriangle::triangle_angle(double length) const {
  const double a = base_arm_m;
  const double b = rod_arm_m;
  const double c = (a * a + b * b - length * length) / (2.0 * a * b);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double CylinderTriangle::angle(double extension_m) const {
  const double gamma = triangle_angle(closed_length_m + extension_m);
  const double gamma_ref = triangle_angle(closed_length_m + reference_extension_m);
  return reference_angle_rad + direction * (gamma - gamma_ref);
}

double CylinderTriangle::extension(double joint_angle_rad) const {
  const double gamma_ref = triangle_angle(closed_length_m + reference_extension_m);
  const double gamma = gamma_ref + (joint_angle_rad - reference_angle_rad) / direction;
  if (!(gamma > 0.0 && gamma < std::numbers::pi)) return std::numeric_limits<double>::quiet_NaN();
  return pin_length(gamma) - closed_length_m;
}

double CylinderTriangle::lever_arm(double extension_m) const {
  const double length = closed_length_m + extension_m;
  return base_arm_m * rod_arm_m * std::sin(triangle_angle(length)) / length;
}

double CylinderTriangle::angle_rate(double extension_m) const {
  return direction / lever_arm(extension_m);
}

}  // namespace bolter::kinematics
