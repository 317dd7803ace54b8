// Tests of the parameter-file validation rules for joints, numbers and the plant section: one
// test (at least) per rule, each checking that the message names the file, the key path and the
// problem.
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

}  // namespace
}  // namespace bolter::config
