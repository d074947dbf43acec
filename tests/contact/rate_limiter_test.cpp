#include "loadcomp/contact/rate_limiter.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

namespace loadcomp::contact {
namespace {

using Vector2 = Eigen::Vector2d;

TEST(RateLimiter, LimitsTheSlopeAndPassesWhatIsSlower) {
  RateLimiter<2> r(Vector2(150.0, 30.0), 500.0);
  EXPECT_EQ(r.step(), Vector2(0.3, 0.06));
  // A 40 N, 15 ms half-sine comes out at most r·T high (the output ramps up until the pulse
  // falls back to it, near its end) and is gone again r·T/r = T later.
  double peak = 0.0, last = 0.0;
  Vector2 previous = Vector2::Zero();
  for (int k = 0; k < 100; ++k) {
    const double t = k / 500.0;
    const double u = (t > 0.02 && t < 0.035) ? 40.0 * std::sin(std::numbers::pi * (t - 0.02) / 0.015) : 0.0;
    const Vector2 y = r.filter(Vector2(u, u));
    ASSERT_LE((y - previous).cwiseAbs()(0), 0.3 + 1e-12);
    ASSERT_LE((y - previous).cwiseAbs()(1), 0.06 + 1e-12);
    peak = std::max(peak, y(0));
    previous = y;
    last = y(0);
  }
  EXPECT_LE(peak, 150.0 * 0.015);
  EXPECT_GT(peak, 1.0);
  EXPECT_EQ(last, 0.0);
  // A push of 30 N in a 0.3 s raised-cosine ramp rises at most at 157 N/s: it passes unchanged
  // through a 200 N/s limit.
  RateLimiter<1> slow(Eigen::Matrix<double, 1, 1>::Constant(200.0), 500.0);
  for (int k = 0; k <= 150; ++k) {
    const double u = 15.0 * (1.0 - std::cos(std::numbers::pi * k / 150.0));
    ASSERT_EQ(slow.filter(Eigen::Matrix<double, 1, 1>::Constant(u))(0), u) << k;
  }
}

TEST(RateLimiter, InfiniteRatePassesExactlyAndZeroGivesZero) {
  const double inf = std::numeric_limits<double>::infinity();
  RateLimiter<2> r(Vector2(inf, 10.0), 500.0);
  for (int k = 0; k < 50; ++k) {
    const Vector2 y = r.filter(Vector2(std::sin(1.3 * k) * 1e3, 0.0));
    ASSERT_EQ(y(0), std::sin(1.3 * k) * 1e3);
    ASSERT_EQ(y(1), 0.0);
  }
  test::AllocationCounter c;
  Vector2 y = r.filter(Vector2::Ones());
  r.reset();
  y += r.filter(Vector2::Zero());
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(y.allFinite());
}

}  // namespace
}  // namespace loadcomp::contact
