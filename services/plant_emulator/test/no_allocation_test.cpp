// The emulator's per-tick path (lockstep collector, engine advance with the valve guard, the
// recorder within its reserved rows) must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <atomic>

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
