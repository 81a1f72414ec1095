// No heap allocation on the control path: every hot call runs with Eigen's runtime malloc
// check armed (EIGEN_RUNTIME_NO_MALLOC, assertions on: set for the whole target in
// tests/CMakeLists.txt) and under a global operator new counter, defined here once. The
// tests themselves are in tests/allocation/ (split into units that build in parallel).
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "allocation/counter.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

std::atomic<long>& ptest_alloc::allocation_count() { return g_allocations; }

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 reports these replacement pairs as mismatched when it inlines them into a caller
// that allocates (a false positive: both sides are malloc/free here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

TEST(AllocationCounter, CountsAnAllocation) {
  // The counter itself works: a std::vector allocates through operator new.
  const long n = ptest_alloc::allocations_in([] {
    std::vector<int> v(100);
    v[3] = 1;
  });
  EXPECT_GE(n, 1);
}

}  // namespace
