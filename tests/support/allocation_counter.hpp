#pragma once
/// @file Counts every heap allocation of the process (operator new and malloc family) while a
/// scope is open, so tests can prove that a real-time path never allocates.

#include <cstddef>

namespace loadcomp::test {

/// Allocations made between construction and count() (operator new in all its forms, including
/// the aligned ones, and malloc, calloc, realloc). Eigen's malloc guard is also closed,
/// which asserts in builds without NDEBUG.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace loadcomp::test
