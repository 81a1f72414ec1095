// No heap allocation on the control path: every hot call runs with Eigen's runtime malloc
// check armed (EIGEN_RUNTIME_NO_MALLOC, assertions on: set for the whole target in
// tests/CMakeLists.txt) and under a global operator new counter (allocation/new_counter.cpp). The
// tests themselves are in tests/allocation/ (split into units that build in parallel).
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "allocation/counter.hpp"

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
