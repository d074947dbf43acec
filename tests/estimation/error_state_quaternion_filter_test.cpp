#include "loadcomp/estimation/error_state_quaternion_filter.hpp"

#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/so3.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::estimation {
namespace {

template <int N>
using Filter = ErrorStateQuaternionFilter<N>;

template <int N>
typename Filter<N>::State random_state(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  typename Filter<N>::State x;
  x.q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  for (int k = 1; k < N; ++k)
    x.rates.template segment<3>(3 * (k - 1)) =
        3.0 * std::pow(10.0, k - 1) * Eigen::Vector3d(n(rng), n(rng), n(rng));  // 3 rad/s, 30 rad/s², …
  return x;
}

template <int N>
ErrorStateQuaternionFilterParams<N> params(Propagation propagation, double psd) {
  ErrorStateQuaternionFilterParams<N> p;
  p.propagation = propagation;
  for (auto& axis : p.noise) axis.psd(N - 1) = psd;
  return p;
}

template <int N>
void expect_transition_jacobian_matches_finite_differences() {
  // F = ∂(f(x ⊞ δ) ⊟ f(x))/∂δ by central differences.
  using F = Filter<N>;
  std::mt19937_64 rng(21 + N);
  const double h = 1e-6;
  for (double dt : {0.001, 0.002, 0.004, 0.01, 0.033, 0.1}) {
    for (int trial = 0; trial < 30; ++trial) {
      const typename F::State x = random_state<N>(rng);
      const typename F::State fx = F::predict_state(x, dt);
      typename F::Covariance fd;
      for (int j = 0; j < F::kErrorSize; ++j) {
        const typename F::ErrorVector d = h * F::ErrorVector::Unit(j);
        fd.col(j) = (F::local(fx, F::predict_state(F::retract(x, d), dt)) -
                     F::local(fx, F::predict_state(F::retract(x, -d), dt))) / (2.0 * h);
      }
      const typename F::Covariance J = F::transition_jacobian(x, dt);
      EXPECT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, J.cwiseAbs().maxCoeff()))
          << "N " << N << " dt " << dt;
    }
  }
}

TEST(ErrorStateQuaternionFilter, TransitionJacobianMatchesFiniteDifferences) {
  expect_transition_jacobian_matches_finite_differences<3>();
  expect_transition_jacobian_matches_finite_differences<4>();
}

TEST(ErrorStateQuaternionFilter, ResetJacobianMatchesFiniteDifferences) {
  // After a correction δθ̂, the error δθ' of the new nominal solves Exp(δθ) = Exp(δθ̂)·Exp(δθ').
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n;
  const double h = 1e-6;
  for (double scale : {1e-6, 1e-3, 0.1, 0.8}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3d dhat = scale * Eigen::Vector3d(n(rng), n(rng), n(rng));
      const auto g = [&](const Eigen::Vector3d& e) {
        return so3::log(so3::exp(dhat).conjugate() * so3::exp(e));
      };
      Eigen::Matrix3d fd;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(j);
        fd.col(j) = (g(dhat + d) - g(dhat - d)) / (2.0 * h);
      }
      EXPECT_LT((Filter<4>::reset_jacobian(dhat) - fd).cwiseAbs().maxCoeff(), 1e-8) << scale;
      EXPECT_LT(g(dhat).norm(), 1e-15);  // the corrected nominal carries no error
    }
  }
}

TEST(ErrorStateQuaternionFilter, ResetMovesTheCovarianceToTheNewTangentSpace) {
  // Samples of the true error δθ ~ N(δθ̂, Σ) re-expressed at the corrected nominal: their
  // covariance is G·Σ·Gᵀ (G = J_r(δθ̂)), not Σ. Checked with a large correction (0.5 rad).
  std::mt19937_64 rng(32);
  std::normal_distribution<double> n;
  const Eigen::Vector3d dhat(0.3, -0.25, 0.3);
  Eigen::Matrix3d L;
  L << 0.02, 0, 0, 0.005, 0.015, 0, -0.004, 0.003, 0.01;
  const Eigen::Matrix3d Sigma = L * L.transpose();
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  constexpr int kSamples = 200000;
  std::vector<Eigen::Vector3d> e(kSamples);
  for (auto& x : e) {
    x = so3::log(so3::exp(dhat).conjugate() *
                 so3::exp(dhat + L * Eigen::Vector3d(n(rng), n(rng), n(rng))));
    mean += x / kSamples;
  }
  for (const auto& x : e) sample += (x - mean) * (x - mean).transpose() / (kSamples - 1);
  const Eigen::Matrix3d G = Filter<3>::reset_jacobian(dhat);
  const double reset_error = (G * Sigma * G.transpose() - sample).norm();
  const double unreset_error = (Sigma - sample).norm();
  std::printf("reset: |G Σ Gᵀ − sample| %.2e, |Σ − sample| %.2e (|Σ| %.2e)\n", reset_error,
              unreset_error, Sigma.norm());
  EXPECT_LT(reset_error, 0.02 * Sigma.norm());
  EXPECT_GT(unreset_error, 5.0 * reset_error);
}

