#pragma once
/// @file A real-time FIR filter on several channels, to run the paper's baseline low-pass
/// (Sec. V, see remez.hpp) after the KDL differentiation.

#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::baseline {

/// The FIR y[n] = Σ_{k=0}^{N−1} h[k]·u[n−k] on `Channels` independent channels, with the taps h
/// fixed at construction. The past inputs live in a ring buffer allocated by the constructor;
/// each input is stored twice (at i and i+N), so the window u[n], …, u[n−N+1] is always the
/// contiguous columns head..head+N−1 and the convolution needs no wrap-around.
/// The state starts at zero (zero input gives zero output and the first N outputs are the
/// start-up transient); reset_to(x) instead fills it with a constant input x, whose output is
/// then x·Σh (the DC gain).
/// For symmetric (or antisymmetric) taps, as design_remez() returns, the phase is linear and every
/// frequency is delayed by the same (N−1)/2 samples: group_delay_samples().
/// step(), reset() and reset_to() are real-time safe: no allocation, no exceptions, no I/O.
template <int Channels>
class FirFilter {
  static_assert(Channels >= 1, "FirFilter needs a fixed, positive number of channels");

 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;

  /// Takes the taps h[0..N−1]; throws std::invalid_argument naming "taps" if they are empty or
  /// not finite. Allocates the ring buffer (2N samples per channel).
  explicit FirFilter(std::vector<double> taps)
      : taps_((validate_taps(taps), std::move(taps))),
        history_(Channels, 2 * static_cast<Eigen::Index>(taps_.size())) {
    reset();
  }

  /// One step on all channels: pushes u[n] and returns y[n].
  Vector step(const Vector& input) noexcept {
    const Eigen::Index n = numtaps();
    head_ = head_ == 0 ? n - 1 : head_ - 1;
    history_.col(head_) = input;
    history_.col(head_ + n) = input;
    Vector output = Vector::Zero();
    for (Eigen::Index k = 0; k < n; ++k)
      output.noalias() += taps_[static_cast<std::size_t>(k)] * history_.col(head_ + k);
    return output;
  }

  /// Zero state: as if the input had always been zero.
  void reset() noexcept {
    history_.setZero();
    head_ = 0;
  }

  /// The state a constant input x leaves: the next outputs (for input x) are x·dc_gain().
  void reset_to(const Vector& x) noexcept {
    for (Eigen::Index j = 0; j < history_.cols(); ++j) history_.col(j) = x;
    head_ = 0;
  }

  int numtaps() const noexcept { return static_cast<int>(taps_.size()); }
  const std::vector<double>& taps() const noexcept { return taps_; }
  /// H(1) = Σ h[k].
  double dc_gain() const noexcept { return std::accumulate(taps_.begin(), taps_.end(), 0.0); }
  /// (N−1)/2 samples, the delay of every frequency for linear-phase taps.
  double group_delay_samples() const noexcept { return 0.5 * (numtaps() - 1); }
  /// The group delay in seconds at the given sample rate (Hz).
  double group_delay(double sample_rate) const noexcept {
    return group_delay_samples() / sample_rate;
  }

 private:
  static void validate_taps(const std::vector<double>& taps) {
    require(!taps.empty(), "taps", "must hold at least one coefficient");
    for (double h : taps) require_finite(h, "taps");
  }

  std::vector<double> taps_;
  Eigen::Matrix<double, Channels, Eigen::Dynamic> history_;  ///< u[n−k] at column head_ + k
  Eigen::Index head_ = 0;
};

}  // namespace loadcomp::baseline
