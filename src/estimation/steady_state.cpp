#include "loadcomp/estimation/steady_state.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace loadcomp::estimation {

namespace {

template <int N>
double relative_change(const ChainMatrix<N>& next, const ChainMatrix<N>& previous) {
  return (next - previous).cwiseAbs().maxCoeff() / std::max(next.cwiseAbs().maxCoeff(), 1e-300);
}

constexpr int kMaxSteps = 200000;
constexpr double kTolerance = 1e-13;

}  // namespace

template <int N>
ChainSteadyState<N> chain_steady_state(const ChainNoise<N>& noise, double r, double dt) {
  ChainSteadyState<N> s;
  s.dt = dt;
  const ChainMatrix<N> F = chain_transition<N>(dt);
  const ChainMatrix<N> Q = chain_process_noise<N>(noise, dt);
  ChainMatrix<N> P = ChainMatrix<N>::Identity();
  P(0, 0) = r;
  ChainVector<N> K = ChainVector<N>::Zero();
  ChainMatrix<N> I_KC = ChainMatrix<N>::Identity();
  for (int k = 0; k < kMaxSteps; ++k) {
    const ChainMatrix<N> P_pred = F * P * F.transpose() + Q;
    K = P_pred.col(0) / (P_pred(0, 0) + r);
    I_KC = ChainMatrix<N>::Identity();
    I_KC.col(0) -= K;
    ChainMatrix<N> next = I_KC * P_pred * I_KC.transpose() + r * K * K.transpose();
    next = 0.5 * (next + next.transpose()).eval();
    const double change = relative_change<N>(next, P);
    P = next;
    if (change < kTolerance) break;
  }
  s.gain = K;
  s.covariance = P;
  s.transition = I_KC * F;
  ChainMatrix<N> Pn = r * K * K.transpose();
  for (int k = 0; k < kMaxSteps; ++k) {
    ChainMatrix<N> next = s.transition * Pn * s.transition.transpose() + r * K * K.transpose();
    next = 0.5 * (next + next.transpose()).eval();
    const double change = relative_change<N>(next, Pn);
    Pn = next;
    if (change < kTolerance) break;
  }
  s.noise_covariance = Pn;
  return s;
}

template <int N>
std::complex<double> ChainSteadyState<N>::response(int d, double frequency) const {
  using Complex = std::complex<double>;
  const double w = 2.0 * M_PI * frequency;
  const Complex z_inv = std::exp(Complex(0.0, -w * dt));
  const Eigen::Matrix<Complex, N, N> M =
      Eigen::Matrix<Complex, N, N>::Identity() - transition.template cast<Complex>() * z_inv;
  const Eigen::Matrix<Complex, N, 1> H = M.partialPivLu().solve(gain.template cast<Complex>());
  return H(d);
}

template <int N>
std::complex<double> ChainSteadyState<N>::relative_response(int d, double frequency) const {
  const std::complex<double> jw(0.0, 2.0 * M_PI * frequency);
  return response(d, frequency) / std::pow(jw, d);
}

template <int N>
double ChainSteadyState<N>::lag_coefficient(int d, int m, double f_max) const {
  // A log-spaced grid over two decades below f_max (lower, H_d − (jω)^d falls below the
  // rounding of H_d).
  constexpr int kPoints = 200;
  double tau = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const double f = f_max * std::pow(10.0, -2.0 * i / (kPoints - 1));
    const double w = 2.0 * M_PI * f;
    const std::complex<double> truth = std::pow(std::complex<double>(0.0, w), d);
    tau = std::max(tau, std::abs(response(d, f) - truth) / std::pow(w, m));
  }
  return tau;
}

template struct ChainSteadyState<3>;
template struct ChainSteadyState<4>;
template ChainSteadyState<3> chain_steady_state<3>(const ChainNoise<3>&, double, double);
template ChainSteadyState<4> chain_steady_state<4>(const ChainNoise<4>&, double, double);

}  // namespace loadcomp::estimation
