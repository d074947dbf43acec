#include "loadcomp/estimation/steady_state.hpp"

#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "loadcomp/estimation/linear_kalman_filter.hpp"

namespace loadcomp::estimation {
namespace {

ChainNoise<4> snap(double psd) {
  ChainNoise<4> n;
  n.psd(3) = psd;
  return n;
}

TEST(ChainSteadyState, IsAFixedPointOfTheRiccatiRecursion) {
  const ChainSteadyState<4> s = chain_steady_state<4>(snap(200.0), 1e-10, 0.002);
  const ChainMatrix<4> F = chain_transition<4>(0.002);
  const ChainMatrix<4> P_pred = F * s.covariance * F.transpose() + chain_process_noise<4>(snap(200.0), 0.002);
  const ChainVector<4> K = P_pred.col(0) / (P_pred(0, 0) + 1e-10);
  EXPECT_LT(((K - s.gain).array() / s.gain.array()).abs().maxCoeff(), 1e-9);
  ChainMatrix<4> I_KC = ChainMatrix<4>::Identity();
  I_KC.col(0) -= K;
  const ChainMatrix<4> P = I_KC * P_pred;
  const ChainVector<4> sd = s.covariance.diagonal().cwiseSqrt();
  EXPECT_LT(((P - s.covariance).array() / (sd * sd.transpose()).array()).abs().maxCoeff(), 1e-9);
}

TEST(ChainSteadyState, NoiseShareIsTheErrorOfTheFilterAtRest) {
  // P_n against the sample covariance of the real filter's error on a motionless point with
  // white measurement noise (2·10⁵ steps); P − P_n is positive semidefinite.
  const ChainNoise<4> noise = snap(200.0);
  const ChainSteadyState<4> s = chain_steady_state<4>(noise, 1e-10, 0.002);
  LinearKalmanFilterParams<4> p;
  for (auto& axis : p.noise) axis = noise;
  LinearKalmanFilter<4> f(p);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1e-5);
  f.initialize(Eigen::Vector3d::Zero());
  ChainVector<4> sum2 = ChainVector<4>::Zero();
  constexpr int kWarmup = 2000, kSteps = 200000;
  for (int k = 0; k < kWarmup + kSteps; ++k) {
    f.update(Eigen::Vector3d(n(rng), n(rng), n(rng)), 0.002);
    if (k < kWarmup) continue;
    for (int d = 0; d < 4; ++d) sum2(d) += f.derivative(d).squaredNorm() / 3.0;
  }
  for (int d = 0; d < 4; ++d)
    EXPECT_NEAR(std::sqrt(sum2(d) / kSteps), std::sqrt(s.noise_covariance(d, d)),
                0.02 * std::sqrt(s.noise_covariance(d, d))) << d;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<ChainMatrix<4>>(s.covariance - s.noise_covariance)
                .eigenvalues().minCoeff(), -1e-12 * s.covariance.cwiseAbs().maxCoeff());
  // The filter's own σ of a is well above the noise it makes at rest.
  EXPECT_GT(s.covariance(2, 2), 2.0 * s.noise_covariance(2, 2));
}

TEST(ChainSteadyState, ConstantAccelerationLagsConstantJerkDoesNot) {
  ChainNoise<3> ca;
  ca.psd(2) = 2.0;
  const ChainSteadyState<3> s3 = chain_steady_state<3>(ca, 1e-10, 0.002);
  const ChainSteadyState<4> s4 = chain_steady_state<4>(snap(200.0), 1e-10, 0.002);
  for (double f : {0.01, 0.05, 0.2}) {
    EXPECT_NEAR(std::abs(s3.relative_response(2, f)), 1.0, 1e-3);
    EXPECT_NEAR(std::abs(s4.relative_response(2, f)), 1.0, 1e-3);
  }
  // The delay −arg(H)/ω of the constant-acceleration â at low frequency is the lag coefficient
  // (m = d + 1); the constant-jerk â has none to first order.
  const double w = 2.0 * M_PI * 0.1;
  const double delay3 = -std::arg(s3.relative_response(2, 0.1)) / w;
  const double delay4 = -std::arg(s4.relative_response(2, 0.1)) / w;
  std::printf("delay of a at 0.1 Hz: constant acceleration %.2f ms, constant jerk %.4f ms\n",
              1e3 * delay3, 1e3 * delay4);
  EXPECT_NEAR(delay3, s3.lag_coefficient(2, 3, 0.1), 1e-3 * delay3);
  EXPECT_GT(delay3, 0.005);
  EXPECT_LT(std::abs(delay4), 1e-3 * delay3);
  // The jerk model's τ grows with the frequency bound, the acceleration model's does not.
  EXPECT_GT(s4.lag_coefficient(2, 3, 3.0), 5.0 * s4.lag_coefficient(2, 3, 0.3));
  EXPECT_NEAR(s3.lag_coefficient(2, 3, 3.0), s3.lag_coefficient(2, 3, 0.3), 0.1 * delay3);
}

TEST(ChainSteadyState, LagCoefficientBoundsTheErrorOfASinusoid) {
  const ChainSteadyState<4> s = chain_steady_state<4>(snap(200.0), 1e-10, 0.002);
  const double tau = s.lag_coefficient(2, 3, 3.0);
  for (double f : {0.2, 1.0, 2.0, 3.0}) {
    const double w = 2.0 * M_PI * f;
    // x = sin ωt: |error of a| = |H_a − (jω)²|, |jerk| = ω³.
    const double error = std::abs(s.response(2, f) - std::pow(std::complex<double>(0.0, w), 2));
    EXPECT_LE(error, tau * w * w * w * (1.0 + 1e-12)) << f;
  }
}

}  // namespace
}  // namespace loadcomp::estimation
