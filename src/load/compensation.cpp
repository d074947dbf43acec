#include "loadcomp/load/compensation.hpp"

#include "loadcomp/core/validate.hpp"

namespace loadcomp::load {

void CompensationParams::validate() const {
  load.validate("load");
  require_finite(g_base, "g_base");
  require(reading == ReadingConvention::kSensorOnLoad ||
                    reading == ReadingConvention::kLoadOnSensor,
                "reading", "must be sensor_on_load or load_on_sensor");
  require_finite(offset, "offset");
}

Compensation::Compensation(const Params& params)
    : params_(validated(params)),
      sign_(reading_sign(params.reading)),
      offset_(params.offset) {}

Vector6d Compensation::non_contact(const SensorMotion& motion) const noexcept {
  return non_contact_wrench(motion, params_.load.vector());
}

Vector6d Compensation::contact(const Vector6d& reading_sensor,
                               const Vector6d& non_contact) const noexcept {
  return non_contact - sign_ * (reading_sensor - offset_);
}

Vector6d Compensation::expected_reading(const Vector6d& non_contact) const noexcept {
  return sign_ * non_contact + offset_;
}

Vector6d Compensation::pseudo_gravity(const Eigen::Matrix3d& R_base_sensor_init) const noexcept {
  SensorMotion rest;
  rest.g_sensor = R_base_sensor_init.transpose() * params_.g_base;
  return regressor(rest) * params_.load.vector();
}

void Compensation::set_tared_at(const Eigen::Matrix3d& R_base_sensor_init) noexcept {
  offset_ = -sign_ * pseudo_gravity(R_base_sensor_init);
}

}  // namespace loadcomp::load
