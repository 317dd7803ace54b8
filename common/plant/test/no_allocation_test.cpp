// The emulator steps its plant every control tick: stepping must not allocate.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Not inlinable: GCC would otherwise pair the inlined free() with operator new and warn
// (-Wmismatched-new-delete) although they are the replacement pair.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace bp = bolter::plant;

TEST(PlantNoAllocation, SteppingDoesNotAllocate) {
  {
    const long b = g_allocations.load();
    void* probe = ::operator new(sizeof(double));  // a direct call cannot be elided
    ::operator delete(probe);
    ASSERT_EQ(g_allocations.load() - b, 1);
  }
  std::array<bp::NonlinearCylinderParams, 6> params;
  for (auto& p : params) p = bp::table1_cylinder();
  params[3] = bp::paper_equivalent_cylinder();  // mixed substeps: the sequential path
  bp::SixJointPlant mixed(params);
  for (auto& p : params) p = bp::table1_cylinder();
  bp::SixJointPlant same(params);  // the interleaved path
  bp::DiscreteLinearPlant linear(bp::paper_plant(), 1e-3);
  const long before = g_allocations.load();
  std::array<double, 6> u{};
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) {
    u.fill(2e-4 * ((k / 100) % 2 ? 1.0 : -1.0));
    sum += mixed.step(u, 1e-3)[0] + same.step(u, 1e-3)[5] + linear.step(u[0]);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}
