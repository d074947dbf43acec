#pragma once
/// @file The estimated motion of the F/T sensor frame: what the pose differentiator produces and
/// what the contact blocks consume.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp {

/// The sensor frame's motion with the standard deviation of each estimate. Linear quantities
/// are those of the sensor origin in base axes; angular ones are those of the sensor frame
/// relative to the base, in sensor axes. Each `*_std` is the σ of the estimate's error, per
/// component, in the same frame and unit: it feeds the adaptive threshold (Eq. 31).
struct MotionEstimate {
  Eigen::Quaterniond q_base_sensor = Eigen::Quaterniond::Identity();  ///< unit
  Eigen::Vector3d v_base_sensor = Eigen::Vector3d::Zero();            ///< m/s
  Eigen::Vector3d a_base_sensor = Eigen::Vector3d::Zero();            ///< m/s²
  Eigen::Vector3d omega_sensor = Eigen::Vector3d::Zero();             ///< rad/s
  Eigen::Vector3d domega_sensor = Eigen::Vector3d::Zero();            ///< rad/s²
  Eigen::Vector3d a_base_sensor_std = Eigen::Vector3d::Zero();        ///< m/s²
  Eigen::Vector3d omega_sensor_std = Eigen::Vector3d::Zero();         ///< rad/s
  Eigen::Vector3d domega_sensor_std = Eigen::Vector3d::Zero();        ///< rad/s²

  /// Every member finite.
  bool all_finite() const noexcept {
    return q_base_sensor.coeffs().allFinite() && v_base_sensor.allFinite() &&
           a_base_sensor.allFinite() && omega_sensor.allFinite() && domega_sensor.allFinite() &&
           a_base_sensor_std.allFinite() && omega_sensor_std.allFinite() &&
           domega_sensor_std.allFinite();
  }
};

}  // namespace loadcomp
