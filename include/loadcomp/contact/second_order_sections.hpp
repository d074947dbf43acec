#pragma once
/// @file A cascade of second-order sections on several channels: what runs every linear
/// low-pass of the contact chain (Butterworth, critically damped).

#include <array>
#include <complex>

#include <Eigen/Core>

namespace loadcomp::contact {

/// One second-order section, H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;

  /// H(1), the gain at DC.
  double dc_gain() const noexcept { return (b0 + b1 + b2) / (1.0 + a1 + a2); }
};

/// At most this many sections in a cascade (a 16th-order filter).
inline constexpr int kMaxSections = 8;

/// Sections and their count, as a design produces them.
struct SectionList {
  std::array<SecondOrderSection, kMaxSections> sections{};
  int count = 0;
};

/// H(e^{i2πf/f_s}) of the cascade at frequency f (Hz) for the sample rate f_s (Hz).
std::complex<double> response(const SectionList& sections, double frequency,
                              double sample_rate) noexcept;

/// `Channels` independent channels, each a cascade of the sections in Direct Form II transposed:
///   y = b0·u + s1,   s1 ← b1·u − a1·y + s2,   s2 ← b2·u − a2·y,
/// the output of one section being the input of the next. The state starts at zero (zero input
/// gives zero output); reset_to(x) instead starts it at the steady state of a constant input x.
/// filter(), reset() and reset_to() are real-time safe.
template <int Channels>
class SectionCascade {
 public:
  using Vector = Eigen::Matrix<double, Channels, 1>;

  explicit SectionCascade(const SectionList& sections) : list_(sections) { reset(); }

  /// One step on all channels: returns the filtered sample.
  Vector filter(const Vector& input) noexcept {
    Vector u = input;
    for (int k = 0; k < list_.count; ++k) {
      const SecondOrderSection& c = list_.sections[k];
      const Vector y = c.b0 * u + s1_[k];
      s1_[k] = c.b1 * u - c.a1 * y + s2_[k];
      s2_[k] = c.b2 * u - c.a2 * y;
      u = y;
    }
    return u;
  }

  /// Zero state.
  void reset() noexcept {
    for (int k = 0; k < kMaxSections; ++k) {
      s1_[k].setZero();
      s2_[k].setZero();
    }
  }

  /// The state a constant input x would leave after a long time: the output is then x·H(1).
  void reset_to(const Vector& x) noexcept {
    Vector u = x;
    for (int k = 0; k < list_.count; ++k) {
      const SecondOrderSection& c = list_.sections[k];
      const Vector y = c.dc_gain() * u;
      s2_[k] = c.b2 * u - c.a2 * y;
      s1_[k] = c.b1 * u - c.a1 * y + s2_[k];
      u = y;
    }
  }

  const SectionList& sections() const noexcept { return list_; }

 private:
  SectionList list_;
  std::array<Vector, kMaxSections> s1_, s2_;
};

}  // namespace loadcomp::contact
