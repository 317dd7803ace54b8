#pragma once
// Ramp tracking of the sampled loop with and without the reference feed-forward
// (controller/feed_forward.hpp), for `bolter-analyze step --feedforward`.
//
// A step has no velocity to feed forward (its derivative is an impulse the planner never
// commands), so the step response is the same with it; what the feed-forward changes is the
// tracking of a moving reference. This runs the loop of the step analysis (common/simulation
// JointLoop, the controllers' own classes) on a ramp setpoint of velocity v from rest, with the
// setpoint's velocity handed to the shaper, and reports the tracking error ref - y at the end,
// once the ramp has settled. Without feed-forward a type-1 loop settles at v / (Kp Kv) (the
// final-value theorem: the law's derivative term, integer or s^mu, vanishes at s -> 0, so the
// velocity-error constant is lim s C(s) P(s) = Kp Kv); with it at ~0. Feed-forward acts on the
// reference only: it does not move the closed loop's poles, so the stability analysis holds.
#include <nlohmann/json.hpp>
#include <optional>

#include "bolter/controller/controller_params.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/plant/linear_plant.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::analyze {

struct TrackingRequest {
  plant::LinearPlant plant;
  controller::ControllerParams controller;  // sampled at controller.sample_time_s
  std::optional<shaping::Shaper> shaper;
  controller::FeedForwardParams feedforward;  // enabled: the one compared with none
  double velocity_m_s = 0.25;
  double duration_s = 0.0;  // of the ramp
};

struct TrackingRun {
  double predicted_error_m = 0.0;  // v / (Kp Kv)
  double error_without_m = 0.0;    // ref - y at the end, no feed-forward
  double error_with_m = 0.0;       // the same with it
  double peak_command_with = 0.0;  // max |u| with the feed-forward
};

// Throws std::invalid_argument for a non-finite or zero velocity, a duration <= 0.
TrackingRun run_tracking(const TrackingRequest& request);

nlohmann::json tracking_json(const TrackingRequest& request, const TrackingRun& run);

}  // namespace bolter::analyze
