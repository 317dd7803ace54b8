// The emulator steps its plant every control tick: stepping must not allocate.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <array>
#include <cmath>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace bp = bolter::plant;

TEST(PlantNoAllocation, SteppingDoesNotAllocate) {
  ASSERT_TRUE(bolter::testing::counter_counts());
  std::array<bp::NonlinearCylinderParams, 6> params;
  for (auto& p : params) p = bp::table1_cylinder();
  params[3] = bp::paper_equivalent_cylinder();  // mixed substeps: the sequential path
  bp::SixJointPlant mixed(params);
  for (auto& p : params) p = bp::table1_cylinder();
  bp::SixJointPlant same(params);  // the interleaved path
  bp::DiscreteLinearPlant linear(bp::paper_plant(), 1e-3);
  std::array<double, 6> u{};
  double sum = 0.0;
  EXPECT_EQ(bolter::testing::allocations_in([&] {
              for (int k = 0; k < 1000; ++k) {
                u.fill(2e-4 * ((k / 100) % 2 ? 1.0 : -1.0));
                sum += mixed.step(u, 1e-3)[0] + same.step(u, 1e-3)[5] + linear.step(u[0]);
              }
            }),
            0);
  EXPECT_TRUE(std::isfinite(sum));
}
