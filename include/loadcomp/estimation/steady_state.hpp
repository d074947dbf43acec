#pragma once
/// @file The steady state of one axis' Kalman filter on a kinematic chain (kinematic_chain.hpp)
/// at a fixed step: its gain, its covariance, the share of that covariance that measurement
/// noise alone causes, and its frequency response. Offline analysis (configuration time, tests,
/// documentation): iterative, not real-time.

#include <complex>

#include <Eigen/Core>

#include "loadcomp/estimation/kinematic_chain.hpp"

namespace loadcomp::estimation {

/// One axis' filter after the transient: x̂ₖ = A·x̂ₖ₋₁ + K·yₖ with A = (1 − K·C)·F(Δt).
///
/// covariance P∞ solves the Riccati recursion P⁻ = F·P·Fᵀ + Q, K = P⁻Cᵀ/(C P⁻ Cᵀ + r),
/// P = (1 − KC)P⁻. Its error eₖ = x̂ₖ − xₖ = A·eₖ₋₁ + K·nₖ − (1 − KC)·wₖ splits into a part from
/// the measurement noise n and one from the process noise w; noise_covariance is the first,
///   P_n = A·P_n·Aᵀ + r·K·Kᵀ:
/// the whole error of the estimate when the model's white process noise is absent (at rest, or
/// along any polynomial motion the model holds exactly). P∞ − P_n is the error the filter
/// expects from its own fictitious process noise.
template <int N>
struct ChainSteadyState {
  double dt = 0.0;                                          ///< s, the step
  ChainVector<N> gain = ChainVector<N>::Zero();             ///< K∞
  ChainMatrix<N> covariance = ChainMatrix<N>::Zero();       ///< P∞, after the correction
  ChainMatrix<N> noise_covariance = ChainMatrix<N>::Zero(); ///< P_n
  ChainMatrix<N> transition = ChainMatrix<N>::Zero();       ///< A = (1 − KC)·F(Δt)

  /// The estimate of derivative d (0 … N−1) for a measured position e^{jωt}, ω = 2πf:
  ///   H_d(f) = [(1 − A·e^{−jωΔt})⁻¹·K]_d.
  /// H_d(f)/(jω)^d is the estimate relative to the true d-th derivative (gain, phase).
  std::complex<double> response(int d, double frequency) const;
  /// H_d(f)/(jω)^d: 1 for a perfect differentiator.
  std::complex<double> relative_response(int d, double frequency) const;
  /// τ = max over f_max/100 ≤ f ≤ f_max of |H_d(f) − (jω)^d| / ω^m (s^{m−d}): for a sinusoidal motion
  /// at any frequency up to f_max, the amplitude of the error of derivative d is at most τ times
  /// the amplitude of derivative m > d. With m = d + 1 and the constant-acceleration model, τ
  /// tends to the estimate's delay as f → 0; the constant-jerk model has no first-order delay
  /// (its error follows the derivative N = 4), so its τ grows with f, the slower the higher m.
  double lag_coefficient(int d, int m, double f_max) const;
};

/// Iterates the Riccati and the noise-share recursions to convergence (relative change below
/// 1e-13, at most 200 000 steps). r > 0 is the measurement variance, dt > 0 the step.
template <int N>
ChainSteadyState<N> chain_steady_state(const ChainNoise<N>& noise, double r, double dt);

extern template struct ChainSteadyState<3>;
extern template struct ChainSteadyState<4>;
extern template ChainSteadyState<3> chain_steady_state<3>(const ChainNoise<3>&, double, double);
extern template ChainSteadyState<4> chain_steady_state<4>(const ChainNoise<4>&, double, double);

}  // namespace loadcomp::estimation
