#include "loadcomp/contact/low_pass.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

LowPassParams LowPassParams::paper() {
  LowPassParams p;
  p.type = Type::kButterworth;
  p.order = 4;
  p.cutoff = 2.5;
  return p;
}

void LowPassParams::validate() const {
  require(type == Type::kButterworth || type == Type::kCriticallyDamped, "low_pass.type",
          "must be butterworth or critically_damped");
  require(order >= 1 && order <= 2 * kMaxSections, "low_pass.order",
          "must be between 1 and " + std::to_string(2 * kMaxSections));
  require_positive(sample_rate, "low_pass.sample_rate");
  require_positive(cutoff, "low_pass.cutoff");
  require(cutoff < 0.5 * sample_rate, "low_pass.cutoff", "must be below half the sample rate");
}

SectionList critically_damped_sections(int order, double cutoff, double sample_rate) noexcept {
  const double omega0 =
      2.0 * std::numbers::pi * cutoff / std::sqrt(std::pow(2.0, 1.0 / order) - 1.0);
  const double p = std::exp(-omega0 / sample_rate);
  SectionList list;
  list.count = (order + 1) / 2;
  for (int k = 0; k < list.count; ++k) {
    SecondOrderSection& s = list.sections[k];
    if (k == 0 && order % 2 == 1) {
      s.b0 = 1.0 - p;
      s.a1 = -p;
    } else {
      s.b0 = (1.0 - p) * (1.0 - p);
      s.a1 = -2.0 * p;
      s.a2 = p * p;
    }
  }
  return list;
}

SectionList low_pass_sections(const LowPassParams& params) {
  params.validate();
  if (params.type == LowPassParams::Type::kCriticallyDamped)
    return critically_damped_sections(params.order, params.cutoff, params.sample_rate);
  ButterworthParams b;
  b.order = params.order;
  b.cutoff = params.cutoff;
  b.sample_rate = params.sample_rate;
  return ButterworthDesign(b).sections();
}

}  // namespace loadcomp::contact
