#include "support/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#if defined(__SANITIZE_ADDRESS__)
#define LOADCOMP_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LOADCOMP_ASAN 1
#endif
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
void count_one() noexcept { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#ifdef LOADCOMP_ASAN

// AddressSanitizer owns the allocator (its own malloc family and operator new): count through the
// hook it calls on every allocation it makes, whatever the entry point.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { count_one(); }
void on_free(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
}  // namespace

#else

// Every allocating entry point of glibc and of the C++ runtime is replaced; each counts one
// allocation and forwards to glibc's own implementation. Functions not replaced here (strdup,
// strndup, reallocarray, getline, std::string, …) reach one of these through the PLT.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void* __libc_valloc(std::size_t);
extern "C" void* __libc_pvalloc(std::size_t);
extern "C" void __libc_free(void*);

namespace {
bool power_of_two(std::size_t x) noexcept { return x != 0 && (x & (x - 1)) == 0; }
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count_one();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count_one();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count_one();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count_one();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count_one();
  if (!power_of_two(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count_one();
  if (!power_of_two(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) {
  count_one();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  count_one();
  return __libc_pvalloc(n);
}
void free(void* p) { __libc_free(p); }
}  // extern "C"

namespace {
void* new_or_null(std::size_t n) noexcept {
  count_one();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* new_aligned_or_null(std::size_t n, std::align_val_t a) noexcept {
  count_one();
  return __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
}
}  // namespace

void* operator new(std::size_t n) {
  if (void* p = new_or_null(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = new_or_null(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = new_aligned_or_null(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = new_aligned_or_null(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return new_or_null(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return new_or_null(n); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return new_aligned_or_null(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return new_aligned_or_null(n, a);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  __libc_free(p);
}

#endif  // LOADCOMP_ASAN

namespace loadcomp::test {

AllocationCounter::AllocationCounter() : start_(g_allocations.load()) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
}

AllocationCounter::~AllocationCounter() {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
}

std::size_t AllocationCounter::count() const { return g_allocations.load() - start_; }

bool AllocationCounter::eigen_guard_active() noexcept {
#if defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(NDEBUG)
  return true;
#else
  return false;
#endif
}

}  // namespace loadcomp::test
