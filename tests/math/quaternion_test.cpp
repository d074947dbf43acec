#include "loadcomp/math/quaternion.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "loadcomp/sim/random.hpp"

namespace loadcomp::math {
namespace {

Eigen::Vector3d random_unit(sim::RandomStream& rng) {
  return rng.normal_vector<3>().normalized();
}

double distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff();
}

// Eq. 5: Σ qᵏ/k! with quaternion products, summed until the terms vanish.
Eigen::Quaterniond exp_series(const Eigen::Vector3d& v) {
  const Eigen::Quaterniond q(0.0, v.x(), v.y(), v.z());
  Eigen::Quaterniond term = Eigen::Quaterniond::Identity();
  Eigen::Vector4d sum = term.coeffs();
  for (int k = 1; k < 40; ++k) {
    term = term * q;
    term.coeffs() /= k;
    sum += term.coeffs();
  }
  return Eigen::Quaterniond(sum(3), sum(0), sum(1), sum(2));
}

TEST(ExpPure, MatchesEigenAngleAxis) {
  sim::RandomStream rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d u = random_unit(rng);
    const double theta = rng.uniform(-2.0 * M_PI, 2.0 * M_PI);
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(theta, u));
    EXPECT_LT(distance(exp_pure(0.5 * theta * u), expected), 1e-15) << theta;  // Eq. 6
  }
}

TEST(ExpPure, MatchesSeriesNearZeroOnBothSidesOfTheBranch) {
  sim::RandomStream rng(2);
  for (double norm : {0.0, 1e-12, 1e-8, 1e-6, 1e-5, 0.5 * kSmallAngle, 0.999 * kSmallAngle,
                      1.001 * kSmallAngle, 1e-3, 1e-2, 0.3}) {
    const Eigen::Vector3d v = norm * random_unit(rng);
    const Eigen::Quaterniond q = exp_pure(v);
    EXPECT_LT(distance(q, exp_series(v)), 2e-16) << norm;
    EXPECT_NEAR(q.norm(), 1.0, 2e-16) << norm;
  }
}

TEST(ExpPure, JacobianMatchesCentralDifferences) {
  sim::RandomStream rng(3);
  const double h = 1e-6;
  for (int i = 0; i < 300; ++i) {
    // Mix large vectors with ones inside the small-angle branch.
    const double u = rng.uniform(0.0, 3.0);
    const double norm = i % 3 == 0 ? 1e-3 * u * kSmallAngle : u;
    const Eigen::Vector3d v = norm * random_unit(rng);
    Eigen::Matrix<double, 4, 3> J;
    const Eigen::Quaterniond e = exp_pure(v, &J);
    EXPECT_EQ(e.coeffs(), exp_pure(v).coeffs());
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d dv = h * Eigen::Vector3d::Unit(j);
      const Eigen::Vector4d fd = (wxyz(exp_pure(v + dv)) - wxyz(exp_pure(v - dv))) / (2.0 * h);
      EXPECT_LT((J.col(j) - fd).cwiseAbs().maxCoeff(), 1e-9) << "norm " << norm << " col " << j;
    }
  }
}

TEST(LogUnit, InvertsExp) {
  sim::RandomStream rng(4);
  for (int i = 0; i < 1000; ++i) {
    const double u = rng.uniform(0.0, M_PI - 1e-6);
    const double norm = i % 4 == 0 ? 1e-7 * u : u;
    const Eigen::Vector3d v = norm * random_unit(rng);
    EXPECT_LT((log_unit(exp_pure(v)) - v).cwiseAbs().maxCoeff(), 1e-12) << norm;
  }
}

TEST(RotationVector, MatchesEigenAngleAxisForEitherSign) {
  sim::RandomStream rng(5);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d u = random_unit(rng);
    const double theta = rng.uniform(0.0, M_PI - 1e-6);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(theta, u));
    EXPECT_LT((rotation_vector(q) - theta * u).norm(), 1e-12);
    EXPECT_LT((rotation_vector(Eigen::Quaterniond(-q.coeffs())) - theta * u).norm(), 1e-12);
  }
}

