#pragma once
// Per-joint parameter files (deploy/params/*.yaml): schema, units, ranges and validation.
//
// A parameter file holds `defaults:` (applied to every joint), `joints:` (per-joint overrides
// keyed by joint id 1..6), `poses:` (named six-joint targets), `planner:` (the planner's own
// settings, not per joint) and `gravity:` (the mass at the drill bit, for the whole boom). Each
// joint's settings are its overrides layered over the defaults, key by key (maps merge, scalars and
// lists replace). Validation is strict: unknown keys, wrong types, out-of-range or non-finite
// values, missing required settings and inconsistent combinations are all errors, and every error
// names the file, the line, the key path where the value was written and the problem, e.g.
//
//   joints.yaml:27: joints.3.controller.gains.mu = 2.5: must be in (0, 2)
//
// Every key, its type, unit, range, default and meaning: the schema (schema.hpp), whose
// reference table is common/config/PARAMETERS.md. The member defaults below are placeholders:
// the parser fills every default from the schema.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bolter/controller/controller_params.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/controller/gains.hpp"
#include "bolter/plant/linear_plant.hpp"

namespace bolter::config {

inline constexpr int kJointCount = 6;

// Every problem found in one file; what() lists them one per line.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> issues);
  const std::vector<std::string>& issues() const { return issues_; }

 private:
  std::vector<std::string> issues_;
};

enum class PlantModel { kLinear, kNonlinear };
enum class PlantPreset { kPaper, kTable1, kPhysical, kCustom };

// The physical parameters of a valve-controlled cylinder (the paper's Table 1 names), SI units.
struct PhysicalParams {
  double stroke_m = 0.0;                      // L
  double bore_m = 0.0;                        // D, cylinder bore
  double rod_m = 0.0;                         // d, piston rod diameter
  double load_mass_kg = 0.0;                  // m_t, drive equivalent load
  double bulk_modulus_pa = 0.0;               // beta_e, oil effective bulk modulus
  double damping_ratio = 0.0;                 // xi_h, hydraulic damping ratio, -
  double valve_area_gradient_m = 0.0;         // c_w, spool area gradient (m^2 per m of stroke)
  double valve_rated_pressure_drop_pa = 0.0;  // Delta p, rated pressure drop across the valve
  double oil_density_kg_m3 = 0.0;             // rho
};

// Table 1 of the paper (bolter/plant/table1.hpp, the schema's plant.physical defaults).
PhysicalParams table1_physical_params();

// The plant emulator's external load on the joint (plant.load; bolter/plant/load.hpp models it).
struct LoadConfig {
  double force_n = 0.0;       // constant, positive extends
  double step_time_s = 0.0;   // when step_force_n is added
  double step_force_n = 0.0;  // added at step_time_s
  double payload_mass_kg = 0.0;
  // The moving mass m_t of the linear model with presets paper / custom (the other presets and
  // the nonlinear model know it); needed there only when a load is given.
  std::optional<double> moving_mass_kg;
  bool any() const { return force_n != 0.0 || step_force_n != 0.0 || payload_mass_kg != 0.0; }
};

struct PlantConfig {
  PlantModel model = PlantModel::kLinear;
  PlantPreset preset = PlantPreset::kPaper;
  double gain_scale = 0.0;
  std::optional<plant::LinearPlant> linear;  // preset custom only
  std::optional<PhysicalParams> physical;    // presets table1 (built in) and physical
  LoadConfig load;
  double valve_overlap = 0.0;  // the nonlinear cylinder's spool overlap, fraction of travel
  // The stroke when the preset knows it (table1, physical), for the limit check.
  std::optional<double> stroke_m() const;
};

struct TuningSpec {
  double wcg_rad_s = 0.0;         // gain crossover frequency, rad/s
  double phase_margin_deg = 0.0;  // phase margin, degrees
  // pid, fopid: the integral's corner w_cg / integral_corner_ratio and order (analysis/tuning.hpp)
  double integral_corner_ratio = 10.0;
  double integral_order = 1.0;  // fopid's lambda; a pid's is 1
};

// The reference feed-forward added to the law (controller/feed_forward.hpp declares the modes).
using FeedForwardMode = controller::FeedForwardMode;

