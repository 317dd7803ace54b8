#pragma once
// The SAMPLED joint position loop exactly as the services run it in lockstep (services/README.md,
// "Timing contract"). It is the reference the distributed system (plant emulator, six joint
// controllers, shaper service) must reproduce to 1e-9, so the ordering below is the contract:
//
//   Tick k is the sample instant t_k = k Ts. Before tick 0 the plant is at rest at y_0.
//   For k = 0, 1, 2, ...:
//     1. y_k   = position of the plant at t_k (its state x_k; nothing else is measured).
//     2. ref_k = y_0                                 if k == 0 (no reference exists yet: hold)
//              = S(sp_1 .. sp_k)                     if k >= 1
//        where sp_k is the planner's setpoint for tick k (the planner answers state k-1 with
//        sp_k) and S is the SampledShaper (common/shaping) run once per tick: at k == 1 its
//        history is first filled with sp_1 (SampledShaper::reset, bumpless start: the planner
//        holds the initial position until its first goal), then ref_k = update(sp_k). Without a
//        shaper ref_k = sp_k.
//     3. u_k   = C.update(ref_k, y_k) + u_ff,k: one update of the discrete controller
//        (common/controller), activated at tick 0 with activate(y_0, 0) (bumpless, zero initial
//        output). u_ff,k is the reference feed-forward (controller/feed_forward.hpp; 0 unless
//        configured) from the shaped velocity and acceleration of ref_k, which the shaper derives
//        from the setpoint's with the same impulse train (0 at k == 0, as the controller's core).
//     4. x_{k+1} = A_d x_k + B_d u_k: the plant advanced over [t_k, t_{k+1}) with u_k held
//        (zero-order hold; common/plant's exact discretization of eq. 1). With a load, the force
//        F(t_k) of plant::LoadSpec is held over the same interval (eq. 1's load path); with a
//        nonlinear cylinder instead of eq. 1, the cylinder is integrated over the interval with
//        the opening u_k x spool_max_m and the external force F(t_k), as the plant emulator does.
//   So there is one tick from the planner to the reference and none from measurement to
//   command; the command computed from y_k acts during [t_k, t_{k+1}).
//
// A step response commanded at t = 0 therefore needs sp_1 = y_0 (the planner's hold, which also
// fills the shaper's history) and sp_k = y_0 + A from k = 2 on: simulate_step() does exactly
// that and reports times from the tick the step reaches the reference (t_k - 2 Ts), so that its
// output can be compared with the continuous response y(t) of common/analysis directly.
//
// JointLoop is built from the classes the services run (common/loop): the shaper service's
// ShaperChannel, the controller's ControllerCore in lockstep with its DiscreteLaw, and the
// emulator's plant model; only the transport between them is missing. So "the distributed run
// equals the monolithic one" tests the transport, not a second implementation of the loop.
// JointLoop::tick() does not allocate.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "bolter/controller/controller_params.hpp"
#include "bolter/controller/discrete_controller.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "bolter/shaping/sampled_shaper.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::simulation {

struct JointLoopConfig {
  plant::LinearPlant plant;                   // eq. 1
  controller::ControllerParams controller;    // its sample_time_s must equal ts_s
  std::optional<shaping::Shaper> shaper;      // none: the reference is the setpoint
  double ts_s = 1e-3;                         // the loop's sample time
  double initial_position = 0.0;              // y_0, plant at rest
  controller::FeedForwardParams feedforward;  // the controllers' (services::JointSetup); off
  // The plant emulator's models (services/plant_emulator, JointModel): a cylinder replaces eq. 1
  // (u is then the normalised command, opening u x spool_max_m, and `plant` is unused); a load
  // adds its payload to the moving mass (plant::with_payload on eq. 1, plant::with_load on the
  // cylinder) and its force on the rod. On eq. 1 a load needs the moving mass m_t of its load
  // path (plant::linear_load_path), payload excluded.
  std::optional<plant::NonlinearCylinderParams> cylinder;
  plant::LoadSpec load;
  double load_moving_mass_kg = 0.0;
};

