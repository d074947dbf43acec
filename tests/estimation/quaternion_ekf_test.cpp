#include "loadcomp/estimation/quaternion_ekf.hpp"

#include <cstdio>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::estimation {
namespace {

Vector10d random_state(sim::RandomStream& rng) {
  Vector10d x;
  x.head<4>() = rng.normal_vector<4>().normalized();
  x.segment<3>(4) = 3.0 * rng.normal_vector<3>();   // rad/s
  x.segment<3>(7) = 30.0 * rng.normal_vector<3>();  // rad/s²
  return x;
}

TEST(QuaternionEkf, TransitionJacobianMatchesCentralDifferences) {
  sim::RandomStream rng(21);
  const double h = 1e-7;
  double worst = 0.0;
  for (double dt : {0.001, 0.002, 0.004, 0.01, 0.033, 0.1}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Vector10d x = random_state(rng);
      const Matrix10d F = QuaternionEkf::transition_jacobian(x, dt);
      Matrix10d F_fd;
      for (int j = 0; j < 10; ++j) {
        const Vector10d dx = h * Vector10d::Unit(j);
        F_fd.col(j) = (QuaternionEkf::predict_state(x + dx, dt) -
                       QuaternionEkf::predict_state(x - dx, dt)) / (2.0 * h);
      }
      const double err = (F - F_fd).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-7) << "dt " << dt;
    }
  }
  RecordProperty("worst_jacobian_error", std::to_string(worst));
}

TEST(QuaternionEkf, PredictionIsEq26AndKeepsTheNorm) {
  sim::RandomStream rng(22);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector10d x = random_state(rng);
    const double dt = 0.002 * (1 + trial % 7);
    const Vector10d next = QuaternionEkf::predict_state(x, dt);
    const Eigen::Quaterniond expected =
        math::integrate(math::from_wxyz(x.head<4>()), x.segment<3>(4), x.segment<3>(7), dt);
    EXPECT_LT((next.head<4>() - math::wxyz(expected)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(next.head<4>().norm(), 1.0, 1e-15);
    EXPECT_EQ(next.segment<3>(4), x.segment<3>(4) + x.segment<3>(7) * dt);
    EXPECT_EQ(next.segment<3>(7), x.segment<3>(7));
  }
}

// Runs the filter on a trajectory with orientation noise; returns the filter.
QuaternionEkf run(const trajectory::Trajectory& trajectory, double dt, double rotation_noise,
                  bool flip_signs, std::vector<Vector10d>* states = nullptr) {
  QuaternionEkf ekf(QuaternionEkfParams{}, 0.002);
  sim::PoseNoise noise(0.0, rotation_noise, 5);
  ekf.initialize(trajectory.at(0.0).q_base);
  for (int k = 1; k * dt <= trajectory.duration(); ++k) {
    Eigen::Quaterniond q = noise.orientation(trajectory.at(k * dt).q_base);
    if (flip_signs && k % 3 == 0) q.coeffs() = -q.coeffs();
    ekf.update(q, dt);
    if (states) states->push_back(ekf.state());
  }
  return ekf;
}

TEST(QuaternionEkf, SignFlippedMeasurementsChangeNothing) {
  // The robot reports −q on every third sample: the estimates are bit-identical.
  const auto trajectory = trajectory::SinusoidTrajectory::standard(4.0);
  std::vector<Vector10d> plain, flipped;
  run(trajectory, 0.002, 1e-5, false, &plain);
  run(trajectory, 0.002, 1e-5, true, &flipped);
  ASSERT_EQ(plain.size(), flipped.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k)
    worst = std::max(worst, (plain[k] - flipped[k]).cwiseAbs().maxCoeff());
  EXPECT_EQ(worst, 0.0);
}

TEST(QuaternionEkf, StateStaysUnitAndCovarianceSymmetricPositiveDefinite) {
  QuaternionEkf ekf(QuaternionEkfParams{}, 0.002);
  const auto trajectory = trajectory::SinusoidTrajectory::standard(20.0);
  sim::PoseNoise noise(0.0, 1e-5, 9);
  ekf.initialize(trajectory.at(0.0).q_base);
  sim::RandomStream rng(23);
  double t = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double dt = rng.uniform(0.0005, 0.02);
    t += dt;
    ekf.update(noise.orientation(trajectory.at(t).q_base), dt);
    EXPECT_NEAR(ekf.state().head<4>().norm(), 1.0, 1e-15);
    const Matrix10d& P = ekf.covariance();
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    if (k % 100 == 0) {
      ASSERT_GT(Eigen::SelfAdjointEigenSolver<Matrix10d>(P).eigenvalues().minCoeff(), 0.0) << k;
    }
  }
}

TEST(QuaternionEkf, UpdateEqualsTheLiteralEkfEquations) {
  // The block-structured update against Eq. 15–19 written out with F of Eq. 24 and C of Eq. 27.
  const QuaternionEkfParams params;
  QuaternionEkf ekf(params, 0.002);
  const auto trajectory = trajectory::SinusoidTrajectory::standard(4.0);
  sim::PoseNoise noise(0.0, 1e-5, 13);
  ekf.initialize(trajectory.at(0.0).q_base);
  Vector10d x = ekf.state();
  Matrix10d P = ekf.covariance();
  Eigen::Matrix<double, 4, 10> C = Eigen::Matrix<double, 4, 10>::Zero();
  C.leftCols<4>().setIdentity();
  const Eigen::Matrix4d R = params.measurement_noise.asDiagonal();
  sim::RandomStream rng(24);
  double t = 0.0, worst_x = 0.0, worst_P = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double dt = rng.uniform(0.001, 0.004);
    t += dt;
    const Eigen::Quaterniond q = noise.orientation(trajectory.at(t).q_base);
    ekf.update(q, dt);
    const Matrix10d F = QuaternionEkf::transition_jacobian(x, dt);
    const Vector10d x_pred = QuaternionEkf::predict_state(x, dt);
    const Matrix10d P_pred =
        F * P * F.transpose() + Matrix10d((dt / 0.002 * params.process_noise).asDiagonal());
    const Eigen::Matrix<double, 10, 4> K =
        P_pred * C.transpose() * (C * P_pred * C.transpose() + R).inverse();
    const Eigen::Vector4d y = math::wxyz(math::same_hemisphere(q, math::from_wxyz(x_pred.head<4>())));
    x = x_pred + K * (y - C * x_pred);
    x.head<4>().normalize();
    const Matrix10d I_KC = Matrix10d::Identity() - K * C;
    P = I_KC * P_pred * I_KC.transpose() + K * R * K.transpose();
    worst_x = std::max(worst_x, (x - ekf.state()).cwiseAbs().maxCoeff());
    // Each difference relative to √(P_ii·P_jj), the scale of its entry.
    const Vector10d sd = P.diagonal().cwiseSqrt();
    worst_P = std::max(worst_P, ((P - ekf.covariance()).cwiseAbs().array() /
                                 (sd * sd.transpose()).array()).maxCoeff());
  }
  // Measured: x within 3.1e-11, P within 7.8e-13 of its entries' scale.
  EXPECT_LT(worst_x, 1e-10);
  EXPECT_LT(worst_P, 2.5e-12);
  std::printf("literal EKF: worst |dx| %.2e, worst relative |dP| %.2e\n", worst_x, worst_P);
}

TEST(QuaternionEkfParams, RejectsInvalidValues) {
  QuaternionEkfParams p;
  p.process_noise(7) = -1e-3;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.measurement_noise(0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.initial_domega_std = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
