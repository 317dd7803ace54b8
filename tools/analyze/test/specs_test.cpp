// Spec parsers of bolter-analyze: well-formed specs give exactly the written numbers, and every
// malformed spec throws SpecError whose message names the offending key or value.
#include "specs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace bolter::analyze {
namespace {

using controller::ControllerType;
using ::testing::HasSubstr;

// Expects `fn` to throw SpecError whose message contains every one of `needles`.
template <typename Fn>
void expect_spec_error(Fn fn, std::initializer_list<const char*> needles) {
  try {
    fn();
    FAIL() << "expected SpecError";
  } catch (const SpecError& e) {
    for (const char* n : needles) EXPECT_THAT(e.what(), HasSubstr(n));
  }
}

TEST(ControllerSpec, FoPdKeepsTheWrittenGains) {
  const auto spec = parse_controller_spec("fopd:kp=32,kd=0.189,mu=0.308");
  EXPECT_EQ(spec.gains.type, ControllerType::kFoPd);
  EXPECT_DOUBLE_EQ(spec.gains.kp, 32.0);
  EXPECT_DOUBLE_EQ(spec.gains.kd, 0.189);
  EXPECT_DOUBLE_EQ(spec.gains.mu, 0.308);
  EXPECT_FALSE(spec.discrete.approx.has_value());  // the controller library's default
}

TEST(ControllerSpec, FoPdAcceptsApproximationOptions) {
  const auto spec =
      parse_controller_spec("fopd:kp=1,kd=0.01,mu=1.5,approx=refined,order=7,wb=0.1,wh=1000");
  EXPECT_EQ(spec.discrete.approx, fractional::Method::kRefinedOustaloup);
  EXPECT_EQ(spec.discrete.order, 7);
  EXPECT_EQ(spec.discrete.omega_low, 0.1);
  EXPECT_EQ(spec.discrete.omega_high, 1000.0);
}

TEST(ControllerSpec, PdHasUnitDerivativeOrder) {
  const auto spec = parse_controller_spec("pd:kp=32,kd=0.189");
  EXPECT_EQ(spec.gains.type, ControllerType::kPd);
  EXPECT_DOUBLE_EQ(spec.gains.mu, 1.0);
  EXPECT_DOUBLE_EQ(spec.gains.derivative_filter_s, 0.0);
}

TEST(ControllerSpec, PidAndFoPidReadIntegralTerms) {
  const auto pid = parse_controller_spec("pid:kp=2,ki=0.5,kd=0.1,tf=0.001");
  EXPECT_EQ(pid.gains.type, ControllerType::kPid);
  EXPECT_DOUBLE_EQ(pid.gains.ki, 0.5);
  EXPECT_DOUBLE_EQ(pid.gains.derivative_filter_s, 0.001);
  const auto fopid = parse_controller_spec("fopid:kp=2,ki=0.5,lambda=0.9,kd=0.1,mu=1.2");
  EXPECT_EQ(fopid.gains.type, ControllerType::kFoPid);
  EXPECT_DOUBLE_EQ(fopid.gains.lambda, 0.9);
  EXPECT_DOUBLE_EQ(fopid.gains.mu, 1.2);
}

TEST(ControllerSpec, WhitespaceAroundItemsIsIgnored) {
  const auto spec = parse_controller_spec("fopd: kp = 32 , kd=0.189 ,mu=0.308");
  EXPECT_DOUBLE_EQ(spec.gains.kp, 32.0);
}

TEST(ControllerSpec, NonNumericValueIsNamed) {
  expect_spec_error([] { parse_controller_spec("fopd:kp=abc,kd=0.189,mu=0.308"); },
                    {"kp", "'abc'", "not a number"});
}

TEST(ControllerSpec, TrailingGarbageAfterNumberIsRejected) {
  expect_spec_error([] { parse_controller_spec("pd:kp=32x,kd=0.1"); }, {"kp", "'32x'"});
}

TEST(ControllerSpec, UnknownKeyIsNamed) {
  expect_spec_error([] { parse_controller_spec("fopd:kp=32,kd=0.189,mu=0.308,foo=1"); },
                    {"unknown key", "'foo'"});
}

TEST(ControllerSpec, MuOutsideOpenIntervalIsRejected) {
  expect_spec_error([] { parse_controller_spec("fopd:kp=32,kd=0.189,mu=2.5"); }, {"mu", "(0, 2)"});
  // The interval is open: both ends are excluded.
  expect_spec_error([] { parse_controller_spec("fopd:kp=32,kd=0.189,mu=2"); }, {"mu"});
  expect_spec_error([] { parse_controller_spec("fopd:kp=32,kd=0.189,mu=0"); }, {"mu"});
}

TEST(ControllerSpec, MissingKpIsNamed) {
  expect_spec_error([] { parse_controller_spec("fopd:kd=0.189,mu=0.308"); },
                    {"missing required key", "'kp'"});
}

TEST(ControllerSpec, MissingMuForFractionalLawIsNamed) {
  expect_spec_error([] { parse_controller_spec("fopd:kp=32,kd=0.189"); }, {"'mu'"});
}

TEST(ControllerSpec, NanAndInfinityAreRejected) {
  expect_spec_error([] { parse_controller_spec("pd:kp=nan,kd=0.1"); }, {"kp", "finite"});
  expect_spec_error([] { parse_controller_spec("pd:kp=32,kd=inf"); }, {"kd", "finite"});
}

TEST(ControllerSpec, NonPositiveKpIsRejected) {
  expect_spec_error([] { parse_controller_spec("pd:kp=-1,kd=0.1"); }, {"kp", "> 0"});
}

TEST(ControllerSpec, MuIsNotAKeyOfIntegerPd) {
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kd=0.1,mu=0.5"); },
                    {"unknown key", "'mu'"});
}

