#pragma once
// Quantities in plant files: a plain number is SI; a string "<number> <unit>" is converted with
// the unit table of the expected dimension. Anything else is an error naming the key.
#include <yaml-cpp/yaml.h>

#include <string>

namespace bolter::plant::detail {

enum class Dim {
  kDimensionless,
  kLength,
  kArea,
  kVolume,
  kPressure,
  kMass,
  kDensity,
  kFlowGain,
  kRate,
  kVelocityGain,
  kTime,
  kForce,
  kDamping,
  kStiffness,
  kConductance,
};

double parse_quantity(const YAML::Node& node, Dim dim, const std::string& key);

}  // namespace bolter::plant::detail
