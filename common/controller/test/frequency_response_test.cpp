// Each discrete law's frequency response against the continuous ControllerGains::evaluate.
//
// Exact identities (checked to rounding):
//   backward Euler  s -> s_be(w) = (1 - e^{-jwT})/T
//   Tustin          s -> s_tu(w) = j (2/T) tan(wT/2), and the trapezoidal integrator is 1/s_tu
//   Oustaloup SOS   F_d(w) = F_c(j c tan(wT/2))   (fractional tests), so the controller's
//                   response equals Kp (1 + Kd F_d(w)) with F_d from the same design.
// Bounds against the continuous law (derived in each test).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/fractional/exact.hpp"
#include "bolter/fractional/fractional_operator.hpp"
#include "bolter/fractional/grunwald_letnikov.hpp"

namespace bc = bolter::controller;
namespace bf = bolter::fractional;
using cd = std::complex<double>;

namespace {

constexpr double kTs = 1e-3;
constexpr double kPi = std::numbers::pi;

bc::DiscreteController make(const bc::ControllerParams& p) {
  bc::DiscreteController c;
  EXPECT_TRUE(c.configure(p).ok());
  return c;
}

cd s_backward_euler(double w) { return (1.0 - std::polar(1.0, -w * kTs)) / kTs; }
cd s_tustin(double w) { return cd(0.0, 2.0 / kTs * std::tan(0.5 * w * kTs)); }

}  // namespace

TEST(ControllerFrequencyResponse, BackwardEulerPdIsTheContinuousLawAtTheMappedPoint) {
  // Identity C_d(w) = C_c(s_be(w)); and since d/ds [s/(1+Tf s)] = 1/(1+Tf s)^2 has modulus <= 1
  // for Re s >= 0 (both s_be and jw have Re >= 0), |C_d - C_c(jw)| <= Kp Kd |s_be - jw|, with
  // |s_be - jw| ~ w^2 T / 2: the error grows like the half-sample delay.
  for (double tf : {0.0, 0.002}) {
    bc::ControllerParams p;
    p.gains.type = bc::ControllerType::kPd;
    p.gains.kp = 32.0;
    p.gains.kd = 0.189;
    p.gains.derivative_filter_s = tf;
    const auto c = make(p);
    for (double w = 0.1; w < kPi / kTs; w *= 1.25) {
      const cd cdisc = c.frequency_response(w);
      EXPECT_LE(std::abs(cdisc - p.gains.evaluate(s_backward_euler(w))), 1e-9 * std::abs(cdisc));
      EXPECT_LE(std::abs(cdisc - p.gains.evaluate(cd(0.0, w))),
                p.gains.kp * p.gains.kd * std::abs(s_backward_euler(w) - cd(0.0, w)) + 1e-9)
          << "w=" << w;
    }
  }
}

TEST(ControllerFrequencyResponse, TustinPidIsTheContinuousLawAtTheWarpedFrequency) {
  // Both the Tustin derivative and the trapezoidal integrator are the continuous terms at s_tu:
  // C_d(w) = C_c(j (2/T) tan(wT/2)) exactly; below 0.1 Nyquist the warp is < 0.83 %.
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPid;
  p.gains.kp = 20.0;
  p.gains.ki = 3.0;
  p.gains.kd = 0.05;
  p.gains.derivative_filter_s = 0.004;
  p.derivative = bc::DerivativeDiscretization::kTustin;
  const auto c = make(p);
  for (double w = 0.01; w < 0.95 * kPi / kTs; w *= 1.25) {
    const cd cdisc = c.frequency_response(w);
    EXPECT_LE(std::abs(cdisc / p.gains.evaluate(s_tustin(w)) - 1.0), 1e-9) << w;
  }
}

