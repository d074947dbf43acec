#pragma once
/// @file Low-pass Butterworth filter of any order, designed at run time, run as second-order
/// sections (paper Sec. IV: the filter that separates intentional human input from impacts).

#include <complex>

#include "loadcomp/contact/second_order_sections.hpp"

namespace loadcomp::contact {

struct ButterworthParams {
  int order = 4;              ///< N ≥ 1 (the paper's 4), at most ButterworthDesign::kMaxOrder
  double cutoff = 2.5;        ///< Hz, −3 dB frequency (the paper's 2.5 Hz)
  double sample_rate = 500.0; ///< Hz; cutoff must be below sample_rate / 2

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The digital low-pass Butterworth of order N as ⌈N/2⌉ second-order sections, exactly as
/// scipy.signal.butter(N, fc, fs=fs, output='sos') (scipy 1.10) builds it:
///   analog prototype poles  p_k = −exp(iπ m/(2N)), m = −N+1, −N+3, …, N−1;
///   pre-warping             ω_a = 2·f_s'·tan(π·W_n/f_s'), W_n = 2·f_c/f_s, f_s' = 2;
///   bilinear transform      z = (2f_s' + ω_a p)/(2f_s' − ω_a p), N zeros at z = −1,
///                           gain k = ω_a^N / Re Π(2f_s' − ω_a p);
///   zpk2sos, pairing 'nearest': for odd N a pole and a zero at z = 0 are added; sections are
///   filled from the last to the first, each time with the remaining pole nearest the unit
///   circle, its conjugate (or the next real pole) and the zeros nearest to it; k multiplies the
///   first section's numerator.
/// So the last section has the highest Q, and for odd N the first holds the real pole.
/// Design happens in the constructor (not real-time); the object is then read-only.
class ButterworthDesign {
 public:
  static constexpr int kMaxOrder = 2 * kMaxSections;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ButterworthDesign(const ButterworthParams& params);

  int section_count() const noexcept { return list_.count; }
  const SecondOrderSection& section(int i) const noexcept { return list_.sections[i]; }
  const SectionList& sections() const noexcept { return list_; }
  /// H(e^{i2πf/f_s}) at frequency f (Hz), the product of the sections.
  std::complex<double> response(double frequency) const noexcept;
  const ButterworthParams& params() const noexcept { return params_; }

 private:
  ButterworthParams params_;
  SectionList list_;
};

/// The Butterworth low-pass on `Channels` independent channels: the design's sections run by a
/// SectionCascade (Direct Form II transposed, zero initial state). filter(), reset() and
/// reset_to() are real-time safe.
template <int Channels>
class ButterworthFilter {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ButterworthFilter(const ButterworthParams& params)
      : design_(params), cascade_(design_.sections()) {}

  /// One step on all channels: returns the filtered sample.
  Vector filter(const Vector& input) noexcept { return cascade_.filter(input); }
  /// Zero state.
  void reset() noexcept { cascade_.reset(); }
  /// The state a constant input x would leave after a long time: the output is then x·H(1).
  void reset_to(const Vector& x) noexcept { cascade_.reset_to(x); }

  const ButterworthDesign& design() const noexcept { return design_; }

 private:
  ButterworthDesign design_;
  SectionCascade<Channels> cascade_;
};

}  // namespace loadcomp::contact
