#pragma once
/// @file Low-pass Butterworth filter of any order, designed at run time, run as second-order
/// sections (paper Sec. IV: the filter that separates intentional human input from impacts).

#include <array>
#include <complex>

#include <Eigen/Core>

namespace loadcomp::contact {

struct ButterworthParams {
  int order = 4;              ///< N ≥ 1 (the paper's 4), at most ButterworthDesign::kMaxOrder
  double cutoff = 2.5;        ///< Hz, −3 dB frequency (the paper's 2.5 Hz)
  double sample_rate = 500.0; ///< Hz; cutoff must be below sample_rate / 2

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One second-order section, H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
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
  static constexpr int kMaxOrder = 16;
  static constexpr int kMaxSections = kMaxOrder / 2;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ButterworthDesign(const ButterworthParams& params);

  int section_count() const noexcept { return section_count_; }
  const SecondOrderSection& section(int i) const noexcept { return sections_[i]; }
  /// H(e^{i2πf/f_s}) at frequency f (Hz), the product of the sections.
  std::complex<double> response(double frequency) const noexcept;
  const ButterworthParams& params() const noexcept { return params_; }

 private:
  ButterworthParams params_;
  int section_count_ = 0;
  std::array<SecondOrderSection, kMaxSections> sections_{};
};

/// The Butterworth low-pass on `Channels` independent channels, each a cascade of the design's
/// second-order sections in Direct Form II transposed:
///   y = b0·u + s1,   s1 ← b1·u − a1·y + s2,   s2 ← b2·u − a2·y,
/// the output of one section being the input of the next. The state starts at zero (zero input
/// gives zero output); reset_to(x) instead starts it at the steady state of a constant input x.
/// filter(), reset() and reset_to() are real-time safe.
template <int Channels>
class ButterworthFilter {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ButterworthFilter(const ButterworthParams& params) : design_(params) { reset(); }

  /// One step on all channels: returns the filtered sample.
  Vector filter(const Vector& input) noexcept {
    Vector u = input;
    for (int k = 0; k < design_.section_count(); ++k) {
      const SecondOrderSection& c = design_.section(k);
      const Vector y = c.b0 * u + s1_[k];
      s1_[k] = c.b1 * u - c.a1 * y + s2_[k];
      s2_[k] = c.b2 * u - c.a2 * y;
      u = y;
    }
    return u;
  }

  /// Zero state.
  void reset() noexcept {
    for (int k = 0; k < ButterworthDesign::kMaxSections; ++k) {
      s1_[k].setZero();
      s2_[k].setZero();
    }
  }

  /// The state a constant input x would leave after a long time: the output is then x·H(1).
  void reset_to(const Vector& x) noexcept {
    Vector u = x;
    for (int k = 0; k < design_.section_count(); ++k) {
      const SecondOrderSection& c = design_.section(k);
      const double gain = (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
      const Vector y = gain * u;
      s2_[k] = c.b2 * u - c.a2 * y;
      s1_[k] = c.b1 * u - c.a1 * y + s2_[k];
      u = y;
    }
  }

  const ButterworthDesign& design() const noexcept { return design_; }

 private:
  ButterworthDesign design_;
  std::array<Vector, ButterworthDesign::kMaxSections> s1_, s2_;
};

}  // namespace loadcomp::contact
