// Derivation of the linear cylinder from physical parameters, and the presets.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/plant/hydraulic_params.hpp"

namespace bp = bolter::plant;

namespace {

constexpr double kPi = std::numbers::pi;

void expect_rejected(const std::function<void(bp::HydraulicCylinderParams&)>& mutate,
                     const std::string& field) {
  bp::HydraulicCylinderParams p = bp::table1_params();
  mutate(p);
  try {
    (void)bp::derive_linear(p);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(HydraulicParams, Table1DerivationByHand) {
  // A_p = pi/4 (0.080^2 - 0.045^2) = pi/4 * 0.004375 = 3.436117e-3 m^2
  // V_t = 1.1 * A_p = 3.779729e-3 m^3
  // omega_h^2 = 4 beta A_p^2 / (V_t m) = 4 beta A_p / (L m) = 4 * 7e8 * 3.436117e-3 / 2200
  //           = 4373.24 -> omega_h = 66.1305 rad/s
  // k_q = 0.62 * 0.018 * sqrt(1.6e6 / 860) = 0.01116 * 43.13311 = 0.481365 m^2/s
  // Kv = k_q / A_p = 140.090 1/s
  const bp::LinearDerivation d = bp::derive_linear(bp::table1_params());
  EXPECT_NEAR(d.piston_area_m2, 3.436117e-3, 1e-9);
  EXPECT_NEAR(d.total_volume_m3, 3.779729e-3, 1e-9);
  EXPECT_NEAR(d.omega_h_rad_s, 66.1305, 1e-4);
  EXPECT_NEAR(d.flow_gain_m2_s, 0.481365, 1e-6);
  EXPECT_NEAR(d.velocity_gain_per_s, 140.090, 1e-3);
  EXPECT_EQ(d.damping_ratio, 0.4);
  EXPECT_EQ(d.plant.omega_h, d.omega_h_rad_s);
}

TEST(HydraulicParams, ScalesLikeTheNaturalFrequencyFormula) {
  // omega_h ~ sqrt(beta / (V_t m)) A_p: x4 beta -> x2 omega; x4 mass -> /2; Kv ~ k_q, not beta.
  const bp::LinearDerivation base = bp::derive_linear(bp::table1_params());
  bp::HydraulicCylinderParams p = bp::table1_params();
  p.bulk_modulus_pa *= 4.0;
  EXPECT_NEAR(bp::derive_linear(p).omega_h_rad_s, 2.0 * base.omega_h_rad_s, 1e-9);
  EXPECT_NEAR(bp::derive_linear(p).velocity_gain_per_s, base.velocity_gain_per_s, 1e-12);
  p = bp::table1_params();
  p.mass_kg *= 4.0;
  EXPECT_NEAR(bp::derive_linear(p).omega_h_rad_s, 0.5 * base.omega_h_rad_s, 1e-9);
  p = bp::table1_params();
  p.valve_pressure_drop_pa *= 4.0;  // k_q ~ sqrt(dp)
  EXPECT_NEAR(bp::derive_linear(p).velocity_gain_per_s, 2.0 * base.velocity_gain_per_s, 1e-9);
}

TEST(HydraulicParams, CapAreaAndExplicitVolumeOptions) {
  // Cap: A = pi/4 0.08^2 = 5.026548e-3; with V_t = L A: omega_h^2 = 4 * 7e8 * 5.026548e-3 / 2200
  // = 6397.4 -> 79.984 rad/s.
  bp::HydraulicCylinderParams p = bp::table1_params();
  p.area = bp::PistonArea::kCap;
  EXPECT_NEAR(bp::derive_linear(p).piston_area_m2, 5.026548e-3, 1e-9);
  EXPECT_NEAR(bp::derive_linear(p).omega_h_rad_s, 79.984, 1e-3);
  // Explicit eq.-1 values: A = 3434e-6, k_q = 0.155 -> Kv = 45.1369; V_t = 10 L A (the factor
  // the paper's 20.9 needs): omega_h^2 = 4 beta A / (10 L m) = 4 * 7e8 * 3434e-6 / 22000 = 437.05
  // -> 20.906 rad/s.
  p = bp::table1_params();
  p.area = bp::PistonArea::kExplicit;
  p.area_m2 = 3434e-6;
  p.flow_gain_m2_s = 0.155;
  p.total_volume_m3 = 10.0 * p.stroke_m * p.area_m2;
  const bp::LinearDerivation d = bp::derive_linear(p);
  EXPECT_NEAR(d.velocity_gain_per_s, 45.1369, 1e-4);
  EXPECT_NEAR(d.omega_h_rad_s, 20.906, 1e-3);
}

TEST(HydraulicParams, PaperAreaIsTheAnnulusWithPiRoundedTo314) {
  // 3.14/4 * (80^2 - 45^2) mm^2 = 0.785 * 4375 = 3434.4 mm^2, vs 3436.1 with the true pi.
  const double annulus_mm2 = kPi / 4.0 * (80.0 * 80.0 - 45.0 * 45.0);
  EXPECT_NEAR(3.14 / 4.0 * 4375.0, 3434.375, 1e-9);
  EXPECT_LT(std::abs(3434.375 - 3434.0) / 3434.0, 2e-4);
  EXPECT_GT(std::abs(annulus_mm2 - 3434.0) / 3434.0, 5e-4);
  EXPECT_NEAR(bp::derive_linear(bp::table1_params()).piston_area_m2 * 1e6, annulus_mm2, 1e-9);
}

TEST(HydraulicParams, PaperPresetIsEq1LastLineExactly) {
  // 45.1 / (s (s^2/436.81 + 0.04 s + 1)): omega_h = sqrt(436.81) = 20.9, zeta = 0.04 * 20.9 / 2
  // = 0.418 (eq. 1's first line says 0.4; the printed 0.04 is 2 * 0.4 / 20.9 = 0.03828 rounded).
  const bp::LinearPlant p = bp::paper_plant();
  EXPECT_DOUBLE_EQ(p.velocity_gain, 45.1);
  EXPECT_NEAR(p.omega_h, 20.9, 1e-12);
  EXPECT_NEAR(p.zeta_h, 0.418, 1e-12);
  const std::complex<double> s(0.0, 7.0);
  EXPECT_NEAR(std::abs(p.evaluate(s) - 45.1 / (s * (s * s / 436.81 + 0.04 * s + 1.0))), 0.0, 1e-12);
}

TEST(HydraulicParams, PresetLookupByName) {
  EXPECT_EQ(bp::plant_preset("paper").velocity_gain, bp::paper_plant().velocity_gain);
  EXPECT_EQ(bp::plant_preset("table1").omega_h, bp::table1_plant().omega_h);
  try {
    (void)bp::plant_preset("papr");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("papr"), std::string::npos);
    EXPECT_NE(m.find("table1"), std::string::npos);
  }
}

TEST(HydraulicParams, RejectsBadPhysicalParametersNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_rejected([&](auto& p) { p.stroke_m = nan; }, "stroke_m");
  expect_rejected([](auto& p) { p.stroke_m = 0.0; }, "stroke_m");
  expect_rejected([](auto& p) { p.bore_m = -0.08; }, "bore_m");
  expect_rejected([](auto& p) { p.rod_m = 0.0; }, "rod_m");
  expect_rejected([](auto& p) { p.rod_m = 0.09; }, "rod_m");
  expect_rejected([&](auto& p) { p.bulk_modulus_pa = nan; }, "bulk_modulus_pa");
  expect_rejected([](auto& p) { p.mass_kg = -1.0; }, "mass_kg");
  expect_rejected([](auto& p) { p.area_gradient_m = 0.0; }, "area_gradient_m");
  expect_rejected([](auto& p) { p.valve_pressure_drop_pa = -1.0; }, "valve_pressure_drop_pa");
  expect_rejected([](auto& p) { p.density_kg_m3 = 0.0; }, "density_kg_m3");
  expect_rejected([](auto& p) { p.discharge_coefficient = 1.5; }, "discharge_coefficient");
  expect_rejected([](auto& p) { p.damping_ratio = 0.0; }, "damping_ratio");
  expect_rejected([](auto& p) { p.total_volume_m3 = -1.0; }, "total_volume_m3");
  expect_rejected([&](auto& p) { p.flow_gain_m2_s = nan; }, "flow_gain_m2_s");
  expect_rejected(
      [](auto& p) {
        p.area = bp::PistonArea::kExplicit;
        p.area_m2 = 0.0;
      },
      "area_m2");
}
