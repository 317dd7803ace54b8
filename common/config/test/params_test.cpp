// Tests of the parameter-file schema: the merge of defaults and per-joint overrides, and one test
// (at least) per validation rule, each checking that the message names the file, the key path and
// the problem.
#include "bolter/config/params.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace bolter::config {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr const char* kFile = "joints.yaml";

// Limits written once in the defaults of most test files.
constexpr const char* kLimits = R"(
  limits:
    position_min_m: 0.0
    position_max_m: 1.0
    velocity_max_m_s: 0.2
    acceleration_max_m_s2: 1.0
    stop_deceleration_m_s2: 2.0
)";

constexpr const char* kFopdController = R"(
  controller:
    type: fopd
    gains: {kp: 0.2, kd: 0.1, mu: 0.5}
)";

// A valid file: defaults with the given controller block (and the limits above), then `rest`.
std::string file_with(const std::string& controller, const std::string& rest = "") {
  return "defaults:" + controller + kLimits + rest;
}
std::string valid_file(const std::string& rest = "") { return file_with(kFopdController, rest); }

// The issues parsing `text` reports (empty when it parses).
std::vector<std::string> issues_of(const std::string& text) {
  try {
    parse_params(text, kFile);
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

MATCHER_P(HasIssue, substring, "has an issue containing \"" + std::string(substring) + "\"") {
  for (const auto& i : arg) {
    if (i.find(substring) != std::string::npos) return true;
  }
  *result_listener << "issues:";
  for (const auto& i : arg) *result_listener << "\n  " << i;
  return false;
}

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

// ------------------------------------------------------------------ joints

TEST(JointRules, JointIdsMustBeOneToSix) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  7: {name: extra}\n")),
              HasIssue("joints.7 = 7: must be an integer in [1, 6]"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  0: {}\n")), HasIssue("joints.0 = 0"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  lift: {}\n")),
              HasIssue("joints.lift = lift: must be an integer"));
}

TEST(JointRules, AJointListedTwiceIsAnError) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {}\n  2: {}\n")),
              HasIssue("joints.2: duplicate key"));
}

TEST(JointRules, NamesMustBeIdentifiersAndUnique) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {name: Boom Lift}\n")),
              HasIssue("joints.1.name = Boom Lift: must be a name"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {name: 3}\n")), HasIssue("joints.1.name = 3"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {name: lift}\n  4: {name: lift}\n")),
              HasIssue("joints.4.name = lift: already the name of joint 1"));
}

TEST(JointRules, NameIsNotADefaultsKey) {
  EXPECT_THAT(issues_of(valid_file("  name: x\n")), HasIssue("defaults.name: unknown key"));
}

TEST(JointRules, FindJointAcceptsIdsAndNames) {
  const Params p = parse_params(valid_file("joints:\n  5: {name: drill_swing}\n"), kFile);
  EXPECT_EQ(p.find_joint("5"), 5);
  EXPECT_EQ(p.find_joint("drill_swing"), 5);
  EXPECT_EQ(p.find_joint("joint2"), 2);
  EXPECT_FALSE(p.find_joint("7").has_value());
  EXPECT_FALSE(p.find_joint("0").has_value());
  EXPECT_FALSE(p.find_joint("nope").has_value());
  EXPECT_THROW(p.joint(0), std::out_of_range);
  EXPECT_THROW(p.joint(7), std::out_of_range);
}

TEST(JointRules, SampleTimeMustBePositiveAndAtMostATenthOfASecond) {
  EXPECT_THAT(issues_of(valid_file("  sample_time_s: 0\n")),
              HasIssue("defaults.sample_time_s = 0: must be in (0, 0.1]"));
  EXPECT_THAT(issues_of(valid_file("  sample_time_s: 0.5\n")),
              HasIssue("defaults.sample_time_s = 0.5"));
}

TEST(JointRules, EveryJointSharesOneSampleTime) {
  EXPECT_THAT(
      issues_of(valid_file("joints:\n  4: {sample_time_s: 0.002}\n")),
      HasIssue("joints.4.sample_time_s = 0.002: every joint must use the same sample time"));
}

