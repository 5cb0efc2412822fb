#pragma once
// Heap-freedom checks. Include in exactly ONE translation unit of a test
// executable (it replaces the global operator new/delete) and wrap the code
// under test in a NoHeapScope: it turns Eigen's runtime malloc check on and
// counts every global operator new in the scope.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

namespace quadctl_test {
inline std::atomic<long>& allocationCount() {
  static std::atomic<long> n{0};
  return n;
}
inline std::atomic<bool>& countingEnabled() {
  static std::atomic<bool> on{false};
  return on;
}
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
  long allocations() const { return allocationCount().load() - start; }
};
}  // namespace quadctl_test

inline void* quadctl_test_counted_alloc(std::size_t n) {
  if (quadctl_test::countingEnabled()) ++quadctl_test::allocationCount();
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new(std::size_t n) { return quadctl_test_counted_alloc(n); }
void* operator new[](std::size_t n) { return quadctl_test_counted_alloc(n); }
inline void* quadctl_test_counted_aligned_alloc(std::size_t n, std::align_val_t a) {
  if (quadctl_test::countingEnabled()) ++quadctl_test::allocationCount();
  std::size_t al = static_cast<std::size_t>(a);
  void* p = std::aligned_alloc(al, (n + al - 1) / al * al);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new(std::size_t n, std::align_val_t a) { return quadctl_test_counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return quadctl_test_counted_aligned_alloc(n, a); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
