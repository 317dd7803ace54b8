// The update path of a controller (the core plus the discrete FO-PD law, configured from the
// default parameter file) must not allocate: every operator new inside the measured window is
// counted by the replacement below.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <atomic>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/loop/controller_core.hpp"
#include "bolter/loop/discrete_law.hpp"
#include "bolter/services/joint_setup.hpp"

TEST(ControllerUpdatePath, DoesNotAllocate) {
  const auto params = bolter::config::load_params(BOLTER_DEFAULT_PARAMS);
  const auto setup =
      bolter::services::joint_setup(params.joint(1), bolter::services::WithShaper::kNo);
  bolter::controller::DiscreteController c;
  ASSERT_TRUE(c.configure(setup.controller).ok());
  bolter::loop::DiscreteLaw law(c);
  bolter::loop::ControllerCore core(law, bolter::loop::LoopMode::kLockstep, 3);
  constexpr int kTicks = 2000;
  ASSERT_TRUE(bolter::testing::counter_counts());
  double y = 0.1, sum = 0.0;
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (int k = 0; k < kTicks; ++k) {
                const auto tick = static_cast<std::uint64_t>(k);
                if (k > 0) core.on_reference(tick, 0.2);
                if (const auto cmd = core.on_state(tick, y)) sum += cmd->spool;
                y += 1e-5;
              }
            }),
            0);
  EXPECT_EQ(core.counters().computed, static_cast<std::uint64_t>(kTicks));
  EXPECT_NE(sum, 0.0);  // the law ran
}