// ------------------------------------------------------------------ numbers

TEST(NumberRules, NanAndInfinityAreRejected) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: .nan}}\n")),
              HasIssue("joints.1.limits.velocity_max_m_s = .nan: must be a finite number"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: .inf}}\n")),
              HasIssue("joints.1.limits.velocity_max_m_s = .inf: must be a finite number"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: -.inf}}\n")),
              HasIssue("must be a finite number"));
}

TEST(NumberRules, TextWhereANumberBelongsIsRejected) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: fast}}\n")),
              HasIssue("joints.1.limits.velocity_max_m_s = fast: must be a number"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: 0.2m}}\n")),
              HasIssue("= 0.2m: must be a number"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {limits: {velocity_max_m_s: [1]}}\n")),
              HasIssue("joints.1.limits.velocity_max_m_s: must be a number"));
}

TEST(NumberRules, IntegersMustBeWholeNumbers) {
  EXPECT_THAT(issues_of(valid_file("  timeouts: {command_timeout_ticks: 2.5}\n")),
              HasIssue("defaults.timeouts.command_timeout_ticks = 2.5: must be an integer"));
}

TEST(NumberRules, ASectionThatIsNotAMappingIsRejected) {
  EXPECT_THAT(issues_of(valid_file("  timeouts: 3\n")),
              HasIssue("defaults.timeouts = 3: must be a mapping"));
}

// ------------------------------------------------------------------ plant

TEST(PlantRules, ModelAndPresetMustBeKnownNames) {
  EXPECT_THAT(issues_of(valid_file("  plant: {model: quadratic}\n")),
              HasIssue("defaults.plant.model = quadratic: must be one of linear | nonlinear"));
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: paper2}\n")),
              HasIssue("must be one of paper | table1 | physical | custom"));
}

TEST(PlantRules, TheNonlinearModelNeedsPhysicalParameters) {
  EXPECT_THAT(issues_of(valid_file("  plant: {model: nonlinear, preset: paper}\n")),
              HasIssue("defaults.plant.model = nonlinear: the nonlinear model needs physical"));
  EXPECT_TRUE(issues_of(valid_file("  plant: {model: nonlinear, preset: table1}\n")).empty());
}

TEST(PlantRules, Table1CarriesThePapersCylinderAndAcceptsOverrides) {
  const Params p = parse_params(valid_file(R"(  plant:
    preset: table1
joints:
  2: {plant: {physical: {load_mass_kg: 2500}}}
)"),
                                kFile);
  ASSERT_TRUE(p.joint(1).plant.physical.has_value());
  // Table 1: stroke 1100 mm, bore 80 mm, 2000 kg.
  EXPECT_DOUBLE_EQ(p.joint(1).plant.physical->stroke_m, 1.1);
  EXPECT_DOUBLE_EQ(p.joint(1).plant.physical->bore_m, 0.08);
  EXPECT_DOUBLE_EQ(p.joint(1).plant.physical->load_mass_kg, 2000.0);
  EXPECT_DOUBLE_EQ(p.joint(2).plant.physical->load_mass_kg, 2500.0);
  EXPECT_DOUBLE_EQ(p.joint(2).plant.physical->bore_m, 0.08);
}

TEST(PlantRules, ThePhysicalPresetNeedsEveryParameter) {
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: physical}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.plant.physical: missing; set it in defaults.plant or "
                       "joints.N.plant"));
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: physical, physical: {stroke_m: 1.1}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.plant.physical.bore_m: missing"));
}

TEST(PlantRules, TheRodMustBeThinnerThanTheBore) {
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: table1, physical: {rod_m: 0.09}}\n")),
              HasIssue("defaults.plant.physical.rod_m = 0.09: the rod must be thinner"));
}

TEST(PlantRules, TheCustomPresetTakesLinearCoefficients) {
  const Params p = parse_params(valid_file(R"(  plant:
    preset: custom
    linear: {velocity_gain: 2.0, omega_h_rad_s: 30.0, zeta_h: 0.2}
)"),
                                kFile);
  ASSERT_TRUE(p.joint(1).plant.linear.has_value());
  EXPECT_DOUBLE_EQ(p.joint(1).plant.linear->omega_h, 30.0);
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: custom}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.plant.linear: missing"));
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: custom, linear: {velocity_gain: 2}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.plant.linear.omega_h_rad_s: missing"));
}

