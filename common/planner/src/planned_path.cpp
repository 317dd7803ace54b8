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

JointArray Planner::planned_at(std::uint64_t tick) const {
  if (motion_.kind == Motion::Kind::kNone) return hold_;
  const std::uint64_t end = end_tick(motion_);
  if (tick < end)
    return positions_of(motion_, motion_.profile.at(seconds_after(tick, motion_.start_tick, ts_)));
  if (motion_.kind == Motion::Kind::kStop && next_.kind != Motion::Kind::kNone) {
    // settle(): the stop's end starts the motion it hands over to, from the stop's rest.
    Motion next = next_;
    next.start_tick = end;
    next.origin = motion_.end;
    return positions_of(next, next.profile.at(seconds_after(tick, end, ts_)));
  }
  return motion_.end;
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
