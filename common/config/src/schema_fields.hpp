#pragma once
// The schema's typed tables: each entry is a ParamInfo plus the accessor of the struct field it
// fills, so parsing, range checks and defaults are loops over one declaration per parameter.
#include <optional>
#include <span>
#include <type_traits>

#include "bolter/config/params.hpp"
#include "bolter/config/schema.hpp"
#include "yaml_reader.hpp"

namespace bolter::config::schema {

template <typename S>
struct Field {
  ParamInfo info;
  double (*get)(const S&);
  void (*set)(S&, double);
};

std::span<const Field<JointConfig>> joint_fields();  // sample_time_s (and name: kText)
std::span<const Field<PlantConfig>> plant_fields();
std::span<const Field<plant::LinearPlant>> linear_fields();
std::span<const Field<PhysicalParams>> physical_fields();
std::span<const Field<LoadConfig>> load_fields();
std::span<const Field<ControllerConfig>> controller_fields();  // type, force_unstable
std::span<const Field<controller::ControllerGains>> gain_fields();
std::span<const Field<TuningSpec>> tuning_fields();
std::span<const Field<controller::FractionalApproximation>> approximation_fields();
std::span<const Field<ControllerConfig>> output_limit_fields();
std::span<const Field<ShaperConfig>> shaper_fields();  // type, tolerance (and design: kText)
std::span<const Field<ShaperMode>> mode_fields();
std::span<const Field<JointLimits>> limit_fields();
std::span<const Field<Timeouts>> timeout_fields();
std::span<const Field<PlannerConfig>> planner_fields();  // the top-level planner: section
std::span<const Field<GravityConfig>> gravity_fields();  // the top-level gravity: section

std::span<const ChoiceName> controller_type_choices();

// The keys a section's map may hold (its entries' keys).
template <typename S>
std::vector<std::string_view> keys_of(std::span<const Field<S>> fields) {
  std::vector<std::string_view> keys;
  for (const auto& f : fields) keys.push_back(f.info.key);
  return keys;
}

template <typename S>
void apply_defaults(std::span<const Field<S>> fields, S& out) {
  for (const auto& f : fields) {
    if (f.info.type != ParamType::kText && f.info.has_default()) f.set(out, f.info.default_value);
  }
}

// Reads one entry from the layers into `out`; false when it is missing-but-required or bad.
template <typename S>
bool read_field(yaml::Ctx& ctx, const yaml::Layers& ls, const Field<S>& f, S& out, double ts,
                bool required) {
  const auto found = yaml::find(ls, f.info.key);
  if (!found) {
    if (required) yaml::report_missing(ctx, ls, f.info.key);
    return !required;
  }
  const auto v = yaml::as_value(ctx, *found, f.info, ts);
  if (v) f.set(out, *v);
  return v.has_value();
}

enum class Requirement { kAsDeclared, kAllRequired };

// Defaults, then every (non-text) entry of the section; false if any was missing or bad.
template <typename S>
bool read_fields(yaml::Ctx& ctx, const yaml::Layers& ls, std::span<const Field<S>> fields, S& out,
                 double ts, Requirement req = Requirement::kAsDeclared) {
  bool ok = true;
  for (const auto& f : fields) {
    if (f.info.type == ParamType::kText) continue;
    const bool required = req == Requirement::kAllRequired || f.info.need == Need::kRequired;
    ok = read_field(ctx, ls, f, out, ts, required) && ok;
  }
  return ok;
}

template <typename S>
const Field<S>& field(std::span<const Field<S>> fields, std::string_view key) {
  for (const auto& f : fields) {
    if (f.info.key == key) return f;
  }
  throw std::out_of_range("no schema entry " + std::string(key));
}

}  // namespace bolter::config::schema