TEST(PlantRules, SectionsThatDoNotBelongToThePresetAreErrors) {
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: paper, linear: {velocity_gain: 2}}\n")),
              HasIssue("defaults.plant.linear: only with preset custom (preset is paper)"));
  EXPECT_THAT(issues_of(valid_file("  plant: {preset: paper, physical: {stroke_m: 1}}\n")),
              HasIssue("defaults.plant.physical: only with preset physical or table1"));
}

TEST(PlantRules, GainScaleIsPositiveAndAtMostTen) {
  EXPECT_THAT(issues_of(valid_file("  plant: {gain_scale: 0}\n")),
              HasIssue("defaults.plant.gain_scale = 0: must be in (0, 10]"));
}

// ------------------------------------------------------------------ controller

TEST(ControllerRules, TypeIsRequiredAndMustBeKnown) {
  EXPECT_THAT(
      issues_of(file_with("\n  controller: {gains: {kp: 1, kd: 0}}\n")),
      HasIssue("joints.{1,2,3,4,5,6}.controller.type: missing; set it in defaults.controller "
               "or joints.N.controller"));
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: lqr, gains: {kp: 1, kd: 0}}\n")),
              HasIssue("defaults.controller.type = lqr: must be one of fopd | pd | pid | fopid"));
}

TEST(ControllerRules, GainsOrTuningIsRequired) {
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: pd}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.controller.gains: missing; set gains or tuning"));
}

TEST(ControllerRules, GainsAndTuningInOneSectionAreAnError) {
  EXPECT_THAT(issues_of(file_with(R"(
  controller:
    type: fopd
    gains: {kp: 0.2, kd: 0.1, mu: 0.5}
    tuning: {wcg_rad_s: 10, phase_margin_deg: 60}
)")),
              HasIssue("defaults.controller.tuning: give either gains or tuning, not both"));
}

TEST(ControllerRules, EachTypeRequiresItsOwnGains) {
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: fopd, gains: {kp: 1, kd: 0.1}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.controller.gains.mu: missing"));
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: pid, gains: {kp: 1, kd: 0.1}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.controller.gains.ki: missing"));
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: fopid, gains: {kp: 1, kd: 0.1, ki: 1, "
                                  "mu: 0.5}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.controller.gains.lambda: missing"));
  const Params p = parse_params(
      file_with("\n  controller: {type: fopid, gains: {kp: 1, kd: 0.1, ki: 2, mu: 0.5, lambda: "
                "0.9}}\n"),
      kFile);
  const auto* g = p.joint(1).controller.gains();
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->type, controller::ControllerType::kFoPid);
  EXPECT_DOUBLE_EQ(g->lambda, 0.9);
  EXPECT_DOUBLE_EQ(g->ki, 2.0);
}

TEST(ControllerRules, GainsOfAnotherControllerTypeAreErrors) {
  EXPECT_THAT(
      issues_of(file_with("\n  controller: {type: pd, gains: {kp: 1, kd: 0.1, mu: 0.5}}\n")),
      HasIssue("defaults.controller.gains.mu = 0.5: not a parameter of a pd controller"));
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: fopd, gains: {kp: 1, kd: 0.1, mu: 0.5, "
                                  "derivative_filter_s: 0.01}}\n")),
              HasIssue("derivative_filter_s = 0.01: not a parameter of a fopd controller"));
  // A joint that changes the type keeps the defaults' gains: the mismatch is reported.
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {controller: {type: pd}}\n")),
              HasIssue("defaults.controller.gains.mu = 0.5: not a parameter of a pd controller"));
}

