// Counting allocations in a test binary that links bolter_allocation_counter: while
// g_counting is set, every global operator new adds one to g_allocations.
#pragma once

#include <atomic>

namespace bolter::testing {

extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;

}  // namespace bolter::testing
