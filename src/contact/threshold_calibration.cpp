#include "loadcomp/contact/threshold_calibration.hpp"

#include <cmath>
#include <limits>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

void ThresholdCalibrationParams::validate() const {
  require_finite(margin, "margin");
  require(margin > 1.0, "margin", "must be above 1");
  require_positive(min_scale, "min_scale");
  require_finite(settle, "settle");
  require(settle >= 0.0, "settle", "must be non-negative");
}

ThresholdCalibration::ThresholdCalibration(const Params& params, const Vector6d& f_min)
    : params_(validated(params)), f_min_(f_min) {
  require_non_negative(f_min, "f_min");
}

void ThresholdCalibration::add(const ContactEstimate& e) noexcept {
  if (!e.offset_ready || !e.filtered.allFinite() || !e.uncertainty.allFinite()) return;
  if (!have_ready_) t_ready_ = e.t, have_ready_ = true;
  if (e.t - t_ready_ < params_.settle) return;
  ++samples_;
  for (int i = 0; i < 6; ++i) {
    const double excess = params_.margin * std::abs(e.filtered(i)) - f_min_(i);
    if (excess <= 0.0) continue;
    const double needed = e.uncertainty(i) > 0.0 ? excess / e.uncertainty(i)
                                                 : std::numeric_limits<double>::infinity();
    scale_(i) = std::max(scale_(i), needed);
  }
}

Vector6d fit_threshold_scale(std::span<const ContactEstimate> log, const Vector6d& f_min,
                             const ThresholdCalibrationParams& params) {
  ThresholdCalibration fit(params, f_min);
  for (const ContactEstimate& e : log) fit.add(e);
  return fit.scale();
}

}  // namespace loadcomp::contact
