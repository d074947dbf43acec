#include "loadcomp/contact/offset_estimator.hpp"

#include <cmath>

#include "loadcomp/math/validate.hpp"

namespace loadcomp::contact {

void OffsetEstimatorParams::validate() const {
  math::require_positive(duration, "offset_estimation.duration");
  math::require_positive(max_speed, "offset_estimation.max_speed");
  math::require_positive(max_acceleration, "offset_estimation.max_acceleration");
  math::require_positive(max_angular_speed, "offset_estimation.max_angular_speed");
  math::require_positive(max_angular_acceleration, "offset_estimation.max_angular_acceleration");
  math::require_positive(max_residual_std, "offset_estimation.max_residual_std");
}

OffsetEstimator::OffsetEstimator(const Params& params) : params_((params.validate(), params)) {}

void OffsetEstimator::reset() noexcept {
  done_ = false;
  count_ = 0;
  mean_.setZero();
  m2_.setZero();
}

Vector6d OffsetEstimator::residual_std() const noexcept {
  if (count_ < 2) return Vector6d::Zero();
  return (m2_ / (count_ - 1)).cwiseSqrt();
}

bool OffsetEstimator::at_rest(const estimation::PoseDerivatives& m) const noexcept {
  return m.v_base_sensor.norm() <= params_.max_speed &&
         m.a_base_sensor.norm() <= params_.max_acceleration &&
         m.omega_sensor.norm() <= params_.max_angular_speed &&
         m.domega_sensor.norm() <= params_.max_angular_acceleration;
}

Status OffsetEstimator::add(double t, const Vector6d& residual,
                            const estimation::PoseDerivatives& motion) noexcept {
  if (!std::isfinite(t) || !residual.allFinite() || !motion.v_base_sensor.allFinite() ||
      !motion.a_base_sensor.allFinite() || !motion.omega_sensor.allFinite() ||
      !motion.domega_sensor.allFinite())
    return Status::kNonFinite;
  if (done_) return Status::kOk;
  if (!at_rest(motion)) {
    count_ = 0;
    return Status::kNotAtRest;
  }
  if (count_ == 0) {
    t_start_ = t;
    mean_.setZero();
    m2_.setZero();
  }
  ++count_;
  const Vector6d delta = residual - mean_;
  mean_ += delta / count_;
  m2_ += delta.cwiseProduct(residual - mean_);
  if (t - t_start_ < params_.duration) return Status::kNotReady;
  if ((residual_std().array() > params_.max_residual_std.array()).any()) {
    count_ = 0;
    return Status::kNotAtRest;
  }
  done_ = true;
  return Status::kOk;
}

}  // namespace loadcomp::contact
