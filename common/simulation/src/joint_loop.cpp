#include "bolter/simulation/joint_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bolter::simulation {

JointLoop::JointLoop(const JointLoopConfig& config)
    : config_(config), plant_(config.plant, config.ts_s), ts_(config.ts_s) {
  if (!std::isfinite(config.initial_position)) {
    throw std::invalid_argument("initial_position must be finite");
  }
  if (config.controller.sample_time_s != config.ts_s) {
    throw std::invalid_argument(
        "controller sample_time_s (" + std::to_string(config.controller.sample_time_s) +
        " s) differs from the loop's ts_s (" + std::to_string(config.ts_s) + " s)");
  }
  if (const auto r = controller_.configure(config.controller); !r) {
    throw std::invalid_argument("controller: " + r.error);
  }
  if (config.shaper) shaper_.emplace(*config.shaper, config.ts_s);
  restart(config.initial_position);
}

void JointLoop::restart() { restart(config_.initial_position); }

void JointLoop::restart(double initial_position) {
  y0_ = initial_position;
  plant_.reset(initial_position);
  controller_.activate(initial_position, 0.0);
  if (shaper_) shaper_->reset(initial_position);
  tick_ = 0;
}

TickSample JointLoop::tick(double setpoint) noexcept {
  TickSample s;
  s.tick = tick_;
  s.time_s = static_cast<double>(tick_) * ts_;
  s.position = plant_.position();  // 1. y_k
  if (tick_ == 0) {                // 2. the hold rule: no reference before tick 1
    s.setpoint = y0_;
    s.reference = y0_;
  } else {
    s.setpoint = setpoint;
    if (shaper_) {
      if (tick_ == 1) shaper_->reset(setpoint);  // the first setpoint fills the history
      s.reference = shaper_->update(setpoint);
    } else {
      s.reference = setpoint;
    }
  }
  s.command = controller_.update(s.reference, s.position);  // 3. u_k
  plant_.step(s.command);                                   // 4. ZOH over [t_k, t_k+1)
  s.next_position = plant_.position();
  ++tick_;
  return s;
}

SixJointLoop::SixJointLoop(const std::array<JointLoopConfig, kJoints>& configs) {
  joints_.reserve(kJoints);
  for (std::size_t j = 0; j < kJoints; ++j) {
    try {
      joints_.emplace_back(configs[j]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("joint " + std::to_string(j + 1) + ": " + e.what());
    }
  }
}

std::array<TickSample, kJoints> SixJointLoop::tick(
    const std::array<double, kJoints>& setpoints) noexcept {
  // The joints are decoupled (one linear plant each), so ticking them one after the other is the
  // same as computing all six commands first and then advancing all six plants.
  std::array<TickSample, kJoints> out{};
  for (std::size_t j = 0; j < kJoints; ++j) out[j] = joints_[j].tick(setpoints[j]);
  return out;
}

void SixJointLoop::restart() {
  for (auto& j : joints_) j.restart();
}

namespace {
void record(Trace& t, const TickSample& s, double time) {
  t.time_s.push_back(time);
  t.setpoint.push_back(s.setpoint);
  t.reference.push_back(s.reference);
  t.position.push_back(s.position);
  t.command.push_back(s.command);
}
}  // namespace

Trace simulate(const JointLoopConfig& config, const std::vector<double>& setpoints) {
  JointLoop loop(config);
  Trace t;
  const std::size_t n = setpoints.size() + 1;
  t.time_s.reserve(n);
  record(t, loop.tick(0.0), 0.0);
  for (const double sp : setpoints) {
    const double time = static_cast<double>(loop.tick_index()) * config.ts_s;
    record(t, loop.tick(sp), time);
  }
  return t;
}

Trace simulate_step(const JointLoopConfig& config, double amplitude, std::size_t samples) {
  if (!std::isfinite(amplitude)) throw std::invalid_argument("step amplitude must be finite");
  JointLoop loop(config);
  const double y0 = config.initial_position;
  loop.tick(y0);  // k = 0: hold
  loop.tick(y0);  // k = 1: sp_1 = y_0, the planner's hold fills the shaper history
  Trace t;
  t.time_s.reserve(samples);
  for (std::size_t i = 0; i < samples; ++i) {
    record(t, loop.tick(y0 + amplitude), static_cast<double>(i) * config.ts_s);
  }
  return t;
}

}  // namespace bolter::simulation
