#include "loadcomp/sim/ft_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "loadcomp/load/regressor.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {

void FtSensorParams::validate() const {
  require_finite(g_base, "g_base");
  require_non_negative(noise_std, "noise_std");
  require_non_negative(resolution, "resolution");
  require_finite(offset, "offset");
  require_finite(offset_drift, "offset_drift");
  require_positive(range, "range");
}

FtSensor::FtSensor(const Params& params, const load::InertialParameters& load)
    : params_(validated(params)), body_(RigidBody::of(validated(load, "load"))),
      rng_(params.seed) {}

Vector6d FtSensor::non_contact(const trajectory::TrajectoryPoint& motion) const {
  const Eigen::Quaterniond q_sensor_base = motion.q_base.normalized().conjugate();
  return newton_euler_wrench(body_, q_sensor_base * motion.a_base, motion.omega_body,
                             motion.domega_body, q_sensor_base * params_.g_base);
}

Vector6d FtSensor::read(const trajectory::TrajectoryPoint& motion, const Vector6d& contact_sensor) {
  return read_wrench(motion.t, non_contact(motion) - contact_sensor);
}

Vector6d FtSensor::read_wrench(double t, const Vector6d& sensor_on_load) {
  Vector6d r = load::reading_sign(params_.reading) * sensor_on_load + params_.offset +
               params_.offset_drift * t;
  saturated_ = false;
  for (int i = 0; i < 6; ++i) {
    r(i) += params_.noise_std(i) * rng_.normal();
    if (params_.resolution(i) > 0.0)
      r(i) = std::round(r(i) / params_.resolution(i)) * params_.resolution(i);
    if (std::abs(r(i)) >= params_.range(i)) {
      saturated_ = true;
      r(i) = std::clamp(r(i), -params_.range(i), params_.range(i));
    }
  }
  return r;
}

Vector6d FtSensor::contact_at(const Eigen::Vector3d& force_sensor,
                              const Eigen::Vector3d& point_sensor) {
  Vector6d w;
  w << force_sensor, point_sensor.cross(force_sensor);
  return w;
}

}  // namespace loadcomp::sim
