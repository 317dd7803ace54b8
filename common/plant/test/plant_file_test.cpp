// Plant files: schema, units, and errors that name the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/plant/hydraulic_params.hpp"

namespace bp = bolter::plant;

namespace {

const std::string kPresetDir = BOLTER_PLANT_PRESET_DIR;

void expect_error(const std::string& yaml, const std::string& fragment) {
  try {
    (void)bp::parse_plant_yaml(yaml);
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PlantFile, PresetFilesEqualTheBuiltInPresets) {
  const bp::LinearPlant t = bp::load_plant_file(kPresetDir + "/table1.yaml");
  const bp::LinearPlant ref = bp::table1_plant();
  EXPECT_NEAR(t.velocity_gain, ref.velocity_gain, 1e-12 * ref.velocity_gain);
  EXPECT_NEAR(t.omega_h, ref.omega_h, 1e-12 * ref.omega_h);
  EXPECT_EQ(t.zeta_h, ref.zeta_h);
  const bp::LinearPlant p = bp::plant_from_spec(kPresetDir + "/paper.yaml");
  EXPECT_NEAR(p.velocity_gain, 45.1, 1e-12);
  EXPECT_NEAR(p.omega_h, 20.9, 1e-9);
  EXPECT_NEAR(p.zeta_h, bp::paper_plant().zeta_h, 1e-9);
  EXPECT_EQ(bp::plant_from_spec("paper").velocity_gain, 45.1);
}

TEST(PlantFile, ConvertsUnits) {
  // 3 Hz = 6 pi rad/s; 20 bar = 2 MPa; a number alone is SI.
  const bp::LinearPlant a =
      bp::parse_plant_yaml("linear: {velocity_gain: 12 1/s, omega_h: 3 Hz, zeta_h: 0.2}");
  EXPECT_NEAR(a.omega_h, 6.0 * std::numbers::pi, 1e-12);
  EXPECT_EQ(a.velocity_gain, 12.0);
  const std::string cyl_mm =
      "cylinder: {stroke: 1100 mm, bore: 8 cm, rod: 45 mm, bulk_modulus: 7000 bar, mass: 2 t, "
      "area_gradient: 18 mm, valve_pressure_drop: 16 bar, density: 0.86 g/cm3, "
      "damping_ratio: 0.4}";
  const bp::LinearPlant b = bp::parse_plant_yaml(cyl_mm);
  EXPECT_NEAR(b.omega_h, bp::table1_plant().omega_h, 1e-9);
  EXPECT_NEAR(b.velocity_gain, bp::table1_plant().velocity_gain, 1e-9);
}

TEST(PlantFile, ErrorsNameTheProblem) {
  expect_error("linear: {velocity_gain: 1, omega_h: 2, zeta: 0.1}", "zeta");
  expect_error("linear: {velocity_gain: 1, omega_h: 2}", "zeta_h");
  expect_error("linear: {velocity_gain: 1, omega_h: 2 kHz, zeta_h: 0.1}", "kHz");
  expect_error("linear: {velocity_gain: one, omega_h: 2, zeta_h: 0.1}", "velocity_gain");
  expect_error("linear: {velocity_gain: -1, omega_h: 2, zeta_h: 0.1}", "velocity_gain");
  expect_error("linear: {velocity_gain: 1, omega_h: .nan, zeta_h: 0.1}", "omega_h");
  expect_error("coefficients: {k: 1, a2: 0.01, a1: 0.1}\nlinear: {velocity_gain: 1}",
               "exactly one");
  expect_error("plant: [1, 2", "malformed");
  expect_error("colour: red", "colour");
  expect_error(
      "cylinder: {stroke: 1 m, bore: 80 mm, rod: 90 mm, bulk_modulus: 700 MPa, "
      "mass: 2000 kg, flow_gain: 0.1, damping_ratio: 0.4}",
      "rod_m");
  // The intervals of the parameters shared with the parameter files (plant_fields.hpp).
  expect_error(
      "cylinder: {stroke: 1 m, bore: 80 mm, rod: 45 mm, bulk_modulus: 700 MPa, "
      "mass: 2000 kg, flow_gain: 0.1, damping_ratio: 12}",
      "cylinder.damping_ratio must be in (0, 10), got 12");
  expect_error(
      "cylinder: {stroke: 1 m, bore: -80 mm, rod: 45 mm, bulk_modulus: 700 MPa, "
      "mass: 2000 kg, flow_gain: 0.1, damping_ratio: 0.4}",
      "cylinder.bore must be > 0, got -0.08");
  expect_error("linear: {velocity_gain: 1, omega_h: 2, zeta_h: 10}",
               "linear.zeta_h must be in (0, 10), got 10");
  try {
    (void)bp::plant_from_spec("/nonexistent/plant.yaml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/plant.yaml"), std::string::npos);
  }
}