TEST(ControllerRules, GainRanges) {
  auto fopd = [](const std::string& gains) {
    return issues_of(file_with("\n  controller: {type: fopd, gains: {" + gains + "}}\n"));
  };
  EXPECT_THAT(fopd("kp: 0, kd: 0.1, mu: 0.5"), HasIssue("kp = 0: must be > 0"));
  EXPECT_THAT(fopd("kp: 1, kd: -0.1, mu: 0.5"), HasIssue("kd = -0.1: must be >= 0"));
  EXPECT_THAT(fopd("kp: 1, kd: 0.1, mu: 0"), HasIssue("mu = 0: must be in (0, 2)"));
  EXPECT_THAT(fopd("kp: 1, kd: 0.1, mu: 2"), HasIssue("mu = 2: must be in (0, 2)"));
  EXPECT_TRUE(fopd("kp: 1, kd: 0, mu: 1.99").empty());
  EXPECT_THAT(
      issues_of(file_with("\n  controller: {type: fopid, gains: {kp: 1, kd: 0, ki: -1, "
                          "mu: 0.5, lambda: 2.5}}\n")),
      AllOf(HasIssue("ki = -1: must be >= 0"), HasIssue("lambda = 2.5: must be in (0, 2)")));
}

TEST(ControllerRules, TuningSpecRanges) {
  auto tuned = [](const std::string& spec, const std::string& type = "fopd") {
    return issues_of(file_with("\n  controller: {type: " + type + ", tuning: {" + spec + "}}\n"));
  };
  EXPECT_TRUE(tuned("wcg_rad_s: 12, phase_margin_deg: 70").empty());
  EXPECT_TRUE(tuned("wcg_rad_s: 12, phase_margin_deg: 70", "pd").empty());
  EXPECT_THAT(tuned("wcg_rad_s: 0, phase_margin_deg: 70"), HasIssue("wcg_rad_s = 0: must be in"));
  EXPECT_THAT(tuned("wcg_rad_s: 12, phase_margin_deg: 180"),
              HasIssue("phase_margin_deg = 180: must be in (0, 180)"));
  EXPECT_THAT(tuned("wcg_rad_s: 12"),
              HasIssue("joints.{1,2,3,4,5,6}.controller.tuning.phase_margin_deg: "
                       "missing"));
}

TEST(ControllerRules, CrossoverMustBeBelowTheNyquistFrequency) {
  // pi / 0.001 s = 3141.6 rad/s.
  EXPECT_THAT(
      issues_of(file_with(
          "\n  controller: {type: fopd, tuning: {wcg_rad_s: 3200, phase_margin_deg: 60}}\n")),
      HasIssue("wcg_rad_s = 3200: must be in (0, 3141.59)"));
}

TEST(ControllerRules, TheTunerDesignsOnlyFopdAndPd) {
  EXPECT_THAT(issues_of(file_with(
                  "\n  controller: {type: pid, tuning: {wcg_rad_s: 10, phase_margin_deg: 60}}\n")),
              HasIssue("defaults.controller.tuning: the tuner designs fopd and pd only"));
}

TEST(ControllerRules, ApproximationRanges) {
  auto with = [](const std::string& a) {
    return issues_of(
        file_with("\n  controller:\n    type: fopd\n    gains: {kp: 0.2, kd: 0.1, "
                  "mu: 0.5}\n    approximation: {" +
                  a + "}\n"));
  };
  EXPECT_TRUE(with("method: gl, gl_memory: 500").empty());
  EXPECT_THAT(with("method: pade"),
              HasIssue("method = pade: must be one of oustaloup | refined_oustaloup | gl"));
  EXPECT_THAT(with("order: 0"), HasIssue("order = 0: must be an integer in [1, 16]"));
  EXPECT_THAT(with("order: 5.5"), HasIssue("order = 5.5: must be an integer"));
  EXPECT_THAT(with("band_low_rad_s: 100, band_high_rad_s: 10"),
              HasIssue("band_high_rad_s = 10: must be above band_low_rad_s"));
  // Above pi / Ts the discrete realisation cannot follow the fit.
  EXPECT_THAT(with("band_high_rad_s: 10000"), HasIssue("band_high_rad_s = 10000: must be in (0, "
                                                       "3141.59)"));
  EXPECT_THAT(with("gl_memory: 0"), HasIssue("gl_memory = 0: must be an integer in [1, 1000000]"));
}

