#include "loadcomp/contact/butterworth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <limits>
#include <numbers>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {
namespace {

using Complex = std::complex<double>;

/// A small fixed-capacity list of complex numbers (poles or zeros) with scipy's selection rules.
class Roots {
 public:
  void push(Complex r) { r_[n_++] = r; }
  int size() const { return n_; }
  Complex at(int i) const { return r_[i]; }
  Complex take(int i) {
    const Complex r = r_[i];
    for (int j = i; j + 1 < n_; ++j) r_[j] = r_[j + 1];
    --n_;
    return r;
  }
  /// Lexicographic (real, then imaginary part), as np.sort orders complex numbers.
  void sort() {
    std::sort(r_.begin(), r_.begin() + n_, [](Complex a, Complex b) {
      return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
    });
  }
  /// np.argmin(|1 − |r||) over all entries (real ones only if `real_only`); first on ties.
  int nearest_unit_circle(bool real_only) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_; ++i) {
      if (real_only && r_[i].imag() != 0.0) continue;
      const double d = std::abs(1.0 - std::abs(r_[i]));
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  }
  /// _nearest_real_complex_idx(r, to, 'any' or 'real').
  int nearest_to(Complex to, bool real_only) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_; ++i) {
      if (real_only && r_[i].imag() != 0.0) continue;
      const double d = std::abs(r_[i] - to);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  }

 private:
  std::array<Complex, ButterworthDesign::kMaxOrder + 2> r_{};
  int n_ = 0;
};

/// scipy's _cplxreal: the member of each conjugate pair with positive imaginary part, by
/// increasing real part, then the real roots in increasing order. Our roots are exact
/// conjugates or exactly real by construction (imaginary parts below 100·ε·|r| are zeroed).
Roots cplxreal(const Roots& in) {
  Roots complex_part, real_part;
  for (int i = 0; i < in.size(); ++i) {
    Complex r = in.at(i);
    if (std::abs(r.imag()) <= 100.0 * std::numeric_limits<double>::epsilon() * std::abs(r))
      real_part.push(Complex(r.real(), 0.0));
    else if (r.imag() > 0.0)
      complex_part.push(r);
  }
  complex_part.sort();
  real_part.sort();
  const Roots& c = complex_part;
  const Roots& re = real_part;
  Roots out;
  for (int i = 0; i < c.size(); ++i) out.push(c.at(i));
  for (int i = 0; i < re.size(); ++i) out.push(re.at(i));
  return out;
}

}  // namespace

void ButterworthParams::validate() const {
  require(order >= 1 && order <= ButterworthDesign::kMaxOrder, "low_pass.order",
                "must be between 1 and " + std::to_string(ButterworthDesign::kMaxOrder));
  require_positive(sample_rate, "low_pass.sample_rate");
  require_positive(cutoff, "low_pass.cutoff");
  require(cutoff < 0.5 * sample_rate, "low_pass.cutoff",
                "must be below half the sample rate");
}

ButterworthDesign::ButterworthDesign(const ButterworthParams& params)
    : params_(validated(params)) {
  const int N = params_.order;
  const double fs2 = 4.0;  // 2·f_s' with scipy's normalised f_s' = 2
  const double Wn = 2.0 * params_.cutoff / params_.sample_rate;
  const double warped = fs2 * std::tan(std::numbers::pi * Wn / 2.0);

  Roots poles, zeros;
  Complex denominator(1.0, 0.0);
  for (int m = -N + 1; m < N; m += 2) {
    Complex p_analog = -std::exp(Complex(0.0, std::numbers::pi * m / (2.0 * N)));
    if (m == 0) p_analog = Complex(-1.0, 0.0);
    p_analog *= warped;
    denominator *= fs2 - p_analog;
    poles.push((fs2 + p_analog) / (fs2 - p_analog));
    zeros.push(Complex(-1.0, 0.0));
  }
  const double gain = std::pow(warped, N) / denominator.real();
  if (N % 2 == 1) {
    poles.push(Complex(0.0, 0.0));
    zeros.push(Complex(0.0, 0.0));
  }
  list_.count = (N + 1) / 2;
  poles = cplxreal(poles);
  zeros = cplxreal(zeros);

  for (int si = list_.count - 1; si >= 0; --si) {
    const Complex p1 = poles.take(poles.nearest_unit_circle(false));
    Complex p2;
    if (p1.imag() == 0.0)
      p2 = poles.take(poles.nearest_unit_circle(true));
    else
      p2 = std::conj(p1);
    // Every zero is real here (−1, and 0 for odd N), so z1 and z2 are the two nearest to p1.
    const Complex z1 = zeros.take(zeros.nearest_to(p1, false));
    const Complex z2 = zeros.take(zeros.nearest_to(p1, true));
    SecondOrderSection& s = list_.sections[si];
    s.b0 = 1.0;
    s.b1 = -(z1 + z2).real();
    s.b2 = (z1 * z2).real();
    s.a1 = -(p1 + p2).real();
    s.a2 = (p1 * p2).real();
  }
  list_.sections[0].b0 *= gain;
  list_.sections[0].b1 *= gain;
  list_.sections[0].b2 *= gain;
}

std::complex<double> ButterworthDesign::response(double frequency) const noexcept {
  return contact::response(list_, frequency, params_.sample_rate);
}

}  // namespace loadcomp::contact
