#pragma once
// Nonlinear time-domain model of one valve-controlled cylinder, for the plant emulator.
// Equations (SI; README.md derives the linearisation):
//
//   command u: spool position command in m (the same input unit as LinearPlant), normalised
//     c = clamp(u / x_v,max, -1, 1)
//   spool s (normalised, |s| <= 1): ideal s = c | first order tau s' = c - s |
//     second order s'' = w_v^2 (c - s) - 2 z_v w_v s'   (position clamped to [-1, 1], rate reset)
//   opening x_e = x_v,max sgn(s) max(|s| - db, 0) / (1 - db)      (db: optional deadband)
//   orifice  Q(area, dp) = Cd area sqrt(2/rho) phi(dp),  phi(dp) = dp / sqrt(|dp| + p_tr)
//     (= sgn(dp) sqrt|dp| (1 + O(p_tr/|dp|)); p_tr regularises the infinite slope at dp = 0)
//   x_e > 0: P->A and B->T open with area w x_e; x_e < 0: P->B and A->T with area w |x_e|
//   laminar leakage G from each port to P and to T, cross-piston leakage C_ip (A->B)
//   Q_A = Q(w x_e+, p_s - p_a) - Q(w x_e-, p_a - p_t) + G (p_s - p_a) - G (p_a - p_t) - C_ip (p_a -
//   p_b) Q_B = Q(w x_e-, p_s - p_b) - Q(w x_e+, p_b - p_t) + G (p_s - p_b) - G (p_b - p_t) + C_ip
//   (p_a - p_b) chambers p_a' = beta / V_a(x) (Q_A - A_a v),  V_a = V_a0 + A_a x
//            p_b' = beta / V_b(x) (Q_B + A_b v),  V_b = V_b0 + A_b (L - x)
//   piston   m v' = A_a p_a - A_b p_b - B v + F_ext + F_stop,   x' = v,   0 <= x <= L
//   end stops: kClamp (after every substep x is clamped to [0, L] and a velocity into the stop is
//     zeroed: a perfectly plastic stop) or kStiffContact (penalty F_stop = -k (x - L) - c v
//     beyond the end, only pushing outwards).
//   pressures are floored at 0 (gauge) after each substep: a crude cavitation limit.
//
// Integration: classical RK4 with `substeps` equal substeps per step(u, dt). Deterministic: the
// result depends only on the parameters, the state and the inputs (no hidden or global state),
// so a distributed emulator and a monolithic simulation built on this class agree bit for bit.
#include <array>
#include <cstddef>

#include "bolter/plant/table1.hpp"

namespace bolter::plant {

enum class SpoolModel { kIdeal, kFirstOrder, kSecondOrder };
enum class EndStopModel { kClamp, kStiffContact };

struct NonlinearCylinderParams {
  // geometry
  double stroke_m = table1::kStrokeM;
  double area_a_m2 = 5.0265e-3;    // cap side (bore)
  double area_b_m2 = 3.4361e-3;    // rod side (annulus)
  double dead_volume_a_m3 = 5e-4;  // lines and end volume at x = 0
  double dead_volume_b_m3 = 5e-4;  // at x = L
  // fluid and load
  double bulk_modulus_pa = table1::kBulkModulusPa;
  double density_kg_m3 = table1::kOilDensityKgM3;
  double mass_kg = table1::kLoadMassKg;
  double viscous_friction_n_s_m = 0.0;  // B
  double external_force_n = 0.0;        // constant load, positive extends
  // valve
  SpoolModel spool = SpoolModel::kFirstOrder;
  double spool_time_constant_s = 0.005;                  // first order
  double spool_natural_freq_rad_s = 250;                 // second order
  double spool_damping = 0.7;                            // second order
  double spool_max_m = 1e-3;                             // x_v,max: spool travel at full command
  double area_gradient_m = table1::kValveAreaGradientM;  // w
  double discharge_coefficient = 0.62;                   // Cd
  double deadband = 0.0;                    // fraction of spool travel without flow, [0, 1)
  double leakage_m3_s_pa = 1e-12;           // G per port to P and to T (also fixes null pressures)
  double cross_port_leakage_m3_s_pa = 0.0;  // C_ip
  double transition_pressure_pa = 1e5;      // p_tr
  double supply_pressure_pa = 16e6;
  double tank_pressure_pa = 0.0;
  // end stops
  EndStopModel end_stop = EndStopModel::kClamp;
  double contact_stiffness_n_m = 1e8;
  double contact_damping_n_s_m = 1e5;
  // numerics and start
  int substeps = 4;
  double initial_position_m = 0.55;
};

// Throws std::invalid_argument naming the first bad field.
void validate(const NonlinearCylinderParams& p);

struct CylinderState {
  double spool = 0.0;       // normalised position s
  double spool_rate = 0.0;  // ds/dt (second-order spool only), 1/s
  double position = 0.0;    // x, m from the retracted stop
  double velocity = 0.0;    // m/s
  double pressure_a = 0.0;  // Pa (gauge)
  double pressure_b = 0.0;
};

class NonlinearCylinder {
 public:
  // Validates (throws std::invalid_argument) and starts at rest (see reset()).
  explicit NonlinearCylinder(const NonlinearCylinderParams& params);

