// update() must not allocate (it runs in the joint controller's real-time loop): count every
// global operator new while controllers of every kind run, including a parameter change.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "bolter/controller/discrete_controller.hpp"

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

namespace bc = bolter::controller;
namespace bf = bolter::fractional;

TEST(NoAllocation, UpdateAndBumplessTransferDoNotAllocate) {
  {  // the counter sees allocations at all
    const long b = g_allocations.load();
    void* probe = ::operator new(sizeof(double));  // a direct call cannot be elided
    ::operator delete(probe);
    ASSERT_EQ(g_allocations.load() - b, 1);
  }
  for (auto type : {bc::ControllerType::kPd, bc::ControllerType::kPid, bc::ControllerType::kFoPd,
                    bc::ControllerType::kFoPid}) {
    for (auto method :
         {bf::Method::kOustaloup, bf::Method::kRefinedOustaloup, bf::Method::kGrunwaldLetnikov}) {
      bc::ControllerParams p;
      p.gains.type = type;
      p.gains.kp = 10.0;
      p.gains.ki = 2.0;
      p.gains.kd = 0.1;
      p.gains.mu = 0.5;
      p.gains.lambda = 0.7;
      p.approximation.method = method;
      p.approximation.gl_memory = 300;
      p.output_min = -1.0;
      p.output_max = 1.0;
      bc::DiscreteController c;
      ASSERT_TRUE(c.configure(p).ok());
      c.activate(0.0, 0.2);
      bc::ControllerParams q = p;
      q.gains.kp = 5.0;
      q.gains.mu = 0.7;  // structural: new filters are designed (and allocated) in configure()
      const long before = g_allocations.load();
      double u = 0.0;
      for (int k = 0; k < 2000; ++k) u += c.update(0.01 * (k % 100), 0.0);
      const long during_run = g_allocations.load() - before;
      ASSERT_TRUE(c.configure(q).ok());
      const long after_configure = g_allocations.load();
      for (int k = 0; k < 2000; ++k) u += c.update(0.01 * (k % 100), 0.0);
      EXPECT_EQ(during_run, 0) << bc::type_name(type) << " " << bf::method_name(method);
      EXPECT_EQ(g_allocations.load() - after_configure, 0)
          << "transfer/update allocated: " << bc::type_name(type);
      EXPECT_TRUE(std::isfinite(u));
    }
  }
}

TEST(NoAllocation, AdoptingAPreparedDesignWhileRunningDoesNotAllocate) {
  for (auto type : {bc::ControllerType::kPd, bc::ControllerType::kFoPd}) {
    bc::ControllerParams p;
    p.gains.type = type;
    p.gains.kp = 10.0;
    p.gains.kd = 0.1;
    p.gains.mu = type == bc::ControllerType::kFoPd ? 0.5 : 1.0;
    bc::DiscreteController c;
    ASSERT_TRUE(c.configure(p).ok());
    c.activate(0.0, 0.2);
    for (int k = 0; k < 100; ++k) c.update(0.01 * k, 0.0);
    bc::ControllerParams q = p;
    q.gains.kp = 5.0;
    if (type == bc::ControllerType::kFoPd) q.gains.mu = 0.7;  // structural: new filters
    bc::DiscreteController::Prepared prepared;
    ASSERT_TRUE(bc::DiscreteController::prepare(q, prepared).ok());  // allocates: off the loop
    const long before = g_allocations.load();
    c.adopt(prepared);
    double u = 0.0;
    for (int k = 0; k < 500; ++k) u += c.update(0.01 * (k % 100), 0.0);
    EXPECT_EQ(g_allocations.load() - before, 0) << bc::type_name(type);
    EXPECT_EQ(c.params().gains.kp, 5.0);
    EXPECT_TRUE(prepared.empty()) << "an adopted design must not be adoptable again";
    EXPECT_TRUE(std::isfinite(u));
  }
}
