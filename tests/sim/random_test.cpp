// The simulator's random streams: the documented formulas on the standard engine's raw output
// (so every standard library draws the same numbers) and the moments of the variates.

#include "loadcomp/sim/random.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

namespace loadcomp::sim {
namespace {

TEST(RandomStream, TheEngineIsTheStandardOne) {
  // [rand.predef]: the 10000th output of a default-constructed std::mt19937_64.
  RandomStream rng(std::mt19937_64::default_seed);
  for (int k = 1; k < 10000; ++k) rng.bits();
  EXPECT_EQ(rng.bits(), 9981545732273789042ull);
}

TEST(RandomStream, VariatesFollowTheDocumentedFormulas) {
  RandomStream rng(42);
  std::mt19937_64 raw(42);
  auto unit = [&] { return static_cast<double>(raw() >> 11) / 9007199254740992.0; };  // 2⁵³
  for (int k = 0; k < 100; ++k) ASSERT_EQ(rng.uniform(), unit());
  int rejected = 0;
  for (int k = 0; k < 1000; ++k) {
    double u, v, s;
    for (;;) {
      u = 2 * unit() - 1;
      v = 2 * unit() - 1;
      s = u * u + v * v;
      if (s > 0.0 && s < 1.0) break;
      ++rejected;
    }
    const double scale = std::sqrt(-2 * std::log(s) / s);
    ASSERT_EQ(rng.normal(), u * scale) << k;
    ASSERT_EQ(rng.normal(), v * scale) << k;
  }
  EXPECT_GT(rejected, 100);  // the rejection branch ran (its rate is 1 − π/4 ≈ 21 %)
  const Eigen::Vector3d x = RandomStream(7).normal_vector<3>();
  RandomStream one_by_one(7);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(x(i), one_by_one.normal()) << i;
}

TEST(RandomStream, MomentsAreThoseOfTheDistributions) {
  RandomStream rng(3);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0, usum = 0, usum2 = 0;
  int beyond_2 = 0;
  for (int k = 0; k < n; ++k) {
    const double z = rng.normal(), u = rng.uniform();
    sum += z, sum2 += z * z, sum4 += z * z * z * z, beyond_2 += std::abs(z) > 2.0;
    usum += u, usum2 += u * u;
    ASSERT_TRUE(u >= 0.0 && u < 1.0);
  }
  const double mean = sum / n, var = sum2 / n - mean * mean, kurtosis = sum4 / n;
  const double tail = static_cast<double>(beyond_2) / n;
  std::printf("normal: mean %.5f var %.5f E[z⁴] %.4f P(|z|>2) %.5f; uniform: mean %.5f var %.5f\n",
              mean, var, kurtosis, tail, usum / n, usum2 / n - usum * usum / n / n);
  // Bounds at 4 standard errors of each estimate for n samples.
  EXPECT_NEAR(mean, 0.0, 4 * std::sqrt(1.0 / n));
  EXPECT_NEAR(var, 1.0, 4 * std::sqrt(2.0 / n));
  EXPECT_NEAR(kurtosis, 3.0, 4 * std::sqrt(96.0 / n));
  EXPECT_NEAR(tail, 0.0455003, 4 * std::sqrt(0.0455 * (1 - 0.0455) / n));
  EXPECT_NEAR(usum / n, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(usum2 / n - usum * usum / n / n, 1.0 / 12, 4 * std::sqrt(1.0 / 180 / n));
}

}  // namespace
}  // namespace loadcomp::sim