TEST(ErrorStateQuaternionFilter, RetractAndLocalAreInverse) {
  using F = Filter<4>;
  std::mt19937_64 rng(33);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 100; ++trial) {
    const F::State x = random_state<4>(rng);
    F::ErrorVector d;
    for (int i = 0; i < F::kErrorSize; ++i) d(i) = 0.5 * n(rng);
    EXPECT_LT((F::local(x, F::retract(x, d)) - d).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// A filter part-way through the standard sinusoid with pose noise.
template <int N>
Filter<N> running_filter(Propagation propagation, int steps) {
  Filter<N> f(params<N>(propagation, N == 4 ? 1000.0 : 10.0));
  const auto trajectory = trajectory::SinusoidTrajectory::standard();
  sim::PoseNoise noise(0.0, 1e-5, 41);
  f.initialize(trajectory.at(0.0).q_base);
  for (int k = 1; k <= steps; ++k) f.update(noise.orientation(trajectory.at(k * 0.002).q_base), 0.002);
  return f;
}

template <int N>
void expect_update_equals_literal_equations() {
  // predict() against F·P·Fᵀ + Q with the dense F, correct() against the ESKF written out
  // (Joseph form, then the reset), on every step of a run.
  using F = Filter<N>;
  Filter<N> f = running_filter<N>(Propagation::kExtended, 200);
  const auto trajectory = trajectory::SinusoidTrajectory::standard();
  sim::PoseNoise noise(0.0, 1e-5, 42);
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> jitter(0.001, 0.02);
  const Eigen::Vector3d R = f.params().rotation_noise;
  double t = 0.4, worst_x = 0.0, worst_P = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double dt = jitter(rng);
    t += dt;
    const typename F::State x0 = f.state();
    const typename F::Covariance P0 = f.covariance();
    const typename F::Covariance Fj = F::transition_jacobian(x0, dt);
    const typename F::State x_pred = F::predict_state(x0, dt);
    const typename F::Covariance P_pred = Fj * P0 * Fj.transpose() + f.process_noise(dt);
    f.predict(dt);
    const typename F::Covariance scale_pred = P_pred.diagonal().cwiseSqrt() *
                                              P_pred.diagonal().cwiseSqrt().transpose();
    worst_P = std::max(worst_P, ((f.covariance() - P_pred).cwiseAbs().array() / scale_pred.array()).maxCoeff());

    const Eigen::Quaterniond y = noise.orientation(trajectory.at(t).q_base);
    Eigen::Matrix<double, 3, F::kErrorSize> H = Eigen::Matrix<double, 3, F::kErrorSize>::Zero();
    H.template leftCols<3>().setIdentity();
    const Eigen::Vector3d z = so3::log(x_pred.q.conjugate() * y);
    const Eigen::Matrix<double, F::kErrorSize, 3> K =
        P_pred * H.transpose() * (H * P_pred * H.transpose() + Eigen::Matrix3d(R.asDiagonal())).inverse();
    const typename F::ErrorVector delta = K * z;
    const typename F::Covariance I_KH = F::Covariance::Identity() - K * H;
    typename F::Covariance P = I_KH * P_pred * I_KH.transpose() + K * R.asDiagonal() * K.transpose();
    typename F::Covariance G = F::Covariance::Identity();
    G.template topLeftCorner<3, 3>() = F::reset_jacobian(delta.template head<3>());
    P = G * P * G.transpose();
    typename F::State x = F::retract(x_pred, delta);
    x.q.normalize();
    // Start every step from the filter's own state, so that differences do not accumulate.
    Filter<N> g = f;
    g.correct(y);
    worst_x = std::max(worst_x, F::local(x, g.state()).cwiseAbs().maxCoeff());
    const typename F::Covariance scale = P.diagonal().cwiseSqrt() * P.diagonal().cwiseSqrt().transpose();
    worst_P = std::max(worst_P, ((g.covariance() - P).cwiseAbs().array() / scale.array()).maxCoeff());
    f = g;
  }
  std::printf("N %d literal ESKF: worst |dx| %.2e, worst relative |dP| %.2e\n", N, worst_x, worst_P);
  EXPECT_LT(worst_x, 1e-9);
  EXPECT_LT(worst_P, 1e-8);
}

TEST(ErrorStateQuaternionFilter, UpdateEqualsTheLiteralEquations) {
  expect_update_equals_literal_equations<3>();
  expect_update_equals_literal_equations<4>();
}

template <int N>
void expect_fixed_axis_rotation_equals_linear_filter(Propagation propagation) {
  // About a fixed axis the orientation filter is the linear filter on the angle: same chain,
  // same noise, H = 1. An independent implementation cross-checks the other.
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  ErrorStateQuaternionFilterParams<N> ap = params<N>(propagation, N == 4 ? 1000.0 : 10.0);
  LinearKalmanFilterParams<N> lp;
  for (int i = 0; i < 3; ++i) lp.noise[i] = ap.noise[i];
  lp.measurement_noise = ap.rotation_noise;
  lp.initial_rate_std = ap.initial_rate_std;
  Filter<N> angular(ap);
  LinearKalmanFilter<N> linear(lp);
  const auto angle = [](double t) { return 0.4 * std::sin(2.0 * M_PI * 0.7 * t) + 0.1 * std::sin(2.0 * M_PI * 2.1 * t); };
  std::mt19937_64 rng(44);
  std::normal_distribution<double> n(0.0, 1e-5);
  angular.initialize(so3::exp(axis * angle(0.0)));
  linear.initialize(axis * angle(0.0));
  double worst = 0.0;
  for (int k = 1; k <= 2500; ++k) {
    const double th = angle(k * 0.002) + n(rng);
    angular.update(so3::exp(axis * th), 0.002);
    linear.update(axis * th, 0.002);
    for (int d = 1; d < N; ++d)
      worst = std::max(worst, (angular.derivative(d) - linear.derivative(d)).norm() /
                                  std::sqrt(linear.variance(d).maxCoeff()));
  }
  EXPECT_LT(worst, propagation == Propagation::kExtended ? 1e-6 : 1e-4) << "N " << N;
}

TEST(ErrorStateQuaternionFilter, AboutAFixedAxisItIsTheLinearFilterOnTheAngle) {
  expect_fixed_axis_rotation_equals_linear_filter<3>(Propagation::kExtended);
  expect_fixed_axis_rotation_equals_linear_filter<4>(Propagation::kExtended);
  expect_fixed_axis_rotation_equals_linear_filter<3>(Propagation::kUnscented);
  expect_fixed_axis_rotation_equals_linear_filter<4>(Propagation::kUnscented);
}

TEST(ErrorStateQuaternionFilter, ConstantJerkModelTracksConstantAngularJerkExactly) {
  // A rotation about a fixed axis with θ(t) a cubic: the jerk model has no steady-state error.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.4, -0.8).normalized();
  const auto angle = [](double t) { return 0.2 * t + 0.5 * t * t + 0.3 * t * t * t; };
  Filter<4> f(params<4>(Propagation::kExtended, 1000.0));
  f.initialize(so3::exp(axis * angle(0.0)));
  for (int k = 1; k <= 2000; ++k) f.update(so3::exp(axis * angle(k * 0.002)), 0.002);
  const double T = 4.0;
  EXPECT_LT((f.omega() - axis * (0.2 + 1.0 * T + 0.9 * T * T)).norm(), 1e-6);
  EXPECT_LT((f.domega() - axis * (1.0 + 1.8 * T)).norm(), 1e-4);
  EXPECT_LT((f.derivative(3) - axis * 1.8).norm(), 1e-3);
}

template <int N>
void expect_sign_flips_change_nothing(Propagation propagation) {
  Filter<N> plain(params<N>(propagation, 1000.0)), flipped(params<N>(propagation, 1000.0));
  const auto trajectory = trajectory::SinusoidTrajectory::standard(4.0);
  sim::PoseNoise noise(0.0, 1e-5, 5);
  plain.initialize(trajectory.at(0.0).q_base);
  flipped.initialize(Eigen::Quaterniond(-trajectory.at(0.0).q_base.coeffs()));
  for (int k = 1; k * 0.002 <= trajectory.duration(); ++k) {
    const Eigen::Quaterniond q = noise.orientation(trajectory.at(k * 0.002).q_base);
    plain.update(q, 0.002);
    flipped.update(k % 3 == 0 ? Eigen::Quaterniond(-q.coeffs()) : q, 0.002);
    ASSERT_EQ(plain.state().rates, flipped.state().rates) << k;
    ASSERT_EQ(plain.covariance(), flipped.covariance()) << k;
  }
}

TEST(ErrorStateQuaternionFilter, SignFlippedMeasurementsChangeNothing) {
  expect_sign_flips_change_nothing<3>(Propagation::kExtended);
  expect_sign_flips_change_nothing<4>(Propagation::kExtended);
  expect_sign_flips_change_nothing<4>(Propagation::kUnscented);
}

template <int N>
void expect_long_run_keeps_invariants(Propagation propagation) {
  Filter<N> f(params<N>(propagation, N == 4 ? 1000.0 : 10.0));
  const auto trajectory = trajectory::SinusoidTrajectory::standard(60.0);
  sim::PoseNoise noise(0.0, 1e-5, 9);
  f.initialize(trajectory.at(0.0).q_base);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> jitter(0.0005, 0.02);
  double t = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double dt = jitter(rng);
    t += dt;
    f.update(noise.orientation(trajectory.at(t).q_base), dt);
    ASSERT_NEAR(f.state().q.norm(), 1.0, 1e-15);
    const auto& P = f.covariance();
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    if (k % 100 == 0) {
      using Solver = Eigen::SelfAdjointEigenSolver<typename Filter<N>::Covariance>;
      ASSERT_GT(Solver(P).eigenvalues().minCoeff(), 0.0) << k;
    }
  }
  EXPECT_EQ(f.unscented_fallbacks(), 0);
}

