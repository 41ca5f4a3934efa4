// Counts calls of the global operator new in the test executable, which replaces it (see
// allocation_counter.cpp); the shared runtime library's allocations go through it too.
#pragma once

#include <cstddef>

namespace dyson::runtime::testing {

std::size_t allocation_count();

}  // namespace dyson::runtime::testing
