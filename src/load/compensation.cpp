#include "loadcomp/load/compensation.hpp"

#include "loadcomp/math/validate.hpp"

namespace loadcomp::load {

void CompensationParams::validate() const {
  load.validate("load");
  math::require_finite(g_base, "g_base");
  math::require(reading == ReadingConvention::kSensorOnLoad ||
                    reading == ReadingConvention::kLoadOnSensor,
                "reading", "must be sensor_on_load or load_on_sensor");
  math::require_finite(offset, "offset");
}

Compensation::Compensation(const Params& params)
    : params_((params.validate(), params)),
      sign_(reading_sign(params.reading)),
      offset_(params.offset) {}

SensorMotion Compensation::sensor_motion(const Eigen::Matrix3d& R_base_sensor,
                                         const Eigen::Vector3d& a_base_sensor,
                                         const Eigen::Vector3d& omega_sensor,
                                         const Eigen::Vector3d& domega_sensor) const noexcept {
  return to_sensor_motion(R_base_sensor, a_base_sensor, omega_sensor, domega_sensor,
                          params_.g_base);
}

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