TEST(Integrate, IsExactForConstantAccelerationAboutAFixedAxis) {
  // With a fixed axis, θ(t) = ω₀t + ½ω̇t² and Eq. 13 is exact at every step.
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const double omega0 = 0.7, domega = -0.3, dt = 0.002;
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  Eigen::Quaterniond q = q0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * dt;
    q = integrate(q, (omega0 + domega * t) * u, domega * u, dt);
  }
  const double T = 5000 * dt;
  const Eigen::Quaterniond expected = q0 * Eigen::Quaterniond(
      Eigen::AngleAxisd(omega0 * T + 0.5 * domega * T * T, u));
  EXPECT_LT(distance(q, expected), 1e-12);
  EXPECT_NEAR(q.norm(), 1.0, 1e-13);
}

TEST(Integrate, KeepsUnitNormOverAMillionSteps) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int k = 0; k < 1000000; ++k)
    q = integrate(q, Eigen::Vector3d(std::sin(1e-4 * k), 2.0, -1.0), Eigen::Vector3d(3, 0, 1), 1e-3);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
}

TEST(SameHemisphere, PicksTheSignNearestTheReference) {
  const Eigen::Quaterniond ref(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond minus_q(-q.coeffs());
  EXPECT_EQ(same_hemisphere(q, ref).coeffs(), q.coeffs());
  EXPECT_EQ(same_hemisphere(minus_q, ref).coeffs(), q.coeffs());
}

TEST(ProductMatrices, MatchEigenProduct) {
  sim::RandomStream rng(6);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(1.0 + i, random_unit(rng)));
    const Eigen::Quaterniond r(Eigen::AngleAxisd(2.0 - i, random_unit(rng)));
    const Eigen::Vector4d expected = wxyz(q * r);
    EXPECT_LT((left_product_matrix(q) * wxyz(r) - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((right_product_matrix(r) * wxyz(q) - expected).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(ZyxAngles, ComposeElementaryRotationsInTheirOrder) {
  // Rz(a)·Ry(b)·Rx(c) written out as matrices, independently of Eigen's AngleAxis.
  const double a = 0.7, b = -0.4, c = 2.1;
  Eigen::Matrix3d rz, ry, rx;
  rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  ry << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
  rx << 1, 0, 0, 0, std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c);
  EXPECT_LT((from_zyx_angles({a, b, c}).toRotationMatrix() - rz * ry * rx).norm(), 1e-15);
}

TEST(ZyxAngles, InvertFromZyxAnglesOnTheirBranchForEitherSign) {
  sim::RandomStream rng(11);
  for (int i = 0; i < 200; ++i) {
    const double a = rng.uniform(-M_PI, M_PI), b = rng.uniform(-1.5, 1.5),
                 c = rng.uniform(-M_PI, M_PI);
    const Eigen::Vector3d abc(a, b, c);
    Eigen::Quaterniond q = from_zyx_angles(abc);
    EXPECT_LT((zyx_angles(q) - abc).norm(), 1e-12) << abc.transpose();
    q.coeffs() = -q.coeffs();
    EXPECT_LT((zyx_angles(q) - abc).norm(), 1e-12) << abc.transpose();
  }
  EXPECT_TRUE(zyx_angles(Eigen::Quaterniond::Identity()).isZero());
}

TEST(ZyxAngles, GimbalLockKeepsTheRotation) {
  for (const double b : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Quaterniond q = from_zyx_angles({0.7, b, 0.4});
    const Eigen::Vector3d abc = zyx_angles(q);
    EXPECT_NEAR(abc(1), b, 1e-7);
    EXPECT_EQ(abc(2), 0.0);
    EXPECT_LT(q.angularDistance(from_zyx_angles(abc)), 1e-9);
  }
}

}  // namespace
}  // namespace loadcomp::math
