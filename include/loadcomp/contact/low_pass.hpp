#pragma once
/// @file The linear low-pass of the contact chain: the paper's Butterworth or a critically
/// damped cascade (paper Sec. IV: the filter that separates intentional human input from
/// impacts).

#include <complex>

#include <Eigen/Core>

#include "loadcomp/contact/butterworth.hpp"
#include "loadcomp/contact/second_order_sections.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

struct LowPassParams {
  enum class Type {
    kButterworth,       ///< maximally flat; the paper's (order 4, 2.5 Hz); overshoots a step
    kCriticallyDamped,  ///< `order` equal real poles: a step response that never overshoots
  };
  /// Default: critically damped, order 2, 15 Hz (12 ms of delay), after the rate limit of
  /// ContactFilterParams; paper() is the paper's 4th-order 2.5 Hz Butterworth (170 ms).
  Type type = Type::kCriticallyDamped;
  int order = 2;              ///< N ≥ 1, at most 2·kMaxSections
  double cutoff = 15.0;       ///< Hz, −3 dB frequency; below sample_rate / 2
  double sample_rate = 500.0; ///< Hz, the rate of every stage of the contact chain

  /// The paper's low-pass (Sec. V): Butterworth, order 4, 2.5 Hz.
  static LowPassParams paper();

  /// Throws std::invalid_argument naming the offending field ("low_pass.cutoff").
  void validate() const;
};

/// The sections of N equal first-order lags with the −3 dB frequency f_c:
///   H(s) = (ω₀/(s + ω₀))^N,   ω₀ = 2π·f_c / √(2^{1/N} − 1)   (|H(i2πf_c)|² = ½),
/// each lag discretised with its pole matched, p = exp(−ω₀/f_s):
///   y[k] = (1 − p)·u[k] + p·y[k−1]   (unit DC gain),
/// paired into second-order sections (b0 = (1 − p)², a1 = −2p, a2 = p²; for odd N the first
/// holds the single lag). Its impulse response is positive, so the output stays between the
/// extremes of the input; its low-frequency delay is N·p/(1 − p) samples (≈ N/ω₀ − N/(2f_s)).
SectionList critically_damped_sections(int order, double cutoff, double sample_rate) noexcept;

/// The sections of `params` (Butterworth: ButterworthDesign, equal to scipy's). Validates;
/// throws std::invalid_argument naming the field. Not real-time (designs).
SectionList low_pass_sections(const LowPassParams& params);

/// The chosen low-pass on `Channels` independent channels, run as a SectionCascade. filter(),
/// reset() and reset_to() are real-time safe.
template <int Channels>
class LowPass {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;
  using Params = LowPassParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit LowPass(const Params& params)
      : params_(validated(params)), cascade_(low_pass_sections(params_)) {}

  Vector filter(const Vector& input) noexcept { return cascade_.filter(input); }
  void reset() noexcept { cascade_.reset(); }
  void reset_to(const Vector& x) noexcept { cascade_.reset_to(x); }

  /// H at frequency f (Hz).
  std::complex<double> response(double frequency) const noexcept {
    return contact::response(cascade_.sections(), frequency, params_.sample_rate);
  }
  const SectionList& sections() const noexcept { return cascade_.sections(); }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  SectionCascade<Channels> cascade_;
};

}  // namespace loadcomp::contact