// What one tick computed (all at t_k, except next_position at t_{k+1}).
struct TickSample {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  double setpoint = 0.0;     // sp_k (y_0 at k = 0)
  double reference = 0.0;    // ref_k
  double feedforward = 0.0;  // u_ff,k, part of command
  double position = 0.0;     // y_k
  double command = 0.0;      // u_k
  double next_position = 0.0;
};

class JointLoop {
 public:
  // Throws std::invalid_argument naming the problem (invalid plant or controller parameters,
  // ts mismatch, shaper that SampledShaper rejects).
  explicit JointLoop(const JointLoopConfig& config);
  JointLoop(JointLoop&&) noexcept;
  JointLoop& operator=(JointLoop&&) noexcept;
  ~JointLoop();

  // Tick k = tick_index(): runs steps 1-4 above with `setpoint` as sp_k (ignored at k = 0).
  TickSample tick(double setpoint) noexcept { return tick(setpoint, 0.0, 0.0); }
  // The same with the setpoint's velocity and acceleration (JointSetpoint), for the feed-forward.
  TickSample tick(double setpoint, double velocity, double acceleration) noexcept;
  // Switches the feed-forward's mode from tick at_tick on (DiscreteLaw, ramped).
  void set_feedforward_mode(controller::FeedForwardMode mode, std::uint64_t at_tick) noexcept;

  // Back to tick 0 with the plant at rest at y_0 (the configuration's unless given).
  void restart();
  void restart(double initial_position);

  std::uint64_t tick_index() const noexcept { return tick_; }
  double position() const noexcept;
  double ts_s() const noexcept { return ts_; }
  const controller::DiscreteController& controller() const noexcept;

 private:
  // The services' classes (common/loop), which hold references to each other: kept behind one
  // pointer so that a JointLoop can move.
  struct Parts;
  void set_up_load(const JointLoopConfig& config);
  JointLoopConfig config_;
  std::unique_ptr<Parts> parts_;
  double ts_ = 0.0;
  double y0_ = 0.0;
  std::uint64_t tick_ = 0;
};

// The six joints of the arm, each its own JointLoop, ticked together (the emulator's lockstep:
// all six commands of tick k are computed from states of tick k, then all plants advance).
inline constexpr std::size_t kJoints = 6;

class SixJointLoop {
 public:
  explicit SixJointLoop(const std::array<JointLoopConfig, kJoints>& configs);
  std::array<TickSample, kJoints> tick(const std::array<double, kJoints>& setpoints) noexcept;
  void restart();
  const JointLoop& joint(std::size_t j) const { return joints_.at(j); }
  std::uint64_t tick_index() const noexcept { return joints_[0].tick_index(); }

 private:
  std::vector<JointLoop> joints_;
};

// A record of a run, one entry per tick.
struct Trace {
  std::vector<double> time_s;  // see simulate_step for the time origin
  std::vector<double> setpoint;
  std::vector<double> reference;
  std::vector<double> position;
  std::vector<double> command;
};

// Runs setpoints.size() + 1 ticks: tick 0 (hold), then sp_k = setpoints[k-1]; time_s = t_k.
Trace simulate(const JointLoopConfig& config, const std::vector<double>& setpoints);

// Step of size `amplitude` from rest at y_0 (header comment): `samples` entries from the tick the
// step reaches the reference (k = kStepTick), time_s = t_k - kStepTick Ts; positions as measured
// (y_k, not y_k - y_0), setpoint y_0 + amplitude.
Trace simulate_step(const JointLoopConfig& config, double amplitude, std::size_t samples);

// The tick at which simulate_step's step reaches the reference.
inline constexpr std::uint64_t kStepTick = 2;

}  // namespace bolter::simulation
