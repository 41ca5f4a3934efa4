// Counts heap allocations, for the tests that hot paths allocate nothing (STYLE.md convention 6).
// allocation_counter.cpp interposes malloc and friends (glibc's __libc_* entry points do the real
// work) for the whole test executable: Eigen's dynamic storage goes through std::malloc, not
// operator new, and libstdc++'s operator new ends in malloc too, so both routes are seen, also
// from inside libdyson_dynamics (under AddressSanitizer, which owns malloc, ASan's allocation
// hooks count the same calls). Only one interposer may exist per executable: link this file
// pair once and use AllocationCounter from every test that needs it.
#pragma once

namespace dyson::dynamics::testing {

// Counts allocations while it is alive (one at a time; not thread-safe across counters).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  // Allocations since construction.
  long count() const;
};

}  // namespace dyson::dynamics::testing
