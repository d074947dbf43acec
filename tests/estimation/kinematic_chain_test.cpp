#include "loadcomp/estimation/kinematic_chain.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace loadcomp::estimation {
namespace {

template <int N>
ChainMatrix<N> generator() {
  ChainMatrix<N> A = ChainMatrix<N>::Zero();
  for (int i = 0; i + 1 < N; ++i) A(i, i + 1) = 1.0;
  return A;
}

// e^{As} by its series (A is nilpotent: N terms).
template <int N>
ChainMatrix<N> exp_series(double s) {
  const ChainMatrix<N> A = generator<N>();
  ChainMatrix<N> term = ChainMatrix<N>::Identity(), sum = term;
  for (int k = 1; k < N; ++k) {
    term = term * A * s / k;
    sum += term;
  }
  return sum;
}

// Van Loan's integral ∫₀^Δt e^{As}·G·e^{Aᵀs} ds, G = diag(psd), by composite Simpson.
template <int N>
ChainMatrix<N> van_loan_quadrature(const ChainVector<N>& psd, double dt) {
  constexpr int kIntervals = 2000;
  const double h = dt / kIntervals;
  ChainMatrix<N> sum = ChainMatrix<N>::Zero();
  for (int i = 0; i <= kIntervals; ++i) {
    const double w = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const ChainMatrix<N> E = exp_series<N>(i * h);
    sum += w * E * psd.asDiagonal() * E.transpose();
  }
  return sum * h / 3.0;
}

template <int N>
void expect_exact_discretisation() {
  for (double dt : {0.001, 0.002, 0.01, 0.1}) {
    EXPECT_LT((chain_transition<N>(dt) - exp_series<N>(dt)).cwiseAbs().maxCoeff(), 1e-15);
    // Each level alone and all together.
    for (int level = 0; level <= N; ++level) {
      ChainNoise<N> noise;
      if (level < N) noise.psd(level) = 1.0 + level;
      else noise.psd = ChainVector<N>::LinSpaced(N, 0.5, 3.0);
      const ChainMatrix<N> Q = chain_process_noise<N>(noise, dt);
      const ChainMatrix<N> reference = van_loan_quadrature<N>(noise.psd, dt);
      const double scale = reference.cwiseAbs().maxCoeff();
      EXPECT_LT((Q - reference).cwiseAbs().maxCoeff(), 1e-9 * scale) << "dt " << dt << " level " << level;
    }
  }
}

TEST(KinematicChain, TransitionAndProcessNoiseAreExact) {
  expect_exact_discretisation<3>();
  expect_exact_discretisation<4>();
}

template <int N>
void expect_two_half_steps_make_one_step() {
  // The same white noise over 2Δt in one step or in two: Q(2h) = F(h)Q(h)F(h)ᵀ + Q(h). This is
  // what makes the tuning independent of the sample rate.
  ChainNoise<N> noise;
  noise.psd = ChainVector<N>::LinSpaced(N, 0.1, 200.0);
  for (double h : {0.0005, 0.001, 0.01}) {
    const ChainMatrix<N> F = chain_transition<N>(h);
    const ChainMatrix<N> Qh = chain_process_noise<N>(noise, h);
    const ChainMatrix<N> Q2h = chain_process_noise<N>(noise, 2.0 * h);
    EXPECT_LT((F * Qh * F.transpose() + Qh - Q2h).cwiseAbs().maxCoeff(),
              1e-13 * Q2h.cwiseAbs().maxCoeff());
    EXPECT_LT((F * F - chain_transition<N>(2.0 * h)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(KinematicChain, TwoHalfStepsMakeOneStep) {
  expect_two_half_steps_make_one_step<3>();
  expect_two_half_steps_make_one_step<4>();
}

TEST(KinematicChain, PaperDensityIsThePapersQAt500Hz) {
  // Sec. V: Q_l = diag(0, 1e-6, 1e-2) per 2 ms step = Δt·diag(0, 5e-4, 5) per second.
  ChainNoise<3> noise;
  noise.density << 0.0, 5e-4, 5.0;
  const ChainMatrix<3> Q = chain_process_noise<3>(noise, 0.002);
  EXPECT_EQ(Q(0, 0), 0.0);
  EXPECT_NEAR(Q(1, 1), 1e-6, 1e-21);
  EXPECT_NEAR(Q(2, 2), 1e-2, 1e-17);
  EXPECT_EQ((Q - ChainMatrix<3>(Q.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  // At 1 kHz, half of it: per second, not per step.
  EXPECT_NEAR(chain_process_noise<3>(noise, 0.001)(2, 2), 0.5e-2, 1e-17);
}

TEST(KinematicChain, ProcessNoiseIsSymmetricPositiveSemidefinite) {
  ChainNoise<4> noise;
  noise.psd << 0.0, 1e-3, 0.3, 200.0;
  for (double dt : {0.001, 0.002, 0.05}) {
    const ChainMatrix<4> Q = chain_process_noise<4>(noise, dt);
    EXPECT_EQ((Q - Q.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<ChainMatrix<4>>(Q).eigenvalues().minCoeff(),
              -1e-12 * Q.cwiseAbs().maxCoeff());
  }
}

}  // namespace
}  // namespace loadcomp::estimation
