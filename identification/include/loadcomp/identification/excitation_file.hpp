#pragma once
/// @file The excitation file: the trajectory of ExcitationTrajectory as the robot's flange must
/// run it (what `loadcomp excite` writes).
///
/// ExcitationTrajectory is the motion of the SENSOR frame (its limits, workspace and
/// conditioning are the sensor frame's). A robot is commanded at its flange, so the file
/// holds the flange pose, p_base_flange = p_base_sensor − R_base_flange·p_flange_sensor,
/// q_base_flange = q_base_sensor ⊗ q_flange_sensor⁻¹, and the flange's derivatives (rigid
/// body, p_sensor_flange = −R_flange_sensorᵀ·p_flange_sensor):
///   v_f = v_s + R_bs(ω × p_sf),  a_f = a_s + R_bs(ω̇ × p_sf + ω × (ω × p_sf)),
///   ω_f = R_fs·ω,  ω̇_f = R_fs·ω̇   (ω, ω̇ the sensor frame's, sensor axes).
/// Columns (io/log_format.hpp's kPoseColumns, then kEstimateColumns, of the flange):
/// `t` (s), `px py pz` (m), `qw qx qy qz` (flange in base), `vx vy vz` (m/s),
/// `ax ay az` (m/s², flange origin, base axes), `wx wy wz` (rad/s), `dwx dwy dwz` (rad/s²,
/// flange axes). Rows at t = i / rate, i = 0 … round(duration·rate), the last one at rest.

#include <cstdint>
#include <iosfwd>
#include <string>

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"
#include "loadcomp/identification/excitation.hpp"

namespace loadcomp::identification {

struct ExciteOptions {
  /// The sensor frame's trajectory: duration, centre, workspace, limits, seed (g_base: the
  /// configuration's gravity, for the conditioning).
  ExcitationParams excitation;
  Pose flange_to_sensor;  ///< sensor frame in the flange frame (the configuration's)
  double rate = 500.0;    ///< Hz, rows per second of the file (the configuration's rate)

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

struct ExciteReport {
  ExcitationReport excitation;  ///< the sensor frame's peaks and cond (16 unknowns)
  std::uint64_t rows = 0;
  double duration = 0.0;  ///< s
  /// Peaks of the flange frame over the written rows (they differ from the sensor frame's by
  /// the lever arm p_flange_sensor).
  double flange_peak_speed = 0.0, flange_peak_acceleration = 0.0;  ///< m/s, m/s²
  Eigen::Vector3d sensor_min = Eigen::Vector3d::Zero(), sensor_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d flange_min = Eigen::Vector3d::Zero(), flange_max = Eigen::Vector3d::Zero();
};

/// Builds the trajectory (a few seconds: the candidates' search) and writes it. Throws
/// std::invalid_argument for invalid options, std::runtime_error if the file cannot be written.
ExciteReport write_excitation(const ExciteOptions& options, const std::string& out_path);

/// Duration, peaks against the limits, workspace, condition number.
void print_excitation_summary(const ExciteReport& report, const ExciteOptions& options,
                              std::ostream& out);

}  // namespace loadcomp::identification
