// The emulator's per-tick path (lockstep collector, engine advance with the valve guard, the
// recorder within its reserved rows) must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <atomic>
#include <string>

#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant_emulator/engine.hpp"

namespace pe = bolter::plant_emulator;

TEST(EmulatorUpdatePath, DoesNotAllocate) {
  constexpr double kTs = 1e-3;
  constexpr std::size_t kTicks = 1000;
  const auto lin = bolter::plant::paper_plant();
  bolter::plant::NonlinearCylinderParams cyl;
  pe::Engine e({pe::JointModel::linear(lin, kTs, 0.1), pe::JointModel::nonlinear(cyl, kTs, 0.5),
                pe::JointModel::linear(lin, kTs, 0.1), pe::JointModel::linear(lin, kTs, 0.1),
                pe::JointModel::linear(lin, kTs, 0.1), pe::JointModel::linear(lin, kTs, 0.1)},
               3, kTs);
  pe::Recorder rec(kTicks);
  pe::LockstepCollector col;
  ASSERT_TRUE(bolter::testing::counter_counts());
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (std::uint64_t k = 0; k < kTicks; ++k) {
                col.begin(k);
                for (int j = 1; j <= pe::kJointCount; ++j) col.offer(j, {k, 0.01, false});
                std::array<std::optional<pe::ValveInput>, pe::kJointCount> fresh{};
                for (int j = 1; j <= pe::kJointCount; ++j)
                  fresh[static_cast<size_t>(j - 1)] = col.input(j);
                pe::Recorder::Row row{};
                row.tick = k;
                e.advance(fresh);
                rec.add(row);
              }
            }),
            0);
  EXPECT_EQ(rec.size(), kTicks);
  EXPECT_GT(e.readings()[1].position, 0.5);  // the nonlinear joint extended under +0.01
}

// The same with gravity through the boom's geometry: the forward kinematics and Jacobian are
// fixed-size (Eigen), so the gravity forces of each tick allocate nothing either.
TEST(EmulatorUpdatePath, WithGravityDoesNotAllocate) {
  constexpr double kTs = 1e-3;
  const std::string dir = BOLTER_PARAMS_DIR;
  bolter::kinematics::Boom boom(bolter::kinematics::load_geometry(dir + "/boom-geometry.yaml"),
                                bolter::kinematics::load_joint_limits(dir + "/joints.yaml"));
  bolter::plant::NonlinearCylinderParams cyl;
  const auto mid = boom.middle();
  auto joint = [&](int j) { return pe::JointModel::nonlinear(cyl, kTs, mid[j]); };
  pe::Engine e({joint(0), joint(1), joint(2), joint(3), joint(4), joint(5)}, 3, kTs);
  e.set_gravity({boom, 300.0});
  const std::array<std::optional<pe::ValveInput>, pe::kJointCount> none{};
  ASSERT_TRUE(bolter::testing::counter_counts());
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (int k = 0; k < 200; ++k) e.advance(none);
            }),
            0);
  EXPECT_NE(e.gravity_force_n(1), 0.0);  // the lift carries the weight
}
