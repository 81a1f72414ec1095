// The global operator new counter (new_counter.hpp): replacement operators on malloc/free that
// count every new and new[].
#include "allocation/new_counter.hpp"

#include <cstdlib>
#include <new>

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
