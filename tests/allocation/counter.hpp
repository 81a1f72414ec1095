// The allocation tests' shared part (test_allocation: split into units that build
// in parallel). Every unit of the target is compiled with EIGEN_RUNTIME_NO_MALLOC and
// without NDEBUG (tests/CMakeLists.txt), so Eigen's runtime malloc check is armed in all of
// them alike; the global operator new counter is allocation/new_counter.cpp.
#pragma once

#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)
#error "the allocation tests need EIGEN_RUNTIME_NO_MALLOC and assertions (see tests/CMakeLists.txt)"
#endif

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>

#include "allocation/new_counter.hpp"

namespace ptest_alloc {

/// Runs `f` with Eigen's allocation forbidden; returns how many operator-new calls it made.
template <class F>
long allocations_in(F&& f) {
  const long before = allocation_count().load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return allocation_count().load() - before;
}

template <class S>
class NoAllocation : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;

}  // namespace ptest_alloc
