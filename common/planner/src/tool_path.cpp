#include "bolter/planner/tool_path.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace bolter::planner {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// d1 this close to -d0 (rad): the shortest rotation between them is not unique.
constexpr double kOppositeTolerance = 1e-6;

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

bool ToolPath::plan(const kinematics::Boom& boom, const Rods& q0, const Eigen::Vector3d& p1,
                    const Eigen::Vector3d& d1_in, double feed_extension,
                    const std::array<PathJointLimits, kinematics::kJointCount>& limits) {
  valid_ = false;
  grid_.clear();
  reason_.clear();
  const kinematics::ToolPose start = boom.forward(q0);
  const Eigen::Vector3d p0 = start.position_m;
  const Eigen::Vector3d d0 = start.direction.normalized();
  const Eigen::Vector3d d1 = d1_in.normalized();
  length_ = (p1 - p0).norm();
  turn_ = std::atan2(d0.cross(d1).norm(), d0.dot(d1));
  if (turn_ > std::numbers::pi - kOppositeTolerance) {
    reason_ = "the feed would turn by 180 deg (no unique rotation)";
    return false;
  }
  Eigen::Vector3d axis = d0.cross(d1);
  if (axis.norm() > 0.0) axis.normalize();

  kinematics::IkOptions opt;
  opt.redundancy = kinematics::Redundancy::kFixedFeed;
  opt.feed_extension_m = feed_extension;
  Rods seed = q0;
  seed[kinematics::kDrillFeed] = feed_extension;
  for (int i = 0; i <= kGridPoints; ++i) {
    const double u = static_cast<double>(i) / kGridPoints;
    const Eigen::Vector3d p = p0 + u * (p1 - p0);
    const Eigen::Vector3d d =
        turn_ > 0.0 ? Eigen::Vector3d(Eigen::AngleAxisd(u * turn_, axis) * d0) : d0;
    opt.seed = seed;
    const kinematics::IkResult r = boom.inverse(p, d, opt);
    if (r.status != kinematics::IkStatus::kOk) {
      reason_ = fmt::format("the line leaves the workspace at {:.0f}% ({:.3f} {:.3f} {:.3f} m): {}",
                            100.0 * u, p.x(), p.y(), p.z(), r.reason);
      return false;
    }
    // One branch: a jump between neighbouring grid points means the seeded solve switched.
    if (i > 0) {
      for (int j = 0; j < kinematics::kJointCount; ++j) {
        const auto k = static_cast<std::size_t>(j);
        if (std::abs(r.extensions[k] - seed[k]) > 0.05) {
          reason_ = fmt::format(
              "the line's IK solution jumps at {:.0f}% (joint {} by {:.3f} m in one grid step)",
              100.0 * u, j + 1, r.extensions[k] - seed[k]);
          return false;
        }
      }
    }
    grid_.push_back(r.extensions);
    seed = r.extensions;
  }

  // Derivatives by u: central differences inside, one-sided at the ends.
  const double h = 1.0 / kGridPoints;
  d1_.assign(grid_.size(), Rods{});
  d2_.assign(grid_.size(), Rods{});
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == grid_.size() ? i : i + 1;
    const std::size_t c = std::clamp<std::size_t>(i, 1, grid_.size() - 2);
    for (std::size_t j = 0; j < 6; ++j) {
      d1_[i][j] = (grid_[b][j] - grid_[a][j]) / (static_cast<double>(b - a) * h);
      d2_[i][j] = (grid_[c + 1][j] - 2.0 * grid_[c][j] + grid_[c - 1][j]) / (h * h);
    }
  }
  u_limits_ = {kInf, kInf, kInf};
  pacing_joint_ = 0;
  for (std::size_t j = 0; j < 6; ++j) {
    double g1 = 0.0, g2 = 0.0;
    for (std::size_t i = 0; i < grid_.size(); ++i) {
      g1 = std::max(g1, std::abs(d1_[i][j]));
      g2 = std::max(g2, std::abs(d2_[i][j]));
    }
    if (g1 == 0.0 && g2 == 0.0) continue;
    const PathJointLimits& l = limits[j];
    double v = g1 > 0.0 ? l.velocity / g1 : kInf;
    if (g2 > 0.0) v = std::min(v, std::sqrt(l.acceleration / (2.0 * g2)));
    if (v < u_limits_.velocity) {
      u_limits_.velocity = v;
      pacing_joint_ = static_cast<int>(j) + 1;
    }
    if (g1 > 0.0) {
      u_limits_.acceleration = std::min(u_limits_.acceleration, l.acceleration / (2.0 * g1));
      u_limits_.jerk = std::min(u_limits_.jerk, l.jerk / g1);
    }
  }
  if (pacing_joint_ == 0) {
    reason_ = "nothing moves";
    return false;
  }
  if (!std::isfinite(u_limits_.acceleration)) u_limits_.acceleration = u_limits_.velocity * 10.0;
  if (!std::isfinite(u_limits_.jerk)) u_limits_.jerk = u_limits_.acceleration * 10.0;
  reason_ = fmt::format("straight line: {:.3f} m, feed turned {:.2f} deg", length_, deg(turn_));
  valid_ = true;
  return true;
}

namespace {

// Index and fraction of u on the grid.
std::pair<std::size_t, double> locate(double u, std::size_t points) {
  const double x = std::clamp(u, 0.0, 1.0) * static_cast<double>(points - 1);
  const auto i = std::min(static_cast<std::size_t>(x), points - 2);
  return {i, x - static_cast<double>(i)};
}

Rods lerp(const std::vector<Rods>& g, double u) {
  const auto [i, f] = locate(u, g.size());
  Rods out{};
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = g[i][j] + f * (g[i + 1][j] - g[i][j]);
  return out;
}

}  // namespace

Rods ToolPath::at(double u) const { return lerp(grid_, u); }

Rods ToolPath::d_du(double u) const { return lerp(d1_, u); }

Rods ToolPath::d2_du2(double u) const { return lerp(d2_, u); }

}  // namespace bolter::planner
