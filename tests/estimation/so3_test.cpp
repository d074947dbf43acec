#include "loadcomp/estimation/so3.hpp"

#include <random>

#include <gtest/gtest.h>

namespace loadcomp::estimation::so3 {
namespace {

Eigen::Vector3d random_vector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n;
  return scale * Eigen::Vector3d(n(rng), n(rng), n(rng));
}

TEST(So3, ExpAndLogAreInverse) {
  std::mt19937_64 rng(1);
  for (double scale : {1e-7, 1e-4, 0.01, 0.5, 1.5}) {
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::Vector3d phi = random_vector(rng, scale);
      if (phi.norm() > 3.0) phi *= 3.0 / phi.norm();
      EXPECT_LT((log(exp(phi)) - phi).norm(), 1e-12 * std::max(1.0, phi.norm())) << scale;
      EXPECT_NEAR(exp(phi).norm(), 1.0, 1e-15);
    }
  }
}

TEST(So3, LogIsTheSameForBothSigns) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Quaterniond q = exp(random_vector(rng, 1.0));
    EXPECT_EQ(log(q), log(Eigen::Quaterniond(-q.coeffs())));
  }
}

TEST(So3, ExpIsTheRotationAboutTheAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Eigen::Quaterniond q = exp(0.7 * axis);
  EXPECT_LT(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, axis))), 1e-15);
}

TEST(So3, SkewIsTheCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(So3, RightJacobianMatchesFiniteDifferences) {
  // Exp(φ + δ) = Exp(φ)·Exp(J_r(φ)·δ) to first order: J_r = ∂Log(Exp(φ)⁻¹·Exp(φ + δ))/∂δ.
  std::mt19937_64 rng(3);
  const double h = 1e-6;
  for (double scale : {1e-6, 1e-3, 0.1, 1.0, 2.0}) {
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::Vector3d phi = random_vector(rng, scale);
      Eigen::Matrix3d fd;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(j);
        fd.col(j) = (log(exp(phi).conjugate() * exp(phi + d)) -
                     log(exp(phi).conjugate() * exp(phi - d))) / (2.0 * h);
      }
      EXPECT_LT((right_jacobian(phi) - fd).cwiseAbs().maxCoeff(), 1e-8) << scale;
    }
  }
}

TEST(So3, RightJacobianIsContinuousAtTheSeriesThreshold) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.9, -0.4).normalized();
  const Eigen::Matrix3d below = right_jacobian(0.99999e-4 * axis);
  const Eigen::Matrix3d above = right_jacobian(1.00001e-4 * axis);
  EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(right_jacobian(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
}

}  // namespace
}  // namespace loadcomp::estimation::so3
