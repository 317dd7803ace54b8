#pragma once
// One-dimensional motion profiles with piecewise-constant jerk ("double S" / seven-segment
// profiles), the building block of every planned motion:
//
//   rest_to_rest : the minimum-time profile from rest at 0 to rest at `distance` with
//                  |v| <= V, |a| <= A, |j| <= J (jerk +J, 0, -J, cruise, -J, 0, +J), optionally
//                  slowed down by uniform time scaling to a longer duration;
//   stop_from    : the shortest jerk-limited deceleration from a moving state (v >= 0) to rest
//                  with |a| <= A_stop, |j| <= J (at most three segments);
//   dwell        : standing still for a given time.
//
// Position is C^2 (position, velocity and acceleration continuous; jerk bounded), so the
// setpoints never kick the loop's hydraulic resonance with steps in acceleration.
//
// Evaluation (`at`) is a closed-form cubic in the time since the start of the segment: no
// allocation, no integration error that grows with time, and the same value for the same t on
// every call (deterministic replays).
#include <array>
#include <cstddef>

namespace bolter::planner {

struct ProfileState {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

struct ProfileLimits {
  double velocity = 0.0;      // V > 0
  double acceleration = 0.0;  // A > 0
  double jerk = 0.0;          // J > 0
};

class JerkProfile {
 public:
  static constexpr std::size_t kMaxSegments = 7;

  JerkProfile() = default;  // zero duration at rest at 0

  // Minimum-time rest-to-rest over `distance` >= 0 within `limits`; if `min_duration_s` is
  // longer than that minimum, the profile is stretched to it by uniform time scaling
  // (t -> t / r: velocity / r, acceleration / r^2, jerk / r^3, all still within the limits).
  static JerkProfile rest_to_rest(double distance, const ProfileLimits& limits,
                                  double min_duration_s = 0.0);
  // Minimum duration of rest_to_rest(distance, limits) without evaluating the profile.
  static double minimum_duration(double distance, const ProfileLimits& limits);

  // From `start` (velocity >= 0, acceleration with start.acceleration^2 <= 2 J velocity when
  // negative, which every rest_to_rest state satisfies) to rest with |a| <= max(decel, |a0|)
  // and |j| <= jerk.
  static JerkProfile stop_from(const ProfileState& start, double deceleration, double jerk);

  // At rest at `position` for `duration_s`.
  static JerkProfile dwell(double position, double duration_s);

  double duration() const { return duration_; }
  // State at time t from the start; t <= 0 gives the start, t >= duration() the final state.
  ProfileState at(double t) const;
  const ProfileState& start() const { return start_; }
  const ProfileState& final_state() const { return end_; }
  // Largest |v|, |a| and |j| over the profile (segment boundaries hold the extremes of a and
  // j; v peaks where a = 0, found per segment).
  double peak_velocity() const;
  double peak_acceleration() const;
  double peak_jerk() const;

 private:
  struct Segment {
    double t0 = 0.0;  // start time
    double duration = 0.0;
    double jerk = 0.0;
    ProfileState s0;  // state at t0
  };
  static ProfileState advance(const ProfileState& s, double jerk, double dt);
  // Appends a segment (skipping empty ones) and returns the state at its end.
  void push(double duration, double jerk);

  std::array<Segment, kMaxSegments> segments_{};
  std::size_t count_ = 0;
  ProfileState start_{};
  ProfileState end_{};
  double duration_ = 0.0;
};

}  // namespace bolter::planner
