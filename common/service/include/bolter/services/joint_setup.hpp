#pragma once
// From one joint's parameter-file entry (bolter::config) to the objects the services run, in one
// place so that the plant emulator, the controller, the shaper and the system tests all build
// the same thing:
//
//   plant model (emulator)    linear: eq. 1 sampled exactly (DiscreteLinearPlant); the plant's
//                             input is the normalised valve command itself.
//                             nonlinear: NonlinearCylinder, common/plant's Table 1 cylinder
//                             (16 MPa supply, 1 mm spool travel) with the file's physical
//                             parameters on top and friction set for their damping ratio; the
//                             normalised command u maps to u * spool_max_m of spool travel.
//   load (emulator)           plant.load: a force (constant and a step) and a payload, on the
//                             emulated plant only (plant::LoadSpec, bolter/plant/load.hpp); the
//                             design model stays the unloaded one.
//   design model (controller) the LinearPlant of the joint per unit of normalised command
//                             (x gain_scale): the paper's eq. 1, Table 1, a custom one, or, for
//                             a nonlinear joint, the cylinder's small-signal model at its rest
//                             point at mid-stroke (plant::linearize_numerically, x spool_max_m).
//   controller                gains from the file, or a tuning spec resolved here by
//                             analysis::tune_fopd / tune_pd / tune_fopid / tune_pid; then checked
//                             by the exact stability analysis (analysis::analyze_stability).
//   feed-forward              controller.feedforward: the inverse of the design model's eq. 1
//                             (controller/feed_forward.hpp): 1/Kv and 2 zh/(wh Kv) always (a
//                             running controller may switch the mode), the file's mode on.
//   shaper                    none | a type designed on an explicit mode | "auto": designed on the
//                             dominant oscillatory mode of the continuous closed loop
//                             (analysis::design_shaper_for_loop).
// Every failure throws SetupError naming the joint and the problem.
#include <optional>
#include <stdexcept>
#include <string>

#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/config/params.hpp"
#include "bolter/controller/controller_params.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "bolter/shaping/shaper.hpp"
#include "bolter/simulation/joint_loop.hpp"

namespace bolter::services {

class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointSetup {
  int id = 0;
  std::string name;
  double ts_s = 1e-3;
  config::PlantModel model = config::PlantModel::kLinear;
  plant::LinearPlant design_plant;                         // per unit normalised command
  std::optional<plant::NonlinearCylinderParams> cylinder;  // model nonlinear, payload included
  plant::LoadSpec load;                                    // plant.load
  double load_moving_mass_kg = 0.0;  // linear model: m_t of the load path, payload (0: unknown)
  controller::ControllerParams controller;
  std::string gains_source;                   // "file" or the tuner's summary
  controller::FeedForwardParams feedforward;  // from design_plant, the file's mode
  std::optional<shaping::Shaper> shaper;
  std::string shaper_source;       // "none", "explicit", "auto (mode w = .., zeta = ..)"
  double shaper_tolerance = 0.05;  // the file's EI tolerance (a shaper designed later uses it)
  config::Timeouts timeouts;
};

// The section 3 tuner for a controller type on a design model (analysis::tune_fopd, tune_pd,
// tune_fopid, tune_pid; `integral` for the last two): the gains and a summary of what was achieved,
// or an error naming the spec (another type, an invalid or infeasible spec). Used by joint_setup
// and by parameter changes.
struct TunedGains {
  std::optional<controller::ControllerGains> gains;
  std::string error;    // when !gains
  std::string summary;  // "tuned for wcg .. rad/s, phase margin .. deg (achieved ..)"
};
TunedGains tuned_gains(const plant::LinearPlant& plant, controller::ControllerType type,
                       double wcg_rad_s, double phase_margin_deg,
                       const analysis::IntegralSpec& integral = {});

// The shaping library's type of a parameter file's shaper type (kNone has none: kZvd).
shaping::ShaperType shaping_type(config::ShaperType type);

// The design model of a joint (see above).
plant::LinearPlant design_plant_of(const config::JointConfig& joint);

// Builds everything; throws SetupError. Does not check stability (stability_of). The shaper is
// designed only when asked: "auto" needs a stable loop, and the controller, which does not shape,
// must be able to report an unstable gain set itself.
enum class WithShaper { kYes, kNo };
JointSetup joint_setup(const config::JointConfig& joint, WithShaper shaper = WithShaper::kYes);

// The exact stability analysis of the joint's continuous loop (design plant, gains).
analysis::StabilityReport stability_of(const JointSetup& setup);
// A one-line reason when unstable or marginal; empty when stable.
std::string instability_reason(const JointSetup& setup, const analysis::StabilityReport& report);

// The monolithic sampled loop of this joint (common/simulation) with the plant at rest at y0:
// the reference a lockstep distributed run must reproduce. Linear joints only.
simulation::JointLoopConfig loop_config(const JointSetup& setup, double initial_position);

// The initial plant positions: a named pose of the file, or mid-range of each joint's limits.
std::array<double, config::kJointCount> initial_positions(const config::Params& params,
                                                          const std::string& pose_name);

}  // namespace bolter::services
