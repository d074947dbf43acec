#include "loadcomp/estimation/linear_kalman_filter.hpp"

#include <cstdio>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <gtest/gtest.h>

#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::estimation {
namespace {

// The 3N-state filter written literally (Eq. 15–22, Eq. 19 in Joseph form), state order
// [p v a (j)] with 3 base axes each: the reference for the per-axis form.
template <int N>
struct FullFilter {
  using Vector = Eigen::Matrix<double, 3 * N, 1>;
  using Matrix = Eigen::Matrix<double, 3 * N, 3 * N>;
  Vector x = Vector::Zero();
  Matrix P = Matrix::Zero();
  LinearKalmanFilterParams<N> params;

  void initialize(const Eigen::Vector3d& p) {
    x.setZero();
    x.template head<3>() = p;
    P.setZero();
    P.diagonal().template head<3>() = params.measurement_noise;
    for (int k = 1; k < N; ++k)
      P.diagonal().template segment<3>(3 * k).setConstant(params.initial_rate_std(k - 1) *
                                                          params.initial_rate_std(k - 1));
  }
  void update(const Eigen::Vector3d& y, double dt) {
    Matrix F = Matrix::Zero(), Q = Matrix::Zero();
    const ChainMatrix<N> Fa = chain_transition<N>(dt);
    for (int axis = 0; axis < 3; ++axis) {
      const ChainMatrix<N> Qa = chain_process_noise<N>(params.noise[axis], dt);
      for (int r = 0; r < N; ++r)
        for (int c = 0; c < N; ++c) {
          F(3 * r + axis, 3 * c + axis) = Fa(r, c);
          Q(3 * r + axis, 3 * c + axis) = Qa(r, c);
        }
    }
    Eigen::Matrix<double, 3, 3 * N> C = Eigen::Matrix<double, 3, 3 * N>::Zero();
    C.template leftCols<3>().setIdentity();
    const Eigen::Matrix3d R = params.measurement_noise.asDiagonal();
    const Vector x_pred = F * x;
    const Matrix P_pred = F * P * F.transpose() + Q;
    const Eigen::Matrix<double, 3 * N, 3> K =
        P_pred * C.transpose() * (C * P_pred * C.transpose() + R).inverse();
    x = x_pred + K * (y - C * x_pred);
    const Matrix I_KC = Matrix::Identity() - K * C;
    P = I_KC * P_pred * I_KC.transpose() + K * R * K.transpose();
  }
};

template <int N>
LinearKalmanFilterParams<N> mixed_params() {
  // Different noise per axis and level, the paper's density on one: the decoupling must not rely
  // on identical axes.
  LinearKalmanFilterParams<N> params;
  params.noise[0].psd(N - 1) = 200.0;
  params.noise[1].psd(N - 1) = 50.0;
  params.noise[1].psd(N - 2) = 0.3;
  params.noise[2].density(1) = 5e-4;
  params.noise[2].density(2) = 5.0;
  params.measurement_noise << 1e-10, 4e-10, 2.5e-11;
  return params;
}

template <int N>
void expect_per_axis_form_equals_full_form() {
  const LinearKalmanFilterParams<N> params = mixed_params<N>();
  LinearKalmanFilter<N> filter(params);
  FullFilter<N> full{.params = params};
  const auto trajectory = trajectory::SinusoidTrajectory::standard();
  sim::RandomStream rng(11);
  double t = 0.0;
  const Eigen::Vector3d p0 = trajectory.at(0.0).p_base;
  filter.initialize(p0);
  full.initialize(p0);
  double max_x = 0.0, max_P = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double dt = rng.uniform(0.5e-3, 6e-3);
    t += dt;
    const Eigen::Vector3d y =
        trajectory.at(t).p_base + 1e-5 * rng.normal_vector<3>();
    filter.update(y, dt);
    full.update(y, dt);
    typename FullFilter<N>::Vector x;
    for (int d = 0; d < N; ++d) x.template segment<3>(3 * d) = filter.derivative(d);
    const typename FullFilter<N>::Vector scale = full.P.diagonal().cwiseSqrt();
    max_x = std::max(max_x, ((x - full.x).cwiseAbs().array() / scale.array()).maxCoeff());
    max_P = std::max(max_P, ((filter.covariance() - full.P).cwiseAbs().array() /
                             (scale * scale.transpose()).array()).maxCoeff());
  }
  // Each difference relative to its σ (x) or √(P_ii·P_jj) (P).
  EXPECT_LT(max_x, 1e-7) << "N " << N;
  EXPECT_LT(max_P, 1e-9) << "N " << N;
}

TEST(LinearKalmanFilter, PerAxisFormEqualsTheFullForm) {
  expect_per_axis_form_equals_full_form<3>();
  expect_per_axis_form_equals_full_form<4>();
}

TEST(LinearKalmanFilter, ConstantAccelerationModelTracksAParabolaExactly) {
  LinearKalmanFilterParams<3> params;
  for (auto& axis : params.noise) axis.psd(2) = 2.0;
  LinearKalmanFilter<3> filter(params);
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

TEST(LinearKalmanFilter, ConstantJerkModelTracksACubicExactly) {
  // The constant-acceleration model lags a cubic: its â trails a by τ·j. The jerk model has
  // no steady-state error on it.
  LinearKalmanFilterParams<3> ca;
  LinearKalmanFilterParams<4> cj;
  for (auto& axis : ca.noise) axis.psd(2) = 2.0;
  for (auto& axis : cj.noise) axis.psd(3) = 200.0;
  LinearKalmanFilter<3> f3(ca);
  LinearKalmanFilter<4> f4(cj);
  const Eigen::Vector3d p0(0.3, -0.2, 0.5), v0(0.1, 0.2, -0.3), a0(1.5, -2.0, 0.7), j0(3.0, 1.0, -2.0);
  const auto p = [&](double t) { return Eigen::Vector3d(p0 + v0 * t + a0 * t * t / 2 + j0 * t * t * t / 6); };
  f3.initialize(p(0));
  f4.initialize(p(0));
  const double dt = 0.002;
  for (int k = 1; k <= 2500; ++k) {
    f3.update(p(k * dt), dt);
    f4.update(p(k * dt), dt);
  }
  const double T = 2500 * dt;
  const Eigen::Vector3d a_true = a0 + j0 * T;
  EXPECT_LT((f4.acceleration() - a_true).norm(), 1e-5);
  EXPECT_LT((f4.derivative(LinearKalmanFilter<4>::kJerk) - j0).norm(), 1e-4);
  EXPECT_GT((f3.acceleration() - a_true).norm(), 0.01);
}

TEST(LinearKalmanFilter, CovarianceStaysSymmetricPositiveDefinite) {
  LinearKalmanFilter<4> filter(mixed_params<4>());
  filter.initialize(Eigen::Vector3d::Zero());
  for (int k = 1; k <= 20000; ++k) {
    filter.update(Eigen::Vector3d::Constant(1e-5 * std::sin(k)), k % 7 == 0 ? 0.1 : 0.001);
    if (k % 1000 != 0) continue;
    const auto P = filter.covariance();
    EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>;
    EXPECT_GT(Solver(P).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(LinearKalmanFilterParams, RejectsInvalidValuesNamingTheField) {
  LinearKalmanFilterParams<4> p;
  p.noise[1].psd(3) = -1.0;
  EXPECT_THROW(
      {
        try {
          p.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("linear.noise[1].psd"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  p = {};
  p.noise[0].density(2) = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.measurement_noise(1) = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.initial_rate_std(2) = 0.0;
  EXPECT_THROW(LinearKalmanFilter<4>{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
