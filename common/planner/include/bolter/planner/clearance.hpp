#pragma once
// How close two booms come along their planned paths (common/kinematics/clearance.hpp: each
// boom as its links' segments). The paths are sampled every `step` ticks; between two samples
// a link's end moves at most as far as the farthest link end moved from one sample to the next
// (the motions are smooth at that scale), so that distance, for each boom, comes off the
// sampled separation: the figure is a lower bound of the separation between the samples too.
// No DDS.
#include <cstdint>
#include <functional>
#include <string>

#include "bolter/kinematics/clearance.hpp"
#include "bolter/planner/planner.hpp"

namespace bolter::planner {

struct BoomPath {
  const kinematics::Boom* boom = nullptr;
  std::function<JointArray(std::uint64_t)> at;  // rod extensions at a tick
};

struct Approach {
  double distance_m = 0.0;  // the lower bound of the separation over [from, to]
  std::uint64_t tick = 0;   // the sample it is least at
  int link_a = 0;           // kinematics::LinkIndex of each boom's closest link there
  int link_b = 0;
};

// Over the ticks [from, to], sampled every `step` (>= 1) ticks and at `to`.
Approach closest_approach(const BoomPath& a, const BoomPath& b, std::uint64_t from,
                          std::uint64_t to, std::uint64_t step);

}  // namespace bolter::planner
