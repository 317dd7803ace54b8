#include "bolter/simulation/joint_loop.hpp"

#include "bolter/loop/controller_core.hpp"
#include "bolter/loop/discrete_law.hpp"
#include "bolter/loop/shaper_channel.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace bolter::simulation {

struct JointLoop::Parts {
  explicit Parts(const JointLoopConfig& c)
      : plant(c.plant, c.ts_s), law(controller, nullptr, c.feedforward) {}
  plant::DiscreteLinearPlant plant;
  std::optional<plant::NonlinearCylinder> cylinder;
  std::optional<plant::NonlinearCylinderParams> cylinder_params;  // with the load's payload
  bool loaded = false;                                            // eq. 1 with its load path
  double base_force = 0.0;  // the cylinder's own external force, the load's excluded
  controller::DiscreteController controller;
  loop::DiscreteLaw law;
  std::optional<loop::ControllerCore> core;
  std::optional<loop::ShaperChannel> channel;
  std::optional<shaping::SampledShaper> shaper;  // the channel's, as configured
};

JointLoop::JointLoop(const JointLoopConfig& config)
    : config_(config), parts_(std::make_unique<Parts>(config)), ts_(config.ts_s) {
  if (!std::isfinite(config.initial_position)) {
    throw std::invalid_argument("initial_position must be finite");
  }
  if (config.controller.sample_time_s != config.ts_s) {
    throw std::invalid_argument(
        fmt::format("controller sample_time_s ({} s) differs from the loop's ts_s ({} s)",
                    config.controller.sample_time_s, config.ts_s));
  }
  if (const auto r = parts_->controller.configure(config.controller); !r) {
    throw std::invalid_argument("controller: " + r.error);
  }
  if (config.shaper) parts_->shaper.emplace(*config.shaper, config.ts_s);
  set_up_load(config);
  restart(config.initial_position);
}

// The emulator's JointModel: the payload in the plant's mass, the force applied per tick.
void JointLoop::set_up_load(const JointLoopConfig& config) {
  auto& p = *parts_;
  plant::validate(config.load);
  if (config.cylinder) {
    p.cylinder_params = plant::with_load(*config.cylinder, config.load);
    p.base_force = p.cylinder_params->external_force_n - config.load.force_n;
    p.cylinder.emplace(*p.cylinder_params);  // validates
    return;
  }
  if (!config.load.any()) return;
  if (!(config.load_moving_mass_kg > 0.0)) {
    throw std::invalid_argument(
        fmt::format("a load on eq. 1 needs load_moving_mass_kg > 0 (its load path), got {}",
                    config.load_moving_mass_kg));
  }
  const double mass = config.load_moving_mass_kg + config.load.payload_mass_kg;
  const auto loaded =
      plant::with_payload(config.plant, config.load_moving_mass_kg, config.load.payload_mass_kg);
  const auto path = plant::linear_load_path(loaded, mass);
  p.plant = plant::DiscreteLinearPlant(loaded, config.ts_s);
  p.plant.set_load_path(path.compliance_m_s_n, path.lead_s);
  p.loaded = true;
}

JointLoop::JointLoop(JointLoop&&) noexcept = default;
JointLoop& JointLoop::operator=(JointLoop&&) noexcept = default;
JointLoop::~JointLoop() = default;

double JointLoop::position() const noexcept {
  return parts_->cylinder ? parts_->cylinder->position() : parts_->plant.position();
}
const controller::DiscreteController& JointLoop::controller() const noexcept {
  return parts_->controller;
}

void JointLoop::restart() { restart(config_.initial_position); }

void JointLoop::restart(double initial_position) {
  auto& p = *parts_;
  y0_ = initial_position;
  p.plant.reset(initial_position);
  p.plant.set_force(0.0);  // a loaded run starts with the load's first change, as the emulator's
  if (p.cylinder) {
    auto c = *p.cylinder_params;
    c.initial_position_m = initial_position;
    p.cylinder.emplace(c);  // at rest, the equilibrium of its own force (NonlinearCylinder::reset)
  }
  p.controller.deactivate();  // the law activates at its first sample, as in the service
  p.law.reset_feedforward();
  // Fresh tick gates: a restarted loop starts at tick 0 like a freshly started process.
  p.core.emplace(p.law, loop::LoopMode::kLockstep, std::numeric_limits<int>::max());
  p.channel.emplace(p.shaper);
  tick_ = 0;
}

void JointLoop::set_feedforward_mode(controller::FeedForwardMode mode,
                                     std::uint64_t at_tick) noexcept {
  parts_->law.set_feedforward_mode(mode, at_tick);
}

TickSample JointLoop::tick(double setpoint, double velocity, double acceleration) noexcept {
  auto& p = *parts_;
  TickSample s;
  s.tick = tick_;
  s.time_s = static_cast<double>(tick_) * ts_;
  s.position = position();  // 1. y_k
  s.setpoint = y0_;         // 2. tick 0: no reference, the core holds y_0
  if (tick_ >= 1) {
    s.setpoint = setpoint;
    // The shaper service's answer to sp_k (its first setpoint fills the history), handed to the
    // controller as the reference of tick k.
    const auto shaped = p.channel->on_setpoint(tick_, setpoint, velocity, acceleration);
    p.core->on_reference(tick_, {shaped->position, shaped->velocity, shaped->acceleration});
  }
  // 3. u_k: the controller's core has both inputs of tick k, so lockstep answers at once.
  const auto command = p.core->on_state(tick_, s.position);
  if (!command) std::abort();  // unreachable: the reference of tick k was given above
  s.reference = command->reference;
  s.command = command->spool;
  s.feedforward = p.law.feedforward_command();
  // 4. ZOH over [t_k, t_k+1) (the emulator's JointModel::step)
  if (p.cylinder) {
    p.cylinder->set_external_force(p.base_force + config_.load.force_at(s.time_s));
    p.cylinder->step(s.command * p.cylinder_params->spool_max_m, ts_);
  } else if (p.loaded) {
    p.plant.step(s.command, config_.load.force_at(s.time_s));
  } else {
    p.plant.step(s.command);
  }
  s.next_position = position();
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
