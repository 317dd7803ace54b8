// Identification from records simulated with the project's exact ZOH plant and known parameters.
// The expected values are the simulation's parameters (independent of the estimator).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/identification/identify.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bi = bolter::identification;
namespace bp = bolter::plant;

namespace {

constexpr double kTs = 1e-3;  // the deployments' control period

// The known plants: eq. 1 as printed, Kv scaled by 0.8 and 1.2, omega_h shifted by -/+ 20 %.
std::vector<std::pair<std::string, bp::LinearPlant>> known_plants() {
  const bp::LinearPlant p = bp::paper_plant();
  auto scaled = [&](double kv, double wh) {
    return bp::LinearPlant{p.velocity_gain * kv, p.omega_h * wh, p.zeta_h};
  };
  return {{"default", p},
          {"gain 0.8", scaled(0.8, 1.0)},
          {"gain 1.2", scaled(1.2, 1.0)},
          {"omega_h -20%", scaled(1.0, 0.8)},
          {"omega_h +20%", scaled(1.0, 1.2)}};
}

// Open loop: u[k] given, y[k+1] = plant.step(u[k]).
bi::Record open_loop(const bp::LinearPlant& plant, const std::vector<double>& u) {
  bp::DiscreteLinearPlant d(plant, kTs);
  d.reset(0.5);
  bi::Record r{kTs, u, {}};
  r.y.push_back(d.position());
  for (std::size_t k = 0; k + 1 < u.size(); ++k) r.y.push_back(d.step(u[k]));
  return r;
}

// A pseudo-random binary input, +-1 mm of spool, switching with probability 1/20 per sample.
std::vector<double> prbs(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::bernoulli_distribution flip(0.05);
  std::vector<double> u(n);
  double level = 1e-3;
  for (double& v : u) {
    if (flip(gen)) level = -level;
    v = level;
  }
  return u;
}

// A linear chirp from 0.2 Hz to 10 Hz over the record, 1 mm amplitude.
std::vector<double> chirp(std::size_t n) {
  std::vector<double> u(n);
  const double t_end = static_cast<double>(n) * kTs, f0 = 0.2, f1 = 10.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kTs;
    u[k] = 1e-3 * std::sin(2.0 * M_PI * (f0 * t + 0.5 * (f1 - f0) / t_end * t * t));
  }
  return u;
}

// Closed loop: a 0.1 m reference step at 0.1 s, u = kp (e + kd de/dt) from the measured y.
bi::Record closed_loop_step(const bp::LinearPlant& plant, double kp, double kd, std::size_t n) {
  bp::DiscreteLinearPlant d(plant, kTs);
  d.reset(0.3);
  bi::Record r{kTs, {}, {}};
  double prev_e = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double ref = k >= 100 ? 0.4 : 0.3;
    const double y = d.position();
    const double e = ref - y;
    const double u = kp * (e + kd * (k == 0 ? 0.0 : (e - prev_e) / kTs));
    prev_e = e;
    r.y.push_back(y);
    r.u.push_back(u);
    d.step(u);
  }
  return r;
}

void expect_within(const bi::Estimate& e, const bp::LinearPlant& truth) {
  ASSERT_TRUE(e.ok) << e.message;
  EXPECT_TRUE(e.excited) << e.message;
  EXPECT_NEAR(e.plant.velocity_gain / truth.velocity_gain, 1.0, 0.03);
  EXPECT_NEAR(e.plant.omega_h / truth.omega_h, 1.0, 0.05);
  EXPECT_NEAR(e.plant.zeta_h / truth.zeta_h, 1.0, 0.05);
  EXPECT_GT(e.vaf, 0.999);
}

void for_each_plant(const std::function<bi::Record(const bp::LinearPlant&)>& make) {
  for (const auto& [name, plant] : known_plants()) {
    SCOPED_TRACE(name);
    expect_within(bi::identify_linear(make(plant)), plant);
  }
}

}  // namespace

TEST(IdentifyLinear, RecoversKnownPlantsFromPrbs) {
  for_each_plant([](const bp::LinearPlant& p) { return open_loop(p, prbs(5000, 7)); });
}

TEST(IdentifyLinear, RecoversKnownPlantsFromChirp) {
  for_each_plant([](const bp::LinearPlant& p) { return open_loop(p, chirp(5000)); });
}

TEST(IdentifyLinear, RecoversKnownPlantsFromClosedLoopStepWithPLaw) {
  for_each_plant([](const bp::LinearPlant& p) { return closed_loop_step(p, 0.155, 0.0, 3000); });
}

