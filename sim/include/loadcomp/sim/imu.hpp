#pragma once
/// @file A simulated IMU (gyro + accelerometer) rigidly mounted on the F/T sensor or the load:
/// the twin of a MEMS IMU for tests.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/imu_sample.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

/// Noise and bias defaults of a BMI088-class MEMS IMU.
struct ImuParams {
  /// ClosedLoop: simulate this IMU and record (and hand over) its samples. sim::Imu itself and
  /// `loadcomp generate` (GenerateOptions::imu) do not read it.
  bool enabled = false;
  /// Unit: the IMU's axes in the sensor frame (R_sensor_imu).
  Eigen::Quaterniond q_sensor_imu = Eigen::Quaterniond::Identity();
  /// m, the IMU's origin in the sensor frame (sensor axes): the lever arm r.
  Eigen::Vector3d p_sensor_imu = Eigen::Vector3d::Zero();
  double rate = 1000.0;                  ///< Hz, the IMU's own output rate
  double gyro_noise_density = 2.4e-4;    ///< rad/s/√Hz, white noise of each gyro axis
  double accel_noise_density = 1.9e-3;   ///< m/s²/√Hz, white noise of each accelerometer axis
  /// rad/s, IMU axes: the gyro's bias at t = 0 (within the BMI088's zero-rate offset).
  Eigen::Vector3d gyro_bias = Eigen::Vector3d(0.005, -0.003, 0.004);
  /// m/s², IMU axes: the accelerometer's bias at t = 0 (within the BMI088's zero-g offset).
  Eigen::Vector3d accel_bias = Eigen::Vector3d(0.08, -0.05, 0.10);
  double gyro_bias_walk = 0.0;   ///< rad/s/√s, random-walk density of the gyro bias; 0: constant
  double accel_bias_walk = 0.0;  ///< m/s²/√s, random-walk density of the accel bias; 0: constant
  std::uint64_t seed = 11;       ///< of the noise and the bias walk

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// An IMU rigidly attached to the sensor frame, sampled at its own rate. Frames: "base" (the
/// robot base, g_base in its axes), "sensor" (the frame whose true motion is given: a
/// trajectory::TrajectoryPoint with q_base = q_base_sensor, p, v, a of its origin in base axes,
/// ω, ω̇ in sensor axes) and "imu" (origin p_sensor_imu, axes q_sensor_imu). With
/// r = p_sensor_imu, R = R_base_sensor and R_imu_sensor = R_sensor_imuᵀ, the exact reading is
///   ω_imu = R_imu_sensor·ω,
///   a_imu = a_base + R·(ω̇ × r + ω × (ω × r))        (the IMU origin's acceleration, base axes),
///   f_imu = R_imu_sensor·Rᵀ·(a_imu − g_base)          (specific force: +|g| up at rest),
/// and tick k (at t_k = k/rate, k ≥ 0) reports
///   gyro_imu = ω_imu + b_g[k] + σ_g·n_g,   specific_force_imu = f_imu + b_a[k] + σ_a·n_a,
///   σ = noise_density·√(rate/2)  (white noise over the band up to Nyquist),
///   b[k+1] = b[k] + bias_walk·√(1/rate)·n_b,   b[0] = the configured bias,
/// n ~ N(0, 1) per axis from a RandomStream seeded with `seed`; every tick draws n_g, n_a, then
/// n_b of the gyro and of the accelerometer (x, y, z each). Ticks that no query reaches still
/// draw their numbers, so tick k's sample does not depend on how often the IMU is queried.
///
/// sample_at(t, sensor_at) is the zero-order hold of another loop: it returns the newest sample
/// with t_k ≤ t, measuring it from sensor_at(t_k) when it is new. Real-time safe (no allocation,
/// no exception, no I/O) when sensor_at is.
class Imu {
 public:
  using Params = ImuParams;

  /// Validates params; g_base (m/s², base axes) must be finite. Throws std::invalid_argument
  /// naming the field.
  Imu(const Params& params, const Eigen::Vector3d& g_base);

  /// The exact rate and specific force (no bias, no noise) of the motion of the sensor frame,
  /// stamped sensor.t.
  ImuSample ideal(const trajectory::TrajectoryPoint& sensor) const noexcept;

  /// The index of the newest tick at or before t (−1 before t = 0).
  std::int64_t tick(double t) const noexcept;
  /// True when the newest tick at or before t has not been measured yet.
  bool due(double t) const noexcept { return tick(t) >= next_tick_; }
  /// The newest sample with t_k ≤ t; when due(t), measured first from sensor_at(t_k) (a
  /// callable double → trajectory::TrajectoryPoint, the sensor frame's true motion at t_k).
  /// Before the first tick, or for a t older than the last sample, the held sample.
  template <typename MotionAt>
  const ImuSample& sample_at(double t, const MotionAt& sensor_at);

  /// The last sample (all zero before the first).
  const ImuSample& sample() const noexcept { return sample_; }
  bool has_sample() const noexcept { return next_tick_ > 0; }
  /// The biases of the next tick (rad/s, m/s², IMU axes): the truth that an estimator's bias
  /// should converge to.
  const Eigen::Vector3d& gyro_bias() const noexcept { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const noexcept { return accel_bias_; }
  /// Per-sample σ of the white noise, density·√(rate/2) (rad/s, m/s²).
  double gyro_std() const noexcept { return gyro_std_; }
  double accel_std() const noexcept { return accel_std_; }
  const Params& params() const noexcept { return params_; }

 private:
  /// Draws the numbers of every tick before k, then measures tick k from its true motion.
  void measure(std::int64_t k, const trajectory::TrajectoryPoint& sensor) noexcept;
  /// One tick's draws: returns n_g, n_a through the arguments and advances the biases.
  void draw(Eigen::Vector3d& n_gyro, Eigen::Vector3d& n_accel) noexcept;

  Params params_;
  Eigen::Vector3d g_base_;
  Eigen::Quaterniond q_imu_sensor_;
  double gyro_std_, accel_std_, gyro_walk_std_, accel_walk_std_;
  RandomStream rng_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  std::int64_t next_tick_ = 0;  ///< the first tick not yet measured
  ImuSample sample_;
};

template <typename MotionAt>
const ImuSample& Imu::sample_at(double t, const MotionAt& sensor_at) {
  const std::int64_t k = tick(t);
  if (k >= next_tick_) measure(k, sensor_at(static_cast<double>(k) / params_.rate));
  return sample_;
}

}  // namespace loadcomp::sim
