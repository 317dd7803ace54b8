// Counting allocations in a test binary that links bolter_allocation_counter: while
// g_counting is set, every global operator new adds one to g_allocations.
#pragma once

#include <atomic>

namespace bolter::testing {

extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;

// True when a direct call of operator new is counted: the replacement is linked and active, so
// a count of zero means something (a direct call cannot be elided).
bool counter_counts();

// The allocations f() makes.
template <class F>
long allocations_in(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.exchange(0);
}

}  // namespace bolter::testing