TEST(ControllerSpec, UnknownTypeAndMalformedItemsAreNamed) {
  expect_spec_error([] { parse_controller_spec("lqr:kp=1"); },
                    {"unknown controller type", "'lqr'"});
  expect_spec_error([] { parse_controller_spec("pd:kp=1,,kd=2"); }, {"empty item"});
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kd"); }, {"'kd'", "key=value"});
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kp=2,kd=0"); }, {"'kp'", "twice"});
  expect_spec_error([] { parse_controller_spec(""); }, {"missing type"});
}

TEST(ControllerSpec, InvalidOustaloupBandAndOrderAreRejected) {
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,wb=10,wh=1"); }, {"wh"});
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,order=2.5"); },
                    {"order", "integer"});
  // 16 is the fractional library's largest Oustaloup order: 17 is refused here, not later.
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,order=17"); },
                    {"order", "[1, 16]", "17"});
  EXPECT_EQ(parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,order=16").discrete.order, 16);
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,approx=pade"); },
                    {"approx", "'pade'"});
}

// The specs check the parameter files' ranges (common/config/PARAMETERS.md) and name the entry.
TEST(ControllerSpec, ValuesOutsideTheParameterFileRangesAreRejected) {
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kd=0.1,umin=-2"); },
                    {"umin", "[-1, 0]", "-2", "controller.output_limits.min"});
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kd=0.1,umax=1.5"); },
                    {"umax", "[0, 1]", "1.5", "controller.output_limits.max"});
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,memory=0"); },
                    {"memory", "[1, 1000000]", "controller.approximation.gl_memory"});
  expect_spec_error([] { parse_controller_spec("pid:kp=1,kd=0,ki=-1"); },
                    {"ki", ">= 0", "controller.gains.ki"});
  expect_spec_error([] { parse_controller_spec("pd:kp=1,kd=0.1,tf=-0.1"); },
                    {"tf", ">= 0", "controller.gains.derivative_filter_s"});
  expect_spec_error([] { parse_controller_spec("fopid:kp=1,kd=0.1,ki=0.1,mu=0.5,lambda=2"); },
                    {"lambda", "(0, 2)", "controller.gains.lambda"});
  expect_spec_error([] { parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,wb=0"); },
                    {"wb", "> 0", "band_low_rad_s"});
  // The file's method name and its short form.
  EXPECT_EQ(parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,approx=refined_oustaloup").discrete.approx,
            fractional::Method::kRefinedOustaloup);
  EXPECT_EQ(parse_controller_spec("fopd:kp=1,kd=1,mu=0.5,approx=refined").discrete.approx,
            fractional::Method::kRefinedOustaloup);
  EXPECT_EQ(parse_controller_spec("pd:kp=1,kd=0.1").gains.derivative_filter_s, 0.0);
}

TEST(ShaperSpec, ToleranceOutsideTheParameterFileRangeIsRejected) {
  expect_spec_error([] { parse_shaper_spec("ei:w=10,zeta=0.1,v=1"); },
                    {"v", "(0, 1)", "shaper.tolerance"});
  expect_spec_error([] { parse_shaper_spec("auto:ei,v=0"); }, {"v", "(0, 1)"});
  EXPECT_DOUBLE_EQ(parse_shaper_spec("ei:w=10,zeta=0.1").tolerance, 0.05);
  expect_spec_error([] { parse_shaper_spec("none:w=10,zeta=0.1"); }, {"unknown shaper type"});
}

TEST(ShaperSpec, ZvdKeepsTheWrittenMode) {
  const auto spec = parse_shaper_spec("zvd:w=345.8105,zeta=0.0176");
  EXPECT_EQ(spec.type, ShaperType::kZvd);
  EXPECT_FALSE(spec.automatic);
  EXPECT_DOUBLE_EQ(spec.omega, 345.8105);
  EXPECT_DOUBLE_EQ(spec.zeta, 0.0176);
}

