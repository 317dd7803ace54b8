#include "bolter/planner/profile.hpp"

#include <algorithm>
#include <cmath>

namespace bolter::planner {

namespace {

// Jerk-phase and acceleration-phase times of a rest-to-peak-velocity ramp to `vp`: with
// |a| reaching A the ramp is jerk +J for Tj = A/J, constant A, jerk -J for Tj (Ta = vp/A + Tj);
// otherwise the acceleration peaks at J Tj < A with Tj = sqrt(vp / J) and Ta = 2 Tj.
struct Ramp {
  double tj = 0.0;
  double ta = 0.0;
};

Ramp ramp_to(double vp, const ProfileLimits& l) {
  const double a = l.acceleration;
  const double j = l.jerk;
  if (vp * j >= a * a) return {a / j, vp / a + a / j};
  const double tj = std::sqrt(vp / j);
  return {tj, 2.0 * tj};
}

// Peak velocity of the minimum-time rest-to-rest profile over `distance`. The distance covered
// by accelerating to vp and braking back (no cruise) is d(vp) = vp Ta(vp), increasing in vp:
//   vp = V                                 if d(V) <= distance (cruise at V);
//   vp^2/A + vp A/J = distance             if A is reached (distance >= d(A^2/J) = 2 A^3/J^2);
//   2 vp^(3/2) / sqrt(J) = distance        otherwise (triangular acceleration).
double peak_velocity_for(double distance, const ProfileLimits& l) {
  const double v = l.velocity;
  const double a = l.acceleration;
  const double j = l.jerk;
  if (v * ramp_to(v, l).ta <= distance) return v;
  if (distance >= 2.0 * a * a * a / (j * j)) {
    return 0.5 * a * (-a / j + std::sqrt(a * a / (j * j) + 4.0 * distance / a));
  }
  return std::cbrt(j * 0.25 * distance * distance);
}

}  // namespace

ProfileState JerkProfile::advance(const ProfileState& s, double jerk, double dt) {
  ProfileState out;
  out.position = s.position + dt * (s.velocity + dt * (0.5 * s.acceleration + dt * jerk / 6.0));
  out.velocity = s.velocity + dt * (s.acceleration + 0.5 * dt * jerk);
  out.acceleration = s.acceleration + dt * jerk;
  return out;
}

void JerkProfile::push(double duration, double jerk) {
  if (!(duration > 0.0) || count_ == kMaxSegments) return;
  Segment& s = segments_[count_++];
  s.t0 = duration_;
  s.duration = duration;
  s.jerk = jerk;
  s.s0 = end_;
  end_ = advance(end_, jerk, duration);
  duration_ += duration;
}

double JerkProfile::minimum_duration(double distance, const ProfileLimits& limits) {
  if (!(distance > 0.0)) return 0.0;
  const double vp = peak_velocity_for(distance, limits);
  const Ramp r = ramp_to(vp, limits);
  const double cruise = std::max(0.0, distance / vp - r.ta);
  return 2.0 * r.ta + cruise;
}

JerkProfile JerkProfile::rest_to_rest(double distance, const ProfileLimits& limits,
                                      double min_duration_s) {
  if (!(distance > 0.0)) return dwell(0.0, min_duration_s);
  const double vp = peak_velocity_for(distance, limits);
  const Ramp r = ramp_to(vp, limits);
  const double cruise = std::max(0.0, distance / vp - r.ta);
  const double t_opt = 2.0 * r.ta + cruise;
  const double scale = min_duration_s > t_opt ? min_duration_s / t_opt : 1.0;
  const double j = limits.jerk / (scale * scale * scale);
  const double tj = r.tj * scale;
  const double ta_flat = std::max(0.0, r.ta - 2.0 * r.tj) * scale;

  JerkProfile p;
  p.push(tj, j);
  p.push(ta_flat, 0.0);
  p.push(tj, -j);
  p.push(cruise * scale, 0.0);
  p.push(tj, -j);
  p.push(ta_flat, 0.0);
  p.push(tj, j);
  // The closed form ends at rest at `distance` up to rounding: make it exact.
  p.end_ = ProfileState{distance, 0.0, 0.0};
  return p;
}

JerkProfile JerkProfile::stop_from(const ProfileState& start, double deceleration, double jerk) {
  JerkProfile p;
  p.start_ = start;
  p.end_ = start;
  const double v0 = std::max(0.0, start.velocity);
  const double a0 = start.acceleration;
  p.start_.velocity = v0;
  p.end_.velocity = v0;
  if (v0 == 0.0 && a0 == 0.0) return p;
  // Never brake softer than the motion already does.
  const double ad = std::max(deceleration, -a0);
  // Jerk -J from a0 down to a_min <= 0, hold a_min for t2, jerk +J back to 0. The velocity
  // change (a0^2 - a_min^2)/(2J) + a_min t2 - a_min^2/(2J) must equal -v0:
  //   with a_min = -Ad:  t2 = (v0 + (a0^2 - 2 Ad^2)/(2J)) / Ad   (if >= 0),
  //   else t2 = 0:       a_min = -sqrt(J v0 + a0^2/2).
  double a_min = -ad;
  double t2 = (v0 + (a0 * a0 - 2.0 * ad * ad) / (2.0 * jerk)) / ad;
  if (t2 < 0.0) {
    t2 = 0.0;
    a_min = -std::sqrt(jerk * v0 + 0.5 * a0 * a0);
  }
  a_min = std::min(a_min, a0);  // (only when a0 already brakes harder: then ramp straight up)
  p.push((a0 - a_min) / jerk, -jerk);
  p.push(t2, 0.0);
  p.push(-a_min / jerk, jerk);
  p.end_.velocity = 0.0;
  p.end_.acceleration = 0.0;
  return p;
}

JerkProfile JerkProfile::dwell(double position, double duration_s) {
  JerkProfile p;
  p.start_ = ProfileState{position, 0.0, 0.0};
  p.end_ = p.start_;
  p.push(std::max(0.0, duration_s), 0.0);
  return p;
}

ProfileState JerkProfile::at(double t) const {
  if (!(t > 0.0)) return start_;
  if (t >= duration_) return end_;
  std::size_t i = count_ - 1;
  while (i > 0 && segments_[i].t0 > t) --i;
  const Segment& s = segments_[i];
  return advance(s.s0, s.jerk, t - s.t0);
}

double JerkProfile::peak_velocity() const {
  double peak = std::max(std::abs(start_.velocity), std::abs(end_.velocity));
  for (std::size_t i = 0; i < count_; ++i) {
    const Segment& s = segments_[i];
    peak = std::max(peak, std::abs(s.s0.velocity));
    if (s.jerk != 0.0) {
      const double tau = -s.s0.acceleration / s.jerk;  // where a = 0
      if (tau > 0.0 && tau < s.duration) {
        peak = std::max(peak, std::abs(advance(s.s0, s.jerk, tau).velocity));
      }
    }
  }
  return peak;
}

double JerkProfile::peak_acceleration() const {
  double peak = std::max(std::abs(start_.acceleration), std::abs(end_.acceleration));
  for (std::size_t i = 0; i < count_; ++i) {
    const Segment& s = segments_[i];
    peak = std::max({peak, std::abs(s.s0.acceleration),
                     std::abs(advance(s.s0, s.jerk, s.duration).acceleration)});
  }
  return peak;
}

double JerkProfile::peak_jerk() const {
  double peak = 0.0;
  for (std::size_t i = 0; i < count_; ++i) peak = std::max(peak, std::abs(segments_[i].jerk));
  return peak;
}

}  // namespace bolter::planner
