#include "bolter/planner/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bolter::planner {

namespace {
double farthest_end_move(const kinematics::Links& before, const kinematics::Links& after) {
  double d = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i)
    d = std::max({d, (after[i].a - before[i].a).norm(), (after[i].b - before[i].b).norm()});
  return d;
}
}  // namespace

Approach closest_approach(const BoomPath& a, const BoomPath& b, std::uint64_t from,
                          std::uint64_t to, std::uint64_t step) {
  step = std::max<std::uint64_t>(1, step);
  Approach best{std::numeric_limits<double>::infinity(), from, 0, 0};
  kinematics::Links prev_a{}, prev_b{};
  double move_a = 0.0, move_b = 0.0;  // the largest move between two samples so far
  std::vector<std::pair<std::uint64_t, kinematics::Separation>> samples;
  for (std::uint64_t k = from;; k = std::min(to, k + step)) {
    const kinematics::Links la = kinematics::links(*a.boom, a.at(k));
    const kinematics::Links lb = kinematics::links(*b.boom, b.at(k));
    if (!samples.empty()) {
      move_a = std::max(move_a, farthest_end_move(prev_a, la));
      move_b = std::max(move_b, farthest_end_move(prev_b, lb));
    }
    samples.emplace_back(k, kinematics::separation(la, lb));
    prev_a = la;
    prev_b = lb;
    if (k >= to) break;
  }
  // Half a step's move from either neighbouring sample, for each boom.
  const double margin = 0.5 * (move_a + move_b);
  for (const auto& [k, s] : samples)
    if (s.distance_m - margin < best.distance_m)
      best = {s.distance_m - margin, k, s.link_a, s.link_b};
  return best;
}

}  // namespace bolter::planner
