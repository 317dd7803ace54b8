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

// operator new counts while g_counting is set (bolter_allocation_counter).
using bolter::testing::g_allocations;
using bolter::testing::g_counting;

TEST(ControllerUpdatePath, DoesNotAllocate) {
  const auto params = bolter::config::load_params(BOLTER_DEFAULT_PARAMS);
  const auto setup =
      bolter::services::joint_setup(params.joint(1), bolter::services::WithShaper::kNo);
  bolter::controller::DiscreteController c;
  ASSERT_TRUE(c.configure(setup.controller).ok());
  bolter::loop::DiscreteLaw law(c);
  bolter::loop::ControllerCore core(law, bolter::loop::LoopMode::kLockstep, 3);
  constexpr int kTicks = 2000;
  {  // The counter works: a direct call cannot be elided.
    g_counting = true;
    void* probe = ::operator new(sizeof(double));
    g_counting = false;
    ::operator delete(probe);
    ASSERT_EQ(g_allocations.exchange(0), 1);
  }
  g_counting = true;
  double y = 0.1, sum = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    const auto tick = static_cast<std::uint64_t>(k);
    if (k > 0) core.on_reference(tick, 0.2);
    if (const auto cmd = core.on_state(tick, y)) sum += cmd->spool;
    y += 1e-5;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(core.counters().computed, static_cast<std::uint64_t>(kTicks));
  EXPECT_NE(sum, 0.0);  // the law ran
}
