#pragma once
/// @file A running median on several channels: removes pulses shorter than half its window
/// (impacts) and passes a monotone signal delayed by half its window.

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace loadcomp::contact {

/// y[k] = median(u[k−L+1], …, u[k]) per channel, over the last L samples (L odd, 1 ≤ L ≤
/// kMaxWindow; L = 1 passes the input through). Until L samples have come, the median of those
/// that have (the mean of the middle two for an even count).
///
/// Properties: a pulse that lasts at most (L − 1)/2 samples on a constant level is removed
/// exactly; a monotone input comes out exactly, delayed by (L − 1)/2 samples; the output always
/// lies between the smallest and largest input of the window.
/// Each channel keeps its window twice, in arrival order (a ring) and sorted; a sample costs
/// O(L) per channel. filter() and reset() are real-time safe.
template <int Channels>
class RunningMedian {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;
  static constexpr int kMaxWindow = 127;

  /// Throws std::invalid_argument unless window is odd and in [1, kMaxWindow].
  explicit RunningMedian(int window) : window_(window) {
    if (window < 1 || window > kMaxWindow || window % 2 == 0)
      throw std::invalid_argument("median window: must be an odd number of samples between 1 and " +
                                  std::to_string(kMaxWindow) + ", got " + std::to_string(window));
  }

  Vector filter(const Vector& input) noexcept {
    const bool full = count_ == window_;
    const int slot = full ? head_ : (head_ + count_) % window_;
    Vector out;
    for (int c = 0; c < Channels; ++c) {
      double* sorted = sorted_[c].data();
      int n = count_;
      if (full) {  // drop the oldest sample from the sorted copy
        const double oldest = ring_[c][slot];
        const int at = static_cast<int>(std::lower_bound(sorted, sorted + n, oldest) - sorted);
        std::copy(sorted + at + 1, sorted + n, sorted + at);
        --n;
      }
      const double x = input(c);
      ring_[c][slot] = x;
      const int at = static_cast<int>(std::upper_bound(sorted, sorted + n, x) - sorted);
      std::copy_backward(sorted + at, sorted + n, sorted + n + 1);
      sorted[at] = x;
      ++n;
      out(c) = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    }
    if (full)
      head_ = (head_ + 1) % window_;
    else
      ++count_;
    return out;
  }

  /// Forgets every sample.
  void reset() noexcept { count_ = head_ = 0; }

  int window() const noexcept { return window_; }

 private:
  int window_;
  int count_ = 0;  ///< samples held, ≤ window_
  int head_ = 0;   ///< ring index of the oldest sample once full
  std::array<std::array<double, kMaxWindow>, Channels> ring_{}, sorted_{};
};

}  // namespace loadcomp::contact
