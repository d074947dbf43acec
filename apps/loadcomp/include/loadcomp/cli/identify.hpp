#pragma once
/// @file Payload identification from the command line: `loadcomp excite` writes an
/// exciting trajectory for the robot to run, `loadcomp identify` fits the load to the log of it.
///
/// excite: identification::ExcitationTrajectory is the motion of the SENSOR frame (its limits, workspace
/// and conditioning are the sensor frame's). A robot is commanded at its flange, so the file
/// holds the flange pose, p_base_flange = p_base_sensor − R_base_flange·p_flange_sensor,
/// q_base_flange = q_base_sensor ⊗ q_flange_sensor⁻¹, and the flange's derivatives (rigid
/// body, p_sensor_flange = −R_flange_sensorᵀ·p_flange_sensor):
///   v_f = v_s + R_bs(ω × p_sf),  a_f = a_s + R_bs(ω̇ × p_sf + ω × (ω × p_sf)),
///   ω_f = R_fs·ω,  ω̇_f = R_fs·ω̇   (ω, ω̇ the sensor frame's, sensor axes).
/// Columns: `t` (s), `px py pz` (m), `qw qx qy qz` (flange in base), `vx vy vz` (m/s),
/// `ax ay az` (m/s², flange origin, base axes), `wx wy wz` (rad/s), `dwx dwy dwz` (rad/s²,
/// flange axes). Rows at t = i / rate, i = 0 … round(duration·rate), the last one at rest.
///
/// identify: a log in the replay format (csv.hpp; `t px py pz qw qx qy qz` of the flange and
/// the F/T reading `fx fy fz tx ty tz`, all six required). The poses go through the zero-lag
/// estimation::smooth_pose_derivatives() with the configuration's differentiator (flange→sensor
/// included), and every accepted row whose reading is inside sensor.range feeds
/// identification::BatchIdentification (Φ and the offset F_o as unknowns, the configuration's reading
/// convention and gravity). The result is the `load` section of the configuration (mass, com,
/// inertia_com, uncertainty.absolute = sigma_factor·σ(Φ), uncertainty.relative = 0).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/identification/batch_identification.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/identification/excitation.hpp"

namespace loadcomp::cli {

// ---------------------------------------------------------------------------------------------
// excite

/// The excitation trajectory's columns after `t` and the pose (see the file comment).
inline constexpr std::array<std::string_view, 12> kExcitationRateColumns = {
    "vx", "vy", "vz", "ax", "ay", "az", "wx", "wy", "wz", "dwx", "dwy", "dwz"};

struct ExciteOptions {
  /// The sensor frame's trajectory: duration, centre, workspace, limits, seed (g_base: the
  /// configuration's gravity, for the conditioning).
  identification::ExcitationParams excitation;
  Pose flange_to_sensor;  ///< sensor frame in the flange frame (the configuration's)
  double rate = 500.0;    ///< Hz, rows per second of the file (the configuration's rate)

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

struct ExciteReport {
  identification::ExcitationReport excitation;  ///< the sensor frame's peaks and cond (16 unknowns)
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

// ---------------------------------------------------------------------------------------------
// identify

struct IdentifyOptions {
  estimation::PoseDifferentiatorParams differentiator;  ///< the configuration's (flange→sensor)
  /// Reading convention (sensor.reading), conditioning and excitation thresholds, weights.
  identification::IdentificationParams identification;
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², base axes
  /// N ×3, N·m ×3: rows with |reading_i| ≥ range_i (saturated) are left out of the fit.
  Vector6d sensor_range = (Vector6d() << 145.0, 145.0, 290.0, 5.0, 5.0, 5.0).finished();
  /// The written uncertainty.absolute is this many σ of Φ. σ from σ̂²(AᵀWA)⁻¹ assumes white
  /// residuals and is optimistic (the errors measured in tests/load are ≈ 2σ), hence 3.
  double sigma_factor = 3.0;

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

struct IdentifyReport {
  std::string in_path;
  std::uint64_t rows_read = 0;
  std::uint64_t rows_used = 0;       ///< samples of the fit
  std::uint64_t rows_rejected = 0;   ///< refused by the differentiator (NaN, bad quaternion, time)
  std::uint64_t rows_saturated = 0;  ///< a reading component at sensor.range
  double t_first = 0.0, t_last = 0.0;  ///< s, of the rows read
  identification::IdentificationResult result;
  /// Derived from Φ with first-order propagation of result.covariance: the centre of mass
  /// (m, sensor axes) and I_c's entries xx, xy, xz, yy, yz, zz (kg·m², sensor axes), and σ.
  Eigen::Vector3d com_std = Eigen::Vector3d::Zero();
  Vector6d inertia_com_std = Vector6d::Zero();

  bool ok() const noexcept { return result.status == identification::IdentificationStatus::kOk; }
};

/// Reads and fits the log. A log the data do not determine is not an exception: the report's
/// result.status says kIllConditioned / kNotExcited / kTooFewSamples (ok() false). Throws
/// CsvError for a missing column or a malformed row, std::runtime_error if the file cannot be
/// read, std::invalid_argument for invalid options.
IdentifyReport identify(const std::string& in_path, const IdentifyOptions& options);

/// The `load` section as YAML for io::parse_config, numbers written so that they read back to
/// the same doubles, with a comment header (source, fit quality, offset). Precondition: ok().
std::string load_yaml(const IdentifyReport& report, const IdentifyOptions& options);

/// Writes load_yaml() to path; throws std::runtime_error if it cannot.
void write_load_yaml(const IdentifyReport& report, const IdentifyOptions& options,
                     const std::string& path);

/// Rows, status, condition number, excitation, residual RMS per axis, consistency, the table
/// of Φ with σ (and the unconstrained fit), the derived com and I_c with σ, the offset. When
/// !ok(), what was not excited and what to do.
void print_identification_summary(const IdentifyReport& report, const IdentifyOptions& options,
                                  std::ostream& out);

}  // namespace loadcomp::cli
