#pragma once
// How close two booms come: each boom as the line segments of its links in the machine frame,
// and the least distance between two such sets. The distance is between the links' axes; a
// clearance compared with it covers the links' half-widths and a margin. No DDS.
//
// A machine's booms are copies of its geometry file's boom, each placed as the file's `booms:`
// says (geometry.hpp's boom_geometry()); the shipped machine's left boom is the right one's
// mirror image in its vertical centre plane (y = 0): mirrored().
#include <Eigen/Core>
#include <array>
#include <string_view>

#include "bolter/kinematics/boom.hpp"

namespace bolter::kinematics {

struct Segment {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
};

// The links of a boom at rod extensions s: the swing bracket (swing pivot to lift pivot), the
// boom with its telescope (lift pivot to boom tip) and the feed (boom tip to the bit).
enum LinkIndex : int { kBracket = 0, kBoomLink = 1, kFeedLink = 2 };
inline constexpr int kLinkCount = 3;
using Links = std::array<Segment, kLinkCount>;
std::string_view link_name(int index);
Links links(const Boom& boom, const Extensions& s);

// The least distance between two segments (either may have zero length), m.
double segment_distance(const Segment& p, const Segment& q);

struct Separation {
  double distance_m = 0.0;
  int link_a = 0;  // LinkIndex of the first boom's closest link
  int link_b = 0;  // and of the second's
};
Separation separation(const Links& a, const Links& b);

// The geometry reflected in the plane y = 0: every offset's y negated, and the joints that turn
// about axes in that plane's normal direction (boom_swing about z, drill_swing about the boom
// axis) turning the other way. forward(mirrored) is forward(geometry) reflected.
Geometry mirrored(const Geometry& g);

}  // namespace bolter::kinematics