struct ControllerConfig {
  controller::ControllerType type = controller::ControllerType::kFoPd;
  // Either explicit gains (gains.type == type) or a tuning spec for the tuner.
  std::variant<controller::ControllerGains, TuningSpec> law;
  // common/controller's own struct and defaults (the file's keys: method, order,
  // band_low_rad_s = omega_low, band_high_rad_s = omega_high, gl_memory).
  controller::FractionalApproximation approximation;
  double output_min = 0.0;  // normalised spool command
  double output_max = 0.0;
  bool force_unstable = false;
  FeedForwardMode feedforward = FeedForwardMode::kNone;
  double feedforward_ramp_s = 0.0;  // the switch-on ramp (schema default)
  double deadband_jump = 0.0;       // dead-band compensation J, normalised command (0: off)
  double deadband_window_m = 0.0;   // its error window e_w (schema default)

  const controller::ControllerGains* gains() const {
    return std::get_if<controller::ControllerGains>(&law);
  }
  const TuningSpec* tuning() const { return std::get_if<TuningSpec>(&law); }
};

enum class ShaperType { kNone, kZv, kZvd, kZvdd, kEi, kEi2, kEi3, kMzv };

struct ShaperMode {
  double omega_rad_s = 0.0;  // natural frequency of the mode to cancel, rad/s
  double zeta = 0.0;         // its damping ratio, [0, 1)
};

struct ShaperConfig {
  ShaperType type = ShaperType::kNone;
  std::optional<ShaperMode> mode;  // nullopt = design on the identified closed-loop mode (auto)
  double tolerance = 0.0;          // EI family: residual vibration allowed
};

struct JointLimits {
  double position_min_m = 0.0;
  double position_max_m = 0.0;
  double velocity_max_m_s = 0.0;
  double acceleration_max_m_s2 = 0.0;
  std::optional<double> jerk_max_m_s3;  // nullopt: the planner's profile bounds jerk itself
  double stop_deceleration_m_s2 = 0.0;
};

struct Timeouts {
  int command_timeout_ticks = 0;  // plant/valve driver holds after this many ticks without command
  int input_timeout_ticks = 0;    // controller holds after this many ticks without state/reference
};

struct JointConfig {
  int id = 0;  // 1..6
  std::string name;
  double sample_time_s = 0.0;
  PlantConfig plant;
  ControllerConfig controller;
  ShaperConfig shaper;
  JointLimits limits;
  Timeouts timeouts;
};

struct Pose {
  std::string name;
  std::array<double, kJointCount> position_m{};
};

// The planner's settings (the file's top-level `planner:`), not per joint.
struct PlannerConfig {
  // A station's command authority lapses after this long without a keep-alive, counted in
  // plant ticks: round(authority_timeout_s / sample_time_s), at least one (planner/authority.hpp).
  double authority_timeout_s = 0.0;
};

// Gravity on the boom (the file's top-level `gravity:`): a point mass at the drill bit whose
// weight loads every joint by the boom's pose. The plant emulator applies it through the boom's
// geometry file (bolter-plant-emulator --geometry; bolter/kinematics/gravity.hpp).
struct GravityConfig {
  double bit_mass_kg = 0.0;        // 0: no gravity load
  double acceleration_m_s2 = 0.0;  // g (schema default: standard gravity)
};

struct Params {
  std::string source;  // file name (or the name given to parse_params)
  std::array<JointConfig, kJointCount> joints;
  std::vector<Pose> poses;  // in file order
  PlannerConfig planner;
  GravityConfig gravity;

  double sample_time_s() const { return joints[0].sample_time_s; }
  // id in 1..6; throws std::out_of_range otherwise.
  const JointConfig& joint(int id) const;
  // "3" or a joint's name -> its id; nullopt when no joint matches.
  std::optional<int> find_joint(std::string_view id_or_name) const;
  const Pose* find_pose(std::string_view name) const;
};

// Reads and validates a parameter file; throws ConfigError (every issue found) or, when the file
// cannot be read, ConfigError with that one issue.
Params load_params(const std::string& path);
// The same for text in memory; `source` is the name used in messages.
Params parse_params(std::string_view yaml_text, const std::string& source);

std::string_view to_string(PlantModel v);
std::string_view to_string(PlantPreset v);
std::string_view to_string(controller::ControllerType v);
std::string_view to_string(fractional::Method v);
std::string_view to_string(ShaperType v);  // the names used in the file ("zvd", "none", ...)

}  // namespace bolter::config
