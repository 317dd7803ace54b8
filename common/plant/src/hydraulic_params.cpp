#include "bolter/plant/hydraulic_params.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "bolter/plant/table1.hpp"

namespace bolter::plant {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void require_positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string("hydraulic cylinder: ") + name +
                                " must be finite and > 0, got " + num(v));
  }
}

}  // namespace

LinearDerivation derive_linear(const HydraulicCylinderParams& p) {
  LinearDerivation d;
  require_positive(p.stroke_m, "stroke_m");
  switch (p.area) {
    case PistonArea::kCap:
      require_positive(p.bore_m, "bore_m");
      d.piston_area_m2 = std::numbers::pi / 4.0 * p.bore_m * p.bore_m;
      break;
    case PistonArea::kAnnulus:
      require_positive(p.bore_m, "bore_m");
      require_positive(p.rod_m, "rod_m");
      if (!(p.rod_m < p.bore_m)) {
        throw std::invalid_argument("hydraulic cylinder: rod_m (" + num(p.rod_m) +
                                    ") must be smaller than bore_m (" + num(p.bore_m) + ")");
      }
      d.piston_area_m2 = std::numbers::pi / 4.0 * (p.bore_m * p.bore_m - p.rod_m * p.rod_m);
      break;
    case PistonArea::kExplicit:
      require_positive(p.area_m2, "area_m2");
      d.piston_area_m2 = p.area_m2;
      break;
  }
  if (p.total_volume_m3) {
    require_positive(*p.total_volume_m3, "total_volume_m3");
    d.total_volume_m3 = *p.total_volume_m3;
  } else {
    d.total_volume_m3 = p.stroke_m * d.piston_area_m2;
  }
  require_positive(p.bulk_modulus_pa, "bulk_modulus_pa");
  require_positive(p.mass_kg, "mass_kg");
  if (p.flow_gain_m2_s) {
    require_positive(*p.flow_gain_m2_s, "flow_gain_m2_s");
    d.flow_gain_m2_s = *p.flow_gain_m2_s;
  } else {
    require_positive(p.discharge_coefficient, "discharge_coefficient");
    if (p.discharge_coefficient > 1.0) {
      throw std::invalid_argument("hydraulic cylinder: discharge_coefficient must be <= 1, got " +
                                  num(p.discharge_coefficient));
    }
    require_positive(p.area_gradient_m, "area_gradient_m");
    require_positive(p.valve_pressure_drop_pa, "valve_pressure_drop_pa");
    require_positive(p.density_kg_m3, "density_kg_m3");
    d.flow_gain_m2_s = p.discharge_coefficient * p.area_gradient_m *
                       std::sqrt(p.valve_pressure_drop_pa / p.density_kg_m3);
  }
  require_positive(p.damping_ratio, "damping_ratio");
  const double a = d.piston_area_m2;
  d.omega_h_rad_s = std::sqrt(4.0 * p.bulk_modulus_pa * a * a / (d.total_volume_m3 * p.mass_kg));
  d.velocity_gain_per_s = d.flow_gain_m2_s / a;
  d.damping_ratio = p.damping_ratio;
  d.plant.velocity_gain = d.velocity_gain_per_s;
  d.plant.omega_h = d.omega_h_rad_s;
  d.plant.zeta_h = d.damping_ratio;
  return d;
}

void validate(const LinearPlant& plant) {
  const auto check = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("linear plant: ") + name +
                                  " must be finite and > 0, got " + num(v));
    }
  };
  check(plant.velocity_gain, "velocity_gain");
  check(plant.omega_h, "omega_h");
  check(plant.zeta_h, "zeta_h");
}

LinearPlant paper_plant() { return LinearPlant::from_coefficients(45.1, 1.0 / 436.81, 0.04); }

HydraulicCylinderParams table1_params() {
  HydraulicCylinderParams p;
  p.stroke_m = table1::kStrokeM;
  p.bore_m = table1::kBoreM;
  p.rod_m = table1::kRodM;
  // Eq. 1's 3434e-6 m^2 is the annulus pi/4 (D^2 - d^2) evaluated with pi = 3.14 (3434.4 mm^2;
  // with the true pi it is 3436.1 mm^2), so the rod side is the working area the paper used.
  p.area = PistonArea::kAnnulus;
  p.bulk_modulus_pa = table1::kBulkModulusPa;
  p.mass_kg = table1::kLoadMassKg;
  // k_q from the area gradient, the rated drop, the density and Cd = 0.62 (not in Table 1; the
  // usual sharp-edged value).
  p.discharge_coefficient = 0.62;
  p.area_gradient_m = table1::kValveAreaGradientM;
  p.valve_pressure_drop_pa = table1::kValveRatedPressureDropPa;
  p.density_kg_m3 = table1::kOilDensityKgM3;
  // Given (not derivable from Table 1: no leakage or friction data).
  p.damping_ratio = table1::kDampingRatio;
  return p;
}

LinearPlant table1_plant() { return derive_linear(table1_params()).plant; }

std::vector<std::string> plant_preset_names() { return {"paper", "table1"}; }

LinearPlant plant_preset(std::string_view name) {
  if (name == "paper") return paper_plant();
  if (name == "table1") return table1_plant();
  throw std::invalid_argument("unknown plant preset '" + std::string(name) +
                              "' (known: paper, table1, or a YAML file path)");
}

LinearPlant plant_from_spec(const std::string& spec) {
  for (const std::string& n : plant_preset_names()) {
    if (spec == n) return plant_preset(spec);
  }
  return load_plant_file(spec);
}

LinearPlant load_plant_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument("plant file '" + path +
                                "' cannot be read (and is not a preset: paper, table1)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_plant_yaml(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("plant file '" + path + "': " + e.what());
  }
}

}  // namespace bolter::plant
