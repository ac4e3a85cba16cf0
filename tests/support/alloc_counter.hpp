#pragma once
// Counts calls to the global operator new in this test binary, to prove that a hot path
// (solver, filter update, controller tick) allocates nothing after setup.
//
// The count is per thread: a tick measured on the test's thread is not charged with what a
// worker thread (the threaded planner's generator, gtest's own threads) allocates meanwhile.
#include <cstddef>

namespace slung::test {

/// Number of global operator new calls made by the calling thread since it started.
std::size_t allocationCount();

/// Counts the calling thread's allocations while it is alive:
/// `AllocationScope s; work(); s.count() == 0`. Use it on one thread only.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace slung::test
