// The engine's joint models with plant.load: the step of the force at its tick, the payload on
// the nonlinear cylinder, and a load change (CHANGE_LOAD) taken over at its tick.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>

#include "bolter/controller/discrete_controller.hpp"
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

namespace {

// Joint 1 held at kRef by a PD law on the engine (the timing contract: u_k from y_k, held over
// the tick); the other joints' valves centred. Returns kRef - y after the ticks run.
struct HeldJoint {
  static constexpr double kRef = 0.5;
  pe::Engine engine;
  bolter::controller::DiscreteController pd;
  explicit HeldJoint(std::array<pe::JointModel, pe::kJointCount> joints, double kp, double kd)
      : engine(std::move(joints), 1 << 30, kTs) {
    bolter::controller::ControllerParams p;
    p.gains.type = bolter::controller::ControllerType::kPd;
    p.gains.kp = kp;
    p.gains.kd = kd;
    p.sample_time_s = kTs;
    p.output_min = -1.0;
    p.output_max = 1.0;
    EXPECT_TRUE(pd.configure(p).ok());
    pd.activate(kRef, 0.0);
  }
  double run_to(std::uint64_t tick) {
    while (engine.tick() < tick) {
      std::array<std::optional<pe::ValveInput>, pe::kJointCount> in;
      for (auto& x : in) x = pe::ValveInput{engine.tick(), 0.0, false};
      in[0]->spool = pd.update(kRef, engine.readings()[0].position);
      engine.advance(in);
    }
    return kRef - engine.readings()[0].position;
  }
};

std::array<pe::JointModel, pe::kJointCount> loaded_joints(const pl::LoadSpec& first) {
  const auto p = pl::paper_plant();
  const auto j = [&](const pl::LoadSpec& l) {
    return pe::JointModel::linear(p, kTs, 0.5, l, 2000.0);
  };
  return {j(first), j({}), j({}), j({}), j({}), j({})};
}

}  // namespace

// A CHANGE_LOAD staged for tick T: the engine takes it over at the start of T's advance() and
// from then on the force is the change's, the file's force and step replaced. The PD law's
// steady-state error follows the force in effect (final-value theorem, load_loop_test.cpp and
// load.hpp): e_ss = -c F / (Kp Kv), c = K_ce/A^2 = 2 zeta_h / (omega_h m_t); paper plant
// (Kv = 45.1, omega_h = 20.9, zeta_h = 0.418), m_t = 2000 kg, Kp = 0.2:
//   file's F = 1500 N -> e_ss = -3.33 mm;  the change's F = -2500 N -> e_ss = +5.54 mm.
// Were the file's step (+4000 N at 6 s) still acting, the error at 14 s would be -c 1500/(Kp Kv)
// instead. The closed loop's slowest mode decays faster than exp(-5 t) (load_process_test.py):
// 2.9 s after each force change its transient is below 1e-5 of e_ss, after 8 s below 1e-6.
TEST(EngineLoad, ChangeTakenOverAtItsTickSettlesPdAtTheNewForcesClosedFormError) {
  const auto p = pl::paper_plant();
  const double kp = 0.2, c = 2.0 * p.zeta_h / (p.omega_h * 2000.0);
  const auto e_ss = [&](double f) { return -c * f / (kp * p.velocity_gain); };
  HeldJoint h(loaded_joints(pl::LoadSpec{1500.0, 6.0, 4000.0, 0.0}), kp, 0.02);
  ASSERT_TRUE(h.engine.takes_load(1));
  EXPECT_EQ(h.engine.stage_load(1, {7, 100.0, 3000}), 0u);
  // A second change before the first took effect replaces it (the service answers 7 refused).
  EXPECT_EQ(h.engine.stage_load(1, {8, -2500.0, 3000}), 7u);
  EXPECT_NEAR(h.run_to(2999), e_ss(1500.0), 1e-5 * std::abs(e_ss(1500.0)));
  EXPECT_EQ(h.engine.applied_load(1).id, 0u);  // not before its tick
  h.run_to(3001);
  const auto a = h.engine.applied_load(1);
  EXPECT_EQ(a.id, 8u);
  EXPECT_EQ(a.tick, 3000u);
  EXPECT_EQ(a.force_n, -2500.0);
  EXPECT_NEAR(h.run_to(5900), e_ss(-2500.0), 1e-5 * std::abs(e_ss(-2500.0)));
  EXPECT_NEAR(h.run_to(14000), e_ss(-2500.0), 1e-6 * std::abs(e_ss(-2500.0)));
  EXPECT_EQ(h.engine.applied_load(2).id, 0u);  // the other joints untouched
}

// A linear joint built without a load path (no moving mass) has no force input: the emulator
// refuses a load change for it (its model would ignore the force).
TEST(EngineLoad, LinearJointWithoutALoadPathTakesNoLoad) {
  const auto p = pl::paper_plant();
  auto joints = loaded_joints({});
  joints[1] = pe::JointModel::linear(p, kTs, 0.5);
  pe::Engine e(std::move(joints), 3, kTs);
  EXPECT_TRUE(e.takes_load(1));
  EXPECT_FALSE(e.takes_load(2));
}
