// Tests of the joint-parameter schema itself: every entry is complete and its default admissible,
// an out-of-range value of any entry is refused with the file, key, value and range, Table 1
// stands in the schema as the paper prints it, and the shipped joints.yaml agrees with it.
#include "bolter/config/schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "bolter/config/params.hpp"
#include "bolter/controller/controller_params.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bolter::config {
namespace {

using ::testing::HasSubstr;

constexpr double kTs = 1e-3;  // the test files' sample time (the schema default)

TEST(Schema, EveryEntryHasAUnitADocAndADefaultInsideItsRange) {
  ASSERT_GT(joint_schema().size(), 40U);
  std::set<std::string> paths;
  for (const auto& p : joint_schema()) {
    SCOPED_TRACE(p.path());
    EXPECT_TRUE(paths.insert(p.path()).second) << "declared twice";
    EXPECT_FALSE(p.unit.empty());
    EXPECT_FALSE(p.doc.empty());
    switch (p.type) {
      case ParamType::kNumber:
      case ParamType::kInteger: {
        const Range r = p.range.at(kTs);
        EXPECT_TRUE(r.lo < r.hi) << "empty range";
        EXPECT_TRUE(std::isfinite(r.lo) || std::isfinite(r.hi)) << "no bound at all";
        if (p.has_default()) {
          EXPECT_TRUE(r.contains(p.default_value)) << p.default_value << " " << r.describe();
          if (p.type == ParamType::kInteger) {
            EXPECT_EQ(p.default_value, std::floor(p.default_value));
          }
        }
        break;
      }
      case ParamType::kChoice:
        EXPECT_GE(p.choices.size(), 2U);
        if (p.has_default()) {
          EXPECT_FALSE(p.choice_name(static_cast<int>(p.default_value)).empty());
        }
        break;
      case ParamType::kBool:
        EXPECT_TRUE(p.default_value == 0.0 || p.default_value == 1.0);
        break;
      case ParamType::kText:
        EXPECT_FALSE(p.default_note.empty());
        break;
    }
    // A required entry has no default that would hide its absence.
    if (p.need == Need::kRequired) {
      EXPECT_FALSE(p.has_default());
    }
  }
}

TEST(Schema, ReferenceTableHasOneRowPerEntry) {
  const std::string doc = schema_markdown();
  for (const auto& p : joint_schema()) {
    EXPECT_THAT(doc, HasSubstr("| `" + p.path() + "` |"));
  }
}

std::string text_of(double v, bool integer = false) {
  if (integer) return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

// A valid file whose joint 1 sets `path` to `value` (inside whatever sibling keys that section
// needs to be valid otherwise).
std::string file_setting(const ParamInfo& p, const std::string& value) {
  const std::string kv = std::string(p.key) + ": " + value;
  const std::string s(p.section);
  std::string joint;
  if (s.empty()) {
    joint = "{" + kv + "}";
  } else if (s == "plant") {
    joint = "{plant: {" + kv + "}}";
  } else if (s == "plant.physical") {
    joint = "{plant: {preset: table1, physical: {" + kv + "}}}";
  } else if (s == "plant.load") {
    // The linear paper model, which takes every plant.load key (with the moving mass a load needs).
    const std::string mass = p.key == "moving_mass_kg" ? "" : "moving_mass_kg: 2000, ";
    joint = "{plant: {preset: paper, load: {" + mass + kv + "}}}";
  } else if (s == "plant.linear") {
    std::string lin;
    for (const char* k : {"velocity_gain", "omega_h_rad_s", "zeta_h"}) {
      lin += (lin.empty() ? "" : ", ") + (k == p.key ? kv : std::string(k) + ": 1");
    }
    joint = "{plant: {preset: custom, linear: {" + lin + "}}}";
  } else if (s == "controller.gains") {
    const bool integer_law = p.key == "derivative_filter_s";
    std::string gains = integer_law ? kv + ", kp: 0.2, kd: 0.1, ki: 0.1" : "";
    if (!integer_law) {
      for (const char* k : {"kp", "kd", "ki", "mu", "lambda"}) {
        gains += (gains.empty() ? "" : ", ") + (k == p.key ? kv : std::string(k) + ": 0.5");
      }
    }
    joint = std::string("{controller: {type: ") + (integer_law ? "pid" : "fopid") + ", gains: {" +
            gains + "}}}";
  } else if (s == "controller.tuning") {
    std::string t;
    for (const char* k : {"wcg_rad_s", "phase_margin_deg"}) {
      t += (t.empty() ? "" : ", ") + (k == p.key ? kv : std::string(k) + ": 10");
    }
    // The integral's keys belong to the laws with an integral (fopid has both).
    const bool integral = p.key.starts_with("integral_");
    if (integral) t += ", " + kv;
    joint =
        std::string("{controller: {") + (integral ? "type: fopid, " : "") + "tuning: {" + t + "}}}";
  } else if (s == "controller.approximation" || s == "controller.output_limits") {
    joint = "{controller: {" + s.substr(s.find('.') + 1) + ": {" + kv + "}}}";
  } else if (s == "shaper.design") {
    std::string d;
    for (const char* k : {"omega_rad_s", "zeta"}) {
      d += (d.empty() ? "" : ", ") + (k == p.key ? kv : std::string(k) + ": 0.1");
    }
    joint = "{shaper: {design: {" + d + "}}}";
  } else {
    joint = "{" + s + ": {" + kv + "}}";
  }
  // Gain maps merge over the defaults' gains: an integer law's file has no mu to inherit.
  const std::string controller = p.key == "derivative_filter_s"
                                     ? "{type: pid, gains: {kp: 0.2, kd: 0.1, ki: 0.1}}"
                                     : "{type: fopd, gains: {kp: 0.2, kd: 0.1, mu: 0.5}}";
  return "defaults:\n"
         "  controller: " +
         controller +
         "\n"
         "  limits: {position_min_m: 0.0, position_max_m: 1.0, velocity_max_m_s: 0.2,\n"
         "           acceleration_max_m_s2: 1.0, stop_deceleration_m_s2: 2.0}\n"
         "joints:\n"
         "  1: " +
         joint + "\n";
}

std::vector<std::string> issues_of_file(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / "bolter_schema_test_joints.yaml";
  std::ofstream(path) << text;
  try {
    load_params(path.string());
  } catch (const ConfigError& e) {
    std::filesystem::remove(path);
    return e.issues();
  }
  std::filesystem::remove(path);
  return {};
}

TEST(Schema, EveryOutOfRangeValueIsRefusedNamingFileKeyValueAndRange) {
  int checked = 0;
  for (const auto& p : joint_schema()) {
    if (p.type != ParamType::kNumber && p.type != ParamType::kInteger) continue;
    const Range r = p.range.at(kTs);
    const double step = p.type == ParamType::kInteger ? 1.0 : 0.5;
    std::vector<double> outside;
    if (std::isfinite(r.lo)) outside.push_back(r.lo_closed ? r.lo - step : r.lo);
    if (std::isfinite(r.hi)) outside.push_back(r.hi_closed ? r.hi + step : std::ceil(r.hi));
    // Inside: the default, or the middle of a bounded range, or just above the lower bound.
    // (position_min_m: below the base file's position_max_m of 1 m.)
    const double inside = p.has_default()                       ? p.default_value
                          : p.path() == "limits.position_min_m" ? 0.5
                          : std::isfinite(r.hi)                 ? 0.5 * (r.lo + r.hi)
                                                                : r.lo + 1.0;
    const bool integer = p.type == ParamType::kInteger;
    SCOPED_TRACE(p.path());
    const auto valid = issues_of_file(file_setting(p, text_of(inside, integer)));
    EXPECT_TRUE(valid.empty()) << "the base file with " << text_of(inside, integer)
                               << " must be valid: " << ::testing::PrintToString(valid);
    for (double v : outside) {
      const std::string value = text_of(v, integer);
      const auto issues = issues_of_file(file_setting(p, value));
      const std::string head =
          "bolter_schema_test_joints.yaml:6: joints.1." + p.path() + " = " + value + ": must be ";
      bool found = false;
      for (const auto& i : issues) {
        if (i.find(head) == std::string::npos) continue;
        found = true;
        if (std::isfinite(r.lo)) {
          EXPECT_THAT(i, HasSubstr(text_of(r.lo, integer)));
        }
        if (std::isfinite(r.hi)) {
          EXPECT_THAT(i, HasSubstr(p.range.hi_nyquist ? "3141.59" : text_of(r.hi, integer)));
        }
      }
      EXPECT_TRUE(found) << "no issue with " << head
                         << "; issues: " << ::testing::PrintToString(issues);
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(Schema, Table1IsThePapersCylinder) {
  // Table 1 as printed: stroke 1100 mm, bore 80 mm, rod 45 mm, load 2000 kg, bulk modulus
  // 7e8 Pa, damping ratio 0.4, area gradient 18 mm, rated drop 1.6 MPa, oil 860 kg/m^3.
  const PhysicalParams c = table1_physical_params();
  EXPECT_DOUBLE_EQ(c.stroke_m, 1.1);
  EXPECT_DOUBLE_EQ(c.bore_m, 0.08);
  EXPECT_DOUBLE_EQ(c.rod_m, 0.045);
  EXPECT_DOUBLE_EQ(c.load_mass_kg, 2000.0);
  EXPECT_DOUBLE_EQ(c.bulk_modulus_pa, 7e8);
  EXPECT_DOUBLE_EQ(c.damping_ratio, 0.4);
  EXPECT_DOUBLE_EQ(c.valve_area_gradient_m, 0.018);
  EXPECT_DOUBLE_EQ(c.valve_rated_pressure_drop_pa, 1.6e6);
  EXPECT_DOUBLE_EQ(c.oil_density_kg_m3, 860.0);
  // The plant library's Table 1 cylinder is the same one.
  const plant::HydraulicCylinderParams h = plant::table1_params();
  EXPECT_EQ(h.stroke_m, c.stroke_m);
  EXPECT_EQ(h.bore_m, c.bore_m);
  EXPECT_EQ(h.rod_m, c.rod_m);
  EXPECT_EQ(h.mass_kg, c.load_mass_kg);
  EXPECT_EQ(h.bulk_modulus_pa, c.bulk_modulus_pa);
  EXPECT_EQ(h.damping_ratio, c.damping_ratio);
  EXPECT_EQ(h.area_gradient_m, c.valve_area_gradient_m);
  EXPECT_EQ(h.valve_pressure_drop_pa, c.valve_rated_pressure_drop_pa);
  EXPECT_EQ(h.density_kg_m3, c.oil_density_kg_m3);
}

TEST(Schema, ShippedJointsFileAgreesWithTheSchemaDefaultsAndTable1) {
  const Params params = load_params(std::string(BOLTER_PARAMS_DIR) + "/joints.yaml");
  for (const auto& j : params.joints) {
    SCOPED_TRACE(j.name);
    // Written out explicitly in the file, meant to be the defaults.
    EXPECT_EQ(j.sample_time_s, param("sample_time_s").default_value);
    EXPECT_EQ(j.plant.gain_scale, param("plant.gain_scale").default_value);
    EXPECT_EQ(j.controller.output_min, param("controller.output_limits.min").default_value);
    EXPECT_EQ(j.controller.output_max, param("controller.output_limits.max").default_value);
    EXPECT_EQ(j.controller.force_unstable ? 1.0 : 0.0,
              param("controller.force_unstable").default_value);
    EXPECT_EQ(static_cast<double>(j.shaper.type), param("shaper.type").default_value);
    EXPECT_EQ(j.shaper.tolerance, param("shaper.tolerance").default_value);
    EXPECT_EQ(j.timeouts.command_timeout_ticks,
              param("timeouts.command_timeout_ticks").default_value);
    EXPECT_EQ(j.timeouts.input_timeout_ticks, param("timeouts.input_timeout_ticks").default_value);
    // "20 mm clear of both end stops of the 1.1 m stroke": Table 1's stroke.
    EXPECT_DOUBLE_EQ(j.limits.position_min_m, 0.02);
    EXPECT_DOUBLE_EQ(j.limits.position_max_m,
                     param("plant.physical.stroke_m").default_value - 0.02);
  }
}

// The controller library checks its own preconditions; every gain a file may hold (the schema's
// range, up to its ends) must pass them, or a valid file would fail at the controller's set-up.
TEST(Schema, EveryGainTheSchemaAdmitsTheControllerAccepts) {
  using controller::ControllerType;
  const std::pair<ControllerType, unsigned> laws[] = {{ControllerType::kPd, kPd},
                                                      {ControllerType::kPid, kPid},
                                                      {ControllerType::kFoPd, kFoPd},
                                                      {ControllerType::kFoPid, kFoPid}};
  int checked = 0;
  for (const auto& [type, bit] : laws) {
    for (const auto& p : joint_schema()) {
      if (p.section != "controller.gains" || !(p.laws & bit)) continue;
      const Range r = p.range;
      const double lo = r.lo_closed ? r.lo : r.lo + 1e-9;
      const double hi = std::isinf(r.hi) ? 1e6 : r.hi_closed ? r.hi : r.hi - 1e-9;
      for (double v : {lo, hi}) {
        controller::ControllerParams cp;
        cp.gains.type = type;
        cp.gains.kp = 1.0;
        cp.gains.kd = 0.1;
        cp.gains.ki = is_fractional(type) || type == ControllerType::kPid ? 0.1 : 0.0;
        cp.gains.mu = is_fractional(type) ? 0.5 : 1.0;
        cp.gains.lambda = type == ControllerType::kFoPid ? 0.5 : 1.0;
        cp.output_min = param("controller.output_limits.min").default_value;
        cp.output_max = param("controller.output_limits.max").default_value;
        const std::string key(p.key);
        if (key == "kp") cp.gains.kp = v;
        if (key == "kd") cp.gains.kd = v;
        if (key == "ki") cp.gains.ki = v;
        if (key == "mu") cp.gains.mu = v;
        if (key == "lambda") cp.gains.lambda = v;
        if (key == "derivative_filter_s") cp.gains.derivative_filter_s = v;
        EXPECT_EQ(controller::validate(cp), "")
            << controller::type_name(type) << " " << key << " = " << v;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2 * (3 + 4 + 3 + 5));  // pd: kp kd tf; pid: + ki; fopd: kp kd mu; fopid
}

TEST(Schema, UnknownPathIsAnError) {
  EXPECT_THROW(param("controller.gains.kq"), std::out_of_range);
  EXPECT_EQ(param("controller.gains.mu").range.describe(), "in (0, 2)");
}

}  // namespace
}  // namespace bolter::config
