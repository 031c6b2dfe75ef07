#pragma once
// Counts calls to the global operator new in a test executable that links
// interpose::test_allocation_counter (which replaces operator new/delete), so
// tests can assert that a hot path allocates nothing.

#include <cstddef>

namespace interpose::testing {

// Operator new calls since the program started.
std::size_t allocation_count();

// Operator new calls made while `f` runs.
template <typename F>
long allocations_during(F&& f) {
  const std::size_t before = allocation_count();
  f();
  return static_cast<long>(allocation_count() - before);
}

}  // namespace interpose::testing
