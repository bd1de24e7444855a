// Counts heap allocations made by the calling thread while a scope is open: the test that a piece of
// control-loop code allocates nothing. Works by interposing malloc and friends (glibc), so it
// sees Eigen's allocations as well as operator new's. Not available under AddressSanitizer.
#pragma once

#include <cstddef>

namespace pronk::test {

bool allocationCountingAvailable();

class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::size_t count() const;  // allocations since the scope opened
 private:
  std::size_t start_;
};

}  // namespace pronk::test
