// Bumpless activation and parameter change.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;
namespace bf = bolter::fractional;

namespace {

constexpr double kTs = 1e-3;

bc::ControllerParams law(bc::ControllerType type, bf::Method method = bf::Method::kOustaloup) {
  bc::ControllerParams p;
  p.gains.type = type;
  p.gains.kp = 32.0;
  p.gains.ki = type == bc::ControllerType::kPid || type == bc::ControllerType::kFoPid ? 5.0 : 0.0;
  p.gains.kd = 0.189;
  p.gains.mu = 0.308;
  p.gains.lambda = 0.9;
  p.gains.derivative_filter_s = 0.002;
  p.approximation.method = method;
  p.approximation.gl_memory = 500;
  p.output_min = -1e4;  // wide: these tests are about the linear law, not saturation
  p.output_max = 1e4;
  return p;
}

// An open-loop error history: the filters see the same input in every controller compared.
double error_at(int k) { return 0.3 + std::sin(0.01 * k) + 0.2 * std::sin(0.13 * k); }

std::vector<bc::ControllerParams> every_law() {
  std::vector<bc::ControllerParams> out;
  out.push_back(law(bc::ControllerType::kPd));
  out.push_back(law(bc::ControllerType::kPid));
  for (auto m :
       {bf::Method::kOustaloup, bf::Method::kRefinedOustaloup, bf::Method::kGrunwaldLetnikov}) {
    out.push_back(law(bc::ControllerType::kFoPd, m));
    out.push_back(law(bc::ControllerType::kFoPid, m));
  }
  return out;
}

}  // namespace

TEST(Bumpless, FirstOutputAfterActivationEqualsTheCurrentOutput) {
  constexpr double kCurrentOutput = 3.7;
  for (const auto& p : every_law()) {
    bc::DiscreteController c;
    ASSERT_TRUE(c.configure(p).ok());
    c.activate(0.12, kCurrentOutput);
    EXPECT_NEAR(c.update(0.52, 0.12), kCurrentOutput, 1e-12)
        << bc::type_name(p.gains.type) << " " << bf::method_name(p.approximation.method);
  }
}

TEST(Bumpless, NoDerivativeKickAfterActivation) {
  // After activation with error e the filters sit in their steady state for e, so with e held
  // the derivative term does not move. What moves:
  //   laws without integral: only the bias b_0 = u_0 - Kp (e + Kd H(1) e), decaying by
  //     rho = exp(-T/tau):  u_1 - u_0 = -(1 - rho) b_0;
  //   integral laws: one trapezoid step  u_1 - u_0 = Kp Ki T g,  g = H_I(1) e (g = e for pid).
  // A cold-started controller instead jumps by about Kp Kd |H(inf)| e at the first sample.
  constexpr double kE = 0.4, kU0 = 1.5;
  for (const auto& p : every_law()) {
    bc::DiscreteController c;
    ASSERT_TRUE(c.configure(p).ok());
    c.activate(0.0, kU0);
    const double u0 = c.update(kE, 0.0);
    const double b0 = c.bias();
    const double u1 = c.update(kE, 0.0);
    const double u2 = c.update(kE, 0.0);
    const bc::ControllerGains& g = p.gains;
    if (bc::has_integral(g)) {
      // Steady integral input: for fopid H_I(1) e; measured from two consecutive increments.
      EXPECT_NEAR(u2 - u1, u1 - u0, 1e-9) << bc::type_name(g.type);
      if (g.type == bc::ControllerType::kPid) {
        EXPECT_NEAR(u1 - u0, g.kp * g.ki * kTs * kE, 1e-12);
      }
    } else {
      const double rho = std::exp(-kTs / p.bumpless_decay_s);
      EXPECT_NEAR(u1 - u0, -(1.0 - rho) * b0, 1e-12) << bc::type_name(g.type);
    }
    bc::DiscreteController cold;
    ASSERT_TRUE(cold.configure(p).ok());
    cold.reset();
    const double jump_cold = std::abs(cold.update(kE, 0.0));
    EXPECT_GT(jump_cold, 100.0 * std::abs(u1 - u0)) << bc::type_name(g.type);
  }
}

TEST(Bumpless, GainChangeWhileRunningContinuesTheOldOutput) {
  // At the sample where new parameters apply, the output equals the old law's output (the
  // difference goes into the integrator or the bias), so the jump is exactly the old law's own
  // step. Afterwards the new law runs: for laws without integral and an unchanged discretisation,
  // u_k(changed) - u_k(new law from the start) = b_{k0} rho^{k-k0} exactly, because the filters
  // are gain-free and saw the same errors.
  constexpr int kChange = 400, kEnd = 800;
  for (const auto& p : every_law()) {
    bc::ControllerParams q = p;
    q.gains.kp = 20.0;
    q.gains.kd = 0.3;
    q.gains.ki = p.gains.ki * 2.0;
    bc::DiscreteController changed, old_law, new_law;
    ASSERT_TRUE(changed.configure(p).ok());
    ASSERT_TRUE(old_law.configure(p).ok());
    ASSERT_TRUE(new_law.configure(q).ok());
    changed.reset();
    old_law.reset();
    new_law.reset();
    double b_change = 0.0;
    for (int k = 0; k < kEnd; ++k) {
      if (k == kChange) {
        ASSERT_TRUE(changed.configure(q).ok());
      }
      const double e = error_at(k);
      const double u = changed.update(e, 0.0);
      const double u_old = old_law.update(e, 0.0);
      const double u_new = new_law.update(e, 0.0);
      if (k <= kChange) {
        EXPECT_NEAR(u, u_old, 1e-12 * (1.0 + std::abs(u_old))) << k;
      }
      if (k == kChange) b_change = changed.bias();
      if (k > kChange && !bc::has_integral(p.gains)) {
        const double rho = std::exp(-kTs / p.bumpless_decay_s);
        EXPECT_NEAR(u - u_new, b_change * std::pow(rho, k - kChange), 1e-9) << k;
      }
    }
    EXPECT_GT(std::abs(old_law.last_output() - changed.last_output()), 0.1)
        << "the change did not take effect for " << bc::type_name(p.gains.type);
  }
}

