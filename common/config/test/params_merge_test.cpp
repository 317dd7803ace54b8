// Tests of the parameter-file schema's layering: the shipped files, the merge of defaults and
// per-joint overrides, how problems are reported (file, line, key path, problem, all together),
// and the file-level rules.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "bolter/config/params.hpp"
#include "params_test_support.hpp"

namespace bolter::config {
namespace {

// ------------------------------------------------------------------ the shipped files

TEST(ShippedParams, DefaultFileLoadsWithTheDocumentedValues) {
  const Params p = load_params(BOLTER_PARAMS_DIR "/joints.yaml");
  for (const auto& j : p.joints) {
    EXPECT_DOUBLE_EQ(j.sample_time_s, 0.001);
    EXPECT_EQ(j.plant.preset, PlantPreset::kPaper);
    EXPECT_EQ(j.plant.model, PlantModel::kLinear);
    EXPECT_EQ(j.controller.type, controller::ControllerType::kFoPd);
    ASSERT_NE(j.controller.gains(), nullptr);
    EXPECT_EQ(j.shaper.type, ShaperType::kZvd);
    EXPECT_FALSE(j.shaper.mode.has_value()) << "design: auto";
    EXPECT_FALSE(j.controller.force_unstable);
    // The 1.1 m stroke less 20 mm at each end.
    EXPECT_DOUBLE_EQ(j.limits.position_min_m, 0.02);
    EXPECT_DOUBLE_EQ(j.limits.position_max_m, 1.08);
    EXPECT_EQ(j.timeouts.command_timeout_ticks, 3);
  }
  EXPECT_EQ(p.joint(1).name, "boom_lift");
  EXPECT_EQ(p.joint(6).name, "drill_feed");
  ASSERT_NE(p.find_pose("home"), nullptr);
}

TEST(ShippedParams, TunedFileCarriesATuningSpecInsteadOfGains) {
  const Params p = load_params(BOLTER_PARAMS_DIR "/joints-tuned.yaml");
  for (const auto& j : p.joints) {
    ASSERT_NE(j.controller.tuning(), nullptr);
    EXPECT_EQ(j.controller.gains(), nullptr);
  }
}

// ------------------------------------------------------------------ merge

TEST(Merge, DefaultsApplyToEveryJointWithoutOverrides) {
  const Params p = parse_params(valid_file(), kFile);
  for (const auto& j : p.joints) {
    const auto* g = j.controller.gains();
    ASSERT_NE(g, nullptr);
    EXPECT_DOUBLE_EQ(g->kp, 0.2);
    EXPECT_DOUBLE_EQ(g->mu, 0.5);
    EXPECT_EQ(g->type, controller::ControllerType::kFoPd);
    EXPECT_DOUBLE_EQ(j.limits.position_max_m, 1.0);
    EXPECT_EQ(j.name, "joint" + std::to_string(j.id));
  }
}

TEST(Merge, BuiltInDefaultsFillWhatTheFileOmits) {
  const Params p = parse_params(valid_file(), kFile);
  const JointConfig& j = p.joint(2);
  EXPECT_DOUBLE_EQ(j.sample_time_s, 1e-3);
  EXPECT_EQ(j.plant.preset, PlantPreset::kPaper);
  EXPECT_DOUBLE_EQ(j.plant.gain_scale, 1.0);
  EXPECT_EQ(j.shaper.type, ShaperType::kZvd);
  EXPECT_FALSE(j.shaper.mode.has_value());
  EXPECT_DOUBLE_EQ(j.controller.output_min, -1.0);
  EXPECT_DOUBLE_EQ(j.controller.output_max, 1.0);
  EXPECT_EQ(j.controller.approximation.method, fractional::Method::kRefinedOustaloup);
  EXPECT_FALSE(j.limits.jerk_max_m_s3.has_value());
  EXPECT_EQ(j.timeouts.command_timeout_ticks, 3);
  EXPECT_EQ(j.timeouts.input_timeout_ticks, 3);
}

TEST(Merge, AJointOverridesSingleKeysAndKeepsTheRestOfTheDefaults) {
  const Params p = parse_params(valid_file(R"(
joints:
  3:
    name: boom_extend
    controller: {gains: {kp: 0.3}}
    limits: {velocity_max_m_s: 0.1}
)"),
                                kFile);
  const auto* g3 = p.joint(3).controller.gains();
  ASSERT_NE(g3, nullptr);
  EXPECT_DOUBLE_EQ(g3->kp, 0.3);  // overridden
  EXPECT_DOUBLE_EQ(g3->kd, 0.1);  // from the defaults
  EXPECT_DOUBLE_EQ(g3->mu, 0.5);
  EXPECT_DOUBLE_EQ(p.joint(3).limits.velocity_max_m_s, 0.1);
  EXPECT_DOUBLE_EQ(p.joint(3).limits.position_max_m, 1.0);
  EXPECT_EQ(p.joint(3).name, "boom_extend");
  // Other joints are untouched.
  EXPECT_DOUBLE_EQ(p.joint(2).controller.gains()->kp, 0.2);
  EXPECT_DOUBLE_EQ(p.joint(2).limits.velocity_max_m_s, 0.2);
}

TEST(Merge, AJointTuningSpecReplacesTheDefaultGains) {
  const Params p = parse_params(valid_file(R"(
joints:
  4:
    controller: {tuning: {wcg_rad_s: 12, phase_margin_deg: 70}}
)"),
                                kFile);
  const auto* t = p.joint(4).controller.tuning();
  ASSERT_NE(t, nullptr);
  EXPECT_DOUBLE_EQ(t->wcg_rad_s, 12.0);
  EXPECT_DOUBLE_EQ(t->phase_margin_deg, 70.0);
  EXPECT_NE(p.joint(5).controller.gains(), nullptr);
}

TEST(Merge, AJointExplicitShaperModeOverridesAutoDesign) {
  const Params p = parse_params(valid_file(R"(
joints:
  1:
    shaper: {type: zv, design: {omega_rad_s: 20.9, zeta: 0.4}}
)"),
                                kFile);
  ASSERT_TRUE(p.joint(1).shaper.mode.has_value());
  EXPECT_DOUBLE_EQ(p.joint(1).shaper.mode->omega_rad_s, 20.9);
  EXPECT_EQ(p.joint(1).shaper.type, ShaperType::kZv);
  EXPECT_FALSE(p.joint(2).shaper.mode.has_value());
}

TEST(Merge, AJointAutoDesignOverridesAnExplicitDefaultMode) {
  const Params p = parse_params(valid_file(R"(  shaper: {design: {omega_rad_s: 20.9, zeta: 0.4}}
joints:
  2: {shaper: {design: auto}}
)"),
                                kFile);
  EXPECT_TRUE(p.joint(1).shaper.mode.has_value());
  EXPECT_FALSE(p.joint(2).shaper.mode.has_value());
}

TEST(Merge, ErrorsInAnOverrideNameTheJointPath) {
  const auto issues = issues_of(valid_file(R"(
joints:
  3:
    controller: {gains: {mu: 2.5}}
)"));
  // File, the override's key path, the value as written, the allowed range.
  EXPECT_THAT(issues, HasIssue("joints.3.controller.gains.mu = 2.5: must be in (0, 2)"));
  EXPECT_THAT(issues, HasIssue("joints.yaml:"));
}

TEST(Merge, AnErrorInTheDefaultsIsReportedOnceNotPerJoint) {
  const auto issues = issues_of(file_with(R"(
  controller:
    type: fopd
    gains: {kp: -1, kd: 0.1, mu: 0.5}
)"));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_THAT(issues[0], HasSubstr("defaults.controller.gains.kp = -1: must be > 0"));
}

// ------------------------------------------------------------------ messages

TEST(Messages, NameTheFileTheLineTheKeyAndTheProblem) {
  // Line numbers count from 1; mu sits on line 4 of this text.
  const std::string text =
      "defaults:\n"
      "  controller:\n"
      "    type: fopd\n"
      "    gains: {kp: 0.2, kd: 0.1, mu: 2.5}\n" +
      std::string(kLimits);
  const auto issues = issues_of(text);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0], "joints.yaml:4: defaults.controller.gains.mu = 2.5: must be in (0, 2)");
}

TEST(Messages, EveryProblemInAFileIsReportedTogether) {
  const auto issues = issues_of(file_with(R"(
  controller:
    type: fopd
    gains: {kp: 0, kd: -0.1, mu: 0.5}
)"));
  EXPECT_THAT(issues, HasIssue("defaults.controller.gains.kp = 0: must be > 0"));
  EXPECT_THAT(issues, HasIssue("defaults.controller.gains.kd = -0.1: must be >= 0"));
}

TEST(Messages, TheSameProblemInSeveralJointsIsOneLineNamingThem) {
  const auto issues = issues_of(
      valid_file("joints:\n  2: {plant: {preset: custom}}\n  4: {plant: {preset: custom}}\n"));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0],
            "joints.yaml: joints.{2,4}.plant.linear: missing; set it in defaults.plant or "
            "joints.N.plant");
}

TEST(Messages, ConfigErrorWhatListsEveryIssue) {
  try {
    parse_params(file_with("\n  controller: {type: fopd, gains: {kp: 0, kd: -1, mu: 0.5}}\n"),
                 kFile);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("kp = 0"), HasSubstr("kd = -1")));
  }
}

