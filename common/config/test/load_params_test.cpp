// plant.load: the external load the plant emulator applies, read per joint with the schema's
// units and ranges, and the moving mass the linear model of presets paper and custom needs;
// plant.valve_overlap, the nonlinear cylinder's dead band.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "bolter/config/params.hpp"

namespace bolter::config {
namespace {

using ::testing::HasSubstr;

constexpr const char* kFile = "joints.yaml";

std::string file_with(const std::string& plant, const std::string& joints = "") {
  return "defaults:\n  plant: " + plant + R"(
  controller:
    type: pd
    gains: {kp: 0.2, kd: 0.02}
  limits:
    position_min_m: 0.0
    position_max_m: 1.0
    velocity_max_m_s: 0.2
    acceleration_max_m_s2: 1.0
    stop_deceleration_m_s2: 2.0
)" + joints;
}

std::string issues_of(const std::string& text) {
  try {
    parse_params(text, kFile);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantLoad, IsReadPerJointOverTheDefaults) {
  const Params p = parse_params(
      file_with("{preset: table1, load: {force_n: -1200.5, payload_mass_kg: 300}}",
                "joints:\n  2: {plant: {load: {step_time_s: 1.5, step_force_n: 800}}}\n"),
      kFile);
  const auto& l1 = p.joint(1).plant.load;
  EXPECT_EQ(l1.force_n, -1200.5);
  EXPECT_EQ(l1.payload_mass_kg, 300.0);
  EXPECT_EQ(l1.step_force_n, 0.0);
  EXPECT_FALSE(l1.moving_mass_kg.has_value());
  const auto& l2 = p.joint(2).plant.load;  // maps merge key by key
  EXPECT_EQ(l2.force_n, -1200.5);
  EXPECT_EQ(l2.step_time_s, 1.5);
  EXPECT_EQ(l2.step_force_n, 800.0);
}

TEST(PlantLoad, NoLoadSectionMeansNoLoad) {
  const Params p = parse_params(file_with("{preset: paper}"), kFile);
  EXPECT_FALSE(p.joint(3).plant.load.any());
}

TEST(PlantLoad, BadValuesAreNamedWithTheirRange) {
  EXPECT_THAT(issues_of(file_with("{preset: table1, load: {payload_mass_kg: -5}}")),
              HasSubstr("plant.load.payload_mass_kg = -5: must be in [0, 1e+06)"));
  EXPECT_THAT(issues_of(file_with("{preset: table1, load: {step_time_s: -1}}")),
              HasSubstr("plant.load.step_time_s = -1: must be >= 0"));
  EXPECT_THAT(issues_of(file_with("{preset: table1, load: {forse_n: 3}}")), HasSubstr("forse_n"));
}

TEST(PlantLoad, TheLinearPaperModelNeedsTheMovingMassAndOnlyIt) {
  EXPECT_THAT(issues_of(file_with("{preset: paper, load: {force_n: 100}}")),
              HasSubstr("needs plant.load.moving_mass_kg"));
  EXPECT_EQ(issues_of(file_with("{preset: paper, load: {force_n: 100, moving_mass_kg: 2000}}")),
            "");
  EXPECT_THAT(issues_of(file_with("{preset: table1, load: {force_n: 100, moving_mass_kg: 2000}}")),
              HasSubstr("plant.load.moving_mass_kg = 2000: only for the linear model"));
}

// The overlap is a property of the nonlinear cylinder's valve; eq. 1 has none to give it.
TEST(ValveOverlap, IsReadForTheNonlinearModelAndRefusedForTheLinearOne) {
  const Params p = parse_params(file_with("{model: nonlinear, preset: table1, valve_overlap: 0.05}",
                                          "joints:\n  2: {plant: {valve_overlap: 0.1}}\n"),
                                kFile);
  EXPECT_EQ(p.joint(1).plant.valve_overlap, 0.05);
  EXPECT_EQ(p.joint(2).plant.valve_overlap, 0.1);
  EXPECT_EQ(parse_params(file_with("{preset: table1}"), kFile).joint(1).plant.valve_overlap, 0.0);
  EXPECT_THAT(issues_of(file_with("{preset: table1, valve_overlap: 0.05}")),
              HasSubstr("plant.valve_overlap = 0.05: a valve overlap needs the nonlinear model"));
  EXPECT_THAT(issues_of(file_with("{model: nonlinear, preset: table1, valve_overlap: 1}")),
              HasSubstr("plant.valve_overlap = 1: must be in [0, 1)"));
}

}  // namespace
}  // namespace bolter::config