TEST(ShaperSpec, EveryTypeNameIsKnown) {
  for (const char* name : {"zv", "zvd", "zvdd", "ei", "ei2", "ei3", "mzv"}) {
    const auto spec = parse_shaper_spec(std::string(name) + ":w=10,zeta=0.1");
    EXPECT_EQ(shaping::to_string(spec.type), name);
  }
}

TEST(ShaperSpec, AutoNeedsOnlyTheType) {
  const auto spec = parse_shaper_spec("auto:zvd");
  EXPECT_TRUE(spec.automatic);
  EXPECT_EQ(spec.type, ShaperType::kZvd);
  const auto ei = parse_shaper_spec("auto:ei,v=0.1");
  EXPECT_EQ(ei.type, ShaperType::kEi);
  EXPECT_DOUBLE_EQ(ei.tolerance, 0.1);
}

TEST(ShaperSpec, BadModesAndNamesAreRejected) {
  expect_spec_error([] { parse_shaper_spec("zvd:w=-1,zeta=0.1"); }, {"w", "> 0"});
  expect_spec_error([] { parse_shaper_spec("zvd:w=10,zeta=1"); }, {"zeta", "[0, 1)"});
  expect_spec_error([] { parse_shaper_spec("zvd:w=10"); }, {"'zeta'"});
  expect_spec_error([] { parse_shaper_spec("zzz:w=10,zeta=0.1"); }, {"unknown shaper type"});
  expect_spec_error([] { parse_shaper_spec("auto:"); }, {"missing type"});
  expect_spec_error([] { parse_shaper_spec("auto:zvd,w=3"); }, {"unknown key", "'w'"});
  expect_spec_error([] { parse_shaper_spec("zvd:w=nan,zeta=0.1"); }, {"w", "finite"});
}

TEST(PlantSpec, TableOnePresetIsAValidPlant) {
  const auto spec = parse_plant_spec("table1");
  EXPECT_GT(spec.plant.velocity_gain, 0.0);
  EXPECT_GT(spec.plant.omega_h, 0.0);
  EXPECT_GT(spec.plant.zeta_h, 0.0);
}

TEST(PlantSpec, PaperPresetIsEquationOne) {
  // Eq. 1: 45.1 / (s (s^2/436.81 + 0.04 s + 1)) -> wh = sqrt(436.81) = 20.9 rad/s,
  // zeta = 0.04 * wh / 2 = 0.418.
  constexpr double kWh = 20.9;
  const auto spec = parse_plant_spec("paper");
  EXPECT_DOUBLE_EQ(spec.plant.velocity_gain, 45.1);
  EXPECT_NEAR(spec.plant.omega_h, kWh, 1e-12);
  EXPECT_NEAR(spec.plant.zeta_h, 0.04 * kWh / 2.0, 1e-12);
}

class PlantFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& body) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("bolter_plant_spec_" + std::to_string(counter_++) + "_" +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
    std::ofstream(path) << body;
    paths_.push_back(path);
    return path.string();
  }
  void TearDown() override {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }

 private:
  int counter_ = 0;
  std::vector<std::filesystem::path> paths_;
};

TEST_F(PlantFileTest, LinearSectionIsReadAsWritten) {
  const auto spec =
      parse_plant_spec(write("linear:\n  velocity_gain: 10\n  omega_h: 50\n  zeta_h: 0.2\n"));
  EXPECT_DOUBLE_EQ(spec.plant.velocity_gain, 10.0);
  EXPECT_DOUBLE_EQ(spec.plant.omega_h, 50.0);
  EXPECT_DOUBLE_EQ(spec.plant.zeta_h, 0.2);
}

TEST_F(PlantFileTest, MissingFileIsNamed) {
  expect_spec_error([] { parse_plant_spec("/nonexistent/bolter_plant.yaml"); },
                    {"/nonexistent/bolter_plant.yaml", "no such file"});
}

TEST_F(PlantFileTest, BadContentsNameTheFileAndTheKey) {
  const auto missing = write("linear:\n  velocity_gain: 10\n  omega_h: 50\n");
  expect_spec_error([&] { parse_plant_spec(missing); }, {missing.c_str(), "zeta_h"});
  expect_spec_error(
      [&] {
        parse_plant_spec(write("linear:\n  velocity_gain: -1\n  omega_h: 50\n  zeta_h: 0.2\n"));
      },
      {"velocity_gain"});
  expect_spec_error([&] { parse_plant_spec(write("linear:\n  bore: 80\n")); }, {"'bore'"});
  expect_spec_error([&] { parse_plant_spec(write("linear: [1, 2\n")); }, {"plant"});
}

TEST(FiniteDouble, AcceptsSignsAndExponents) {
  EXPECT_DOUBLE_EQ(parse_finite_double("+1.5e-3", "x"), 1.5e-3);
  EXPECT_DOUBLE_EQ(parse_finite_double("-2", "x"), -2.0);
  expect_spec_error([] { parse_finite_double("", "value of x"); }, {"value of x"});
}

}  // namespace
}  // namespace bolter::analyze
