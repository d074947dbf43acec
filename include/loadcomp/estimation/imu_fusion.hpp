#pragma once
/// @file An IMU rigidly mounted on the F/T sensor or the load, as measurements for the pose
/// differentiator's filters: its samples in sensor axes, averaged per pose update, and its
/// biases.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/imu_sample.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::estimation {

/// One of the IMU's two sensors (`differentiator.imu.gyro`, `.accel`).
struct ImuChannelParams {
  /// White noise density (rad/s/√Hz, m/s²/√Hz): each sample's σ is density·√(rate/2).
  double noise_density = 0.0;
  double bias_std = 0.0;   ///< rad/s, m/s²: prior σ of the bias at (re)start; > 0
  double bias_walk = 0.0;  ///< rad/s/√s, m/s²/√s: random-walk density of the bias; > 0
};

/// An IMU rigidly on the sensor or the load (`differentiator.imu`). The defaults are a
/// BMI088-class MEMS IMU at the sensor origin in sensor axes.
struct ImuFusionParams {
  bool enabled = false;
  /// The IMU frame in the sensor frame: p_sensor_imu (m, sensor axes), q_sensor_imu.
  Pose sensor_to_imu;
  /// Hz, the IMU's output rate (its samples' noise bandwidth is rate/2); samples come at their
  /// own times, not necessarily the loop's. > 0.
  double rate = 1000.0;
  /// s, samples whose mean time lies further than this before a pose update are not used
  /// there. > 0.
  double max_age = 0.01;
  /// m/s², gravity in base axes (the configuration's `gravity`).
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);
  /// Gyro: 0.014 °/s/√Hz, ±1 °/s bias (BMI088).
  ImuChannelParams gyro{2.4e-4, 0.0175, 1e-5};
  /// Accelerometer: 190 µg/√Hz, ±20 mg bias (BMI088).
  ImuChannelParams accel{1.9e-3, 0.2, 1e-4};

  /// Throws std::invalid_argument naming the offending field (`imu.<field>`).
  void validate() const;
};

/// The mean of the IMU samples of one interval, in sensor axes, biases not removed.
struct ImuMeasurement {
  double t = 0.0;  ///< s, the mean time of the samples
  int samples = 0;
  Eigen::Vector3d omega_sensor = Eigen::Vector3d::Zero();           ///< rad/s, R_si·ω_imu
  Eigen::Vector3d specific_force_sensor = Eigen::Vector3d::Zero();  ///< m/s², R_si·f_imu
  double omega_variance = 0.0;  ///< rad²/s², of the mean per axis: σ_g²/samples
  double force_variance = 0.0;  ///< m²/s⁴, of the mean per axis: σ_a²/samples
};

/// The IMU's samples and biases, for the pose differentiator's filters.
///
/// Frames: R_si = R(q_sensor_imu), r = p_sensor_imu, R_bs = R(q_base_sensor). The gyro
/// measures the rate and the accelerometer the specific force at the IMU origin, in IMU axes;
/// rotated into sensor axes,
///   R_si·ω_imu = ω + b_g + n_g,
///   R_si·f_imu = R_bsᵀ(a − g) + ω̇ × r + ω × (ω × r) + b_a + n_a,
/// with a the sensor origin's acceleration (base axes), both biases b in sensor axes (constant
/// under the rigid mount) and white noise of variance σ² = noise_density²·rate/2 per sample.
///
/// add() collects the samples; take() returns their mean for one pose update (variance σ²/n)
/// and starts a new interval. The biases are one scalar Kalman filter per sensor axis, b a
/// random walk (bias_walk), measured by y = the mean minus the filters' prediction of it
/// (update_biases). That prediction comes from filters that the IMU corrects as well, but
/// their low frequencies follow the pose alone (the position pins the integrals of a, the
/// orientation those of ω), so y's low frequencies are the bias; bias_walk sets how fast it
/// is tracked (steady-state time constant √(R·Δt)/bias_walk, about 1.3 s for the
/// accelerometer at 500 Hz).
///
/// add() rejects a sample with a non-finite value (Status::kNonFinite) or a time not after the
/// previous one (kTimeNotIncreasing), state untouched. Every method is real-time safe.
class ImuFusion {
 public:
  using Params = ImuFusionParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ImuFusion(const Params& params);

  Status add(const ImuSample& sample) noexcept;
  /// The mean of the samples added since the last take(), if there are any and their mean
  /// time is at most max_age before t; the interval restarts either way.
  bool take(double t, ImuMeasurement& out) noexcept;
  /// One bias step over dt s from y = measured − predicted (bias-free), per sensor axis, with
  /// the variance of each y.
  void update_biases(const Eigen::Vector3d& y_gyro, const Eigen::Vector3d& var_gyro,
                     const Eigen::Vector3d& y_accel, const Eigen::Vector3d& var_accel,
                     double dt) noexcept;
  /// Forgets every sample and the biases (back to their prior).
  void reset() noexcept;
  /// Forgets the samples of the current interval.
  void clear() noexcept { sum_ = Sum{}; }

  double t_last() const noexcept { return t_last_; }  ///< s, the newest sample's time
  const Eigen::Vector3d& gyro_bias_sensor() const noexcept { return b_gyro_; }    ///< rad/s
  const Eigen::Vector3d& accel_bias_sensor() const noexcept { return b_accel_; }  ///< m/s²
  const Eigen::Vector3d& gyro_bias_variance() const noexcept { return P_gyro_; }
  const Eigen::Vector3d& accel_bias_variance() const noexcept { return P_accel_; }
  const Eigen::Matrix3d& R_sensor_imu() const noexcept { return R_sensor_imu_; }
  const Params& params() const noexcept { return params_; }

 private:
  struct Sum {
    double t = 0.0;
    int n = 0;
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  };

  Params params_;
  Eigen::Matrix3d R_sensor_imu_;
  double var_gyro_ = 0.0, var_accel_ = 0.0;  ///< per sample
  Sum sum_;
  bool have_sample_ = false;
  double t_last_ = 0.0;
  Eigen::Vector3d b_gyro_ = Eigen::Vector3d::Zero(), b_accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d P_gyro_, P_accel_;  ///< bias variances per sensor axis
};

}  // namespace loadcomp::estimation
