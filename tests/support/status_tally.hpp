#pragma once
/// @file Counts the statuses a real-time block returned, without allocating, so that a test can
/// run every branch inside one test::AllocationCounter scope and check afterwards that it did.

#include <array>
#include <cstddef>

#include "loadcomp/core/status.hpp"

namespace loadcomp::test {

class StatusTally {
 public:
  /// Records s and returns it.
  Status operator()(Status s) noexcept {
    ++counts_[static_cast<std::size_t>(s)];
    return s;
  }
  int operator[](Status s) const noexcept { return counts_[static_cast<std::size_t>(s)]; }

 private:
  std::array<int, static_cast<std::size_t>(Status::kNotReady) + 1> counts_{};
};

}  // namespace loadcomp::test