  // At rest at initial_position_m: v = 0, spool and pressures at the equilibrium that holds the
  // piston still (rest_state()); with a deadband or no equilibrium, centred spool and the null
  // pressures (p_s + p_t)/2.
  void reset();
  void set_state(const CylinderState& s) noexcept { state_ = s; }

  // Advance by dt with the command u (m of spool) held; returns the position (m).
  double step(double command_m, double dt_s) noexcept;

  // The right-hand side at state s (pure; the end-stop clamp and the pressure floor act between
  // substeps and are not part of it).
  CylinderState derivatives(const CylinderState& s, double command_m) const noexcept;
  // Chamber inflows (m^3/s) for a given spool opening (m), pressures: the valve part of the RHS.
  std::array<double, 2> chamber_flows(double opening_m, double pa, double pb) const noexcept;
  double opening_m(double spool) const noexcept;  // x_e

  // The external force from the next step on (a load that changes during a run).
  void set_external_force(double force_n) noexcept { p_.external_force_n = force_n; }
  // The moving mass from the next step on (a payload that changes during a run); a mass that is
  // not finite and > 0 is ignored (the caller validates).
  void set_mass(double mass_kg) noexcept {
    if (mass_kg > 0.0 && mass_kg < 1e300) {
      p_.mass_kg = mass_kg;
      inv_mass_ = 1.0 / mass_kg;
    }
  }

  const CylinderState& state() const noexcept { return state_; }
  double position() const noexcept { return state_.position; }
  const NonlinearCylinderParams& params() const noexcept { return p_; }

 private:
  friend class SixJointPlant;  // interleaves the RK4 stages of its joints
  CylinderState rhs(const CylinderState& s, double command_m) const noexcept;
  void begin_substep(double command_m) noexcept;
  void finish_substep(const CylinderState& k1, const CylinderState& k2, const CylinderState& k3,
                      const CylinderState& k4, double h) noexcept;
  void apply_constraints() noexcept;

  NonlinearCylinderParams p_;
  CylinderState state_{};
  double orifice_k_ = 0.0;      // Cd w sqrt(2/rho)
  double inv_mass_ = 0.0;       // 1/m
  double inv_spool_max_ = 0.0;  // 1/x_v,max
  double opening_scale_ = 0.0;  // x_v,max / (1 - db)
};

// Six joints, each with its own parameters, stepped together (the emulator's plant). When all
// joints use the same number of substeps the RK4 stages of the six joints are computed side by
// side (independent dependency chains the CPU can overlap); the arithmetic of each joint is
// unchanged, so every joint's trajectory is bit-identical to a lone NonlinearCylinder's.
class SixJointPlant {
 public:
  static constexpr std::size_t kJoints = 6;
  explicit SixJointPlant(const std::array<NonlinearCylinderParams, kJoints>& params);
  const std::array<double, kJoints>& step(const std::array<double, kJoints>& commands_m,
                                          double dt_s) noexcept;
  void reset();
  const std::array<double, kJoints>& positions() const noexcept { return positions_; }
  NonlinearCylinder& joint(std::size_t i) { return joints_[i]; }
  const NonlinearCylinder& joint(std::size_t i) const { return joints_[i]; }

 private:
  std::array<NonlinearCylinder, kJoints> joints_;
  std::array<double, kJoints> positions_{};
};

}  // namespace bolter::plant
