// update() must not allocate (it runs in the joint controller's real-time loop): count every
// global operator new while controllers of every kind run, including a parameter change.
#include <gtest/gtest.h>

#include <bolter/testing/allocation_counter.hpp>

#include <cmath>

#include "bolter/controller/discrete_controller.hpp"

namespace bc = bolter::controller;
namespace bf = bolter::fractional;

TEST(NoAllocation, UpdateAndBumplessTransferDoNotAllocate) {
  ASSERT_TRUE(bolter::testing::counter_counts());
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
      double u = 0.0;
      const long during_run = bolter::testing::allocations_in([&] {
        for (int k = 0; k < 2000; ++k) u += c.update(0.01 * (k % 100), 0.0);
      });
      ASSERT_TRUE(c.configure(q).ok());
      const long after_configure = bolter::testing::allocations_in([&] {
        for (int k = 0; k < 2000; ++k) u += c.update(0.01 * (k % 100), 0.0);
      });
      EXPECT_EQ(during_run, 0) << bc::type_name(type) << " " << bf::method_name(method);
      EXPECT_EQ(after_configure, 0) << "transfer/update allocated: " << bc::type_name(type);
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
    double u = 0.0;
    EXPECT_EQ(bolter::testing::allocations_in([&] {
                c.adopt(prepared);
                for (int k = 0; k < 500; ++k) u += c.update(0.01 * (k % 100), 0.0);
              }),
              0)
        << bc::type_name(type);
    EXPECT_EQ(c.params().gains.kp, 5.0);
    EXPECT_TRUE(prepared.empty()) << "an adopted design must not be adoptable again";
    EXPECT_TRUE(std::isfinite(u));
  }
}
