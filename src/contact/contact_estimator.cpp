#include "loadcomp/contact/contact_estimator.hpp"

#include <cmath>

#include "loadcomp/contact/dead_zone.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {
void ContactEstimatorParams::validate() const {
  compensation.validate();
  threshold.validate();
  low_pass.validate();
  offset_estimation.validate();
  require_positive(sensor_range, "sensor_range");
}

ContactEstimator::ContactEstimator(const Params& params)
    : params_(validated(params)),
      compensation_(params.compensation),
      threshold_(params.threshold, params.compensation.load),
      low_pass_(params.low_pass),
      offset_estimator_(params.offset_estimation),
      offset_ready_(params.offset_mode == OffsetMode::kFixed),
      tare_pending_(params.offset_mode == OffsetMode::kTare) {}

void ContactEstimator::reset() noexcept {
  low_pass_.reset();
  started_ = false;
  if (params_.offset_mode == OffsetMode::kEstimate) offset_ready_ = false;
  if (estimating_offset()) offset_estimator_.reset();
  estimate_ = ContactEstimate{};
}

void ContactEstimator::set_offset(const Vector6d& offset) noexcept {
  compensation_.set_offset(offset);
  offset_ready_ = true;
  tare_pending_ = false;
}

void ContactEstimator::set_tared_at(const Eigen::Quaterniond& q_base_sensor_init) noexcept {
  compensation_.set_tared_at(q_base_sensor_init.normalized().toRotationMatrix());
  offset_ready_ = true;
  tare_pending_ = false;
}

void ContactEstimator::restart_offset_estimation() noexcept {
  offset_estimator_.reset();
  offset_ready_ = false;
  tare_pending_ = false;
}

Status ContactEstimator::update(double t, const Vector6d& reading_sensor,
                                const MotionEstimate& motion) noexcept {
  if (!std::isfinite(t) || !reading_sensor.allFinite() || !motion.all_finite())
    return Status::kNonFinite;
  if (std::abs(motion.q_base_sensor.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  if (started_ && !(t > t_last_)) return Status::kTimeNotIncreasing;
  started_ = true;
  t_last_ = t;

  ContactEstimate& e = estimate_;
  e.t = t;
  e.saturated = (reading_sensor.cwiseAbs().array() >= params_.sensor_range.array()).any();

  const Eigen::Matrix3d R_base_sensor = motion.q_base_sensor.normalized().toRotationMatrix();
  const load::SensorMotion m =
      load::to_sensor_motion(R_base_sensor, motion.a_base_sensor, motion.omega_sensor,
                             motion.domega_sensor, params_.compensation.g_base);
  e.nc = compensation_.non_contact(m);
  e.threshold = threshold_.threshold(m, R_base_sensor, motion.a_base_sensor_std,
                                     motion.omega_sensor_std, motion.domega_sensor_std);

  Status status = Status::kOk;
  if (tare_pending_) {
    set_tared_at(motion.q_base_sensor);
    low_pass_.reset();
    status = Status::kInitialized;
  } else if (!offset_ready_) {
    if (e.saturated) {
      offset_estimator_.reset();
      status = Status::kSaturated;
    } else {
      status = offset_estimator_.add(t, reading_sensor - compensation_.sign() * e.nc, motion);
    }
    if (status == Status::kOk) {
      compensation_.set_offset(offset_estimator_.offset());
      offset_ready_ = true;
      low_pass_.reset();
      status = Status::kInitialized;
    } else {
      e.contact.setZero();
      e.filtered.setZero();
      e.human.setZero();
      e.offset_ready = false;
      return status;
    }
  }
  e.offset_ready = true;
  e.contact = compensation_.contact(reading_sensor, e.nc);
  e.filtered = low_pass_.filter(e.contact);
  e.human = dead_zone(e.filtered, e.threshold);
  if (e.saturated) {
    e.human.setZero();
    return Status::kSaturated;
  }
  return status;
}

}  // namespace loadcomp::contact
