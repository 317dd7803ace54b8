#include "bolter/testing/allocation_counter.hpp"

#include <cstdlib>
#include <new>

namespace bolter::testing {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

bool counter_counts() {
  return allocations_in([] {
           void* probe = ::operator new(sizeof(double));
           ::operator delete(probe);
         }) == 1;
}
}  // namespace bolter::testing

// Not inlinable: GCC would otherwise pair the inlined free() with operator new and warn
// (-Wmismatched-new-delete) although they are the replacement pair.
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (bolter::testing::g_counting.load(std::memory_order_relaxed))
    bolter::testing::g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
