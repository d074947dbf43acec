#pragma once
/// @file The pose differentiator: velocities and accelerations of the sensor frame from the
/// robot's reported flange pose alone (paper Sec. III, the first block of Fig. 2).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/motion.hpp"
#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/quaternion_ekf.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::estimation {

struct PoseDifferentiatorParams {
  LinearKalmanFilterParams linear;   ///< position filter (Eq. 14–22)
  QuaternionEkfParams angular;       ///< orientation filter (Eq. 23–27)
  double nominal_dt = 0.002;         ///< s, the step at which Q_l and Q_a are given (500 Hz)
  double max_dt = 0.5;               ///< s, a longer gap between samples restarts the filters
  Pose flange_to_sensor;             ///< sensor frame in the flange frame (p_flange_sensor, q_flange_sensor)

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One pose reported by the robot: the flange frame in the robot base frame at time t.
struct FlangePoseSample {
  double t = 0.0;                                                    ///< s
  Eigen::Vector3d p_base_flange = Eigen::Vector3d::Zero();           ///< m
  Eigen::Quaterniond q_base_flange = Eigen::Quaterniond::Identity(); ///< either sign
};

/// The estimate after a sample: the MotionEstimate (its frames and σ) with the time, the
/// filtered position and the σ of the velocity. The `*_std` members are √diag(P) of the filters.
struct PoseDerivatives : MotionEstimate {
  double t = 0.0;                                           ///< s
  Eigen::Vector3d p_base_sensor = Eigen::Vector3d::Zero();  ///< m, filtered
  Eigen::Vector3d v_base_sensor_std = Eigen::Vector3d::Zero();  ///< m/s
};

/// Composes the flange pose with the flange→sensor transform,
///   p_base_sensor = p_base_flange + R_base_flange·p_flange_sensor,
///   q_base_sensor = q_base_flange ⊗ q_flange_sensor,
/// and runs the linear Kalman filter on p_base_sensor and the quaternion EKF on q_base_sensor.
///
/// Δt comes from the timestamps. The first sample, and the first after a gap longer than
/// max_dt, (re)starts both filters (Status::kInitialized). A sample with non-finite values, a
/// quaternion whose norm is off by more than the tolerance, or a time not after the previous
/// sample's is rejected with a status and leaves the state untouched.
/// `update` is real-time safe: no allocation, no exceptions, no I/O.
class PoseDifferentiator {
 public:
  using Params = PoseDifferentiatorParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit PoseDifferentiator(const Params& params);

  Status update(const FlangePoseSample& sample) noexcept;
  /// Forgets every sample: the next one initialises.
  void reset() noexcept { initialized_ = false; }

  bool initialized() const noexcept { return initialized_; }
  const PoseDerivatives& estimate() const noexcept { return estimate_; }
  const LinearKalmanFilter& linear_filter() const noexcept { return linear_; }
  const QuaternionEkf& angular_filter() const noexcept { return angular_; }
  const Params& params() const noexcept { return params_; }

 private:
  void publish(double t) noexcept;

  Params params_;
  LinearKalmanFilter linear_;
  QuaternionEkf angular_;
  bool initialized_ = false;
  double t_last_ = 0.0;
  PoseDerivatives estimate_;
};

}  // namespace loadcomp::estimation
