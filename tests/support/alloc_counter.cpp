// Counting replacements of the global allocation functions (see
// alloc_counter.hpp). Linked into every test executable.
#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace quadctl_test {
std::atomic<long>& allocationCount() {
  static std::atomic<long> n{0};
  return n;
}
std::atomic<bool>& countingEnabled() {
  static std::atomic<bool> on{false};
  return on;
}
}  // namespace quadctl_test

namespace {
void* countedAlloc(std::size_t n) {
  if (quadctl_test::countingEnabled()) ++quadctl_test::allocationCount();
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* countedAlignedAlloc(std::size_t n, std::align_val_t a) {
  if (quadctl_test::countingEnabled()) ++quadctl_test::allocationCount();
  const std::size_t al = static_cast<std::size_t>(a);
  void* p = std::aligned_alloc(al, (n + al - 1) / al * al);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return countedAlloc(n); }
void* operator new[](std::size_t n) { return countedAlloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return countedAlignedAlloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return countedAlignedAlloc(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
