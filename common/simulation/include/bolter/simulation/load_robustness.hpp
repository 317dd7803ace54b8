#pragma once
// The load-robustness grid: the three laws (PD, FO-PD^mu, FO-PI^lambda D^mu), each tuned ONCE on
// the nominal plant by section 3's constraints (phase margin, flat phase and |L| = 1 at the gain
// crossover; the integral's corner for FO-PI^lambda D^mu), with and without a ZVD shaper and
// with and without the velocity feed-forward, run through the sampled loop (JointLoop) on eq. 1
// and on the nonlinear cylinder, with the payload and the plant gain changed:
//
//   payload  the moving mass m = s m_t (s = payload scale, m_t = Table 1's load mass 2000 kg).
//            Eq. 1: omega_h^2 = 4 beta_e A^2 / (V_t m) and zeta_h = (K_ce/A) sqrt(beta_e m / V_t)
//            (plant/load.hpp), so omega_h ~ 1/sqrt(m), zeta_h ~ sqrt(m), Kv = K_q/A unchanged:
//            omega_h / sqrt(s), zeta_h sqrt(s) (plant::with_payload for s >= 1; the same
//            relation below). Cylinder: its mass parameter m s (its own physics then decides:
//            omega_h ~ 1/sqrt(m) as eq. 1, but its damping is the friction B's,
//            zeta ~ B sqrt(V_t / (beta_e m)) / (2 A), which falls as the mass grows).
//   gain     Kv x g. Eq. 1: velocity_gain x g. Cylinder: the valve's area gradient x g (the flow
//            gain k_q = Cd w sqrt((p_s - p_t)/rho) is proportional to it, Kv = k_q / A).
//
// The command is the services' normalised valve command (opening = u x spool_max_m), so the
// nominal eq. 1 is the paper's per m of opening times spool_max_m (the small-signal model of the
// paper-equivalent cylinder, plant::paper_equivalent_cylinder, per unit command: the same plant,
// so one tuning serves both), and the controller's output is limited to the valve's travel
// [-1, 1] on both plants.
//
// Per case: a move of move_m from mid-stroke along the planner's jerk-limited profile
// (planner::JerkProfile::rest_to_rest), recorded for the profile plus settle_s, gives overshoot
// and 2 % settling time (metrics::step_metrics, times from the start of the move), the tracking
// RMS against the planner's setpoint while the profile runs (metrics::tracking_error) and the
// final positioning error (target - y at the end); a hold at mid-stroke with a constant force
// load_force_n from t = 0 gives the steady-state error under load (r - y after load_hold_s). The
// hold does not depend on the shaper or the feed-forward (a constant setpoint has no velocity and
// passes the unit-DC-gain shaper unchanged), so it runs once per law, plant, payload and gain.
// No DDS.
#include <optional>
#include <string>
#include <vector>

#include "bolter/analysis/tuning.hpp"
#include "bolter/controller/gains.hpp"
#include "bolter/planner/profile.hpp"
#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::simulation {

enum class Law { kPd, kFoPd, kFoPid };
enum class PlantKind { kLinear, kNonlinear };
std::string law_name(Law law);           // "PD", "FO-PD", "FO-PID"
std::string plant_name(PlantKind kind);  // "linear", "nonlinear"

struct LoadGridSpec {
  // Section 3's spec (the project's default: bolter-analyze paper's w_cg and phase margin, the
  // parameter schema's integral corner ratio 10 and order 1).
  double wcg_rad_s = 15.0;
  double phase_margin_deg = 60.0;
  analysis::IntegralSpec integral{};
  std::vector<Law> laws{Law::kPd, Law::kFoPd, Law::kFoPid};
  std::vector<bool> zvd{false, true};
  std::vector<bool> feedforward{false, true};
  std::vector<PlantKind> plants{PlantKind::kLinear, PlantKind::kNonlinear};
  std::vector<double> payload_scales{0.5, 1.0, 1.5};
  std::vector<double> gain_scales{0.7, 1.0, 1.3};
  double ts_s = 1e-3;
  double move_m = 0.05;
  // Within the valve: the feed-forward of 0.025 m/s is 0.55 of full opening at the nominal gain.
  planner::ProfileLimits limits{0.025, 0.25, 5.0};
  double settle_s = 3.0;
  double load_force_n = 1500.0;  // extends the rod (the parameter files' sign)
  double load_hold_s = 20.0;
};

struct LoadCase {
  Law law = Law::kPd;
  bool zvd = false;
  bool feedforward = false;
  PlantKind plant = PlantKind::kLinear;
  double payload_scale = 1.0;
  double gain_scale = 1.0;
};

struct LoadMetrics {
  double overshoot_pct = 0.0;
  std::optional<double> settling_time_s;  // 2 %, from the start of the move; empty: not settled
  double tracking_rms_m = 0.0;            // planner setpoint - y while the profile runs
  double final_error_m = 0.0;             // target - y at the end of the record
  double load_error_m = 0.0;              // r - y after the hold under the constant force
  bool finite = false;                    // every sample of both runs finite
};

struct LoadResult {
  LoadCase c;
  LoadMetrics m;
};

// A law as tuned on the nominal plant, and the ZVD designed on its nominal closed loop's dominant
// oscillatory mode (analysis::design_shaper_for_loop): the shaper the grid's ZVD cases use.
struct TunedLaw {
  Law law = Law::kPd;
  analysis::TuningResult tuning;
  std::optional<shaping::Shaper> zvd;  // empty when the nominal loop has no oscillatory mode
};

struct LoadGrid {
  LoadGridSpec spec;
  plant::LinearPlant nominal;               // eq. 1 per unit command
  plant::NonlinearCylinderParams cylinder;  // nominal cylinder
  double moving_mass_kg = 0.0;              // m_t
  double move_duration_s = 0.0;             // the profile's
  std::vector<TunedLaw> laws;
  std::vector<LoadResult> results;  // laws x plants x payloads x gains x zvd x feedforward
  // The case's result; throws std::out_of_range when the grid does not have it.
  const LoadResult& at(const LoadCase& c) const;
};

// Throws std::invalid_argument naming the problem: an empty or non-finite grid axis, a payload
// or gain scale <= 0, a move or time that is not finite and > 0, a spec a law cannot be tuned
// to (infeasible, with the tuner's reason).
LoadGrid run_load_grid(const LoadGridSpec& spec = {});

}  // namespace bolter::simulation
