#pragma once
// Counts heap allocations, so that a test can show a hot path allocates nothing. Link
// tests/support/allocation_counter.cpp into the test binary (it replaces the global operator new and
// delete for the whole binary); then compare allocation_count() before and after the code under test.
#include <cstddef>

namespace rsms::test {

std::size_t allocation_count();

}  // namespace rsms::test
