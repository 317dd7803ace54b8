#pragma once
// External load on a joint: a force on the rod and a payload mass (both plant models).
//
// Eq. 1 with the load term (the paper's F; Merritt, Hydraulic Control Systems, 1967, ch. 5):
//   flow      Q_L = K_q x_v - K_c p_L                          (valve linearised at its null)
//   continuity Q_L = A s X + C_tp p_L + (V_t / (4 beta_e)) s p_L   (leakage C_tp, compression)
//   force     A p_L = m_t s^2 X + B s X + F                    (F opposes extension)
// With K_ce = K_c + C_tp (the total flow-pressure coefficient: valve slope dQ/dp_L plus leakage)
// eliminate p_L = (K_q x_v - A s X) / (K_ce + V_t s/(4 beta_e)) from the force balance:
//   A (K_q x_v - A s X) = (K_ce + V_t s/(4 beta_e)) (m_t s^2 X + B s X + F)
// For B K_ce / A^2 << 1 (the friction-free form eq. 1 uses) and dividing by A^2:
//   X = [ (K_q/A) X_v - (K_ce/A^2)(1 + V_t s / (4 beta_e K_ce)) F ]
//       / ( s (s^2/omega_h^2 + 2 zeta_h s/omega_h + 1) )
//   omega_h^2 = 4 beta_e A^2 / (V_t m_t),   zeta_h = (K_ce/A) sqrt(beta_e m_t / V_t)
// The load path needs K_ce/A^2 and V_t/(4 beta_e K_ce); both follow from the plant's own
// omega_h, zeta_h (B = 0) and the moving mass m_t, without A, V_t or beta_e:
//   sqrt(V_t/(beta_e m_t)) = 2 A / (omega_h m_t)  ->  K_ce/A^2 = 2 zeta_h / (omega_h m_t)
//   V_t / (4 beta_e K_ce) = 1 / (omega_h^2 m_t (K_ce/A^2)) = 1 / (2 zeta_h omega_h)
// so X/F = -(1/m_t) (s + 2 zeta_h omega_h) / (s (s^2 + 2 zeta_h omega_h s + omega_h^2)): at high
// frequency -1/(m_t s^2), the force accelerating the bare mass, as it must.
// A payload m adds to m_t: omega_h ~ 1/sqrt(m_t) and zeta_h ~ sqrt(m_t) (K_ce-dominated damping),
// Kv = K_q/A unchanged.
//
// Sign: the parameter files and NonlinearCylinderParams::external_force_n count a force that
// extends the rod as positive, so the paper's F is -force here.
#include <cmath>

#include "bolter/plant/linear_plant.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bolter::plant {

// A constant force, a step change of it at a given time, and a payload mass.
struct LoadSpec {
  double force_n = 0.0;          // from t = 0, positive extends
  double step_time_s = 0.0;      // when step_force_n is added (from the start of the run)
  double step_force_n = 0.0;     // added at step_time_s
  double payload_mass_kg = 0.0;  // added to the moving mass

  bool any() const noexcept {
    return force_n != 0.0 || step_force_n != 0.0 || payload_mass_kg != 0.0;
  }
  // The force (N) at time t (s).
  double force_at(double t_s) const noexcept {
    return force_n + (step_force_n != 0.0 && t_s >= step_time_s ? step_force_n : 0.0);
  }
};

// Throws std::invalid_argument naming the bad field (non-finite, negative mass or time).
void validate(const LoadSpec& load);

// The load path of eq. 1 for a plant with moving mass m_t (above): position per force.
struct LinearLoadPath {
  double compliance_m_s_n = 0.0;  // K_ce / A^2 = 2 zeta_h / (omega_h m_t), (m/s) per N
  double lead_s = 0.0;            // V_t / (4 beta_e K_ce) = 1 / (2 zeta_h omega_h)
};
LinearLoadPath linear_load_path(const LinearPlant& plant, double moving_mass_kg);

// The linear plant with its moving mass m_t changed to m: omega_h sqrt(m_t/m) (the oil spring
// on another mass), zeta_h sqrt(m/m_t), Kv unchanged.
LinearPlant at_moving_mass(const LinearPlant& plant, double moving_mass_kg, double mass_kg);
// The linear plant with a payload on a moving mass m_t: at_moving_mass(m_t + payload).
LinearPlant with_payload(const LinearPlant& plant, double moving_mass_kg, double payload_kg);
// The cylinder with the payload added to mass_kg and the constant force as external_force_n
// (on top of what the parameters already carry).
NonlinearCylinderParams with_load(NonlinearCylinderParams p, const LoadSpec& load);

// Closed-loop steady state of eq. 1 + load under u = Kp (r - x) (u in the plant's input unit):
// the final-value theorem on E = R - X with a constant paper-F gives e_ss = F (K_ce/A^2) / (Kp Kv)
// (load_test.cpp derives it). force_n here is the parameter-file sign (extending positive).
inline double p_control_steady_error(double force_n, double kp, const LinearPlant& plant,
                                     double moving_mass_kg) {
  return -force_n * linear_load_path(plant, moving_mass_kg).compliance_m_s_n /
         (kp * plant.velocity_gain);
}

}  // namespace bolter::plant
