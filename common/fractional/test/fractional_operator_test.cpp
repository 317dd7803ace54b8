// The unified operator: Oustaloup-SOS and Gruenwald-Letnikov time responses against each other
// and against the exact steady-state sine response.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bolter/fractional/exact.hpp"
#include "bolter/fractional/fractional_operator.hpp"

namespace bf = bolter::fractional;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTs = 1e-3;
}  // namespace

TEST(FractionalOperator, GlAndOustaloupTimeResponsesAgreeOnASine) {
  // Input sin(w0 t), w0 = 10 rad/s; after the transients both outputs are the exact response
  // A w0^alpha sin(w0 t + alpha pi/2) distorted by their own frequency error:
  //   classic Oustaloup on [0.5, 1000]: phase deficit alpha (atan(wb/w0) + atan(w0/wh))
  //     = 0.5 (0.0500 + 0.0100) = 0.0300 rad (magnitude error ~ 1e-3, ripple negligible, N=7);
  //   GL (full memory): delay alpha h / 2 -> phase alpha w0 h / 2 = 0.0025 rad, magnitude factor
  //     |2 sin(w0 h/2) / (w0 h)|^alpha = 1 - 2e-6.
  // A phase error e moves a unit sine by at most |e|, so each output stays within
  // w0^alpha (e + 2e-3) of the exact one, and the two within the sum.
  constexpr double kAlpha = 0.5, kW0 = 10.0;
  bf::OperatorSpec os;
  os.alpha = kAlpha;
  os.method = bf::Method::kOustaloup;
  os.omega_low = 0.5;
  os.omega_high = 1000.0;
  os.order = 7;
  bf::OperatorSpec gs = os;
  gs.method = bf::Method::kGrunwaldLetnikov;
  constexpr int kSteps = 30000;  // 30 s: the slowest Oustaloup pole (> 0.5 rad/s) has decayed
  gs.gl_memory = kSteps + 1;
  bf::FractionalOperator ous(os, kTs), gl(gs, kTs);
  const double amp = std::pow(kW0, kAlpha);
  const double e_ous = kAlpha * (std::atan(0.5 / kW0) + std::atan(kW0 / 1000.0)) + 2e-3;
  const double e_gl = kAlpha * kW0 * kTs / 2.0 + 2e-3;
  double max_diff = 0.0;
  for (int k = 0; k <= kSteps; ++k) {
    const double t = k * kTs;
    const double u = std::sin(kW0 * t);
    const double yo = ous.step(u);
    const double yg = gl.step(u);
    if (t < 25.0) continue;
    const double exact = amp * std::sin(kW0 * t + kAlpha * kPi / 2.0);
    EXPECT_LE(std::abs(yo - exact), amp * e_ous) << t;
    EXPECT_LE(std::abs(yg - exact), amp * e_gl) << t;
    EXPECT_LE(std::abs(yo - yg), amp * (e_ous + e_gl)) << t;
    max_diff = std::max(max_diff, std::abs(yo - yg));
  }
  // ... and the comparison is not vacuous: the two differ by about the Oustaloup deficit.
  EXPECT_GT(max_diff, 0.5 * amp * (e_ous - e_gl - 4e-3));
}

TEST(FractionalOperator, OrderZeroIsTheIdentity) {
  bf::OperatorSpec os;
  os.alpha = 0.0;
  bf::FractionalOperator op(os, kTs);
  for (double x : {1.0, -2.0, 3.5}) EXPECT_EQ(op.step(x), x);
}

TEST(FractionalOperator, SteadyStateInitialisationForEveryMethod) {
  for (auto m :
       {bf::Method::kOustaloup, bf::Method::kRefinedOustaloup, bf::Method::kGrunwaldLetnikov}) {
    bf::OperatorSpec os;
    os.alpha = 0.7;
    os.method = m;
    os.gl_memory = 300;
    bf::FractionalOperator op(os, kTs);
    op.set_steady_state(1.5);
    for (int k = 0; k < 500; ++k) {
      EXPECT_NEAR(op.step(1.5), 1.5 * op.steady_state_gain(), 1e-10) << bf::method_name(m);
    }
  }
}

TEST(FractionalOperator, ParsesMethodNamesAndRejectsUnknownOnes) {
  EXPECT_EQ(bf::parse_method("oustaloup"), bf::Method::kOustaloup);
  EXPECT_EQ(bf::parse_method("refined"), bf::Method::kRefinedOustaloup);
  EXPECT_EQ(bf::parse_method("gl"), bf::Method::kGrunwaldLetnikov);
  try {
    (void)bf::parse_method("tustin");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tustin"), std::string::npos);
  }
}

TEST(FractionalOperator, RejectsABandAboveNyquist) {
  bf::OperatorSpec os;
  os.omega_high = 4000.0;  // Nyquist at 1 kHz is 3141.6 rad/s
  try {
    bf::FractionalOperator op(os, kTs);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("omega_high"), std::string::npos) << e.what();
  }
}
