#pragma once
// The emulated arm without DDS: six joint models advanced together one tick at a time with the
// valve decision of each joint held over the tick (zero-order hold), plus the per-tick recording.
//
//   linear joint     DiscreteLinearPlant (eq. 1 sampled exactly); input = normalised command;
//                    pressures are not modelled (reported as 0), the spool follows the command.
//   nonlinear joint  NonlinearCylinder integrated over Ts with command u * spool_max_m; end-stop
//                    flags when the rod is at either end of its stroke.
//   load             plant::LoadSpec (bolter/plant/load.hpp): the force at the start of each tick
//                    (constant plus the step from step_time_s on, t = tick x Ts) is held over
//                    the tick; linear: eq. 1's load path (on a moving mass m_t) and the payload's
//                    omega_h, zeta_h; nonlinear: the external force and the payload's mass.
//   load change      stage_load() (any thread; CHANGE_LOAD of bolter/parameter_change): from the
//                    first tick >= at_tick the joint's constant force is force_n, the file's
//                    force and step replaced; taken over at the start of that tick's advance().
//                    A linear joint takes one only with a load path (a moving mass m_t known).
//                    A payload in the change (finite) replaces the joint's payload: the
//                    cylinder's mass, or eq. 1 sampled anew at the new mass (set_payload).
//   gravity          set_gravity() (before the run; off by default): a point mass at the drill
//                    bit on the boom's geometry (bolter/kinematics/gravity.hpp), whose mass a
//                    load change of any joint may replace (bit_mass_kg); at the start of
//                    each advance() the rod forces J_p^T (0, 0, -m g) at the positions of tick k
//                    are added to each joint's load and held over the tick.
// advance() does not allocate; the recorder's rows are reserved up front.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bolter/kinematics/gravity.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "bolter/plant_emulator/command_intake.hpp"
#include "bolter/services/concurrency.hpp"

namespace bolter::plant_emulator {

struct JointReading {
  double position = 0.0;    // m
  double velocity = 0.0;    // m/s
  double pressure_a = 0.0;  // Pa
  double pressure_b = 0.0;  // Pa
  double spool = 0.0;       // normalised
  std::uint32_t flags = 0;  // JOINT_* bits of the last decision and the model
};

class JointModel {
 public:
  static JointModel linear(const plant::LinearPlant& plant, double ts_s, double x0);
  static JointModel nonlinear(const plant::NonlinearCylinderParams& params, double ts_s, double x0);
  // With a load (throws std::invalid_argument for a bad load or mass). `params` of the cylinder
  // already carry the payload and the constant force (plant::with_load).
  static JointModel linear(const plant::LinearPlant& plant, double ts_s, double x0,
                           const plant::LoadSpec& load, double moving_mass_kg);
  static JointModel nonlinear(const plant::NonlinearCylinderParams& params, double ts_s, double x0,
                              const plant::LoadSpec& load);

  void step(double spool) noexcept;
  JointReading reading() const noexcept;
  // Whether set_force and set_payload act: a nonlinear cylinder, or a linear model built with a
  // load path (whose moving mass is known).
  bool takes_load() const noexcept { return takes_load_; }
  // The constant force from the next step on (N, positive extends), without the file's step.
  void set_force(double force_n) noexcept {
    load_.force_n = force_n;
    load_.step_force_n = 0.0;
  }
  double force_n() const noexcept { return load_.force_n; }
  // Added to the load from the next step on (gravity through the boom's geometry), N.
  void set_gravity_force(double force_n) noexcept { gravity_force_ = force_n; }
  double gravity_force_n() const noexcept { return gravity_force_; }
  // The payload (kg, >= 0) on the moving mass from the next step on. Nonlinear: the cylinder's
  // mass. Linear: eq. 1 at the new mass (plant::with_payload: omega_h, zeta_h and the load path
  // change, Kv does not), sampled anew and continued from the state (x, v, a) and held force
  // the joint has, which are physical and so the same on either plant.
  void set_payload(double payload_kg) noexcept;
  double payload_kg() const noexcept { return load_.payload_mass_kg; }

 private:
  JointModel() = default;
  std::variant<plant::DiscreteLinearPlant, plant::NonlinearCylinder> model_{};
  double ts_ = 0.0;
  double spool_ = 0.0;
  plant::LoadSpec load_{};
  double base_force_ = 0.0;          // the cylinder's own external force, below the load
  double base_mass_ = 0.0;           // the moving mass below the payload (cylinder; linear: m_t)
  plant::LinearPlant base_plant_{};  // linear: eq. 1 without the payload
  double gravity_force_ = 0.0;
  std::uint64_t steps_ = 0;
  bool takes_load_ = false;
};

// A load change on its way from another thread to advance(), and the last one taken over.
struct LoadChange {
  std::uint64_t id = 0;  // the request id
  double force_n = 0.0;
  std::uint64_t at_tick = 0;  // taken over at the first tick >= at_tick
  double payload_kg = std::numeric_limits<double>::quiet_NaN();   // NaN: keep
  double bit_mass_kg = std::numeric_limits<double>::quiet_NaN();  // the boom's; NaN: keep
};
struct LoadApplied {
  std::uint64_t id = 0;  // 0: none yet
  std::uint64_t tick = 0;
  double force_n = 0.0;
  double payload_kg = 0.0;   // in effect from tick
  double bit_mass_kg = 0.0;  // the boom's, in effect from tick (0 without gravity)
};

// Gravity on a point mass at the bit (set_gravity).
struct GravityLoad {
  kinematics::Boom boom;
  double bit_mass_kg = 0.0;
  double gravity_m_s2 = kinematics::kStandardGravityM_S2;
};

class Engine {
 public:
  // Each joint's own command_timeout_ticks (the parameter file's, per joint).
  Engine(std::array<JointModel, kJointCount> joints,
         const std::array<int, kJointCount>& command_timeout_ticks, double ts_s);
  // The same timeout for every joint.
  Engine(std::array<JointModel, kJointCount> joints, int command_timeout_ticks, double ts_s);

