// Tests of the parameter-file validation rules for the controller and shaper sections: one test
// (at least) per rule, each checking that the message names the key path and the problem.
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

TEST(ControllerRules, TheIntegralsTuningKeysBelongToTheLawsWithAnIntegral) {
  EXPECT_TRUE(issues_of(file_with("\n  controller: {type: pid, tuning: {wcg_rad_s: 10, "
                                  "phase_margin_deg: 60, integral_corner_ratio: 8}}\n"))
                  .empty());
  EXPECT_TRUE(issues_of(file_with("\n  controller: {type: fopid, tuning: {wcg_rad_s: 10, "
                                  "phase_margin_deg: 60, integral_order: 0.8}}\n"))
                  .empty());
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: pd, tuning: {wcg_rad_s: 10, "
                                  "phase_margin_deg: 60, integral_corner_ratio: 8}}\n")),
              HasIssue("integral_corner_ratio = 8: not a parameter of a pd controller"));
  EXPECT_THAT(issues_of(file_with("\n  controller: {type: pid, tuning: {wcg_rad_s: 10, "
                                  "phase_margin_deg: 60, integral_order: 0.8}}\n")),
              HasIssue("integral_order = 0.8: not a parameter of a pid controller"));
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

}  // namespace
}  // namespace bolter::config
