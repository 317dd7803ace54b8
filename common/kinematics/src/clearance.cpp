#include "bolter/kinematics/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "chain.hpp"

namespace bolter::kinematics {

std::string_view link_name(int index) {
  switch (index) {
    case kBracket:
      return "swing bracket";
    case kBoomLink:
      return "boom";
    case kFeedLink:
      return "feed";
  }
  return "?";
}

Links links(const Boom& boom, const Extensions& s) {
  detail::ChainPose c;
  detail::chain(boom.geometry(), boom.joint_coordinates(s), c);
  return {Segment{boom.geometry().swing_pivot_m, c.lift_pivot}, Segment{c.lift_pivot, c.boom_tip},
          Segment{c.boom_tip, c.position}};
}

// The closest points of p(s) = p.a + s d1 and q(t) = q.a + t d2, s, t in [0, 1]: the
// unconstrained minimum of |p(s) - q(t)|^2 clamped to the square, each parameter re-solved
// for the other's clamped value (C. Ericson, Real-Time Collision Detection, 2005, sec. 5.1.9).
double segment_distance(const Segment& p, const Segment& q) {
  const Eigen::Vector3d d1 = p.b - p.a, d2 = q.b - q.a, r = p.a - q.a;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kPoint = 1e-18;  // m^2: a segment this short is a point
  double s = 0.0, t = 0.0;
  if (a <= kPoint && e <= kPoint) return r.norm();
  if (a <= kPoint) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kPoint) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      // denom = a e sin^2(angle) >= 0. Nearly parallel, it is all rounding: any s is as good
      // (start from p.a), and the result is within ~1e-9 m of the minimum for metre segments.
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p.a + s * d1) - (q.a + t * d2)).norm();
}

Separation separation(const Links& a, const Links& b) {
  Separation best{segment_distance(a[0], b[0]), 0, 0};
  for (int i = 0; i < kLinkCount; ++i)
    for (int j = 0; j < kLinkCount; ++j) {
      const double d =
          segment_distance(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(j)]);
      if (d < best.distance_m) best = {d, i, j};
    }
  return best;
}

Geometry mirrored(const Geometry& g) {
  Geometry m = g;
  m.source = g.source + " (mirrored in y = 0)";
  m.swing_pivot_m.y() = -g.swing_pivot_m.y();
  m.lift_pivot_m.y() = -g.lift_pivot_m.y();
  m.bit_offset_m.y() = -g.bit_offset_m.y();
  // q = reference_angle + direction (gamma - gamma_ref): both negated, q is negated.
  for (const int j : {kBoomSwing, kDrillSwing}) {
    auto& t = m.joints[static_cast<std::size_t>(j)];
    t.direction = -t.direction;
    t.reference_angle_rad = -t.reference_angle_rad;
  }
  return m;
}

const BoomPlacement& boom_placement(const Geometry& file, std::string_view name) {
  const auto& booms = file.booms;
  const auto it = name.empty()
                      ? booms.begin()
                      : std::find_if(booms.begin(), booms.end(),
                                     [&](const BoomPlacement& b) { return b.name == name; });
  if (it == booms.end())
    throw GeometryError(file.source + ": no boom '" + std::string(name) +
                        "' (booms: " + boom_names(file) + ")");
  return *it;
}

Geometry boom_geometry(const Geometry& file, std::string_view name) {
  const BoomPlacement& place = boom_placement(file, name);
  Geometry g = place.mirror ? mirrored(file) : file;
  if (place.swing_pivot_m) g.swing_pivot_m = *place.swing_pivot_m;
  g.booms.clear();
  return g;
}

std::string boom_names(const Geometry& file) {
  std::string out;
  for (const auto& b : file.booms) out += (out.empty() ? "" : ", ") + b.name;
  return out.empty() ? "none" : out;
}

}  // namespace bolter::kinematics
