#include "loadcomp/contact/contact_estimator.hpp"

#include <cmath>

#include "loadcomp/contact/dead_zone.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {
void ContactEstimatorParams::validate() const {
  compensation.validate();
  threshold.validate();
  low_pass.validate();
  filter.validate(low_pass.sample_rate);
  offset_estimation.validate();
  require_positive(sensor_range, "sensor_range");
}

ContactEstimatorParams ContactEstimatorParams::with_paper_chain() const {
  ContactEstimatorParams p = *this;
  p.filter = ContactFilterParams::paper();
  const double sample_rate = low_pass.sample_rate;
  p.low_pass = LowPassParams::paper();
  p.low_pass.sample_rate = sample_rate;
  const UncertaintyThresholdParams paper = UncertaintyThresholdParams::paper();
  p.threshold.sensor_noise_std = paper.sensor_noise_std;
  p.threshold.orientation_std = paper.orientation_std;
  p.threshold.relative_to_offset = paper.relative_to_offset;
  p.threshold.propagation = paper.propagation;
  p.threshold.load_propagation = paper.load_propagation;
  p.threshold.scale = paper.scale;
  p.threshold_hold = false;
  return p;
}

ContactEstimator::ContactEstimator(const Params& params)
    : params_(validated(params)),
      compensation_(params.compensation),
      threshold_(params.threshold, params.compensation.load),
      filter_(params.filter, params.low_pass),
      threshold_hold_(params.threshold_hold ? filter_.memory_samples() : 1),
      offset_estimator_(params.offset_estimation, params.compensation),
      offset_ready_(params.offset_mode == OffsetMode::kFixed),
      tare_pending_(params.offset_mode == OffsetMode::kTare) {}

void ContactEstimator::reset() noexcept {
  filter_.reset();
  threshold_hold_.reset();
  started_ = false;
  if (params_.offset_mode == OffsetMode::kEstimate) {
    offset_ready_ = false;
    threshold_.clear_reference();
  }
  if (estimating_offset()) offset_estimator_.reset();
  estimate_ = ContactEstimate{};
}

void ContactEstimator::set_offset(const Vector6d& offset) noexcept {
  compensation_.set_offset(offset);
  threshold_.clear_reference();
  offset_ready_ = true;
  tare_pending_ = false;
}

void ContactEstimator::set_tared_at(const Eigen::Quaterniond& q_base_sensor_init) noexcept {
  const Eigen::Matrix3d R_base_sensor_init = q_base_sensor_init.normalized().toRotationMatrix();
  compensation_.set_tared_at(R_base_sensor_init);
  threshold_.set_reference(R_base_sensor_init.transpose() * params_.compensation.g_base,
                           Vector6d::Zero());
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
  e.uncertainty = threshold_.uncertainty(m, R_base_sensor, motion.a_base_sensor_std,
                                         motion.omega_sensor_std, motion.domega_sensor_std);
  e.threshold = threshold_hold_.filter(threshold_.threshold(e.uncertainty));

  Status status = Status::kOk;
  if (tare_pending_) {
    set_tared_at(motion.q_base_sensor);
    filter_.reset();
    status = Status::kInitialized;
  } else if (!offset_ready_) {
    if (e.saturated) {
      offset_estimator_.reset();
      status = Status::kSaturated;
    } else {
      status = offset_estimator_.add(t, reading_sensor, motion);
    }
    if (status == Status::kOk) {
      compensation_.set_offset(offset_estimator_.offset());
      threshold_.set_reference(offset_estimator_.gravity_sensor(), offset_estimator_.offset_std());
      offset_ready_ = true;
      filter_.reset();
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
  e.filtered = filter_.filter(e.contact);
  e.human = dead_zone(e.filtered, e.threshold);
  if (e.saturated) {
    e.human.setZero();
    return Status::kSaturated;
  }
  return status;
}

}  // namespace loadcomp::contact
