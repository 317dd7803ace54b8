#include "units.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace bolter::plant::detail {
namespace {

const std::map<std::string, double>& table(Dim dim) {
  static const std::map<std::string, double> kNone{{"", 1.0}, {"-", 1.0}};
  static const std::map<std::string, double> kLength{{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}};
  static const std::map<std::string, double> kArea{{"m2", 1.0},    {"m^2", 1.0},  {"cm2", 1e-4},
                                                   {"cm^2", 1e-4}, {"mm2", 1e-6}, {"mm^2", 1e-6}};
  static const std::map<std::string, double> kVolume{{"m3", 1.0},   {"m^3", 1.0},  {"L", 1e-3},
                                                     {"l", 1e-3},   {"cm3", 1e-6}, {"cm^3", 1e-6},
                                                     {"mm3", 1e-9}, {"mm^3", 1e-9}};
  static const std::map<std::string, double> kPressure{
      {"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}, {"bar", 1e5}};
  static const std::map<std::string, double> kMass{{"kg", 1.0}, {"g", 1e-3}, {"t", 1e3}};
  static const std::map<std::string, double> kDensity{
      {"kg/m3", 1.0}, {"kg/m^3", 1.0}, {"g/cm3", 1e3}, {"g/cm^3", 1e3}};
  static const std::map<std::string, double> kFlowGain{{"m2/s", 1.0}, {"m^2/s", 1.0}};
  static const std::map<std::string, double> kRate{{"rad/s", 1.0}, {"Hz", 2.0 * std::numbers::pi}};
  static const std::map<std::string, double> kVelocityGain{{"1/s", 1.0}, {"s^-1", 1.0}};
  static const std::map<std::string, double> kTime{{"s", 1.0}, {"ms", 1e-3}};
  static const std::map<std::string, double> kForce{{"N", 1.0}, {"kN", 1e3}};
  static const std::map<std::string, double> kDamping{
      {"N*s/m", 1.0}, {"Ns/m", 1.0}, {"N s/m", 1.0}, {"kN*s/m", 1e3}};
  static const std::map<std::string, double> kStiffness{
      {"N/m", 1.0}, {"N/mm", 1e3}, {"kN/mm", 1e6}, {"MN/m", 1e6}};
  static const std::map<std::string, double> kConductance{
      {"m3/(s*Pa)", 1.0}, {"m^3/(s*Pa)", 1.0}, {"L/min/bar", 1e-3 / 60.0 / 1e5}};
  switch (dim) {
    case Dim::kDimensionless:
      return kNone;
    case Dim::kLength:
      return kLength;
    case Dim::kArea:
      return kArea;
    case Dim::kVolume:
      return kVolume;
    case Dim::kPressure:
      return kPressure;
    case Dim::kMass:
      return kMass;
    case Dim::kDensity:
      return kDensity;
    case Dim::kFlowGain:
      return kFlowGain;
    case Dim::kRate:
      return kRate;
    case Dim::kVelocityGain:
      return kVelocityGain;
    case Dim::kTime:
      return kTime;
    case Dim::kForce:
      return kForce;
    case Dim::kDamping:
      return kDamping;
    case Dim::kStiffness:
      return kStiffness;
    case Dim::kConductance:
      return kConductance;
  }
  return kNone;
}

std::string known_units(Dim dim) {
  std::string out;
  for (const auto& [u, f] : table(dim)) {
    if (u.empty()) continue;
    if (!out.empty()) out += ", ";
    out += u;
  }
  return out.empty() ? "none (dimensionless)" : out;
}

}  // namespace

double parse_quantity(const YAML::Node& node, Dim dim, const std::string& key) {
  if (!node.IsScalar())
    throw std::invalid_argument(key + ": expected a number or '<number> <unit>'");
  const std::string text = node.Scalar();
  std::istringstream in(text);
  double value = 0.0;
  if (!(in >> value)) {
    throw std::invalid_argument(key + ": '" + text + "' is not a number or '<number> <unit>'");
  }
  std::string unit;
  std::getline(in >> std::ws, unit);
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
  const auto& t = table(dim);
  double factor = 1.0;
  if (!unit.empty()) {
    const auto it = t.find(unit);
    if (it == t.end()) {
      throw std::invalid_argument(key + ": unknown unit '" + unit +
                                  "' (known: " + known_units(dim) + ")");
    }
    factor = it->second;
  }
  if (!std::isfinite(value)) throw std::invalid_argument(key + ": value is not finite");
  return value * factor;
}

}  // namespace bolter::plant::detail