// The largest order the fractional library designs is 16 (common/fractional's Oustaloup design
// refuses more): 16 is accepted, 17 is an issue naming the file, its line and the key.
TEST(ControllerRules, OustaloupOrderStopsWhereTheFractionalLibraryDoes) {
  const std::string text = file_with(
      "\n  controller:\n    type: fopd\n    gains: {kp: 0.2, kd: 0.1, mu: 0.5}\n"
      "    approximation: {order: 17}\n");
  // The line of "approximation:", counted here from the text (1-based).
  const auto at = text.find("approximation:");
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  EXPECT_THAT(issues_of(text),
              HasIssue("joints.yaml:" + std::to_string(line) +
                       ": defaults.controller.approximation.order = 17: must be an integer in "
                       "[1, 16]"));
  std::string sixteen = text;
  sixteen.replace(sixteen.find("order: 17"), 9, "order: 16");
  EXPECT_TRUE(issues_of(sixteen).empty()) << ::testing::PrintToString(issues_of(sixteen));
}

TEST(ControllerRules, OutputLimitsStayWithinTheSpoolRangeAndAroundZero) {
  auto with = [](const std::string& a) {
    return issues_of(valid_file("joints:\n  1: {controller: {output_limits: {" + a + "}}}\n"));
  };
  EXPECT_TRUE(with("min: -0.5, max: 0.8").empty());
  EXPECT_THAT(with("min: -1.5"), HasIssue("output_limits.min = -1.5: must be in [-1, 0]"));
  EXPECT_THAT(with("max: 1.2"), HasIssue("output_limits.max = 1.2: must be in [0, 1]"));
  EXPECT_THAT(with("min: 0, max: 0"), HasIssue("joints.1.controller.output_limits.max: must be "
                                               "above min"));
}

TEST(ControllerRules, ForceUnstableIsABoolean) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  1: {controller: {force_unstable: maybe}}\n")),
              HasIssue("joints.1.controller.force_unstable = maybe: must be true or false"));
  const Params p =
      parse_params(valid_file("joints:\n  1: {controller: {force_unstable: true}}\n"), kFile);
  EXPECT_TRUE(p.joint(1).controller.force_unstable);
  EXPECT_FALSE(p.joint(2).controller.force_unstable);
}

// ------------------------------------------------------------------ shaper

TEST(ShaperRules, TypeMustBeKnown) {
  EXPECT_THAT(issues_of(valid_file("  shaper: {type: zvdx}\n")),
              HasIssue("defaults.shaper.type = zvdx: must be one of zvd | zv | zvdd | ei | ei2 | "
                       "ei3 | mzv | none"));
  const Params p = parse_params(valid_file("  shaper: {type: none}\n"), kFile);
  EXPECT_EQ(p.joint(1).shaper.type, ShaperType::kNone);
}

TEST(ShaperRules, DesignIsAutoOrAMode) {
  EXPECT_THAT(issues_of(valid_file("  shaper: {design: manual}\n")),
              HasIssue("defaults.shaper.design = manual: must be auto or a mapping"));
  EXPECT_THAT(issues_of(valid_file("  shaper: {design: {omega_rad_s: 20}}\n")),
              HasIssue("joints.{1,2,3,4,5,6}.shaper.design.zeta: missing"));
  EXPECT_THAT(issues_of(valid_file("  shaper: {design: {omega_rad_s: 20, zeta: 1}}\n")),
              HasIssue("defaults.shaper.design.zeta = 1: must be in [0, 1)"));
  EXPECT_THAT(issues_of(valid_file("  shaper: {design: {omega_rad_s: 20, zeta: 0.1, w: 1}}\n")),
              HasIssue("defaults.shaper.design.w: unknown key"));
  // Impulses pi / wd apart need wd below pi / Ts.
  EXPECT_THAT(issues_of(valid_file("  shaper: {design: {omega_rad_s: 5000, zeta: 0.1}}\n")),
              HasIssue("omega_rad_s = 5000: must be in (0, 3141.59)"));
}

