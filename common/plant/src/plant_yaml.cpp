// Plant files (YAML). Exactly one of three sections:
//   linear:       {velocity_gain, omega_h, zeta_h}
//   coefficients: {k, a2, a1}                 K / (s (a2 s^2 + a1 s + 1)), as eq. 1 prints it
//   cylinder:     HydraulicCylinderParams fields without their unit suffix (stroke, bore, ...)
// The keys and intervals shared with the parameter files come from plant_fields.hpp.
// plus optional `name` and `description`. Unknown keys are errors (a typo must not silently
// fall back to a default).
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>

#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/plant_fields.hpp"
#include "units.hpp"

namespace bolter::plant {
namespace {

using detail::Dim;
using detail::parse_quantity;

void reject_unknown(const YAML::Node& map, const std::set<std::string>& known,
                    const std::string& where) {
  for (const auto& kv : map) {
    // A key that is a sequence or mapping (YAML allows "? [a, b]: 1") names nothing here.
    if (!kv.first.IsScalar()) throw std::invalid_argument(where + ": a key that is not a name");
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument(where + ": unknown key '" + key + "' (known: " + list + ")");
    }
  }
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// A quantity of the shared field `f` (by its file key), checked against the field's interval.
double field_value(const YAML::Node& n, const PlantField& f, Dim dim, const std::string& where) {
  const std::string key(f.file_key);
  const double v = parse_quantity(n, dim, where + "." + key);
  if (!f.contains(v)) {
    std::string interval = f.hi == detail::kInf
                               ? std::string(f.lo_closed ? ">= " : "> ") + num(f.lo)
                               : std::string("in ") + (f.lo_closed ? "[" : "(") + num(f.lo) + ", " +
                                     num(f.hi) + (f.hi_closed ? "]" : ")");
    throw std::invalid_argument(where + "." + key + " must be " + interval + ", got " + num(v));
  }
  return v;
}

double required(const YAML::Node& map, const PlantField& f, Dim dim, const std::string& where) {
  const YAML::Node n = map[std::string(f.file_key)];
  if (!n) throw std::invalid_argument(where + ": missing '" + std::string(f.file_key) + "'");
  return field_value(n, f, dim, where);
}

double required(const YAML::Node& map, const std::string& key, Dim dim, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n) throw std::invalid_argument(where + ": missing '" + key + "'");
  return parse_quantity(n, dim, where + "." + key);
}

std::set<std::string> file_keys(std::span<const PlantField> fields,
                                std::initializer_list<std::string> more) {
  std::set<std::string> out(more);
  for (const auto& f : fields) out.emplace(f.file_key);
  return out;
}

LinearPlant parse_linear(const YAML::Node& n) {
  reject_unknown(n, file_keys(kLinearFields, {}), "linear");
  LinearPlant p;
  p.velocity_gain = required(n, plant_field("velocity_gain"), Dim::kVelocityGain, "linear");
  p.omega_h = required(n, plant_field("omega_h_rad_s"), Dim::kRate, "linear");
  p.zeta_h = required(n, plant_field("zeta_h"), Dim::kDimensionless, "linear");
  return p;
}

LinearPlant parse_coefficients(const YAML::Node& n) {
  reject_unknown(n, {"k", "a2", "a1"}, "coefficients");
  const double k = required(n, "k", Dim::kVelocityGain, "coefficients");
  const double a2 = required(n, "a2", Dim::kDimensionless, "coefficients");
  const double a1 = required(n, "a1", Dim::kDimensionless, "coefficients");
  if (!(a2 > 0.0)) throw std::invalid_argument("coefficients.a2 must be > 0");
  if (!(a1 > 0.0)) throw std::invalid_argument("coefficients.a1 must be > 0");
  return LinearPlant::from_coefficients(k, a2, a1);
}

LinearPlant parse_cylinder(const YAML::Node& n) {
  HydraulicCylinderParams p;
  const std::string w = "cylinder";
  reject_unknown(
      n, file_keys(kCylinderFields, {"area", "total_volume", "flow_gain", "discharge_coefficient"}),
      w);
  const auto optional = [&](std::string_view key, Dim dim, double& out) {
    const PlantField& f = plant_field(key);
    if (const YAML::Node v = n[std::string(f.file_key)]) out = field_value(v, f, dim, w);
  };
  p.stroke_m = required(n, plant_field("stroke_m"), Dim::kLength, w);
  optional("bore_m", Dim::kLength, p.bore_m);
  optional("rod_m", Dim::kLength, p.rod_m);
  if (n["area"]) {
    const std::string a = n["area"].Scalar();
    if (a == "cap") {
      p.area = PistonArea::kCap;
    } else if (a == "annulus") {
      p.area = PistonArea::kAnnulus;
    } else {
      p.area = PistonArea::kExplicit;
      p.area_m2 = parse_quantity(n["area"], Dim::kArea, w + ".area (cap, annulus or an area)");
    }
  }
  if (n["total_volume"]) {
    p.total_volume_m3 = parse_quantity(n["total_volume"], Dim::kVolume, w + ".total_volume");
  }
  p.bulk_modulus_pa = required(n, plant_field("bulk_modulus_pa"), Dim::kPressure, w);
  p.mass_kg = required(n, plant_field("load_mass_kg"), Dim::kMass, w);
  if (n["flow_gain"]) {
    p.flow_gain_m2_s = parse_quantity(n["flow_gain"], Dim::kFlowGain, w + ".flow_gain");
  } else {
    if (n["discharge_coefficient"]) {
      p.discharge_coefficient = parse_quantity(n["discharge_coefficient"], Dim::kDimensionless,
                                               w + ".discharge_coefficient");
    }
    p.area_gradient_m = required(n, plant_field("valve_area_gradient_m"), Dim::kLength, w);
    p.valve_pressure_drop_pa =
        required(n, plant_field("valve_rated_pressure_drop_pa"), Dim::kPressure, w);
    p.density_kg_m3 = required(n, plant_field("oil_density_kg_m3"), Dim::kDensity, w);
  }
  p.damping_ratio = required(n, plant_field("damping_ratio"), Dim::kDimensionless, w);
  return derive_linear(p).plant;
}

}  // namespace

LinearPlant parse_plant_yaml(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument("a plant file must be a YAML mapping");
  reject_unknown(root, {"name", "description", "linear", "coefficients", "cylinder"}, "plant");
  const int sections =
      (root["linear"] ? 1 : 0) + (root["coefficients"] ? 1 : 0) + (root["cylinder"] ? 1 : 0);
  if (sections != 1) {
    throw std::invalid_argument(
        "a plant file needs exactly one of the sections linear, coefficients, cylinder");
  }
  LinearPlant p;
  try {
    if (root["linear"]) p = parse_linear(root["linear"]);
    if (root["coefficients"]) p = parse_coefficients(root["coefficients"]);
    if (root["cylinder"]) p = parse_cylinder(root["cylinder"]);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("malformed plant file: ") + e.what());
  }
  validate(p);
  return p;
}

}  // namespace bolter::plant
