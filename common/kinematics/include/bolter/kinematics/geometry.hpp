#pragma once
// The boom's geometry: the kinematic chain's link lengths and offsets, each joint's mechanism and
// the tool frame at the drill bit, read from a geometry file (deploy/params/boom-geometry.yaml;
// the format is in common/kinematics/README.md).
//
// The chain (machine frame: x forward, y left, z up):
//   swing pivot  --Rz(boom_swing)-->  lift_pivot_m (swing frame)  --Ry(-boom_lift)-->
//   boom axis x, length boom_length_m + boom_extend  --Ry(drill_tilt) Rx(drill_swing)-->
//   feed frame at the boom tip: bit at bit_offset_m + drill_feed along the feed axis z.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bolter/kinematics/cylinder_triangle.hpp"

namespace bolter::kinematics {

inline constexpr int kJointCount = 6;

// Indices into every six-joint array: the order (and names) of deploy/params/joints.yaml's
// ids 1..6.
enum JointIndex : int {
  kBoomLift = 0,    // revolute about the swung horizontal axis, cylinder-driven
  kBoomSwing = 1,   // revolute about the vertical axis, cylinder-driven
  kBoomExtend = 2,  // prismatic telescope: rod extension = boom extension
  kDrillTilt = 3,   // feed dump/tilt: revolute about the boom tip's transverse axis, cylinder
  kDrillSwing = 4,  // feed swing: revolute about the tilted boom axis, cylinder
  kDrillFeed = 5,   // prismatic feed: the bit moves along the feed direction
};

// joints.yaml's names, by index.
std::string_view joint_name(int index);
bool is_revolute(int index);

// One of the machine's booms (the file's `booms:`): a copy of the file's boom, by the name the
// deployment's arm runs under (and a bolting plan's `boom` names). `mirror`: the copy is the
// file's boom reflected in the machine's centre plane y = 0 (kinematics::mirrored);
// `swing_pivot_m`: where this boom's swing pivot is (machine frame), if not where the (mirrored)
// file's boom has it: a machine whose booms are mounted staggered or off-centre.
struct BoomPlacement {
  std::string name;
  bool mirror = false;
  std::optional<Eigen::Vector3d> swing_pivot_m;
};

struct Geometry {
  std::string source;                      // file name, for messages
  Eigen::Vector3d swing_pivot_m{0, 0, 0};  // machine frame
  Eigen::Vector3d lift_pivot_m{0, 0, 0};   // swing frame, from the swing pivot
  double boom_length_m = 0.0;             // lift pivot to boom tip along the boom at zero extension
  Eigen::Vector3d bit_offset_m{0, 0, 0};  // feed frame, boom tip to bit at zero feed extension
  double positioning_feed_extension_m = 0.0;  // the feed's extension while positioning (IK)
  // Revolute joints (kBoomLift, kBoomSwing, kDrillTilt, kDrillSwing) use their triangle; the
  // prismatic joints use only triangle.stroke_m.
  std::array<CylinderTriangle, kJointCount> joints{};
  // The machine's booms, in the file's order; without `booms:` in the file, the right boom (this
  // one) and the left (its mirror image). A geometry placed by boom_geometry() has none.
  std::vector<BoomPlacement> booms;
};

// A geometry file that cannot be used; the message names the file and the key.
class GeometryError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

Geometry load_geometry(const std::string& path);
Geometry parse_geometry(std::string_view yaml_text, const std::string& source);

// The machine's boom `name` among `file.booms`; an empty name is the first boom (a one-boom
// deployment's arm has no name). Throws GeometryError naming the booms the file has when it
// has no boom of that name.
const BoomPlacement& boom_placement(const Geometry& file, std::string_view name);
// The geometry of that boom: the file's boom placed as its entry says (clearance.hpp's
// mirrored(), then its own swing pivot).
Geometry boom_geometry(const Geometry& file, std::string_view name);
// The names of `file.booms`, "right, left": for messages.
std::string boom_names(const Geometry& file);

}  // namespace bolter::kinematics
