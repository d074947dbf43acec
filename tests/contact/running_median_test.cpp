#include "loadcomp/contact/running_median.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

/// The median of the last `window` entries of x (all of them while fewer), by sorting a copy.
double brute_median(const std::vector<double>& x, int window) {
  const int n = std::min<int>(window, static_cast<int>(x.size()));
  std::vector<double> w(x.end() - n, x.end());
  std::sort(w.begin(), w.end());
  return n % 2 == 1 ? w[n / 2] : 0.5 * (w[n / 2 - 1] + w[n / 2]);
}

TEST(RunningMedian, EqualsTheSortedWindowOnEveryChannel) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int window : {1, 3, 15, 25, RunningMedian<3>::kMaxWindow}) {
    RunningMedian<3> m(window);
    std::vector<std::vector<double>> x(3);
    for (int k = 0; k < 600; ++k) {
      Eigen::Vector3d u(normal(rng), std::round(4 * normal(rng)), k % 5 == 0 ? 10.0 : -1.0);  // ties too
      for (int c = 0; c < 3; ++c) x[c].push_back(u(c));
      const Eigen::Vector3d y = m.filter(u);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(y(c), brute_median(x[c], window)) << window << " " << k;
    }
  }
}

TEST(RunningMedian, RemovesPulsesUpToHalfItsWindowAndDelaysARamp) {
  const int L = 25, half = (L - 1) / 2;
  for (int width : {1, half, half + 1}) {
    RunningMedian<1> m(L);
    double peak = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double u = 5.0 + ((k >= 100 && k < 100 + width) ? 40.0 : 0.0);
      const double y = m.filter(Eigen::Matrix<double, 1, 1>::Constant(u))(0);
      if (k >= L) peak = std::max(peak, y);
    }
    if (width <= half) {
      EXPECT_EQ(peak, 5.0) << width;
    } else {
      EXPECT_EQ(peak, 45.0) << width;  // a pulse longer than half the window passes
    }
  }
  RunningMedian<1> m(L);
  for (int k = 0; k < 100; ++k) {
    const double y = m.filter(Eigen::Matrix<double, 1, 1>::Constant(0.1 * k))(0);
    if (k >= L - 1) {
      ASSERT_NEAR(y, 0.1 * (k - half), 1e-12) << k;  // exactly (L − 1)/2 late
    }
  }
}

TEST(RunningMedian, RejectsBadWindowsResetsAndDoesNotAllocate) {
  EXPECT_THROW(RunningMedian<1>(0), std::invalid_argument);
  EXPECT_THROW(RunningMedian<1>(4), std::invalid_argument);
  EXPECT_THROW(RunningMedian<1>(RunningMedian<1>::kMaxWindow + 2), std::invalid_argument);
  RunningMedian<6> m(25);
  Eigen::Matrix<double, 6, 1> y;
  test::AllocationCounter c;
  for (int k = 0; k < 100; ++k) y = m.filter(Eigen::Matrix<double, 6, 1>::Constant(k));
  m.reset();
  y = m.filter(Eigen::Matrix<double, 6, 1>::Constant(-3.0));
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(y, (Eigen::Matrix<double, 6, 1>::Constant(-3.0)).eval());  // forgot the old samples
}

}  // namespace
}  // namespace loadcomp::contact
