#pragma once
// The joint-parameter schema: every setting a parameter file can give a joint, declared once
// (src/schema.cpp) with its key, type, unit, admissible interval, default and a one-line
// description. The parser (params.cpp) reads, range-checks and defaults each value from this
// table; bolter-analyze's command-line specs check the same parameters against the same
// entries; PARAMETERS.md is schema_markdown()'s output (a test keeps the two equal).
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <string_view>

namespace bolter::config {

// An interval with open or closed ends. hi_nyquist: the upper end is pi / Ts (the Nyquist
// frequency bounds every frequency a sampled loop can realise), known once the sample time is.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  bool hi_closed = false;
  bool hi_nyquist = false;

  // The concrete interval at sample time ts (unchanged unless hi_nyquist).
  constexpr Range at(double ts) const {
    Range r = *this;
    if (hi_nyquist) {
      r.hi = std::numbers::pi / ts;
      r.hi_closed = false;
      r.hi_nyquist = false;
    }
    return r;
  }
  // Without a sample time a Nyquist bound is not checked (only the lower end is).
  constexpr bool contains(double v) const {
    const bool lo_ok = lo_closed ? v >= lo : v > lo;
    const bool hi_ok = hi_nyquist || (hi_closed ? v <= hi : v < hi);
    return lo_ok && hi_ok;
  }
  // "> 0", "in (0, 2)", "in [0, 1)", "<= 1"; with `integer`, "an integer in [1, 16]".
  std::string describe(bool integer = false) const;
  // For the reference table: "(0, π/Ts)", "[1, 16]", "> 0".
  std::string notation(bool integer = false) const;
};

enum class ParamType {
  kNumber,   // finite double
  kInteger,  // whole number
  kBool,
  kChoice,  // one of `choices`
  kText,    // described only (name, shaper.design); parsed by its section's own code
};

enum class Need { kOptional, kRequired };

struct ChoiceName {
  std::string_view name;
  int value;  // the enum's value
};

// Bits of controller::ControllerType (pd, pid, fopd, fopid) for the gains each law has.
inline constexpr unsigned kPd = 1U << 0;
inline constexpr unsigned kPid = 1U << 1;
inline constexpr unsigned kFoPd = 1U << 2;
inline constexpr unsigned kFoPid = 1U << 3;
inline constexpr unsigned kAllLaws = kPd | kPid | kFoPd | kFoPid;

struct ParamInfo {
  std::string_view section;  // "controller.gains" ("" for the joint's top level)
  std::string_view key;      // "kp"
  ParamType type = ParamType::kNumber;
  std::string_view unit;                                            // "-" for dimensionless
  Range range;                                                      // kNumber, kInteger
  double default_value = std::numeric_limits<double>::quiet_NaN();  // NaN: none; choice: value
  std::string_view default_note;  // in the reference table instead of (or after) the value
  Need need = Need::kOptional;
  std::string_view doc;
  std::span<const ChoiceName> choices;
  unsigned laws = kAllLaws;  // controller.gains only: the laws that have this gain

  std::string path() const {
    return section.empty() ? std::string(key) : std::string(section) + "." + std::string(key);
  }
  bool has_default() const { return !std::isnan(default_value); }
  std::string_view choice_name(int value) const;  // "" when not a choice
};

// Every joint parameter, in the order of the reference table.
std::span<const ParamInfo> joint_schema();
// The planner's parameters (the file's top-level `planner:` section), in table order.
std::span<const ParamInfo> planner_schema();
// The boom's gravity load (the file's top-level `gravity:` section), in table order.
std::span<const ParamInfo> gravity_schema();
// The entry at `path` ("controller.gains.kp", "planner.authority_timeout_s",
// "gravity.bit_mass_kg"): a joint parameter or one of a top-level section; throws std::out_of_range
// when there is none.
const ParamInfo& param(std::string_view path);
// The reference table (common/config/PARAMETERS.md).
std::string schema_markdown();

}  // namespace bolter::config