TEST(ShaperRules, ToleranceIsAFraction) {
  EXPECT_THAT(issues_of(valid_file("  shaper: {type: ei, tolerance: 1.5}\n")),
              HasIssue("defaults.shaper.tolerance = 1.5: must be in (0, 1)"));
}

// ------------------------------------------------------------------ limits

TEST(LimitRules, EveryLimitExceptJerkIsRequired) {
  const auto issues = issues_of("defaults:" + std::string(kFopdController));
  for (const char* key : {"position_min_m", "position_max_m", "velocity_max_m_s",
                          "acceleration_max_m_s2", "stop_deceleration_m_s2"}) {
    // One line for the six joints, naming where to set it.
    EXPECT_THAT(issues, HasIssue(std::string("joints.{1,2,3,4,5,6}.limits.") + key +
                                 ": missing; set it in defaults.limits or joints.N.limits"));
  }
  EXPECT_THAT(issues, ::testing::Not(HasIssue("jerk")));
}

TEST(LimitRules, AJointCanSupplyLimitsTheDefaultsLack) {
  // Joint 1 alone has a velocity limit: only the other joints report it missing.
  const std::string text = "defaults:" + std::string(kFopdController) + R"(
  limits: {position_min_m: 0, position_max_m: 1, acceleration_max_m_s2: 1,
           stop_deceleration_m_s2: 2}
joints:
  1: {limits: {velocity_max_m_s: 0.1}}
)";
  const auto issues = issues_of(text);
  EXPECT_THAT(issues, ::testing::Not(HasIssue("joints.1.limits.velocity_max_m_s")));
  EXPECT_THAT(issues, HasIssue("joints.{2,3,4,5,6}.limits.velocity_max_m_s: missing"));
}

TEST(LimitRules, PositionMaxMustBeAboveMin) {
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {limits: {position_min_m: 1.0}}\n")),
              HasIssue("defaults.limits.position_max_m = 1.0: must be above position_min_m"));
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {limits: {position_min_m: -0.1}}\n")),
              HasIssue("joints.2.limits.position_min_m = -0.1: must be >= 0"));
}

TEST(LimitRules, PositionMaxMustFitTheKnownStroke) {
  // Table 1 stroke: 1.1 m.
  EXPECT_THAT(
      issues_of(valid_file("  plant: {preset: table1}\njoints:\n  3: {limits: {position_max_m: "
                           "1.2}}\n")),
      HasIssue("joints.3.limits.position_max_m = 1.2: exceeds the cylinder stroke 1.1 m"));
  EXPECT_TRUE(issues_of(valid_file("  plant: {preset: table1}\n")).empty());
}

TEST(LimitRules, RatesMustBePositive) {
  for (const char* key :
       {"velocity_max_m_s", "acceleration_max_m_s2", "jerk_max_m_s3", "stop_deceleration_m_s2"}) {
    EXPECT_THAT(issues_of(valid_file("joints:\n  6: {limits: {" + std::string(key) + ": 0}}\n")),
                HasIssue("joints.6.limits." + std::string(key) + " = 0: must be > 0"));
  }
  const Params p = parse_params(valid_file("joints:\n  6: {limits: {jerk_max_m_s3: 20}}\n"), kFile);
  EXPECT_EQ(p.joint(6).limits.jerk_max_m_s3, 20.0);
  EXPECT_FALSE(p.joint(5).limits.jerk_max_m_s3.has_value());
}

TEST(LimitRules, AStopBrakesAtLeastAsHardAsAPlannedMotion) {
  // kLimits: acceleration 1.0 m/s^2; a stop deceleration of 0.5 is softer.
  EXPECT_THAT(issues_of(valid_file("joints:\n  2: {limits: {stop_deceleration_m_s2: 0.5}}\n")),
              HasIssue("joints.2.limits.stop_deceleration_m_s2 = 0.5: must be at least "
                       "acceleration_max_m_s2 (1)"));
  EXPECT_TRUE(
      issues_of(valid_file("joints:\n  2: {limits: {stop_deceleration_m_s2: 1.0}}\n")).empty());
}

