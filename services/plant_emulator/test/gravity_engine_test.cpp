// The engine's pose-dependent gravity (set_gravity: a mass at the bit through the boom's geometry)
// and a payload changed on a running joint (a load change with payload_kg).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>

#include "bolter/kinematics/gravity.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/plant_emulator/engine.hpp"

namespace bk = bolter::kinematics;
namespace pe = bolter::plant_emulator;
namespace pl = bolter::plant;

namespace {

constexpr double kTs = 1e-3;
constexpr double kBitMass = 500.0;

bk::Boom shipped_boom() {
  const std::string dir = BOLTER_PARAMS_DIR;
  return bk::Boom(bk::load_geometry(dir + "/boom-geometry.yaml"),
                  bk::load_joint_limits(dir + "/joints.yaml"));
}

// Six `paper` emulator cylinders (symmetric: at the null point with the valve shut nothing but
// an external force moves them) at the middle of the shipped limits, ideal spool.
pe::Engine six_cylinders(const bk::Boom& boom) {
  auto p = pl::paper_equivalent_cylinder();
  const bk::Extensions mid = boom.middle();
  auto joint = [&](int j) { return pe::JointModel::nonlinear(p, kTs, mid[j], pl::LoadSpec{}); };
  return pe::Engine({joint(0), joint(1), joint(2), joint(3), joint(4), joint(5)}, 3, kTs);
}

const std::array<std::optional<pe::ValveInput>, pe::kJointCount> kNoInput{};

}  // namespace

TEST(EngineGravity, OffByDefault) {
  pe::Engine e = six_cylinders(shipped_boom());
  e.advance(kNoInput);
  for (int j = 1; j <= pe::kJointCount; ++j) EXPECT_EQ(e.gravity_force_n(j), 0.0);
}

// Each tick holds the rod forces of the positions it starts from: what the kinematics library
// gives for those positions (gravity_test.cpp checks the library itself by virtual work).
TEST(EngineGravity, EachTickHoldsTheRodForcesOfItsStartingPose) {
  const bk::Boom boom = shipped_boom();
  pe::Engine e = six_cylinders(boom);
  e.set_gravity({boom, kBitMass});
  for (int k = 0; k < 50; ++k) {
    bk::Extensions s{};
    for (int j = 0; j < pe::kJointCount; ++j) s[j] = e.readings()[j].position;
    const bk::Extensions expected = bk::gravity_rod_forces(boom, s, kBitMass);
    e.advance(kNoInput);
    for (int j = 1; j <= pe::kJointCount; ++j) {
      EXPECT_DOUBLE_EQ(e.gravity_force_n(j), expected[j - 1]) << "joint " << j << " tick " << k;
    }
  }
}

// With every valve centred the rods give way to gravity: over the first tick each accelerates
// at F / m before the chamber pressures react, v = F Ts / m within the pressure build-up's share
// O((omega_h Ts)^2) ~ 1e-3 (2 % allowed, as in load_engine_test.cpp); the swing joint (vertical
// axis) carries no weight and stays still.
TEST(EngineGravity, RodsWithShutValvesGiveWayInTheDirectionOfTheirLoad) {
  const bk::Boom boom = shipped_boom();
  pe::Engine e = six_cylinders(boom);
  e.set_gravity({boom, kBitMass});
  const double m = pl::paper_equivalent_cylinder().mass_kg;
  e.advance(kNoInput);
  int loaded = 0;
  for (int j = 1; j <= pe::kJointCount; ++j) {
    const double f = e.gravity_force_n(j), v = e.readings()[j - 1].velocity;
    if (std::abs(f) < 1.0) {
      EXPECT_LT(std::abs(v), 1e-9) << "joint " << j;
      continue;
    }
    ++loaded;
    EXPECT_NEAR(v, f * kTs / m, 0.02 * std::abs(f) * kTs / m) << "joint " << j;
  }
  EXPECT_GE(loaded, 3);  // lift, extend and the feed at least, at the middle pose
  EXPECT_NEAR(e.gravity_force_n(bk::kBoomSwing + 1), 0.0, 1e-6);
}

