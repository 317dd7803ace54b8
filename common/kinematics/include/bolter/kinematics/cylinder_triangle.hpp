#pragma once
// A revolute joint driven by a hydraulic cylinder through its mounting triangle: the joint pivot,
// the cylinder's base pin (base_arm_m from the pivot) and its rod-end pin (rod_arm_m from the
// pivot). The cylinder's pin-to-pin length L = closed_length_m + extension closes the triangle;
// the law of cosines gives the triangle angle at the pivot,
//   L^2 = a^2 + b^2 - 2 a b cos(gamma),
// and the joint angle is q = reference_angle + direction (gamma - gamma(reference_extension)).
// The lever arm (perpendicular distance from the pivot to the cylinder's line of action) is
// h = a b sin(gamma) / L = dL/dgamma, so dq/d(extension) = direction / h.

namespace bolter::kinematics {

struct CylinderTriangle {
  double base_arm_m = 0.0;       // a: pivot to the cylinder's base pin
  double rod_arm_m = 0.0;        // b: pivot to the rod-end pin
  double closed_length_m = 0.0;  // pin-to-pin length at zero rod extension
  double stroke_m = 0.0;         // mechanical stroke; the triangle closes over [0, stroke]
  double direction = 1.0;        // +1: the joint angle grows with gamma; -1: it shrinks
  double reference_extension_m = 0.0;
  double reference_angle_rad = 0.0;  // joint angle at reference_extension_m

  // Pin-to-pin length <-> triangle angle (law of cosines). triangle_angle clamps to [0, pi].
  double pin_length(double triangle_angle_rad) const;
  double triangle_angle(double pin_length_m) const;
  // Rod extension <-> joint angle. extension() is the closed-form inverse of angle(); it returns
  // NaN when no closed triangle (0 < gamma < pi) gives that angle.
  double angle(double extension_m) const;
  double extension(double joint_angle_rad) const;
  // Lever arm h = a b sin(gamma) / L at a rod extension, m (= dL/dgamma).
  double lever_arm(double extension_m) const;
  // d(joint angle)/d(rod extension) = direction / h, rad/m.
  double angle_rate(double extension_m) const;
};

}  // namespace bolter::kinematics
