#pragma once
// Bolting plans (no DDS): a file of holes in roadway coordinates -> holes in the machine frame,
// each checked through the inverse kinematics before anything moves (format and frames:
// common/bolting/README.md, example: deploy/plans/roof-3x3.yaml).
//
// Roadway frame R: origin on the floor on the roadway's centreline at the plan's station 0;
// x_R along the roadway towards the face, y_R across (left positive), z_R up. The roof is the
// plane z_R = roadway.height_m, the ribs y_R = +-width_m / 2.
// Machine frame M (common/kinematics): x forward, y left, z up, origin on the floor. The plan's
// `machine` gives M's origin in R (along_m, across_m; both frames on the floor) and its heading
// psi (M's x axis turned left of x_R by psi):
//   p_M = Rz(-psi) (p_R - o),   o = (along_m, across_m, 0);   directions d_M = Rz(-psi) d_R.
//
// A hole: its collar c on the roof and its axis d (unit, into the rock; up for a hole square
// to the roof, leaning towards a rib or the face by 90 deg - angle_to_roof_deg). Drilling it:
// the bit to the standoff point c - standoff_m d with the feed along d (feed retracted), the
// operator's confirmation, then the feed `standoff_m + depth_m` in (approach) and out (retract).
#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bolter/kinematics/boom.hpp"

namespace bolter::bolting {

// A plan that cannot be used: "FILE:LINE: what" (the line of the key or hole at fault).
class PlanError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Hole {
  int number = 0;     // 1.. in drilling order
  int line = 0;       // the file line it comes from (its pattern key, or its own entry)
  std::string label;  // "row 2 hole 3", "hole 10" (holes: list)
  Eigen::Vector3d collar_roadway{0, 0, 0};
  Eigen::Vector3d direction_roadway{0, 0, 1};
  Eigen::Vector3d collar_m{0, 0, 0};     // machine frame
  Eigen::Vector3d direction_m{0, 0, 1};  // machine frame, unit
  Eigen::Vector3d standoff_m{0, 0, 0};   // the bit's positioning point, machine frame
  bool rib_hole = false;
};

struct Plan {
  std::string source;  // the file
  std::string boom;    // "right" or "left": the geometry file's boom of that name (kinematics::
                       // boom_geometry: the shipped machine's left boom is the right's mirror)
  double width_m = 0.0;
  double height_m = 0.0;
  double along_m = 0.0, across_m = 0.0, heading_deg = 0.0;  // machine in roadway
  double standoff_m = 0.0;                                  // collar standoff along the hole axis
  double depth_m = 0.0;                                     // drilled depth beyond the collar
  std::vector<Hole> holes;
  double feed_travel_m() const { return standoff_m + depth_m; }
};

// Reads and validates the file (strictly: unknown keys, non-numbers, NaN/inf, out-of-range
// values, collars outside the roadway are refused). No kinematics: see check().
Plan parse_plan(std::string_view yaml_text, const std::string& source);
Plan load_plan(const std::string& path);

// Every hole through the IK (seeded with the previous hole's solution, the first with
// `seed`): its standoff point with the feed retracted, and the feed's travel within its limits.
// Throws PlanError naming the hole's line and the IK's reason for the first that cannot be
// drilled. Returns the rods of each standoff.
std::vector<kinematics::Extensions> check(const Plan& plan, const kinematics::Boom& boom,
                                          const std::optional<kinematics::Extensions>& seed = {});

}  // namespace bolter::bolting