TEST(EngineGravity, RefusesABadMass) {
  const bk::Boom boom = shipped_boom();
  pe::Engine e = six_cylinders(boom);
  EXPECT_THROW(e.set_gravity({boom, -1.0}), std::invalid_argument);
  EXPECT_THROW(e.set_gravity({boom, std::nan("")}), std::invalid_argument);
}

// A payload staged for tick 11 with a force of 4000 N: until then the joint rests (no force);
// over tick 11 it accelerates the base mass plus the new payload, v = F Ts / (m + m_p) (2 %, as
// above), where the file's payload (0) would give F Ts / m, 1.75x that.
TEST(EnginePayloadChange, APayloadTakesEffectAtItsTick) {
  auto p = pl::table1_cylinder();
  p.spool = pl::SpoolModel::kIdeal;
  auto joint = [&] { return pe::JointModel::nonlinear(p, kTs, 0.55, pl::LoadSpec{}); };
  pe::Engine e({joint(), joint(), joint(), joint(), joint(), joint()}, 1000, kTs);
  ASSERT_TRUE(e.takes_load(1));
  std::array<std::optional<pe::ValveInput>, pe::kJointCount> hold{};
  const double rest_spool = e.readings()[0].spool;
  for (auto& h : hold) h = pe::ValveInput{0, rest_spool, false};
  e.stage_load(1, {7, 4000.0, 11, 1500.0});
  for (int k = 0; k < 11; ++k) {
    for (auto& h : hold) h->state_tick = e.tick();
    e.advance(hold);
  }
  EXPECT_NEAR(e.readings()[0].velocity, 0.0, 1e-9);
  EXPECT_EQ(e.applied_load(1).id, 0u);
  for (auto& h : hold) h->state_tick = e.tick();
  e.advance(hold);
  const auto a = e.applied_load(1);
  EXPECT_EQ(a.id, 7u);
  EXPECT_EQ(a.tick, 11u);
  EXPECT_EQ(a.payload_kg, 1500.0);
  const double expected = 4000.0 * kTs / (p.mass_kg + 1500.0);
  EXPECT_NEAR(e.readings()[0].velocity, expected, 0.02 * expected);
}

// A change without a payload (NaN) keeps the payload in effect.
TEST(EnginePayloadChange, AChangeWithoutAPayloadKeepsTheOneInEffect) {
  auto p = pl::table1_cylinder();
  auto joint = [&] { return pe::JointModel::nonlinear(p, kTs, 0.55, pl::LoadSpec{}); };
  pe::Engine e({joint(), joint(), joint(), joint(), joint(), joint()}, 3, kTs);
  e.stage_load(2, {1, 0.0, 0, 800.0});
  e.advance(kNoInput);
  e.stage_load(2, {2, 100.0, 0, std::nan("")});
  e.advance(kNoInput);
  EXPECT_EQ(e.applied_load(2).id, 2u);
  EXPECT_EQ(e.applied_load(2).payload_kg, 800.0);
}

// Eq. 1 with a load path on a moving mass m_t (load.hpp): a force step dF makes the acceleration
// jump by wh^2 (K_ce/A^2) T dF = dF / m_t (the bare mass; c T = 1 / (wh^2 m_t)), and over one
// tick from rest v = dF Ts / m_t to within ~zeta wh Ts (1 %). A payload m_p staged with the force
// on a linear joint makes that dF Ts / (m_t + m_p): 2 % as for the cylinder above, where the
// file's payload (0) would give 1.75x that.
TEST(EnginePayloadChange, ALinearJointTakesAPayloadAtItsTick) {
  constexpr double kMass = 2000.0, kPayload = 1500.0, kForce = 4000.0;
  auto joint = [&] {
    return pe::JointModel::linear(pl::paper_plant(), kTs, 0.55, pl::LoadSpec{}, kMass);
  };
  pe::Engine e({joint(), joint(), joint(), joint(), joint(), joint()}, 1000, kTs);
  ASSERT_TRUE(e.takes_load(1));
  std::array<std::optional<pe::ValveInput>, pe::kJointCount> hold{};
  for (auto& h : hold) h = pe::ValveInput{0, 0.0, false};
  e.stage_load(1, {3, kForce, 5, kPayload});
  for (int k = 0; k < 6; ++k) {
    for (auto& h : hold) h->state_tick = e.tick();
    e.advance(hold);
  }
  EXPECT_EQ(e.applied_load(1).tick, 5u);
  EXPECT_EQ(e.applied_load(1).payload_kg, kPayload);
  const double expected = kForce * kTs / (kMass + kPayload);
  EXPECT_NEAR(e.readings()[0].velocity, expected, 0.02 * expected);
  EXPECT_NEAR(e.readings()[1].velocity, 0.0, 1e-12);  // joint 2 unchanged
}