TEST(ErrorStateQuaternionFilter, StateStaysUnitAndCovarianceSymmetricPositiveDefinite) {
  expect_long_run_keeps_invariants<3>(Propagation::kExtended);
  expect_long_run_keeps_invariants<4>(Propagation::kExtended);
  expect_long_run_keeps_invariants<3>(Propagation::kUnscented);
  expect_long_run_keeps_invariants<4>(Propagation::kUnscented);
}

TEST(ErrorStateQuaternionFilter, UnscentedAndExtendedAgreeWhenTheErrorIsSmall) {
  // With errors of 1e-5 rad the prediction is linear to within their square: the UKF and the
  // ESKF must give the same estimates to a small fraction of their σ.
  Filter<4> ekf = running_filter<4>(Propagation::kExtended, 3000);
  Filter<4> ukf = running_filter<4>(Propagation::kUnscented, 3000);
  for (int d = 1; d <= 3; ++d) {
    const double sigma = std::sqrt(ekf.variance(d).maxCoeff());
    EXPECT_LT((ekf.derivative(d) - ukf.derivative(d)).norm(), 1e-3 * sigma) << d;
    EXPECT_LT(((ekf.variance(d) - ukf.variance(d)).array() / ekf.variance(d).array()).abs().maxCoeff(), 1e-3) << d;
  }
}

TEST(ErrorStateQuaternionFilterParams, RejectsInvalidValuesNamingTheField) {
  auto message = [](const ErrorStateQuaternionFilterParams<4>& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ErrorStateQuaternionFilterParams<4> p;
  EXPECT_EQ(message(p), "");
  p.noise[2].psd(1) = -1.0;
  EXPECT_NE(message(p).find("angular.noise[2].psd"), std::string::npos);
  p = {};
  p.rotation_noise(0) = 0.0;
  EXPECT_NE(message(p).find("angular.rotation_noise"), std::string::npos);
  p = {};
  p.initial_rate_std(0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(p).find("angular.initial_rate_std"), std::string::npos);
  EXPECT_THROW(Filter<4>{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
