#pragma once
// Heap-freedom checks. Every test executable links alloc_counter.cpp, which
// replaces the global operator new/delete and (outside AddressSanitizer
// builds, on glibc) malloc, calloc, realloc and the aligned variants with
// counting versions; wrap the code under test in a NoHeapScope: it turns
// Eigen's runtime malloc check on (Debug builds only: NDEBUG compiles it out)
// and counts every allocation in the scope.
//
// The replacements live in their own translation unit on purpose: defined
// inline in a header, GCC 12 inlines them into std::make_unique and reports
// a (false) -Wmismatched-new-delete between `new` and std::free.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <Eigen/Core>
#include <atomic>

namespace quadctl_test {
std::atomic<long>& allocationCount();
std::atomic<bool>& countingEnabled();
/// True if the C allocation functions are counted (not under ASan).
bool countsMalloc();

struct NoHeapScope {
  long start;
  NoHeapScope() : start(allocationCount().load()) {
    countingEnabled() = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoHeapScope() {
    Eigen::internal::set_is_malloc_allowed(true);
    countingEnabled() = false;
  }
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;
  long allocations() const { return allocationCount().load() - start; }
};
}  // namespace quadctl_test
