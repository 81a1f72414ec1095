// The process's operator new / new[] counter, for tests that prove a call allocates nothing:
// a test program adds allocation/new_counter.cpp (the replacement operators, defined once)
// to its sources and reads `allocation_count()` before and after.
#pragma once

#include <atomic>

namespace ptest_alloc {

/// operator new / new[] calls of the process so far.
std::atomic<long>& allocation_count();

}  // namespace ptest_alloc