// ------------------------------------------------------------------ file-level rules

TEST(FileRules, AMissingFileIsAnErrorNamingIt) {
  try {
    load_params("/nonexistent/joints.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/joints.yaml: cannot read"));
  }
}

TEST(FileRules, YamlSyntaxErrorsGiveLineAndColumn) {
  const auto issues = issues_of("defaults:\n  controller: {type: fopd\n");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_THAT(issues[0], AllOf(HasSubstr("joints.yaml:"), HasSubstr("YAML syntax error")));
}

TEST(FileRules, TheTopLevelMustBeAMapping) {
  EXPECT_THAT(issues_of("- 1\n- 2\n"), HasIssue("must be a mapping"));
}

TEST(FileRules, UnknownTopLevelKeysAreErrors) {
  EXPECT_THAT(issues_of(valid_file("jionts: {}\n")),
              HasIssue("jionts: unknown key (did you mean 'joints'?)"));
}

TEST(FileRules, UnknownKeysInASectionAreErrorsWithASuggestion) {
  EXPECT_THAT(issues_of(valid_file("  shaper: {tpye: zv}\n")),
              HasIssue("defaults.shaper.tpye: unknown key (did you mean 'type'?)"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {limits: {velocity_max: 0.1}}\n")),
              HasIssue("joints.2.limits.velocity_max: unknown key"));
}

TEST(FileRules, DuplicateKeysAreErrors) {
  EXPECT_THAT(issues_of(valid_file("  shaper: {type: zv, type: zvd}\n")),
              HasIssue("defaults.shaper.type: duplicate key"));
}

TEST(FileRules, OnlyVersionOneExists) {
  EXPECT_TRUE(issues_of("version: 1\n" + valid_file()).empty());
  EXPECT_THAT(issues_of("version: 2\n" + valid_file()),
              HasIssue("version = 2: must be an integer in [1, 1]"));
}

}  // namespace
}  // namespace bolter::config

