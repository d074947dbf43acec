#pragma once
/// @file One sample of an inertial measurement unit rigidly mounted on the F/T sensor or the load.

#include <cmath>

#include <Eigen/Core>

namespace loadcomp {

/// What the IMU measured at time t, in its own axes ("imu"): the angular rate of its frame
/// relative to the base and the specific force at its origin, f = a − g (a resting IMU reads
/// +9.81 m/s² upwards). Both include the IMU's biases and noise.
struct ImuSample {
  double t = 0.0;                                               ///< s, the loop's clock
  Eigen::Vector3d gyro_imu = Eigen::Vector3d::Zero();           ///< rad/s
  Eigen::Vector3d specific_force_imu = Eigen::Vector3d::Zero(); ///< m/s²

  bool all_finite() const noexcept;
};

inline bool ImuSample::all_finite() const noexcept {
  return std::isfinite(t) && gyro_imu.allFinite() && specific_force_imu.allFinite();
}

}  // namespace loadcomp
