#include "loadcomp/drivers/kuka_frames.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace loadcomp::drivers {
namespace {

constexpr double kDegree = M_PI / 180.0;

Eigen::Matrix3d rz(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}
Eigen::Matrix3d ry(double b) {
  Eigen::Matrix3d r;
  r << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
  return r;
}
Eigen::Matrix3d rx(double c) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c);
  return r;
}

TEST(KukaFrames, AnglesAreZThenYThenX) {
  const KukaFrame f{500.0, -250.0, 1000.0, 30.0, -20.0, 110.0};
  const Pose p = pose_from_kuka(f);
  EXPECT_TRUE(p.p.isApprox(Eigen::Vector3d(0.5, -0.25, 1.0), 1e-15));
  const Eigen::Matrix3d expected = rz(30 * kDegree) * ry(-20 * kDegree) * rx(110 * kDegree);
  EXPECT_LT((p.q.toRotationMatrix() - expected).norm(), 1e-14);
  // A = 90° turns base x into y.
  const Pose a = pose_from_kuka({0, 0, 0, 90, 0, 0});
  EXPECT_LT((a.q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // A tool pointing down (A 180, B 0, C 180) maps its z to −z.
  const Pose down = pose_from_kuka({0, 0, 0, 180, 0, 180});
  EXPECT_LT((down.q * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(KukaFrames, RoundTripsAwayFromGimbalLock) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-179.0, 179.0), tilt(-89.0, 89.0), mm(-2000, 2000);
  for (int i = 0; i < 1000; ++i) {
    const KukaFrame f{mm(rng), mm(rng), mm(rng), angle(rng), tilt(rng), angle(rng)};
    const KukaFrame back = kuka_from_pose(pose_from_kuka(f));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], f[k], 1e-9);
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(back[k], f[k], 1e-9) << i << " " << k;
  }
}

TEST(KukaFrames, GimbalLockKeepsTheRotation) {
  for (const double b : {90.0, -90.0}) {
    const Pose p = pose_from_kuka({0, 0, 0, 40, b, 25});
    const KukaFrame f = kuka_from_pose(p);
    EXPECT_NEAR(f[4], b, 1e-6);
    EXPECT_EQ(f[5], 0.0);
    EXPECT_LT(p.q.angularDistance(pose_from_kuka(f).q), 1e-9);
  }
}

}  // namespace
}  // namespace loadcomp::drivers