TEST(IdentifyLinear, RecoversKnownPlantsFromClosedLoopStepWithPdLaw) {
  for_each_plant([](const bp::LinearPlant& p) { return closed_loop_step(p, 0.2, 0.02, 3000); });
}

TEST(IdentifyLinear, ReportsSlowInputAsNotExcitingTheMode) {
  // A 0.05 Hz sine: two decades below omega_h = 20.9 rad/s the joint is a pure integrator.
  std::vector<double> u(10000);
  for (std::size_t k = 0; k < u.size(); ++k) {
    u[k] = 1e-3 * std::sin(2.0 * M_PI * 0.05 * static_cast<double>(k) * kTs);
  }
  const bp::LinearPlant truth = bp::paper_plant();
  const bi::Estimate e = bi::identify_linear(open_loop(truth, u));
  ASSERT_TRUE(e.ok) << e.message;
  EXPECT_FALSE(e.excited) << "mode sensitivity " << e.mode_sensitivity;
  EXPECT_NE(e.message.find("does not excite the hydraulic mode"), std::string::npos) << e.message;
  EXPECT_NE(bi::format_estimate(e).find("does not excite"), std::string::npos);
  // The integrator's gain is still determined by a slow input.
  EXPECT_NEAR(e.plant.velocity_gain / truth.velocity_gain, 1.0, 0.03);
}

TEST(IdentifyLinear, NoisyPositionsGiveIntervalsContainingTheTruth) {
  // 95 % intervals: over 20 independent records each parameter's interval holds the truth in
  // at least 16 (the probability of fewer is below 2 % for a correct 95 % interval).
  const bp::LinearPlant truth = bp::paper_plant();
  int kv_in = 0, wh_in = 0, zeta_in = 0;
  const int runs = 20;
  for (int s = 0; s < runs; ++s) {
    bi::Record r = open_loop(truth, prbs(4000, 100 + static_cast<unsigned>(s)));
    std::mt19937 gen(1000 + static_cast<unsigned>(s));
    std::normal_distribution<double> noise(0.0, 20e-6);  // 20 um position noise
    for (double& y : r.y) y += noise(gen);
    const bi::Estimate e = bi::identify_linear(r);
    ASSERT_TRUE(e.ok) << e.message;
    auto in = [](const bi::Interval& i, double v) { return i.lower <= v && v <= i.upper; };
    kv_in += in(e.velocity_gain, truth.velocity_gain);
    wh_in += in(e.omega_h, truth.omega_h);
    zeta_in += in(e.zeta_h, truth.zeta_h);
    EXPECT_GT(e.velocity_gain.upper, e.velocity_gain.lower);
    EXPECT_GT(e.omega_h.relative_std_error, 0.0);
  }
  EXPECT_GE(kv_in, 16);
  EXPECT_GE(wh_in, 16);
  EXPECT_GE(zeta_in, 16);
}

TEST(IdentifyLinear, NoiseFreeIntervalsAreTight) {
  const bp::LinearPlant truth = bp::paper_plant();
  const bi::Estimate e = bi::identify_linear(open_loop(truth, prbs(5000, 3)));
  ASSERT_TRUE(e.ok);
  EXPECT_LT(e.omega_h.relative_std_error, 1e-4);
  EXPECT_LT(e.nrms, 1e-4);
}

TEST(IdentifyLinear, RecordWithoutInputIsNotIdentified) {
  const bi::Estimate e =
      bi::identify_linear(open_loop(bp::paper_plant(), std::vector<double>(500, 0.0)));
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.message.find("no valve input"), std::string::npos) << e.message;
}

TEST(IdentifyLinear, MalformedRecordsAreRejectedWithTheProblemNamed) {
  bi::Record r{kTs, std::vector<double>(100, 1e-3), std::vector<double>(99, 0.0)};
  try {
    bi::identify_linear(r);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("100 valve commands but 99 positions"), std::string::npos)
        << ex.what();
  }
  r.y.push_back(0.0);
  r.sample_time_s = 0.0;
  EXPECT_THROW(bi::identify_linear(r), std::invalid_argument);
  r.sample_time_s = kTs;
  r.y[5] = std::nan("");
  EXPECT_THROW(bi::identify_linear(r), std::invalid_argument);
  bi::Record short_record{kTs, std::vector<double>(10, 1e-3), std::vector<double>(10, 0.0)};
  EXPECT_THROW(bi::identify_linear(short_record), std::invalid_argument);
}
