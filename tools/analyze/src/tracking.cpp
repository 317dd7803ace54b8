#include "tracking.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "bolter/simulation/joint_loop.hpp"

namespace bolter::analyze {
namespace {

// ref - y at the last tick of a ramp from rest at 0; the peak |u| along the way.
std::pair<double, double> ramp_error(const TrackingRequest& r,
                                     const controller::FeedForwardParams& ff) {
  simulation::JointLoopConfig cfg;
  cfg.plant = r.plant;
  cfg.controller = r.controller;
  cfg.shaper = r.shaper;
  cfg.ts_s = r.controller.sample_time_s;
  cfg.feedforward = ff;
  simulation::JointLoop loop(cfg);
  const double ts = cfg.ts_s;
  const auto ticks = static_cast<std::uint64_t>(std::llround(r.duration_s / ts));
  loop.tick(0.0);
  loop.tick(0.0);  // the planner's hold fills the shaper's history
  double error = 0.0, peak = 0.0;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    // The ramp starts at the tick after the hold: sp = v i Ts, velocity v throughout.
    const auto s = loop.tick(r.velocity_m_s * static_cast<double>(i) * ts, r.velocity_m_s, 0.0);
    error = s.reference - s.position;
    peak = std::max(peak, std::fabs(s.command));
  }
  return {error, peak};
}

}  // namespace

TrackingRun run_tracking(const TrackingRequest& r) {
  if (!std::isfinite(r.velocity_m_s) || r.velocity_m_s == 0.0)
    throw std::invalid_argument("--ramp-velocity must be finite and non-zero");
  if (!(r.duration_s > 0.0) || !std::isfinite(r.duration_s))
    throw std::invalid_argument("the ramp duration must be a finite number of seconds > 0");
  TrackingRun run;
  run.predicted_error_m = r.velocity_m_s / (r.controller.gains.kp * r.plant.velocity_gain);
  run.error_without_m = ramp_error(r, {}).first;
  const auto [e, peak] = ramp_error(r, r.feedforward);
  run.error_with_m = e;
  run.peak_command_with = peak;
  return run;
}

nlohmann::json tracking_json(const TrackingRequest& r, const TrackingRun& run) {
  nlohmann::json j;
  j["ramp_velocity_m_s"] = r.velocity_m_s;
  j["ramp_duration_s"] = r.duration_s;
  j["feedforward_velocity_gain"] = r.feedforward.velocity_gain;
  j["feedforward_acceleration_gain"] =
      r.feedforward.mode == controller::FeedForwardMode::kAcceleration
          ? r.feedforward.acceleration_gain
          : 0.0;
  j["feedforward_ramp_ticks"] = r.feedforward.ramp_ticks;
  j["predicted_error_without_m"] = run.predicted_error_m;
  j["error_without_m"] = run.error_without_m;
  j["error_with_m"] = run.error_with_m;
  j["peak_command_with"] = run.peak_command_with;
  j["poles"] =
      "unchanged: the feed-forward acts on the reference only, outside the loop "
      "(1 + C P = 0 is the same), so the stability analysis holds as it is";
  return j;
}

}  // namespace bolter::analyze
