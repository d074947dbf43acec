#include "loadcomp/contact/sliding_max.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

TEST(SlidingMax, EqualsTheLargestOfTheLastSamples) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int window : {1, 2, 7, 95, SlidingMax<2>::kMaxWindow}) {
    SlidingMax<2> m(window);
    std::vector<Eigen::Vector2d> x;
    for (int k = 0; k < 3000; ++k) {
      // Long monotone runs (both directions) and ties as well as noise.
      const double trend = (k / 400) % 2 == 0 ? 0.01 * (k % 400) : -0.01 * (k % 400);
      x.emplace_back(normal(rng), std::round(trend));
      const Eigen::Vector2d y = m.filter(x.back());
      Eigen::Vector2d expected = x.back();
      for (int j = std::max(0, k - window + 1); j <= k; ++j) expected = expected.cwiseMax(x[j]);
      ASSERT_EQ(y, expected) << window << " " << k;
    }
  }
}

TEST(SlidingMax, RejectsBadWindowsResetsAndDoesNotAllocate) {
  EXPECT_THROW(SlidingMax<1>(0), std::invalid_argument);
  EXPECT_THROW(SlidingMax<1>(SlidingMax<1>::kMaxWindow + 1), std::invalid_argument);
  SlidingMax<6> m(50);
  Eigen::Matrix<double, 6, 1> y;
  test::AllocationCounter c;
  for (int k = 0; k < 200; ++k) y = m.filter(Eigen::Matrix<double, 6, 1>::Constant(100.0 - k));
  EXPECT_EQ(y(0), 100.0 - 199 + 49);
  m.reset();
  y = m.filter(Eigen::Matrix<double, 6, 1>::Constant(-5.0));
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(y(3), -5.0);
}

}  // namespace
}  // namespace loadcomp::contact