// ------------------------------------------------------------------ timeouts

TEST(TimeoutRules, TimeoutsAreAtLeastOneTick) {
  EXPECT_THAT(issues_of(valid_file("  timeouts: {command_timeout_ticks: 0}\n")),
              HasIssue("command_timeout_ticks = 0: must be an integer in [1, 100000]"));
  const Params p =
      parse_params(valid_file("joints:\n  2: {timeouts: {input_timeout_ticks: 5}}\n"), kFile);
  EXPECT_EQ(p.joint(2).timeouts.input_timeout_ticks, 5);
  EXPECT_EQ(p.joint(1).timeouts.input_timeout_ticks, 3);
}

// ------------------------------------------------------------------ poses

TEST(PoseRules, PosesHoldSixPositionsInFileOrder) {
  const Params p = parse_params(valid_file(R"(poses:
  home: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
  drill-1: [1, 1, 1, 1, 1, 1]
)"),
                                kFile);
  ASSERT_EQ(p.poses.size(), 2u);
  EXPECT_EQ(p.poses[0].name, "home");
  EXPECT_DOUBLE_EQ(p.find_pose("home")->position_m[5], 0.6);
  EXPECT_NE(p.find_pose("drill-1"), nullptr);
  EXPECT_EQ(p.find_pose("away"), nullptr);
}

TEST(PoseRules, APoseNeedsExactlySixNumbers) {
  EXPECT_THAT(issues_of(valid_file("poses:\n  home: [0.1, 0.2]\n")),
              HasIssue("poses.home: must be a list of six positions"));
  EXPECT_THAT(issues_of(valid_file("poses:\n  home: 0.1\n")),
              HasIssue("poses.home = 0.1: must be a list of six positions"));
  EXPECT_THAT(issues_of(valid_file("poses:\n  home: [0.1, 0.2, x, 0.4, 0.5, 0.6]\n")),
              HasIssue("poses.home.3 = x: must be a number"));
  EXPECT_THAT(issues_of(valid_file("poses:\n  home: [0.1, 0.2, .nan, 0.4, 0.5, 0.6]\n")),
              HasIssue("poses.home.3 = .nan: must be a finite number"));
}

TEST(PoseRules, APoseMustLieWithinEachJointsLimits) {
  // Joint 4's range is narrowed to [0, 0.3]: 0.4 is outside it, 0.3 is on its edge.
  const std::string overrides = "joints:\n  4: {limits: {position_max_m: 0.3}}\n";
  EXPECT_THAT(issues_of(valid_file(overrides + "poses:\n  p: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]\n")),
              HasIssue("poses.p.4 = 0.4: must be in [0, 0.3]"));
  EXPECT_TRUE(
      issues_of(valid_file(overrides + "poses:\n  p: [0.1, 0.2, 0.3, 0.3, 0.5, 0.6]\n")).empty());
}

TEST(PoseRules, PoseNamesAreIdentifiersAndUnique) {
  EXPECT_THAT(issues_of(valid_file("poses:\n  Home: [0, 0, 0, 0, 0, 0]\n")),
              HasIssue("poses.Home: pose names are 1..63 characters"));
  EXPECT_THAT(
      issues_of(valid_file("poses:\n  home: [0, 0, 0, 0, 0, 0]\n  home: [1, 1, 1, 1, 1, 1]\n")),
      HasIssue("poses.home: duplicate key"));
}

// ------------------------------------------------------------------ names

TEST(Names, ToStringGivesTheFileSpelling) {
  EXPECT_EQ(to_string(ShaperType::kZvd), "zvd");
  EXPECT_EQ(to_string(ShaperType::kNone), "none");
  EXPECT_EQ(to_string(controller::ControllerType::kFoPd), "fopd");
  EXPECT_EQ(to_string(fractional::Method::kRefinedOustaloup), "refined_oustaloup");
  EXPECT_EQ(to_string(PlantPreset::kTable1), "table1");
  EXPECT_EQ(to_string(PlantModel::kNonlinear), "nonlinear");
}

}  // namespace
}  // namespace bolter::config
