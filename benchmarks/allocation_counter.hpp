#pragma once
// Heap-allocation counters for the benchmarks. allocation_counter.cpp replaces the global operator
// new (every form) and interposes the C allocator (malloc, calloc, realloc, the aligned forms): Eigen
// allocates through std::malloc, not operator new, so counting new alone would miss it.
#include <cstdint>

namespace vamm::bench {

struct AllocationCount {
  std::uint64_t operator_new = 0;  // calls of any global operator new
  std::uint64_t heap = 0;          // calls of the C allocator, whoever made them (new included)
};

AllocationCount allocation_count() noexcept;

}  // namespace vamm::bench