  std::uint64_t tick() const noexcept { return tick_; }
  double time_s() const noexcept { return static_cast<double>(tick_) * ts_; }
  double ts_s() const noexcept { return ts_; }
  // The state at tick(): what the emulator publishes for that tick.
  const std::array<JointReading, kJointCount>& readings() const noexcept { return readings_; }
  // The valve decisions applied over the last tick (what advance() used).
  const std::array<ValveDecision, kJointCount>& decisions() const noexcept { return decisions_; }
  const ValveGuard& guard(int joint) const noexcept {
    return guards_[static_cast<std::size_t>(joint - 1)];
  }

  // Decides each joint's valve from its fresh input (nullopt = none arrived for this tick),
  // holds it over [t_k, t_k+1) and advances to tick k+1.
  void advance(const std::array<std::optional<ValveInput>, kJointCount>& fresh) noexcept;

  // Emergency stop (bolter/emergency_stop): while engaged every valve is centred (JOINT_VALVE_HELD)
  // whatever the commands say; the guards keep their bookkeeping, so releasing it resumes with
  // the commands that arrive then.
  void set_emergency_stop(bool engaged) noexcept { estop_ = engaged; }
  bool emergency_stop() const noexcept { return estop_; }
  std::uint64_t emergency_stop_ticks() const noexcept { return estop_ticks_; }

  // Load changes (header). takes_load is fixed at construction (any thread may ask).
  bool takes_load(int joint) const noexcept {
    return joints_[static_cast<std::size_t>(joint - 1)].takes_load();
  }
  // The constant force of `joint` (the advancing thread's, or before the run).
  double joints_force_n(int joint) const noexcept {
    return joints_[static_cast<std::size_t>(joint - 1)].force_n();
  }
  // Any thread: stages `c` for `joint`; returns the id of a staged change it replaced before
  // that one took effect (0: none).
  std::uint64_t stage_load(int joint, const LoadChange& c) noexcept;
  // Any thread: the change of `joint` advance() took over last.
  LoadApplied applied_load(int joint) const noexcept;
  double joints_payload_kg(int joint) const noexcept {
    return joints_[static_cast<std::size_t>(joint - 1)].payload_kg();
  }

  // Gravity through the boom's geometry (header), before the run. Throws std::invalid_argument
  // for a bad mass or g.
  void set_gravity(GravityLoad gravity);
  bool has_gravity() const noexcept { return gravity_.has_value(); }
  double bit_mass_kg() const noexcept { return gravity_ ? gravity_->bit_mass_kg : 0.0; }
  // The gravity force each joint's rod carries over the last tick (0 without gravity).
  double gravity_force_n(int joint) const noexcept {
    return joints_[static_cast<std::size_t>(joint - 1)].gravity_force_n();
  }

 private:
  struct LoadStage {
    services::SpinFlag lock;
    std::array<LoadChange, kJointCount> staged{};
    std::array<bool, kJointCount> is_staged{};
    std::atomic<bool> any{false};
    std::array<services::SeqLockBox<LoadApplied>, kJointCount> applied;
  };
  void take_over_loads() noexcept;
  void apply_gravity() noexcept;
  static std::array<double, kJointCount> apply_gravity_at(
      const GravityLoad& g, const std::array<JointReading, kJointCount>& readings);

  std::array<JointModel, kJointCount> joints_;
  std::array<ValveGuard, kJointCount> guards_;
  std::array<JointReading, kJointCount> readings_{};
  std::array<ValveDecision, kJointCount> decisions_{};
  double ts_;
  std::uint64_t tick_ = 0;
  bool estop_ = false;
  std::uint64_t estop_ticks_ = 0;
  std::unique_ptr<LoadStage> loads_ = std::make_unique<LoadStage>();  // the engine moves
  std::optional<GravityLoad> gravity_;
};

// Per-tick rows: tick, t_s, then per joint q v u r sp f (see services/plant_emulator/README.md).
class Recorder {
 public:
  struct JointRow {
    double q, v, u, r, sp;
    std::uint32_t f;
  };
  struct Row {
    std::uint64_t tick;
    double t_s;
    std::array<JointRow, kJointCount> joints;
  };

  explicit Recorder(std::size_t capacity) { rows_.reserve(capacity); }
  // False (and counted) when the reserved capacity is full: the hot path never reallocates.
  bool add(const Row& row) noexcept {
    if (rows_.size() == rows_.capacity()) {
      ++dropped_;
      return false;
    }
    rows_.push_back(row);
    return true;
  }
  std::size_t size() const noexcept { return rows_.size(); }
  std::uint64_t dropped() const noexcept { return dropped_; }
  const std::vector<Row>& rows() const noexcept { return rows_; }
  // Every double with %.17g (round-trips exactly). Returns an error message, empty on success.
  std::string write_csv(const std::string& path) const;

 private:
  std::vector<Row> rows_;
  std::uint64_t dropped_ = 0;
};

}  // namespace bolter::plant_emulator