// The state (x, v, a) is physical and carried over: a payload changed while the joint moves
// leaves position and velocity continuous. Over the first tick on the new plant the position
// advances by v Ts to first order, as on the old one; only the acceleration's response differs.
TEST(EnginePayloadChange, ALinearJointMovingKeepsItsStateThroughAPayloadChange) {
  constexpr double kMass = 2000.0;
  auto joint = [&] {
    return pe::JointModel::linear(pl::paper_plant(), kTs, 0.2, pl::LoadSpec{}, kMass);
  };
  pe::Engine changed({joint(), joint(), joint(), joint(), joint(), joint()}, 1000, kTs);
  pe::Engine same({joint(), joint(), joint(), joint(), joint(), joint()}, 1000, kTs);
  std::array<std::optional<pe::ValveInput>, pe::kJointCount> open{};
  for (auto& h : open) h = pe::ValveInput{0, 0.2, false};
  changed.stage_load(1, {1, 0.0, 300, 1000.0});
  for (int k = 0; k < 301; ++k) {
    for (auto& h : open) h->state_tick = changed.tick();
    changed.advance(open);
    same.advance(open);
  }
  // Kv u = 45.1 * 0.2 = 9 mm/ms at steady speed; after 0.3 s the joint moves at close to it.
  const auto& a = changed.readings()[0];
  const auto& b = same.readings()[0];
  ASSERT_GT(b.velocity, 0.5 * 45.1 * 0.2);
  EXPECT_NEAR(a.position, b.position, 1e-3 * std::abs(b.velocity) * kTs);
  EXPECT_NEAR(a.velocity, b.velocity, 0.01 * b.velocity);
  EXPECT_NE(a.velocity, b.velocity);  // the new plant did act over the tick
}

// A load change with a bit mass replaces the boom's (from its tick on): the rod forces are the
// weight's, linear in the mass at the pose (F = J_p^T (0, 0, -m g)), so at the next tick's
// pose they are the library's for the new mass.
TEST(EngineGravity, ALoadChangeReplacesTheMassAtTheBit) {
  const bk::Boom boom = shipped_boom();
  pe::Engine e = six_cylinders(boom);
  e.set_gravity({boom, kBitMass});
  e.stage_load(3, {9, 0.0, 2, std::nan(""), 2 * kBitMass});
  e.advance(kNoInput);
  e.advance(kNoInput);
  EXPECT_EQ(e.bit_mass_kg(), kBitMass);  // staged for tick 2
  bk::Extensions s{};
  for (int j = 0; j < pe::kJointCount; ++j) s[j] = e.readings()[j].position;
  e.advance(kNoInput);
  EXPECT_EQ(e.bit_mass_kg(), 2 * kBitMass);
  EXPECT_EQ(e.applied_load(3).bit_mass_kg, 2 * kBitMass);
  const bk::Extensions expected = bk::gravity_rod_forces(boom, s, 2 * kBitMass);
  for (int j = 1; j <= pe::kJointCount; ++j)
    EXPECT_DOUBLE_EQ(e.gravity_force_n(j), expected[j - 1]) << "joint " << j;
}
