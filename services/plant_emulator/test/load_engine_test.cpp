// The engine's joint models with plant.load: the step of the force at its tick and the payload
// on the nonlinear cylinder.
#include <gtest/gtest.h>

#include <cmath>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant_emulator/engine.hpp"

namespace pe = bolter::plant_emulator;
namespace pl = bolter::plant;

namespace {
constexpr double kTs = 1e-3;
}  // namespace

TEST(EngineLoad, NonlinearStepForceAcceleratesTheLoadedMassFromItsTick) {
  // The cylinder starts at its rest point under the constant force (with_load), so it stays put
  // (held at the rest spool) until the step. At tick k_s = ceil(t_s / Ts) the force grows by dF:
  // over that tick v' = dF / (m + m_payload) before the chamber pressures react (they need
  // ~1/omega_h ~ 50 ms), so the first tick's velocity is dF Ts / (m + m_payload) to within the
  // pressure build-up's share, O((omega_h Ts)^2) ~ 1e-3 (2 % allowed).
  auto base = pl::table1_cylinder();
  base.spool = pl::SpoolModel::kIdeal;
  const pl::LoadSpec load{-3000.0, 0.0105, 4000.0, 1500.0};  // step at tick 11
  const auto params = pl::with_load(base, load);
  EXPECT_EQ(params.mass_kg, base.mass_kg + 1500.0);
  EXPECT_EQ(params.external_force_n, base.external_force_n - 3000.0);
  auto m = pe::JointModel::nonlinear(params, kTs, 0.55, load);
  const auto r0 = m.reading();
  const double hold = r0.spool;  // normalised: the rest spool
  for (int k = 0; k < 11; ++k) m.step(hold);
  EXPECT_NEAR(m.reading().position, 0.55, 1e-9);
  EXPECT_NEAR(m.reading().velocity, 0.0, 1e-9);
  m.step(hold);
  const double expected = 4000.0 * kTs / (base.mass_kg + 1500.0);
  EXPECT_NEAR(m.reading().velocity, expected, 0.02 * expected);
}

TEST(EngineLoad, LinearJointWithALoadDriftsAsTheLoadPathSays) {
  // Valve centred, 1000 N from t = 0 on m = 2000 kg plus a 500 kg payload (m' = 2500 kg): v -> c F
  // with c = 2 zeta'/(omega' m') on the payload's plant, omega' = omega sqrt(m/m'),
  // zeta' = zeta sqrt(m'/m) (load.hpp):
  //   c = 2 zeta sqrt(m'/m) / (omega sqrt(m/m') m') = 2 zeta / (omega m)
  // so the payload leaves the drift rate unchanged (K_ce/A^2 does not depend on the mass). The
  // transient decays as exp(-zeta' omega' t) = exp(-8.7 t): below 1e-14 at 4 s.
  const auto p = pl::paper_plant();
  auto m = pe::JointModel::linear(p, kTs, 0.5, pl::LoadSpec{1000.0, 0.0, 0.0, 500.0}, 2000.0);
  for (int k = 0; k < 4000; ++k) m.step(0.0);
  EXPECT_NEAR(m.reading().velocity, 2.0 * p.zeta_h / (p.omega_h * 2000.0) * 1000.0, 1e-9);
  EXPECT_THROW(pe::JointModel::linear(p, kTs, 0.5, pl::LoadSpec{1.0, 0.0, 0.0, 0.0}, 0.0),
               std::invalid_argument);
}
