#pragma once
// Descriptors of the plant parameters that both file formats hold: the parameter files'
// `plant.physical` / `plant.linear` maps (common/config, keys with unit suffixes) and the plant
// files' `cylinder` / `linear` sections (plant_yaml.cpp, keys without them). One entry per
// parameter: both keys, unit, admissible interval, default and a one-line description. Plain
// data (no YAML), so the plant library and the configuration schema read the same list.
#include <array>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "bolter/plant/table1.hpp"

namespace bolter::plant {

struct PlantField {
  std::string_view key;       // parameter files (unit in the name)
  std::string_view file_key;  // plant files
  std::string_view unit;
  double lo;  // admissible interval lo..hi, each end open or closed
  double hi;
  bool lo_closed;
  bool hi_closed;
  double default_value;  // Table 1 for the physical fields; NaN: no default
  std::string_view doc;

  constexpr bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
};

namespace detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace detail

// Table 1's cylinder (PhysicalParams in common/config, HydraulicCylinderParams here).
inline constexpr std::array<PlantField, 9> kCylinderFields{{
    {"stroke_m", "stroke", "m", 0.0, detail::kInf, false, false, table1::kStrokeM,
     "cylinder stroke L"},
    {"bore_m", "bore", "m", 0.0, detail::kInf, false, false, table1::kBoreM, "cylinder bore D"},
    {"rod_m", "rod", "m", 0.0, detail::kInf, false, false, table1::kRodM,
     "piston rod diameter d, below the bore"},
    {"load_mass_kg", "mass", "kg", 0.0, detail::kInf, false, false, table1::kLoadMassKg,
     "drive equivalent load m_t"},
    {"bulk_modulus_pa", "bulk_modulus", "Pa", 0.0, detail::kInf, false, false,
     table1::kBulkModulusPa, "oil effective bulk modulus beta_e"},
    {"damping_ratio", "damping_ratio", "-", 0.0, 10.0, false, false, table1::kDampingRatio,
     "hydraulic damping ratio xi_h"},
    {"valve_area_gradient_m", "area_gradient", "m", 0.0, detail::kInf, false, false,
     table1::kValveAreaGradientM, "spool area gradient c_w (m^2 per m of spool travel)"},
    {"valve_rated_pressure_drop_pa", "valve_pressure_drop", "Pa", 0.0, detail::kInf, false, false,
     table1::kValveRatedPressureDropPa, "rated pressure drop across the valve"},
    {"oil_density_kg_m3", "density", "kg/m^3", 0.0, detail::kInf, false, false,
     table1::kOilDensityKgM3, "oil density rho"},
}};

// Eq. 1's three coefficients (LinearPlant).
inline constexpr std::array<PlantField, 3> kLinearFields{{
    {"velocity_gain", "velocity_gain", "1/s", 0.0, detail::kInf, false, false, detail::kNaN,
     "velocity gain Kv"},
    {"omega_h_rad_s", "omega_h", "rad/s", 0.0, detail::kInf, false, false, detail::kNaN,
     "hydraulic natural frequency omega_h"},
    {"zeta_h", "zeta_h", "-", 0.0, 10.0, false, false, detail::kNaN,
     "hydraulic damping ratio zeta_h"},
}};

// The entry with parameter-file key `key`; a name not in the lists is a programming error.
constexpr const PlantField& plant_field(std::string_view key) {
  for (const auto& f : kCylinderFields) {
    if (f.key == key) return f;
  }
  for (const auto& f : kLinearFields) {
    if (f.key == key) return f;
  }
  throw std::invalid_argument("plant_field: unknown key");  // a compile error in constexpr use
}

}  // namespace bolter::plant
