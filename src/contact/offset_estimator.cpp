#include "loadcomp/contact/offset_estimator.hpp"

#include <cmath>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

void OffsetEstimatorParams::validate() const {
  require_positive(duration, "offset_estimation.duration");
  require_positive(max_speed, "offset_estimation.max_speed");
  require_positive(max_acceleration, "offset_estimation.max_acceleration");
  require_positive(max_angular_speed, "offset_estimation.max_angular_speed");
  require_positive(max_angular_acceleration, "offset_estimation.max_angular_acceleration");
  require_positive(max_residual_std, "offset_estimation.max_residual_std");
}

const char* to_string(OffsetRefusal::Reason reason) noexcept {
  switch (reason) {
    case OffsetRefusal::kNone: return "";
    case OffsetRefusal::kSpeed: return "max_speed";
    case OffsetRefusal::kAcceleration: return "max_acceleration";
    case OffsetRefusal::kAngularSpeed: return "max_angular_speed";
    case OffsetRefusal::kAngularAcceleration: return "max_angular_acceleration";
    case OffsetRefusal::kResidualSpread: return "max_residual_std";
  }
  return "";
}

OffsetEstimator::OffsetEstimator(const Params& params) : params_(validated(params)) {}

void OffsetEstimator::reset() noexcept {
  done_ = false;
  count_ = 0;
  mean_.setZero();
  m2_.setZero();
  refusal_ = OffsetRefusal{};
}

Vector6d OffsetEstimator::residual_std() const noexcept {
  if (count_ < 2) return Vector6d::Zero();
  return (m2_ / (count_ - 1)).cwiseSqrt();
}

bool OffsetEstimator::at_rest(double t, const MotionEstimate& m) noexcept {
  const double measured[4] = {m.v_base_sensor.norm(), m.a_base_sensor.norm(),
                              m.omega_sensor.norm(), m.domega_sensor.norm()};
  const double limits[4] = {params_.max_speed, params_.max_acceleration,
                            params_.max_angular_speed, params_.max_angular_acceleration};
  const OffsetRefusal::Reason reasons[4] = {OffsetRefusal::kSpeed, OffsetRefusal::kAcceleration,
                                            OffsetRefusal::kAngularSpeed,
                                            OffsetRefusal::kAngularAcceleration};
  for (int i = 0; i < 4; ++i) {
    if (measured[i] > limits[i]) {
      refusal_ = {reasons[i], t, measured[i], limits[i], -1};
      return false;
    }
  }
  return true;
}

Status OffsetEstimator::add(double t, const Vector6d& residual,
                            const MotionEstimate& motion) noexcept {
  if (!std::isfinite(t) || !residual.allFinite() || !motion.all_finite())
    return Status::kNonFinite;
  if (done_) return Status::kOk;
  if (!at_rest(t, motion)) {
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
  const Vector6d spread = residual_std();
  for (int i = 0; i < 6; ++i) {
    if (spread(i) > params_.max_residual_std(i)) {
      refusal_ = {OffsetRefusal::kResidualSpread, t, spread(i), params_.max_residual_std(i), i};
      count_ = 0;
      return Status::kNotAtRest;
    }
  }
  done_ = true;
  return Status::kOk;
}

}  // namespace loadcomp::contact
