#pragma once
/// @file Compensation of the load's non-contact wrench in an F/T reading (paper Sec. IV, Eq. 30).

#include <Eigen/Core>

#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/load/regressor.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::load {

struct CompensationParams {
  InertialParameters load;  ///< Φ about the sensor origin, sensor axes; must be set (default invalid)
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², gravity in base axes
  ReadingConvention reading = ReadingConvention::kSensorOnLoad;
  Vector6d offset = Vector6d::Zero();  ///< N, N·m: initial offset F_o, in the reading's own sign

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Eq. 30 with explicit signs. All wrenches are [f; τ] at the sensor origin in sensor axes.
///
/// Model of the reading r, with s = reading_sign(convention) and W_sl the wrench the sensor
/// applies to the load:  r = s·W_sl + F_o.
/// Newton–Euler for the load (sensor, gravity and environment act on it):
///   W_sl + W_env = F_nc   (Eq. 28, gravity folded in)   ⇒   W_env = F_nc − s·(r − F_o).
/// contact() returns W_env: the wrench the environment (the human) applies to the load,
/// positive along the push, which is what the admittance controller must receive.
///
/// Correspondence with the paper: Eq. 30 models F_s = F_nc + F_c + F_o (so F_s is read in the
/// sensor-on-load sign, s = +1) with a sensor tared at a static pose, i.e. F_o = −F_g_init with
/// F_g_init = V_s(0, 0, 0, g_s_init)·Φ, which gives F̂_c = F_s − F̂_nc + F̂_g_init. There F_c is
/// the contact's contribution to the reading, i.e. the wrench transmitted through the sensor,
/// which is minus the push: W_env = −F̂_c(paper). set_tared_at() reproduces the paper's tare.
///
/// Stateless apart from the offset. Every const method is real-time safe.
class Compensation {
 public:
  using Params = CompensationParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit Compensation(const Params& params);

  /// Eq. 28: F_nc, the wrench the sensor applies to the load without contact.
  Vector6d non_contact(const SensorMotion& motion) const noexcept;
  /// Eq. 30: W_env = F_nc − s·(r − F_o).
  Vector6d contact(const Vector6d& reading_sensor, const Vector6d& non_contact) const noexcept;
  /// The reading without contact: s·F_nc + F_o. reading − expected_reading() + F_o is the
  /// one-sample estimate of the offset.
  Vector6d expected_reading(const Vector6d& non_contact) const noexcept;
  /// F_g_init = V_s(0, 0, 0, g_s_init)·Φ with g_s_init = R_base_sensor_initᵀ·g_base.
  Vector6d pseudo_gravity(const Eigen::Matrix3d& R_base_sensor_init) const noexcept;

  /// Sets F_o (reading sign). Real-time safe.
  void set_offset(const Vector6d& offset) noexcept { offset_ = offset; }
  /// The sensor was zeroed (its own tare) at rest with orientation R_base_sensor_init and no
  /// contact: F_o = −s·F_g_init. Real-time safe.
  void set_tared_at(const Eigen::Matrix3d& R_base_sensor_init) noexcept;

  const Vector6d& offset() const noexcept { return offset_; }
  double sign() const noexcept { return sign_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double sign_;
  Vector6d offset_;
};

}  // namespace loadcomp::load
