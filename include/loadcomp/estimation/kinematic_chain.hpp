#pragma once
/// @file The kinematic model of every differentiator filter, per axis: a chain of N integrators
/// x = [x⁽⁰⁾, x⁽¹⁾, …, x⁽ᴺ⁻¹⁾] (position or rotation error and its derivatives), driven by
/// white noise, and its exact discretisation for any Δt.
///
/// Continuous model, per axis:
///   ẋ⁽ᵏ⁾ = x⁽ᵏ⁺¹⁾ + w_k (k < N−1),   ẋ⁽ᴺ⁻¹⁾ = w_{N−1},   E[w_k(t)·w_k(s)] = psd_k·δ(t − s).
/// N = 3 is the constant-acceleration model, N = 4 the constant-jerk model. psd_{N−1} drives the
/// highest derivative: white jerk (N = 3, m²/s⁵ or rad²/s⁵) or white snap (N = 4, m²/s⁷ or
/// rad²/s⁷); a lower level adds white noise on a lower derivative (psd_2: white jerk on ȧ).
///
/// Discretisation over Δt (e^{AΔt} and Van Loan's integral ∫₀^Δt e^{As}·b_k·b_kᵀ·e^{Aᵀs} ds in
/// closed form, b_k the unit vector of level k):
///   F_ij = Δt^{j−i}/(j−i)!  (j ≥ i, else 0),
///   Q_ij = Σ_{k ≥ i, j} psd_k·Δt^{2k+1−i−j} / ((2k+1−i−j)·(k−i)!·(k−j)!)  + δ_ij·Δt·densityᵢ.
/// The first term is exact for any Δt. `density` is the paper's form (Sec. V's diagonal Q_l,
/// Q_a): white noise on each state discretised to first order as Δt·diag(density), which equals
/// the paper's per-step Q at the step where Q = Δt·density. Both are per second, so the sample
/// rate does not change the tuning.
/// Every function is real-time safe.

#include <Eigen/Core>

namespace loadcomp::estimation {

/// Two steps whose lengths differ by at most this fraction share F and Q: timestamps k·Δt
/// differ by rounding (1e-13 s at 1000 s), which changes Q by less than 1e-8 of itself.
inline constexpr double kSameStep = 1e-9;

template <int N>
using ChainVector = Eigen::Matrix<double, N, 1>;
template <int N>
using ChainMatrix = Eigen::Matrix<double, N, N>;

/// The continuous noise of one axis' chain (see the file comment).
template <int N>
struct ChainNoise {
  ChainVector<N> psd = ChainVector<N>::Zero();      ///< psd_k of the white noise on ẋ⁽ᵏ⁾, exact
  ChainVector<N> density = ChainVector<N>::Zero();  ///< per state, per second (paper form)
};

namespace detail {
constexpr double factorial(int n) noexcept { return n <= 1 ? 1.0 : n * factorial(n - 1); }
/// [1, 10, 100, …]: the default prior σ of the derivatives in the state (per s, s², s³).
template <int M>
Eigen::Matrix<double, M, 1> decades() noexcept {
  Eigen::Matrix<double, M, 1> v;
  for (int i = 0; i < M; ++i) v(i) = i == 0 ? 1.0 : 10.0 * v(i - 1);
  return v;
}
}  // namespace detail

/// F(Δt) = e^{AΔt} of the chain.
template <int N>
ChainMatrix<N> chain_transition(double dt) noexcept {
  ChainMatrix<N> F = ChainMatrix<N>::Zero();
  for (int i = 0; i < N; ++i) {
    double power = 1.0;  // Δt^{j−i}
    for (int j = i; j < N; ++j) {
      F(i, j) = power / detail::factorial(j - i);
      power *= dt;
    }
  }
  return F;
}

/// Q(Δt) of the chain: exact for the white noises psd, first order for the paper's density.
template <int N>
ChainMatrix<N> chain_process_noise(const ChainNoise<N>& noise, double dt) noexcept {
  ChainMatrix<N> Q = ChainMatrix<N>::Zero();
  for (int k = 0; k < N; ++k) {
    if (noise.psd(k) == 0.0) continue;
    for (int i = 0; i <= k; ++i) {
      for (int j = 0; j <= k; ++j) {
        const int e = 2 * k + 1 - i - j;
        double power = 1.0;
        for (int m = 0; m < e; ++m) power *= dt;
        Q(i, j) += noise.psd(k) * power /
                   (e * detail::factorial(k - i) * detail::factorial(k - j));
      }
    }
  }
  Q.diagonal() += dt * noise.density;
  return Q;
}

}  // namespace loadcomp::estimation
