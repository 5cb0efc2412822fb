// Counting replacements of the global allocation functions (see
// alloc_counter.hpp). Linked into every test executable.
//
// Eigen allocates with std::malloc (not operator new), and its own check,
// EIGEN_RUNTIME_NO_MALLOC, is compiled out under NDEBUG: so the C allocation
// functions are counted too (glibc's __libc_* entry points do the work).
// Under AddressSanitizer, which must own malloc, only operator new is
// counted here (plus Eigen's check, active in that Debug build).
#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define QUADCTL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QUADCTL_TEST_ASAN 1
#endif
#endif

namespace quadctl_test {
std::atomic<long>& allocationCount() {
  static std::atomic<long> n{0};
  return n;
}
std::atomic<bool>& countingEnabled() {
  static std::atomic<bool> on{false};
  return on;
}
bool countsMalloc() {
#if defined(QUADCTL_TEST_ASAN) || !defined(__GLIBC__)
  return false;
#else
  return true;
#endif
}
}  // namespace quadctl_test

namespace {
inline void count() {
  if (quadctl_test::countingEnabled().load(std::memory_order_relaxed)) ++quadctl_test::allocationCount();
}
}  // namespace

#if !defined(QUADCTL_TEST_ASAN) && defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
  count();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  count();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}
#define QUADCTL_RAW_MALLOC __libc_malloc
#define QUADCTL_RAW_MEMALIGN(a, n) __libc_memalign(a, n)
#else
#define QUADCTL_RAW_MALLOC std::malloc
#define QUADCTL_RAW_MEMALIGN(a, n) std::aligned_alloc(a, ((n) + (a) - 1) / (a) * (a))
#endif

namespace {
void* countedAlloc(std::size_t n) {
  count();
  void* p = QUADCTL_RAW_MALLOC(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* countedAlignedAlloc(std::size_t n, std::align_val_t a) {
  count();
  void* p = QUADCTL_RAW_MEMALIGN(static_cast<std::size_t>(a), n ? n : 1);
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