namespace bolter::config {
namespace {

// The top-level planner: section (not per joint).
TEST(PlannerSection, TheAuthorityTimeoutDefaultsToTheSchemasValue) {
  const Params p = parse_params(valid_file(), kFile);
  EXPECT_EQ(p.planner.authority_timeout_s, 5.0);  // PARAMETERS.md: default 5
}

TEST(PlannerSection, IsReadFromTheTopLevel) {
  const Params p = parse_params(valid_file("planner:\n  authority_timeout_s: 2.5\n"), kFile);
  EXPECT_EQ(p.planner.authority_timeout_s, 2.5);
}

TEST(PlannerSection, BadValuesAndKeysAreNamed) {
  EXPECT_THAT(issues_of(valid_file("planner:\n  authority_timeout_s: 0\n")),
              HasIssue("planner.authority_timeout_s = 0: must be in (0, 3600]"));
  EXPECT_THAT(issues_of(valid_file("planner:\n  authority_timeout: 3\n")),
              HasIssue("authority_timeout"));
  EXPECT_THAT(issues_of(valid_file("planner: 3\n")), HasIssue("planner = 3: must be a mapping"));
}

// The top-level gravity: section (the whole boom).
TEST(GravitySection, IsOffByDefaultWithStandardGravity) {
  const Params p = parse_params(valid_file(), kFile);
  EXPECT_EQ(p.gravity.bit_mass_kg, 0.0);
  EXPECT_EQ(p.gravity.acceleration_m_s2, 9.80665);  // the standard gravity (CGPM 1901)
}

TEST(GravitySection, IsReadFromTheTopLevel) {
  const Params p =
      parse_params(valid_file("gravity:\n  bit_mass_kg: 80\n  acceleration_m_s2: 9.81\n"), kFile);
  EXPECT_EQ(p.gravity.bit_mass_kg, 80.0);
  EXPECT_EQ(p.gravity.acceleration_m_s2, 9.81);
}

TEST(GravitySection, BadValuesAndKeysAreNamed) {
  EXPECT_THAT(issues_of(valid_file("gravity:\n  bit_mass_kg: -1\n")),
              HasIssue("gravity.bit_mass_kg = -1: must be in [0, 100000)"));
  EXPECT_THAT(issues_of(valid_file("gravity:\n  acceleration_m_s2: .nan\n")),
              HasIssue("gravity.acceleration_m_s2"));
  EXPECT_THAT(issues_of(valid_file("gravity:\n  mass: 3\n")), HasIssue("mass"));
  EXPECT_THAT(issues_of(valid_file("gravity: [1]\n")), HasIssue("gravity"));
}

}  // namespace
}  // namespace bolter::config
