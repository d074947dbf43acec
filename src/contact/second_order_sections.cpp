#include "loadcomp/contact/second_order_sections.hpp"

#include <numbers>

namespace loadcomp::contact {

std::complex<double> response(const SectionList& sections, double frequency,
                              double sample_rate) noexcept {
  using Complex = std::complex<double>;
  const Complex z_inv = std::exp(Complex(0.0, -2.0 * std::numbers::pi * frequency / sample_rate));
  Complex H(1.0, 0.0);
  for (int k = 0; k < sections.count; ++k) {
    const SecondOrderSection& s = sections.sections[k];
    H *= (s.b0 + z_inv * (s.b1 + z_inv * s.b2)) / (1.0 + z_inv * (s.a1 + z_inv * s.a2));
  }
  return H;
}

}  // namespace loadcomp::contact
