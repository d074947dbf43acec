#pragma once
/// @file The largest value of each channel over its last samples: the threshold held over the
/// memory of the contact filter.

#include <array>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace loadcomp::contact {

/// y[k] = max(u[k−L+1], …, u[k]) per channel (all samples so far while fewer than L), with a
/// monotone queue per channel: each sample enters and leaves it once, so filter() costs O(1)
/// amortised and O(L) at worst. 1 ≤ L ≤ kMaxWindow; L = 1 passes the input through.
/// filter() and reset() are real-time safe.
template <int Channels>
class SlidingMax {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;
  static constexpr int kMaxWindow = 1024;

  /// Throws std::invalid_argument unless window is in [1, kMaxWindow].
  explicit SlidingMax(int window) : window_(window) {
    if (window < 1 || window > kMaxWindow)
      throw std::invalid_argument("sliding max window: must be between 1 and " +
                                  std::to_string(kMaxWindow) + " samples, got " +
                                  std::to_string(window));
  }

  Vector filter(const Vector& input) noexcept {
    Vector out;
    for (int c = 0; c < Channels; ++c) {
      Queue& q = queues_[c];
      // Drop what left the window, then every entry the new sample dominates.
      if (q.size > 0 && q.index[q.head] <= k_ - window_) q.pop_front();
      while (q.size > 0 && q.value[q.back()] <= input(c)) q.pop_back();
      q.push_back(k_, input(c));
      out(c) = q.value[q.head];
    }
    ++k_;
    return out;
  }

  void reset() noexcept {
    k_ = 0;
    for (Queue& q : queues_) q.head = q.size = 0;
  }

  int window() const noexcept { return window_; }

 private:
  /// A ring of (sample index, value) with decreasing values from head to back.
  struct Queue {
    std::array<long, kMaxWindow> index{};
    std::array<double, kMaxWindow> value{};
    int head = 0, size = 0;
    int back() const noexcept { return (head + size - 1) % kMaxWindow; }
    void pop_front() noexcept { head = (head + 1) % kMaxWindow, --size; }
    void pop_back() noexcept { --size; }
    void push_back(long i, double v) noexcept {
      const int at = (head + size) % kMaxWindow;
      index[at] = i;
      value[at] = v;
      ++size;
    }
  };

  int window_;
  long k_ = 0;
  std::array<Queue, Channels> queues_{};
};

}  // namespace loadcomp::contact
