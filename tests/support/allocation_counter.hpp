#pragma once
/// @file Counts every heap allocation of the process while a scope is open, so tests can prove
/// that a real-time path never allocates.

#include <cstddef>

namespace loadcomp::test {

/// Allocations made between construction and count(), through any entry point: the malloc
/// family (malloc, calloc, realloc, memalign, aligned_alloc, posix_memalign, valloc, pvalloc, and
/// what reaches them: strdup, reallocarray, …) and every operator new (plain, array, aligned,
/// nothrow). Under AddressSanitizer it counts through the sanitizer's allocation hook instead.
/// In a build with EIGEN_RUNTIME_NO_MALLOC (LOADCOMP_RT_CHECKS, cmake/Checks.cmake) the scope
/// also closes Eigen's malloc guard, so that an Eigen allocation aborts at its call site when
/// asserts are on (eigen_guard_active()).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;

  /// True when this build aborts on an Eigen allocation inside the scope.
  static bool eigen_guard_active() noexcept;

 private:
  std::size_t start_;
};

}  // namespace loadcomp::test
