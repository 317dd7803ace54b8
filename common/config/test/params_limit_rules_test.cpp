// Tests of the parameter-file validation rules for limits, timeouts and poses, and of the
// names the file spells: one test (at least) per rule.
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
