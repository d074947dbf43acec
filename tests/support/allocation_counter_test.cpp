// The allocation counter itself: every allocating entry point counts exactly one allocation,
// releases count none, and in the real-time-checked build an Eigen allocation inside the scope
// aborts.

#include "support/allocation_counter.hpp"

#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace loadcomp::test {
namespace {

/// Keeps the compiler from removing an allocation whose result is not otherwise used.
void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

struct alignas(128) OverAligned {
  double x[4];
};

std::size_t allocations_of(const std::function<void()>& f) {
  AllocationCounter counter;
  f();
  return counter.count();
}

struct EntryPoint {
  const char* name;
  std::function<void()> allocate_and_release;
};

TEST(AllocationCounter, CountsEveryAllocatingEntryPointOnce) {
  const std::vector<EntryPoint> entries = {
      {"malloc", [] { void* p = std::malloc(40); escape(p); std::free(p); }},
      {"calloc", [] { void* p = std::calloc(5, 8); escape(p); std::free(p); }},
      {"realloc(nullptr)", [] { void* p = std::realloc(nullptr, 40); escape(p); std::free(p); }},
      {"memalign", [] { void* p = memalign(64, 100); escape(p); std::free(p); }},
      {"aligned_alloc", [] { void* p = aligned_alloc(64, 128); escape(p); std::free(p); }},
      {"posix_memalign", [] {
         void* p = nullptr;
         EXPECT_EQ(posix_memalign(&p, 64, 100), 0);
         escape(p);
         std::free(p);
       }},
      {"valloc", [] { void* p = valloc(100); escape(p); std::free(p); }},
      {"pvalloc", [] { void* p = pvalloc(100); escape(p); std::free(p); }},
      {"strdup", [] { char* p = strdup("a string"); escape(p); std::free(p); }},
      {"strndup", [] { char* p = strndup("a string", 3); escape(p); std::free(p); }},
      {"new", [] { int* p = new int(3); escape(p); delete p; }},
      {"new[]", [] { int* p = new int[10]; escape(p); delete[] p; }},
      {"new aligned", [] { auto* p = new OverAligned; escape(p); delete p; }},
      {"new[] aligned", [] { auto* p = new OverAligned[3]; escape(p); delete[] p; }},
      {"new nothrow", [] { int* p = new (std::nothrow) int(3); escape(p); delete p; }},
      {"new[] nothrow", [] { int* p = new (std::nothrow) int[10]; escape(p); delete[] p; }},
      {"new aligned nothrow",
       [] { auto* p = new (std::nothrow) OverAligned; escape(p); delete p; }},
      {"new[] aligned nothrow",
       [] { auto* p = new (std::nothrow) OverAligned[3]; escape(p); delete[] p; }},
      {"operator new", [] { void* p = ::operator new(24); escape(p); ::operator delete(p, 24); }},
      {"operator new aligned", [] {
         void* p = ::operator new(256, std::align_val_t{256});
         escape(p);
         ::operator delete(p, std::align_val_t{256});
       }},
      {"operator new[] aligned nothrow", [] {
         void* p = ::operator new[](256, std::align_val_t{256}, std::nothrow);
         escape(p);
         ::operator delete[](p, std::align_val_t{256}, std::nothrow);
       }},
      {"std::vector", [] { std::vector<double> v(100); escape(v.data()); }},
      {"std::string", [] { std::string s(100, 'x'); escape(s.data()); }},
  };
  for (const EntryPoint& e : entries)
    EXPECT_EQ(allocations_of(e.allocate_and_release), 1u) << e.name;
}

TEST(AllocationCounter, CountsEachReallocationAndNoRelease) {
  void* p = std::malloc(16);
  escape(p);
  EXPECT_EQ(allocations_of([&] { p = std::realloc(p, 1 << 20); escape(p); }), 1u);
  EXPECT_EQ(allocations_of([&] { p = reallocarray(p, 1 << 10, 2048); escape(p); }), 1u);
  EXPECT_EQ(allocations_of([&] { std::free(p); }), 0u);
  int* q = new int[4];
  escape(q);
  EXPECT_EQ(allocations_of([&] { delete[] q; }), 0u);
  EXPECT_EQ(allocations_of([] {}), 0u);
}

TEST(AllocationCounter, EigenAllocationInsideTheScopeAbortsInTheCheckedBuild) {
  if (!AllocationCounter::eigen_guard_active())
    GTEST_SKIP() << "needs EIGEN_RUNTIME_NO_MALLOC and asserts (cmake -DLOADCOMP_RT_CHECKS=ON)";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        AllocationCounter counter;
        Eigen::VectorXd v(100);
        escape(v.data());
      },
      "heap allocation is forbidden");
  // Outside a scope Eigen may allocate.
  Eigen::VectorXd v(100);
  escape(v.data());
}

}  // namespace
}  // namespace loadcomp::test
