#include "loadcomp/estimation/linear_kalman_filter.hpp"

#include <cstdio>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::estimation {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// The paper's 9-state filter written literally (Eq. 15–22; Eq. 19 in the Joseph form the filter
// uses), the reference for the three-axis form.
struct FullFilter {
  Vector9d x = Vector9d::Zero();
  Matrix9d P = Matrix9d::Zero();
  LinearKalmanFilterParams params;
  double nominal_dt;

  void initialize(const Eigen::Vector3d& p) {
    x.setZero();
    x.head<3>() = p;
    P.setZero();
    P.diagonal() << params.measurement_noise,
        Eigen::Vector3d::Constant(params.initial_velocity_std * params.initial_velocity_std),
        Eigen::Vector3d::Constant(params.initial_acceleration_std * params.initial_acceleration_std);
  }
  void update(const Eigen::Vector3d& y, double dt) {
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Matrix9d A = Matrix9d::Zero();
    A << I, dt * I, 0.5 * dt * dt * I,
         Eigen::Matrix3d::Zero(), I, dt * I,
         Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), I;      // Eq. 21
    Eigen::Matrix<double, 3, 9> C = Eigen::Matrix<double, 3, 9>::Zero();
    C.leftCols<3>() = I;                                           // Eq. 22
    const Matrix9d Q = (dt / nominal_dt * params.process_noise).asDiagonal();
    const Eigen::Matrix3d R = params.measurement_noise.asDiagonal();
    const Vector9d x_pred = A * x;                                 // Eq. 15
    const Matrix9d P_pred = A * P * A.transpose() + Q;             // Eq. 16
    const Eigen::Matrix<double, 9, 3> K =
        P_pred * C.transpose() * (C * P_pred * C.transpose() + R).inverse();  // Eq. 17
    x = x_pred + K * (y - C * x_pred);                             // Eq. 18
    const Matrix9d I_KC = Matrix9d::Identity() - K * C;            // Eq. 19, Joseph form
    P = I_KC * P_pred * I_KC.transpose() + K * R * K.transpose();
  }
};

TEST(LinearKalmanFilter, ThreeAxisFormEqualsTheNineStateForm) {
  LinearKalmanFilterParams params;
  // Different noise per axis: the decoupling must not rely on identical axes.
  params.process_noise << 1e-9, 0, 2e-9, 1e-6, 3e-6, 5e-7, 1e-2, 4e-2, 2e-3;
  params.measurement_noise << 1e-10, 4e-10, 2.5e-11;
  LinearKalmanFilter filter(params, 0.002);
  FullFilter full{.params = params, .nominal_dt = 0.002};
  const auto trajectory = trajectory::SinusoidTrajectory::standard();
  sim::RandomStream rng(11);
  double t = 0.0;
  const Eigen::Vector3d p0 = trajectory.at(0.0).p_base;
  filter.initialize(p0);
  full.initialize(p0);
  double max_x = 0.0, max_P = 0.0, largest_P = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double dt = rng.uniform(0.5e-3, 6e-3);
    t += dt;
    const Eigen::Vector3d y =
        trajectory.at(t).p_base + 1e-5 * rng.normal_vector<3>();
    filter.update(y, dt);
    full.update(y, dt);
    Vector9d x;
    x << filter.position(), filter.velocity(), filter.acceleration();
    max_x = std::max(max_x, (x - full.x).cwiseAbs().maxCoeff());
    max_P = std::max(max_P, (filter.covariance() - full.P).cwiseAbs().maxCoeff());
    largest_P = std::max(largest_P, full.P.cwiseAbs().maxCoeff());
  }
  std::printf("largest difference: state %.3g, covariance %.3g of its largest entry %.3g\n", max_x,
              max_P, largest_P);
  // Roundoff of two orders of operations. Measured: state 6.0e-13, covariance 1.04e-12 of 100
  // (1.0e-14 relative; the absolute difference grows with the largest entry, the prior).
  EXPECT_LT(max_x, 1e-12);
  EXPECT_LT(max_P / largest_P, 1e-13);
}

TEST(LinearKalmanFilter, TracksConstantAccelerationWithoutSteadyStateError) {
  // The model is exact for a parabola: after convergence the error vanishes.
  LinearKalmanFilter filter(LinearKalmanFilterParams{}, 0.002);
  const Eigen::Vector3d p0(0.3, -0.2, 0.5), v0(0.1, 0.2, -0.3), a0(1.5, -2.0, 0.7);
  filter.initialize(p0);
  const double dt = 0.002;
  for (int k = 1; k <= 5000; ++k) {
    const double t = k * dt;
    filter.update(p0 + v0 * t + 0.5 * a0 * t * t, dt);
  }
  const double T = 5000 * dt;
  // Measured: 6.1e-12 m/s, 1.2e-10 m/s² (roundoff).
  EXPECT_LT((filter.velocity() - (v0 + a0 * T)).norm(), 1e-9);
  EXPECT_LT((filter.acceleration() - a0).norm(), 1e-8);
}

TEST(LinearKalmanFilter, CovarianceStaysSymmetricPositiveDefinite) {
  LinearKalmanFilter filter(LinearKalmanFilterParams{}, 0.002);
  filter.initialize(Eigen::Vector3d::Zero());
  for (int k = 1; k <= 20000; ++k) {
    filter.update(Eigen::Vector3d::Constant(1e-5 * std::sin(k)), k % 7 == 0 ? 0.1 : 0.001);
    if (k % 1000 != 0) continue;
    const auto P = filter.covariance();
    EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>>;
    EXPECT_GT(Solver(P).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(LinearKalmanFilterParams, RejectsInvalidValuesNamingTheField) {
  LinearKalmanFilterParams p;
  p.process_noise(4) = -1.0;
  EXPECT_THROW(
      {
        try {
          p.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("linear.process_noise"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  p = {};
  p.measurement_noise(1) = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.initial_velocity_std = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(LinearKalmanFilter(LinearKalmanFilterParams{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
