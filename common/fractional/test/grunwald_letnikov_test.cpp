// Gruenwald-Letnikov against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/fractional/grunwald_letnikov.hpp"

namespace bf = bolter::fractional;

namespace {

// sign of Gamma(x) for x not a non-positive integer: negative on (-1,0), (-3,-2), ...
double gamma_sign(double x) {
  if (x > 0.0) return 1.0;
  return static_cast<int>(std::ceil(-x)) % 2 == 1 ? -1.0 : 1.0;
}

}  // namespace

TEST(GrunwaldLetnikov, RecursiveWeightsEqualTheGammaFunctionClosedForm) {
  // w_k = (-1)^k binom(alpha, k) = Gamma(k - alpha) / (Gamma(-alpha) Gamma(k + 1)).
  for (double alpha : {0.308, 0.5, 0.9, 1.5, -0.4}) {
    const std::vector<double> w = bf::grunwald_letnikov_weights(alpha, 400);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double kk = static_cast<double>(k);
      const double magnitude =
          std::exp(std::lgamma(kk - alpha) - std::lgamma(-alpha) - std::lgamma(kk + 1.0));
      const double expected = gamma_sign(kk - alpha) * gamma_sign(-alpha) * magnitude;
      EXPECT_NEAR(w[k], expected, 1e-11 * std::abs(expected) + 1e-300) << alpha << " k=" << k;
    }
  }
}

TEST(GrunwaldLetnikov, WeightsComposeLikeOperatorOrders) {
  // (1 - q)^a (1 - q)^b = (1 - q)^(a+b): the weight sequences convolve.
  const double a = 0.3, b = 0.9;
  const std::size_t n = 200;
  const auto wa = bf::grunwald_letnikov_weights(a, n);
  const auto wb = bf::grunwald_letnikov_weights(b, n);
  const auto wab = bf::grunwald_letnikov_weights(a + b, n);
  for (std::size_t k = 0; k < n; ++k) {
    double c = 0.0;
    for (std::size_t i = 0; i <= k; ++i) c += wa[i] * wb[k - i];
    EXPECT_NEAR(c, wab[k], 1e-13) << k;
  }
}

TEST(GrunwaldLetnikov, OrderOneIsTheBackwardDifference) {
  constexpr double kH = 0.01;
  bf::GrunwaldLetnikov d(1.0, kH, 50);
  double prev = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double x = std::sin(0.1 * k) + 0.01 * k * k;
    EXPECT_NEAR(d.step(x), (x - prev) / kH, 1e-9);
    prev = x;
  }
}

TEST(GrunwaldLetnikov, PowerOfTimeMatchesClosedFormToFirstOrder) {
  // D^alpha t^p = Gamma(p+1)/Gamma(p+1-alpha) t^(p-alpha). GL's symbol is
  // ((1 - e^{-sh})/h)^alpha = s^alpha e^{-alpha s h/2} (1 + O(h^2 s^2)): it evaluates the
  // derivative half alpha steps late, so its leading error at t is
  //   -(alpha h / 2) d/dt D^alpha t^p = -(alpha h/2) (p - alpha) Gamma(p+1)/Gamma(p+1-alpha)
  //   t^(p-alpha-1)
  // (zero for p = alpha). We require the error to equal this within 1 % + h^2.
  constexpr double kT = 1.0;
  for (double alpha : {0.308, 0.5, 0.9, 1.5}) {
    for (double p : {1.0, 1.5, 2.0}) {
      for (int n : {500, 1000, 2000}) {
        const double h = kT / n;
        bf::GrunwaldLetnikov d(alpha, h, static_cast<std::size_t>(n) + 1);  // full memory
        double y = 0.0;
        for (int k = 0; k <= n; ++k) y = d.step(std::pow(k * h, p));
        const double c = std::tgamma(p + 1.0) / std::tgamma(p + 1.0 - alpha);
        const double exact = c * std::pow(kT, p - alpha);
        const double predicted =
            -(alpha * h / 2.0) * (p - alpha) * c * std::pow(kT, p - alpha - 1.0);
        EXPECT_NEAR(y - exact, predicted, 0.01 * std::abs(predicted) + h * h)
            << "alpha=" << alpha << " p=" << p << " n=" << n;
      }
    }
  }
}

TEST(GrunwaldLetnikov, ShortMemoryErrorIsBoundedByTheDroppedWeights) {
  // For 0 < alpha < 1, w_k < 0 for k >= 1 and sum_k w_k = 0, so the weights dropped beyond M sum
  // to |sum_{k<M} w_k| and the truncation error is at most h^-alpha max|x| |sum_{k<M} w_k|.
  // A constant input (after rest) attains it: that case is checked for equality.
  constexpr double kH = 1e-3, kAlpha = 0.5;
  constexpr std::size_t kMemory = 100, kSteps = 3000;
  bf::GrunwaldLetnikov full(kAlpha, kH, kSteps + 1), shortm(kAlpha, kH, kMemory);
  const auto w = bf::grunwald_letnikov_weights(kAlpha, kSteps + 1);
  double head = 0.0;
  for (std::size_t k = 0; k < kMemory; ++k) head += w[k];
  const double bound = std::pow(kH, -kAlpha) * std::abs(head);
  double y_full = 0.0, y_short = 0.0;
  for (std::size_t k = 0; k <= kSteps; ++k) {
    const double x = std::sin(0.01 * static_cast<double>(k));  // |x| <= 1
    y_full = full.step(x);
    y_short = shortm.step(x);
    EXPECT_LE(std::abs(y_full - y_short), bound + 1e-12) << k;
  }
  bf::GrunwaldLetnikov full_c(kAlpha, kH, kSteps + 1), short_c(kAlpha, kH, kMemory);
  for (std::size_t k = 0; k <= kSteps; ++k) {
    y_full = full_c.step(1.0);
    y_short = short_c.step(1.0);
  }
  double tail = 0.0;  // sum_{M <= k <= kSteps} w_k, what the short memory drops here
  for (std::size_t k = kMemory; k <= kSteps; ++k) tail += w[k];
  EXPECT_NEAR(y_short - y_full, -std::pow(kH, -kAlpha) * tail, 1e-9);
  EXPECT_LE(std::abs(y_short - y_full), bound);
}

TEST(GrunwaldLetnikov, FilledHistoryGivesTheSteadyStateOutput) {
  bf::GrunwaldLetnikov d(0.308, 1e-3, 500);
  constexpr double kX = -1.75;
  d.fill(kX);
  for (int k = 0; k < 1200; ++k) EXPECT_NEAR(d.step(kX), d.steady_state_gain() * kX, 1e-10);
}

TEST(GrunwaldLetnikov, RejectsBadArgumentsNamingThem) {
  const auto expect_error = [](auto&& fn, const std::string& what) {
    try {
      fn();
      ADD_FAILURE() << "accepted a bad " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error([] { bf::GrunwaldLetnikov(std::nan(""), 1e-3, 10); }, "alpha");
  expect_error([] { bf::GrunwaldLetnikov(2.0, 1e-3, 10); }, "alpha");
  expect_error([] { bf::GrunwaldLetnikov(0.5, 0.0, 10); }, "step_s");
  expect_error([] { bf::GrunwaldLetnikov(0.5, 1e-3, 0); }, "memory");
}