TEST(Bumpless, StructuralChangeWhileRunningContinuesTheOldOutput) {
  // Changing mu, the approximation method or even the law type rebuilds the filters (seeded in
  // the steady state of the current error); the transfer sample still equals the old output.
  struct Change {
    bc::ControllerParams from, to;
  };
  std::vector<Change> changes;
  bc::ControllerParams a = law(bc::ControllerType::kFoPd);
  bc::ControllerParams b = a;
  b.gains.mu = 0.6;
  changes.push_back({a, b});
  b = a;
  b.approximation.method = bf::Method::kGrunwaldLetnikov;
  changes.push_back({a, b});
  changes.push_back({law(bc::ControllerType::kPid), law(bc::ControllerType::kPd)});
  changes.push_back({law(bc::ControllerType::kPd), law(bc::ControllerType::kFoPid)});
  for (const auto& ch : changes) {
    bc::DiscreteController c, ref;
    ASSERT_TRUE(c.configure(ch.from).ok());
    ASSERT_TRUE(ref.configure(ch.from).ok());
    c.reset();
    ref.reset();
    for (int k = 0; k < 300; ++k) {
      if (k == 200) {
        ASSERT_TRUE(c.configure(ch.to).ok());
      }
      const double u = c.update(error_at(k), 0.0);
      const double u_ref = ref.update(error_at(k), 0.0);
      if (k == 200) {
        EXPECT_NEAR(u, u_ref, 1e-12 * (1.0 + std::abs(u_ref)));
        EXPECT_EQ(c.params().gains.type, ch.to.gains.type);
      }
    }
  }
}

TEST(Bumpless, ActivationTakesOverAPendingParameterChange) {
  // configure() while active defers the new law to the next update(); an activate() in between
  // must not lose it.
  bc::DiscreteController c;
  ASSERT_TRUE(c.configure(law(bc::ControllerType::kPd)).ok());
  c.reset();
  (void)c.update(0.1, 0.0);
  ASSERT_TRUE(c.configure(law(bc::ControllerType::kFoPid)).ok());
  c.activate(0.0, 0.75);
  EXPECT_NEAR(c.update(0.3, 0.0), 0.75, 1e-12);
  EXPECT_EQ(c.params().gains.type, bc::ControllerType::kFoPid);
}

TEST(Bumpless, APreparedDesignAdoptedWhileRunningActsAsConfigure) {
  // prepare() + adopt() is configure() split across threads: the same outputs, sample for
  // sample, for a gain change and for a structural one (mu).
  constexpr int kChange = 300, kEnd = 600;
  for (const auto& p : every_law()) {
    bc::ControllerParams q = p;
    q.gains.kp = 20.0;
    q.gains.mu = 0.5;
    bc::DiscreteController configured, adopted;
    ASSERT_TRUE(configured.configure(p).ok());
    ASSERT_TRUE(adopted.configure(p).ok());
    configured.activate(0.0, 0.1);
    adopted.activate(0.0, 0.1);
    bc::DiscreteController::Prepared prepared;
    ASSERT_TRUE(bc::DiscreteController::prepare(q, prepared).ok());
    EXPECT_FALSE(prepared.empty());
    EXPECT_EQ(prepared.params().gains.kp, 20.0);
    for (int k = 0; k < kEnd; ++k) {
      if (k == kChange) {
        ASSERT_TRUE(configured.configure(q).ok());
        adopted.adopt(prepared);
      }
      const double e = error_at(k);
      EXPECT_EQ(configured.update(e, 0.0), adopted.update(e, 0.0)) << k;
    }
  }
}

TEST(Bumpless, AnInvalidDesignIsNotPreparedAndTheRunningLawStays) {
  bc::ControllerParams p = law(bc::ControllerType::kFoPd);
  bc::ControllerParams bad = p;
  bad.gains.mu = 2.5;
  bc::DiscreteController::Prepared prepared;
  const auto r = bc::DiscreteController::prepare(bad, prepared);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("mu"), std::string::npos) << r.error;
  EXPECT_TRUE(prepared.empty());
  bc::DiscreteController c;
  ASSERT_TRUE(c.configure(p).ok());
  c.adopt(prepared);  // nothing to adopt
  EXPECT_EQ(c.params().gains.mu, p.gains.mu);
}