TEST(ControllerFrequencyResponse, OustaloupFoPdMatchesTheContinuousLawWithinTheBand) {
  // C_d = Kp (1 + Kd F_d), C_c = Kp (1 + Kd (jw)^mu): |C_d - C_c| = Kp Kd |F_d - (jw)^mu|.
  // Refined Oustaloup, N = 7 on [0.1, 1000]: the fractional tests bound |ln(F_c / s^mu)| inside
  // the band by the Euler-Maclaurin term (~mu(1-mu^2)L^2/96, L = 0.61: 1.2e-3), the ripple (~0)
  // and the Pade remainder 1.2 mu(1-mu^2)/12 ((w/wh)^3 + (wb/w)^3) (<= 0.056 at the edges);
  // Tustin warping adds 2 ln(1 + eps), eps = (2/(wT)) tan(wT/2) - 1. Since |e^z - 1| <= 1.1 |z|
  // for |z| < 0.2, |F_d - (jw)^mu| <= 1.1 w^mu (sum of those).
  constexpr double kMu = 0.308, kWb = 0.1, kWh = 1000.0;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kFoPd;
  p.gains.kp = 32.0;
  p.gains.kd = 0.189;
  p.gains.mu = kMu;
  p.approximation.method = bf::Method::kRefinedOustaloup;
  p.approximation.order = 7;
  p.approximation.omega_low = kWb;
  p.approximation.omega_high = kWh;
  const auto c = make(p);
  bf::OperatorSpec os;
  os.alpha = kMu;
  os.method = bf::Method::kRefinedOustaloup;
  os.order = 7;
  os.omega_low = kWb;
  os.omega_high = kWh;
  const bf::FractionalOperator op(os, kTs);
  const double spacing = std::log(kWh / kWb) / 15.0;
  const double em = 2.0 * kMu * (1.0 - kMu * kMu) * spacing * spacing / 24.0 * 0.5;
  for (double w = kWb; w <= kWh; w *= 1.2) {
    const cd cdisc = c.frequency_response(w);
    EXPECT_LE(std::abs(cdisc - p.gains.kp * (1.0 + p.gains.kd * op.response(w))),
              1e-12 * std::abs(cdisc));
    const double eps = 2.0 / (w * kTs) * std::tan(0.5 * w * kTs) - 1.0;
    const double pade =
        1.2 * kMu * (1.0 - kMu * kMu) / 12.0 * (std::pow(w / kWh, 3) + std::pow(kWb / w, 3));
    const double bound = 1.1 * std::pow(w, kMu) * (em + 2.0 * pade + 2.0 * std::log1p(eps));
    EXPECT_LE(std::abs(cdisc - p.gains.evaluate(cd(0.0, w))), p.gains.kp * p.gains.kd * bound)
        << "w=" << w;
  }
}

TEST(ControllerFrequencyResponse, GrunwaldLetnikovFoPdMatchesWithinTruncationAndDelayBound) {
  // GL with memory M: F = h^-mu sum_{k<M} w_k q^k. Infinite memory gives s_be^mu exactly; the
  // dropped tail is bounded by h^-mu sum_{k>=M} |w_k| = h^-mu |sum_{k<M} w_k| (0 < mu < 1: all
  // w_k, k >= 1, negative; total sum 0). Hence
  //   |F - (jw)^mu| <= h^-mu |sum_{k<M} w_k| + |s_be^mu - (jw)^mu|.
  constexpr double kMu = 0.5;
  constexpr std::size_t kMemory = 2000;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kFoPd;
  p.gains.kp = 10.0;
  p.gains.kd = 0.2;
  p.gains.mu = kMu;
  p.approximation.method = bf::Method::kGrunwaldLetnikov;
  p.approximation.gl_memory = kMemory;
  const auto c = make(p);
  double head = 0.0;
  for (double w : bf::grunwald_letnikov_weights(kMu, kMemory)) head += w;
  const double tail = std::pow(kTs, -kMu) * std::abs(head);
  for (double w = 1.0; w < kPi / kTs; w *= 1.3) {
    const cd err = c.frequency_response(w) - p.gains.evaluate(cd(0.0, w));
    const double delay =
        std::abs(bf::fractional_power(s_backward_euler(w), kMu) - bf::exact_response(w, kMu));
    EXPECT_LE(std::abs(err), p.gains.kp * p.gains.kd * (tail + delay) * (1.0 + 1e-9) + 1e-12) << w;
  }
}

TEST(ControllerFrequencyResponse, FoPidIntegralIsTrapezoidTimesFractionalRemainder) {
  // I_d(w) = (1/s_tu(w)) F_{1-lambda}(w); for lambda = 1 that is the Tustin integrator exactly.
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kFoPid;
  p.gains.kp = 5.0;
  p.gains.ki = 2.0;
  p.gains.kd = 0.0;
  p.gains.mu = 0.5;
  p.gains.lambda = 1.0;
  const auto c = make(p);
  for (double w = 0.01; w < 0.9 * kPi / kTs; w *= 1.5) {
    const cd expected = p.gains.kp * (1.0 + p.gains.ki / s_tustin(w));
    EXPECT_LE(std::abs(c.frequency_response(w) / expected - 1.0), 1e-9) << w;
  }
  // lambda = 0.6, w in [1, 100] (a decade inside the default band [0.1, 1000], N = 5, L = 0.84):
  // the refined s^0.4 is within 2 * 0.4 (1 - 0.16) L^2 / 24 * 0.5 = 5e-3 (Euler-Maclaurin; the
  // Pade terms are < 1e-4 here) and the trapezoid warp is < 8.4e-4 at 100 rad/s, so the integral
  // term is within ~0.6 %; the proportional term leads it by at most lambda pi/2 = 54 deg, so they
  // add without cancelling and the whole law is within 0.6 % too. We allow 1 %.
  p.gains.lambda = 0.6;
  const auto c2 = make(p);
  for (double w = 1.0; w <= 100.0; w *= 1.5) {
    const cd cc = p.gains.evaluate(cd(0.0, w));
    EXPECT_LE(std::abs(c2.frequency_response(w) / cc - 1.0), 0.01) << w;
  }
}
