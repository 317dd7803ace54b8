// The planned path ahead: what step() will output at a later tick if nothing new arrives,
// evaluated without stepping (for checks that look along a boom's future motion, such as the
// clearance between two booms).
#include <algorithm>

#include "bolter/planner/planner.hpp"

namespace bolter::planner {

namespace {
double seconds_after(std::uint64_t tick, std::uint64_t start, double ts) {
  return tick <= start ? 0.0 : static_cast<double>(tick - start) * ts;
}
}  // namespace

JointArray Planner::path_through(const Motion& first, const Motion& then,
                                 std::uint64_t tick) const {
  if (first.kind != Motion::Kind::kNone && tick < end_tick(first))
    return positions_of(first, first.profile.at(seconds_after(tick, first.start_tick, ts_)));
  if (then.kind == Motion::Kind::kNone) return first.end;
  return positions_of(then, then.profile.at(seconds_after(tick, then.start_tick, ts_)));
}

JointArray Planner::planned_at(std::uint64_t tick) const {
  if (motion_.kind == Motion::Kind::kNone) return hold_;
  if (motion_.kind != Motion::Kind::kStop || next_.kind == Motion::Kind::kNone)
    return path_through(Motion{}, motion_, tick);
  // settle(): the stop's end starts the motion it hands over to, from the stop's rest.
  Motion next = next_;
  next.start_tick = end_tick(motion_);
  next.origin = motion_.end;
  return path_through(motion_, next, tick);
}

std::uint64_t Planner::planned_end_tick() const {
  if (motion_.kind == Motion::Kind::kNone) return last_tick_;
  const std::uint64_t end = end_tick(motion_);
  if (motion_.kind != Motion::Kind::kStop || next_.kind == Motion::Kind::kNone) return end;
  Motion next = next_;
  next.start_tick = end;
  return end_tick(next);
}

}  // namespace bolter::planner
