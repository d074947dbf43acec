#pragma once
/// @file The filter between the raw contact estimate and the dead-zone (paper Sec. IV: the
/// low-pass that keeps the intentional human input and rejects impacts), as a chain of stages.

#include <limits>

#include <Eigen/Core>

#include "loadcomp/contact/low_pass.hpp"
#include "loadcomp/contact/rate_limiter.hpp"
#include "loadcomp/contact/running_median.hpp"
#include "loadcomp/contact/sliding_max.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

/// The stages before the low-pass: against impacts. paper() switches both off (the paper's
/// chain is its low-pass alone).
struct ContactFilterParams {
  /// s, length of the running median; 0 switches it off (the default). Rounded to the nearest
  /// odd number of samples at the low-pass's sample rate (at most RunningMedian::kMaxWindow).
  /// It removes any pulse shorter than half of it and delays by half of it: 0.05 makes knocks up
  /// to 24 ms vanish whole, for 24 ms more delay.
  double median_window = 0.0;
  /// N/s ×3, N·m/s ×3, the fastest change of the contact estimate that passes; +∞ switches a
  /// component off. A hand pushing F within a raised-cosine ramp of T seconds changes at most
  /// at π·F/(2T) (30 N in 0.3 s: 157 N/s), an impact of 40 N in 15 ms at 8400 N/s. Default:
  /// 100 N/s and 20 N·m/s (the same push 0.2 m from the sensor): a push with F/T up to 64 N/s
  /// passes unchanged, a faster one is slowed in the middle of its ramp (30 N in 0.3 s falls
  /// up to 6.3 N behind), what outlasts the median is cut to a ramp.
  Vector6d rate_limit = (Vector6d() << 100.0, 100.0, 100.0, 20.0, 20.0, 20.0).finished();

  /// No median, no rate limit: the paper's chain.
  static ContactFilterParams paper();

  /// Throws std::invalid_argument naming the offending field ("filter.rate_limit"); the
  /// median's window must fit RunningMedian at sample_rate (Hz).
  void validate(double sample_rate) const;
};

/// The odd number of samples of a median window of `seconds` at `sample_rate` (1 for 0).
int median_samples(double seconds, double sample_rate) noexcept;

/// Per sample, on the six components of the contact wrench:
///   x₁ = median over the last L samples of F̂_c     (RunningMedian, if median_window > 0)
///   x₂ = x₁ rate-limited per component              (RateLimiter, if rate_limit < ∞)
///   F̂_c_f = LowPass(x₂)                            (Butterworth or critically damped)
/// All stages start at zero (zero input gives zero output). With the critically damped
/// low-pass every stage is a weighted mean or an order statistic of what it has seen, so the
/// output stays between the extremes of 0 and the inputs so far (no overshoot).
/// filter() and reset() are real-time safe.
class ContactFilter {
 public:
  /// Validates both; throws std::invalid_argument naming the field.
  ContactFilter(const ContactFilterParams& params, const LowPassParams& low_pass);

  Vector6d filter(const Vector6d& contact) noexcept;
  void reset() noexcept;

  int median_window_samples() const noexcept { return median_.window(); }
  /// Samples over which an input still counts in the output (the current one included): the
  /// median's window and the low-pass's impulse response until it holds 99 % of its total
  /// absolute sum, L + n − 1 (at most SlidingMax::kMaxWindow). The rate limit is left out (it
  /// only slows changes).
  int memory_samples() const noexcept { return memory_samples_; }
  const LowPass<6>& low_pass() const noexcept { return low_pass_; }
  const ContactFilterParams& params() const noexcept { return params_; }

 private:
  ContactFilterParams params_;
  RunningMedian<6> median_;
  RateLimiter<6> rate_limiter_;
  LowPass<6> low_pass_;
  int memory_samples_ = 1;
};

}  // namespace loadcomp::contact
