#pragma once
/// @file Simulated logs with their truth (what `loadcomp generate` writes), from the project's
/// own test trajectories.
///
/// The trajectory (trajectory::SinusoidTrajectory::standard or trajectory::MinimumJerkTrajectory::standard)
/// is the motion of the sensor frame. The log holds what a robot would report — the flange
/// pose, p_base_flange = p_base_sensor − R_base_flange·p_flange_sensor and
/// q_base_flange = q_base_sensor ⊗ q_flange_sensor⁻¹, with sim::PoseNoise added and the
/// quaternion's sign toggled every `flip_sign_every` rows — in the replay input columns
/// `t px py pz qw qx qy qz` (io/log_format.hpp), with `imu` the IMU's sample at the row's time
/// (a sim::Imu on the sensor at the log's rate with seed + 2000; mount, noise and biases from
/// imu_params), `imu_gx imu_gy imu_gz` (rad/s) `imu_ax imu_ay imu_az` (specific force, m/s²)
/// in the IMU's axes, followed by the exact derivatives of the sensor frame in the
/// replay output's frames: `true_vx true_vy true_vz true_ax … true_wx … true_dwx … true_dwz`,
/// then the F/T reading of a sim::FtSensor carrying the true load along the true motion of the
/// sensor frame, `fx fy fz tx ty tz` (N, N·m, sensor frame, in the `reading` convention, with
/// the sensor's noise, quantisation, offset and range clamp), and the true wrench that the
/// environment applies to the load, `true_contact_fx … true_contact_tz` (Eq. 30's sign; zero
/// without pushes).
///
/// `rest` s at the start pose come first (the rest that offset estimation needs), then the
/// trajectory starts smoothly through the time warp t' = τ(t): τ = 0 during the rest, then τ̇
/// rises from 0 to 1 over kStartRamp s along the minimum-jerk profile 10u³ − 15u⁴ + 6u⁵, then
/// τ̇ = 1. The truth follows exactly: v = v'τ̇, a = a'τ̇² + v'τ̈, ω = ω'τ̇, ω̇ = ω̇'τ̇² + ω'τ̈.
/// With rest = 0 the trajectory starts at t = 0 unchanged.
///
/// Pushes (push_every > 0): a human push every push_every s after the rest and the ramp, each
/// 2 s long with 0.3 s raised-cosine ramps, of push_force N along sensor x (alternating sign)
/// applied on the default cylinder's side at (0, 0.0575, 0.038) m in the sensor frame.
///
/// Rows are at t = i / rate, i = 0 … round(seconds·rate) − 1. The minimum-jerk moves take
/// about 5 s; a longer log repeats them, each repetition starting from the pose where the
/// previous one ended (every repetition starts and ends at rest, so the motion stays smooth).

#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "loadcomp/io/config.hpp"
#include "loadcomp/load/compensation.hpp"
#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/sim/imu.hpp"

namespace loadcomp::sim {

/// s, the smooth start after the rest (see above).
inline constexpr double kStartRamp = 1.0;

/// kExcitation: identification::ExcitationTrajectory with its default parameters (the sensor frame's
/// motion of `loadcomp excite`), lasting seconds − rest and simply delayed by the rest (it
/// starts at rest and smoothly by itself, so no time warp).
enum class TrajectoryKind { kSinusoid, kMinimumJerk, kExcitation };

/// "sinusoid" / "minjerk" / "excitation"; throws std::invalid_argument for anything else.
TrajectoryKind parse_trajectory_kind(std::string_view name);
std::string_view to_string(TrajectoryKind kind) noexcept;

struct GenerateOptions {
  TrajectoryKind trajectory = TrajectoryKind::kMinimumJerk;
  double seconds = 12.0;          ///< s, length of the log
  double rate = 500.0;            ///< Hz, the paper's control rate
  double noise_position = 1e-5;   ///< m, σ of the position noise (paper: 10 µm)
  double noise_rotation = 1e-5;   ///< rad, σ of the rotation noise, body axes
  std::uint64_t flip_sign_every = 0;  ///< rows between quaternion sign toggles; 0 = never
  std::uint64_t seed = 1;         ///< of the noise
  Pose flange_to_sensor;          ///< sensor frame in the flange frame (as in the config)
  double rest = 1.0;              ///< s at the start pose before the trajectory; ≥ 0
  /// The simulated F/T sensor: true load, gravity (base axes) and reading convention — by
  /// default (and with --config) the configuration's.
  load::InertialParameters load = io::default_load();
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s²
  load::ReadingConvention reading = load::ReadingConvention::kSensorOnLoad;
  /// N ×3, N·m ×3, clamp of the readings (sensor.range).
  Vector6d ft_range = (Vector6d() << 145.0, 145.0, 290.0, 5.0, 5.0, 5.0).finished();
  /// N ×3, N·m ×3, the sensor's offset F_o (reading sign): an untared sensor.
  Vector6d ft_offset = (Vector6d() << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02).finished();
  /// The readings' white noise (ft_noise_std) and ATI Mini45 quantisation; false: exact
  /// readings.
  bool ft_noise = true;
  /// N ×3, N·m ×3, σ of the readings' white noise (sim::FtSensorParams' default).
  Vector6d ft_noise_std = (Vector6d() << 0.03, 0.03, 0.03, 8e-4, 8e-4, 8e-4).finished();
  double push_every = 0.0;        ///< s between push starts; 0 = no pushes
  double push_force = 10.0;       ///< N, peak of each push
  bool imu = false;               ///< write the IMU columns (`--imu`)
  /// The IMU's mount, noise and biases; it runs at the log's rate with seed + 2000
  /// (imu_params.rate, .seed and .enabled are not read).
  ImuParams imu_params;

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

/// Writes the log; returns the number of data rows. Throws std::invalid_argument for invalid
/// options, std::runtime_error if the file cannot be written.
std::uint64_t generate_log(const GenerateOptions& options, const std::string& out_path);

}  // namespace loadcomp::sim
