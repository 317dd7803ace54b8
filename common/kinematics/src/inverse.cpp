// Numerical inverse kinematics: damped Gauss-Newton (Levenberg-Marquardt) on the pose error
// [p - p*, l (d - d*)] (five constraints: the bit position and the feed direction, a unit
// vector), in joint coordinates, with the joints kept inside a box by projection. The step solves
// (J^T J + lambda I) step = -J^T r, which equals -J^T (J J^T + lambda I)^-1 r: with the feed column
// removed it is the Newton step of five joints; with all six it is the least-norm step, which
// settles the redundancy (roll about the feed axis is free, six joints for five constraints) by
// moving as little as possible from the seed.
//
// Refusals: the solve within the position limits fails from every start -> the same solve within
// the cylinders' full strokes: it converges -> out of limits (naming the joint), it fails ->
// unreachable. A converged pose whose rod-space Jacobian loses rank -> singular (naming the joint
// whose motion is lost).
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "bolter/kinematics/boom.hpp"
#include "chain.hpp"

namespace bolter::kinematics {
namespace {

using detail::Coordinates;
using Mat5x6 = Eigen::Matrix<double, 5, kJointCount>;
using Mat6 = Eigen::Matrix<double, 6, kJointCount>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Box {
  Coordinates lo{}, hi{};
};

struct Problem {
  const Geometry* g;
  Eigen::Vector3d p_target, d_target, u, v;
  double scale;  // direction rows in metres: boom length
  std::array<bool, kJointCount> active{};
};

struct Solve {
  Coordinates q{};
  bool converged = false;
  double position_error = 0.0;
  double direction_error = 0.0;
  int iterations = 0;
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Residual [p - p*, scale (d - d*)] and its Jacobian by q (inactive columns zero). d - d*, not
// its two components across d*, so that the antipode (d = -d*) is no zero of the residual.
void evaluate(const Problem& pr, const Coordinates& q, detail::ChainPose& c, Vec6& r, Mat6* j) {
  detail::chain(*pr.g, q, c);
  r.head<3>() = c.position - pr.p_target;
  r.tail<3>() = pr.scale * (c.direction - pr.d_target);
  if (j == nullptr) return;
  *j = c.jacobian;
  j->bottomRows<3>() *= pr.scale;
  for (int k = 0; k < kJointCount; ++k) {
    if (!pr.active[static_cast<std::size_t>(k)]) j->col(k).setZero();
  }
}

Solve solve(const Problem& pr, Coordinates q, const Box& box, const IkOptions& o) {
  Solve s;
  detail::ChainPose c;
  Vec6 r;
  Mat6 j;
  for (std::size_t k = 0; k < kJointCount; ++k) q[k] = std::clamp(q[k], box.lo[k], box.hi[k]);
  evaluate(pr, q, c, r, &j);
  double cost = r.squaredNorm();
  double lambda = 1e-8;
  int slow = 0;
  for (s.iterations = 0; s.iterations < o.max_iterations; ++s.iterations) {
    s.position_error = r.head<3>().norm();
    s.direction_error = angle_between(c.direction, pr.d_target);
    if (s.position_error <= o.position_tolerance_m &&
        s.direction_error <= o.direction_tolerance_rad) {
      s.converged = true;
      break;
    }
    // A joint at a bound that the step would push out of the box stops taking part.
    Mat6 jf = j;
    Eigen::Matrix<double, kJointCount, 1> step;
    for (int pass = 0; pass < 2; ++pass) {
      const Mat6 a = jf.transpose() * jf + lambda * Mat6::Identity();
      step = -a.ldlt().solve(jf.transpose() * r);
      bool frozen = false;
      for (int k = 0; k < kJointCount; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if ((q[ku] <= box.lo[ku] && step(k) < 0.0) || (q[ku] >= box.hi[ku] && step(k) > 0.0)) {
          if (jf.col(k).squaredNorm() > 0.0) frozen = true;
          jf.col(k).setZero();
        }
      }
      if (!frozen) break;
    }
    Coordinates trial = q;
    for (std::size_t k = 0; k < kJointCount; ++k) {
      trial[k] = std::clamp(q[k] + step(static_cast<Eigen::Index>(k)), box.lo[k], box.hi[k]);
    }
    Vec6 r_trial;
    evaluate(pr, trial, c, r_trial, nullptr);
    const double cost_trial = r_trial.squaredNorm();
    if (cost_trial < cost) {
      // Five steps in a row that gain less than 1e-6 of the cost: settled away from the target.
      slow = cost_trial > cost * (1.0 - 1e-6) ? slow + 1 : 0;
      q = trial;
      evaluate(pr, q, c, r, &j);
      cost = cost_trial;
      if (slow >= 5) break;
      lambda = std::max(lambda * 0.1, 1e-10);
    } else {
      evaluate(pr, q, c, r, nullptr);  // restore c for the error report
      lambda *= 10.0;
      if (lambda > 1e4) break;  // no descent left: a local minimum of the distance
    }
  }
  s.q = q;
  s.position_error = r.head<3>().norm();
  s.direction_error = angle_between(c.direction, pr.d_target);
  return s;
}

constexpr int kSpreadStarts = 8;

// The i-th element of the van der Corput sequence in `base`, in (0, 1).
double halton(int i, int base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

std::string num(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << std::fixed << v;
  return o.str();
}

}  // namespace

IkResult Boom::inverse(const Eigen::Vector3d& position_m, const Eigen::Vector3d& direction,
                       const IkOptions& o) const {
  if (!position_m.allFinite() || !direction.allFinite() || !(direction.norm() > 1e-12)) {
    throw std::invalid_argument(
        "inverse kinematics: the target needs a finite position and a "
        "finite, non-zero direction");
  }
  const Geometry& g = geometry_;
  Problem pr{&g, position_m, direction.normalized(), {}, {}, g.boom_length_m, {}};
  // u, v: an orthonormal pair across the target direction.
  const Eigen::Vector3d helper =
      std::abs(pr.d_target.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  pr.u = pr.d_target.cross(helper).normalized();
  pr.v = pr.d_target.cross(pr.u);
  pr.active.fill(true);

  IkResult out;
  Extensions seed = o.seed.value_or(middle());
  if (o.redundancy == Redundancy::kFixedFeed) {
    const double feed = o.feed_extension_m.value_or(g.positioning_feed_extension_m);
    const RodLimits& fl = limits_[kDrillFeed];
    if (!(feed >= fl.min_m && feed <= fl.max_m)) {
      out.status = IkStatus::kOutOfLimits;
      out.joint = kDrillFeed;
      out.reason = "out of limits: drill_feed's positioning extension " + num(feed) +
                   " m is outside its limits [" + num(fl.min_m) + ", " + num(fl.max_m) + "] m";
      return out;
    }
    seed[kDrillFeed] = feed;
    pr.active[kDrillFeed] = false;
  }

  // Beyond the chain's longest reach from the swing pivot (triangle inequality over its links at
  // full stroke): unreachable without a search.
  const double reach = g.lift_pivot_m.norm() + g.boom_length_m + g.joints[kBoomExtend].stroke_m +
                       g.bit_offset_m.norm() + g.joints[kDrillFeed].stroke_m;
  const double distance = (position_m - g.swing_pivot_m).norm();
  if (distance > reach) {
    out.status = IkStatus::kUnreachable;
    out.extensions = seed;
    out.position_error_m = distance - reach;
    out.reason = "unreachable: the point is " + num(distance) +
                 " m from the swing pivot; the boom reaches at most " + num(reach) + " m";
    return out;
  }

  // Boxes in joint coordinates: the limits, and the full strokes.
  Box limits_box, stroke_box;
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const CylinderTriangle& t = g.joints[k];
    const bool rev = is_revolute(static_cast<int>(k));
    auto coord = [&](double s) { return rev ? t.angle(s) : s; };
    const double a = coord(limits_[k].min_m), b = coord(limits_[k].max_m);
    limits_box.lo[k] = std::min(a, b);
    limits_box.hi[k] = std::max(a, b);
    const double c = coord(0.0), d = coord(t.stroke_m);
    stroke_box.lo[k] = std::min(c, d);
    stroke_box.hi[k] = std::max(c, d);
    seed[k] = std::clamp(seed[k], limits_[k].min_m, limits_[k].max_m);
  }
  const Coordinates q0 = joint_coordinates(seed);
  if (!pr.active[kDrillFeed]) {
    limits_box.lo[kDrillFeed] = limits_box.hi[kDrillFeed] = q0[kDrillFeed];
    stroke_box.lo[kDrillFeed] = stroke_box.hi[kDrillFeed] = q0[kDrillFeed];
  }

  // Starts: the seed (or the middle of the limits), then the middle, then fixed points spread
  // over the limits (a Halton sequence), until one converges. Every start is tried again within
  // the strokes before a target is called unreachable.
  const int seeded = o.seed ? 1 : 0;
  auto start = [&](int i) {  // i = 0: q0; 1: the middle (when seeded); then the spread points
    if (i == 0) return q0;
    Extensions e = middle();
    if (i > seeded) {
      const std::array<int, kJointCount> bases{2, 3, 5, 7, 11, 13};
      for (std::size_t k = 0; k < kJointCount; ++k) {
        e[k] =
            limits_[k].min_m + halton(i - seeded, bases[k]) * (limits_[k].max_m - limits_[k].min_m);
      }
    }
    Coordinates q = joint_coordinates(e);
    if (!pr.active[kDrillFeed]) q[kDrillFeed] = q0[kDrillFeed];
    return q;
  };
  const int start_count = 1 + seeded + kSpreadStarts;
  int iterations = 0;
  auto better = [&](const Solve& x, const Solve& y) {
    if (x.converged != y.converged) return x.converged;
    return x.position_error + pr.scale * x.direction_error <
           y.position_error + pr.scale * y.direction_error;
  };
  auto search = [&](const Box& box, const Coordinates* first) {
    Solve best;
    for (int i = first ? -1 : 0; i < start_count; ++i) {
      const Solve x = solve(pr, i < 0 ? *first : start(i), box, o);
      iterations += x.iterations;
      if (i == (first ? -1 : 0) || better(x, best)) best = x;
      if (best.converged) break;
    }
    return best;
  };
  Solve s = search(limits_box, nullptr);
  const bool within_limits = s.converged;
  if (!s.converged) {
    const Coordinates last = s.q;
    const Solve wide = search(stroke_box, &last);
    if (wide.converged || better(wide, s)) s = wide;
  }

  auto to_rods = [&](const Coordinates& q) {
    Extensions e{};
    for (std::size_t k = 0; k < kJointCount; ++k) {
      e[k] = is_revolute(static_cast<int>(k)) ? g.joints[k].extension(q[k]) : q[k];
    }
    return e;
  };
  out.extensions = to_rods(s.q);
  out.position_error_m = s.position_error;
  out.direction_error_rad = s.direction_error;
  out.iterations = iterations;

  if (!s.converged) {
    out.status = IkStatus::kUnreachable;
    out.reason =
        "unreachable: no configuration within the cylinders' strokes reaches the target; "
        "the closest found is " +
        num(s.position_error) + " m from the point and " +
        num(s.direction_error * 180.0 / std::numbers::pi, 2) + " deg off the direction";
    return out;
  }
  if (!within_limits) {
    // Converged within the strokes: which rods leave their limits (possibly none: the first
    // solve only missed the solution)?
    double worst = 0.0;
    for (int k = 0; k < kJointCount; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const double e = out.extensions[ku];
      const double excess = std::max(limits_[ku].min_m - e, e - limits_[ku].max_m);
      if (excess > worst + 1e-12) {
        worst = excess;
        out.joint = k;
      }
    }
    if (out.joint >= 0) {
      const auto ju = static_cast<std::size_t>(out.joint);
      out.status = IkStatus::kOutOfLimits;
      out.reason = "out of limits: " + std::string(joint_name(out.joint)) + " would need " +
                   num(out.extensions[ju]) + " m, its limits are [" + num(limits_[ju].min_m) +
                   ", " + num(limits_[ju].max_m) + "] m";
      return out;
    }
  }
  for (std::size_t k = 0; k < kJointCount; ++k) {
    out.extensions[k] = std::clamp(out.extensions[k], limits_[k].min_m, limits_[k].max_m);
  }

  // Singularity: the rank of the five constraints by the active rods.
  const ForwardResult f = forward_with_jacobian(out.extensions);
  Mat5x6 jr;
  jr.topRows<3>() = f.jacobian.topRows<3>();
  jr.row(3) = pr.scale * pr.u.transpose() * f.jacobian.bottomRows<3>();
  jr.row(4) = pr.scale * pr.v.transpose() * f.jacobian.bottomRows<3>();
  for (int k = 0; k < kJointCount; ++k) {
    if (!pr.active[static_cast<std::size_t>(k)]) jr.col(k).setZero();
  }
  const Eigen::JacobiSVD<Mat5x6> svd(jr, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  const double ratio = sv(4) / sv(0);
  if (!(ratio >= o.singular_ratio)) {
    Eigen::Index k = 0;
    svd.matrixV().col(4).cwiseAbs().maxCoeff(&k);
    out.status = IkStatus::kSingular;
    out.joint = static_cast<int>(k);
    out.reason =
        "singular: at this pose the joints lose a direction of motion (sigma_min / "
        "sigma_max = " +
        num(ratio, 6) + "); " + std::string(joint_name(out.joint)) +
        "'s motion is the one mostly lost";
    return out;
  }
  out.status = IkStatus::kOk;
  return out;
}

}  // namespace bolter::kinematics
