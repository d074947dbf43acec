#include "loadcomp/contact/dead_zone.hpp"

#include <gtest/gtest.h>

namespace loadcomp::contact {
namespace {

TEST(DeadZone, Eq33PerComponent) {
  EXPECT_DOUBLE_EQ(dead_zone(1.5, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(dead_zone(-1.5, 0.5), -1.0);
  EXPECT_DOUBLE_EQ(dead_zone(0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(dead_zone(-0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(dead_zone(0.2, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(dead_zone(0.2, 0.0), 0.2);
  static_assert(dead_zone(3.0, 1.0) == 2.0);

  const Vector6d f = (Vector6d() << 2.0, -2.0, 0.3, 0.05, -0.5, 0.0).finished();
  const Vector6d th = (Vector6d() << 0.4, 0.4, 0.4, 0.1, 0.1, 0.1).finished();
  const Vector6d expected = (Vector6d() << 1.6, -1.6, 0.0, 0.0, -0.4, 0.0).finished();
  EXPECT_NEAR((dead_zone(f, th) - expected).norm(), 0.0, 1e-15);
}

TEST(DeadZone, ContinuousAndOddInTheInput) {
  for (double x = -2.0; x <= 2.0; x += 0.01) {
    EXPECT_DOUBLE_EQ(dead_zone(-x, 0.7), -dead_zone(x, 0.7));
    EXPECT_NEAR(dead_zone(x + 1e-9, 0.7), dead_zone(x, 0.7), 1.1e-9);
  }
}

}  // namespace
}  // namespace loadcomp::contact
