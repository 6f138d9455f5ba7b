#pragma once
// Heap allocations made by the current thread while a CountAllocations is alive, for the
// "nothing allocates in the cycle" tests. alloc_count.cpp replaces malloc and its relatives
// (operator new ends there too), so C and C++ allocations are both seen.

#include <cstdint>

namespace test_support {

class CountAllocations {
 public:
  CountAllocations() noexcept;  // resets the count and starts counting on this thread
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  [[nodiscard]] std::uint64_t count() const noexcept;
};

}  // namespace test_support
