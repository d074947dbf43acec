#pragma once
/// @file A per-channel slew-rate limit: the contact estimate may change no faster than a hand
/// pushes, so an impact's steep edge is cut to a small ramp.

#include <Eigen/Core>

namespace loadcomp::contact {

/// y[k] = clamp(u[k], y[k−1] − r·Δt, y[k−1] + r·Δt) per channel, Δt = 1/sample_rate, y
/// starting at 0. r = +∞ passes the channel through. An input that changes more slowly than r
/// comes out unchanged (after a start from 0 within reach); a pulse of height F and duration T
/// comes out at most min(F, r·T) high. filter() and reset() are real-time safe.
template <int Channels>
class RateLimiter {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;

  /// rate: units per second per channel (N/s, N·m/s), > 0, +∞ allowed; the caller validates.
  RateLimiter(const Vector& rate, double sample_rate) : step_(rate / sample_rate) { reset(); }

  Vector filter(const Vector& input) noexcept {
    y_ = input.cwiseMax(y_ - step_).cwiseMin(y_ + step_);
    return y_;
  }

  void reset() noexcept { y_.setZero(); }

  /// The largest change per sample.
  const Vector& step() const noexcept { return step_; }

 private:
  Vector step_;
  Vector y_;
};

}  // namespace loadcomp::contact
