#pragma once
// Forward and inverse kinematics of the boom in rod extensions (the joints' positions everywhere
// else in the system). No DDS.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "bolter/config/params.hpp"
#include "bolter/kinematics/geometry.hpp"

namespace bolter::kinematics {

using Extensions = std::array<double, kJointCount>;  // rod extensions, m, joints.yaml order

struct RodLimits {
  double min_m = 0.0;
  double max_m = 0.0;
};
using Limits = std::array<RodLimits, kJointCount>;

// The drill bit's position and the feed direction (unit), machine frame.
struct ToolPose {
  Eigen::Vector3d position_m;
  Eigen::Vector3d direction;
};

struct ForwardResult {
  ToolPose pose;
  // Rows 0-2: d(position)/d(extension), rows 3-5: d(direction)/d(extension); one column per rod.
  Eigen::Matrix<double, 6, kJointCount> jacobian;
};

enum class IkStatus { kOk, kUnreachable, kOutOfLimits, kSingular };
std::string_view to_string(IkStatus s);

enum class Redundancy {
  kFixedFeed,     // drill_feed held at feed_extension_m (default: the geometry's positioning
                  // extension); the other five joints solve the five constraints
  kLeastNormStep  // all six joints; each step is the least-norm step from the current point,
                  // so the solution stays near the seed
};

struct IkOptions {
  Redundancy redundancy = Redundancy::kFixedFeed;
  std::optional<double> feed_extension_m;  // kFixedFeed; nullopt: the geometry's value
  std::optional<Extensions> seed;          // nullopt: the middle of the limits
  double position_tolerance_m = 1e-9;
  double direction_tolerance_rad = 1e-9;
  int max_iterations = 60;
  // A solution whose Jacobian has sigma_min / sigma_max below this is refused as singular
  // (direction rows scaled by the boom length so that they compare with the position rows).
  double singular_ratio = 1e-3;
};

struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  Extensions extensions{};        // kOk: the solution; kOutOfLimits: what the target would need
  std::string reason;             // empty for kOk
  int joint = -1;                 // the joint the refusal is about (out of limits, singular), or -1
  double position_error_m = 0.0;  // of the returned extensions
  double direction_error_rad = 0.0;  // of the returned extensions
  int iterations = 0;
};

class Boom {
 public:
  // Throws std::invalid_argument when a limit is not inside its joint's stroke (min < max).
  Boom(Geometry geometry, const Limits& limits);

  const Geometry& geometry() const { return geometry_; }
  const Limits& limits() const { return limits_; }

  // Joint angles (revolute joints, rad) and lengths (prismatic, m) of rod extensions.
  std::array<double, kJointCount> joint_coordinates(const Extensions& s) const;
  // Extensions within the strokes.
  ToolPose forward(const Extensions& s) const;
  ForwardResult forward_with_jacobian(const Extensions& s) const;

  // A drilling point (bit position) and feed direction (any non-zero length) -> rod extensions
  // within the limits. Throws std::invalid_argument for a non-finite target or zero direction.
  IkResult inverse(const Eigen::Vector3d& position_m, const Eigen::Vector3d& direction,
                   const IkOptions& options = {}) const;

  Extensions middle() const;  // the middle of every joint's limits

 private:
  Geometry geometry_;
  Limits limits_;
};

// The limits of deploy/params/joints.yaml (position_min_m, position_max_m per joint): of a
// parameter file read already (`source` names it in errors), or of the file at a path.
Limits joint_limits(const config::Params& params, const std::string& source);
Limits load_joint_limits(const std::string& joints_yaml_path);

}  // namespace bolter::kinematics
