#pragma once
// Counts calls to the global operator new in this test binary, to prove that a hot path
// (solver, filter update, controller tick) allocates nothing after setup.
#include <cstddef>

namespace slung::test {

/// Number of global operator new calls since the program started.
std::size_t allocationCount();

/// Counts allocations made while it is alive: `AllocationScope s; work(); s.count() == 0`.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace slung::test
