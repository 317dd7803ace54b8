#pragma once
// The linear valve-controlled cylinder (eq. 1, linear_plant.hpp) derived from physical
// parameters, the two presets and plant files. All quantities SI.
//
//   A_p   effective piston area: the cap (bore) area pi D^2/4, the annulus pi (D^2 - d^2)/4, or
//         an explicit value
//   V_t   total compressed volume, default stroke * A_p (what eq. 1 implies, see README)
//   k_q   valve flow gain, m^3/s per m of spool travel (so the plant input is the spool position
//         in m and Kv has units 1/s). Either given, or from the orifice equation of a critically
//         lapped 4-way valve, each metering edge passing Q = Cd w x_v sqrt(2 dp_edge / rho):
//         with the valve drop dp split over the two edges (dp_edge = dp/2),
//             k_q = Cd w sqrt(dp / rho)
//   omega_h = sqrt(4 beta_e A_p^2 / (V_t m_t)),   Kv = k_q / A_p,   zeta_h given.
//
// Bad input (NaN, zero, negative, rod >= bore) -> std::invalid_argument naming the parameter.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bolter/plant/linear_plant.hpp"

namespace bolter::plant {

enum class PistonArea { kCap, kAnnulus, kExplicit };

struct HydraulicCylinderParams {
  double stroke_m = 0.0;  // L
  double bore_m = 0.0;    // D
  double rod_m = 0.0;     // d (0 allowed with PistonArea::kCap)
  PistonArea area = PistonArea::kAnnulus;
  double area_m2 = 0.0;                   // A_p when area == kExplicit
  std::optional<double> total_volume_m3;  // V_t; default stroke * A_p
  double bulk_modulus_pa = 0.0;           // beta_e
  double mass_kg = 0.0;                   // m_t
  std::optional<double> flow_gain_m2_s;   // k_q; default from the orifice equation below
  double discharge_coefficient = 0.62;    // Cd (sharp-edged orifice)
  double area_gradient_m = 0.0;           // w (Table 1's c_w)
  double valve_pressure_drop_pa = 0.0;    // dp over both metering edges
  double density_kg_m3 = 0.0;             // rho
  double damping_ratio = 0.0;             // zeta_h
};

struct LinearDerivation {
  double piston_area_m2 = 0.0;
  double total_volume_m3 = 0.0;
  double flow_gain_m2_s = 0.0;
  double omega_h_rad_s = 0.0;
  double velocity_gain_per_s = 0.0;
  double damping_ratio = 0.0;
  LinearPlant plant;
};

LinearDerivation derive_linear(const HydraulicCylinderParams& p);

// Throws std::invalid_argument if Kv, omega_h or zeta_h is not finite and > 0.
void validate(const LinearPlant& plant);

// Eq. 1's last line exactly: 45.1 / (s (s^2/436.81 + 0.04 s + 1)) -> omega_h = 20.9 rad/s,
// zeta_h = 0.04 * 20.9 / 2 = 0.418 (not the 0.4 of its first line: the 0.04 is rounded).
LinearPlant paper_plant();
// Table 1's physical parameters (the choices made for the unspecified ones are in the README).
HydraulicCylinderParams table1_params();
LinearPlant table1_plant();

std::vector<std::string> plant_preset_names();  // {"paper", "table1"}
// A preset by name; throws std::invalid_argument listing the known names.
LinearPlant plant_preset(std::string_view name);
// A preset name or a YAML plant file (see README for the schema); throws on any problem.
LinearPlant plant_from_spec(const std::string& spec);
LinearPlant load_plant_file(const std::string& path);
LinearPlant parse_plant_yaml(const std::string& text);

}  // namespace bolter::plant
