#pragma once
/// @file Payload identification from a logged CSV file (what `loadcomp identify` does).
///
/// The log is in the replay format (io/log_format.hpp): `t px py pz qw qx qy qz` of the flange
/// and the F/T reading `fx fy fz tx ty tz`, all six required, named and in the units of
/// IdentifyOptions::log. The poses go through the
/// zero-lag estimation::smooth_pose_derivatives() with the configuration's differentiator
/// (flange→sensor included), and every accepted row whose reading is inside sensor.range feeds
/// BatchIdentification (Φ and the offset F_o as unknowns, the configuration's reading
/// convention and gravity). The result is the `load` section of the configuration (mass, com,
/// inertia_com, uncertainty.absolute = sigma_factor·σ(Φ), uncertainty.relative = 0), written by
/// io::format_load_section.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/identification/batch_identification.hpp"

namespace loadcomp::identification {

struct IdentifyOptions {
  estimation::PoseDifferentiatorParams differentiator;  ///< the configuration's (flange→sensor)
  /// Reading convention (sensor.reading), conditioning and excitation thresholds, weights.
  IdentificationParams identification;
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², base axes
  /// N ×3, N·m ×3: rows with |reading_i| ≥ range_i (saturated) are left out of the fit.
  Vector6d sensor_range = (Vector6d() << 145.0, 145.0, 290.0, 5.0, 5.0, 5.0).finished();
  /// The written uncertainty.absolute is this many σ of Φ. σ from σ̂²(AᵀWA)⁻¹ assumes white
  /// residuals and is optimistic (the errors measured in tests/load are ≈ 2σ), hence 3.
  double sigma_factor = 3.0;
  /// true: the weights' σ (identification.reading_std) are measured on the log's first rest
  /// (rest_std); identification.reading_std stays when the log has none. false: they are
  /// identification.reading_std (`--reading-std`).
  bool reading_std_from_rest = true;
  /// s: the shortest first rest whose readings give the weights' σ.
  double min_rest = 0.4;
  io::LogFormat log;  ///< the log's column names, units and orientation convention
  /// Called while the log is read (bytes read so far, file size); may be empty.
  std::function<void(std::uint64_t bytes_done, std::uint64_t bytes_total)> progress;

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
  IdentificationResult result;
  /// N ×3, N·m ×3: the weights' σ of the fit, and where they come from ("the rest window
  /// 0 .. 1 s (500 rows)", "--reading-std", or the default's and why the log gave none).
  Vector6d reading_std = Vector6d::Zero();
  std::string reading_std_source;
  /// σ of the centre of mass (m, sensor axes) and of I_c's xx, xy, xz, yy, yz, zz (kg·m²),
  /// from result.covariance (derived_std); zero unless ok().
  DerivedStd derived;

  bool ok() const noexcept { return result.status == IdentificationStatus::kOk; }
};

/// The reading's σ over the log's first rest (rest_std).
struct RestStd {
  Vector6d std = Vector6d::Zero();
  std::uint64_t rows = 0;
  double seconds = 0.0;
};
/// The σ of each reading component over the log's first rest: the rows from the first on that
/// the differentiator accepted while the smoothed |v| ≤ 5 mm/s and |ω| ≤ 0.01 rad/s,
///   σ_i = √(Σ_k (r_i[k+1] − r_i[k])² / (2·(n − 1))),
/// of first differences, so that a slow drift (the offset, gravity's share as the motion
/// begins) does not count. Zero σ and rows with fewer than two rows at rest.
RestStd rest_std(const estimation::PoseDerivativeTrack& track, const std::vector<Vector6d>& readings);

/// Reads and fits the log. A log the data do not determine is not an exception: the report's
/// result.status says kIllConditioned / kNotExcited / kTooFewSamples (ok() false). Throws
/// io::CsvError for a missing column or a malformed row, std::runtime_error if the file cannot be
/// read, std::invalid_argument for invalid options.
IdentifyReport identify_log(const std::string& in_path, const IdentifyOptions& options);

/// The `load` section as YAML for io::parse_config (io::format_load_section: numbers that read
/// back to the same doubles), with a comment header (source, fit quality, offset). Throws
/// std::logic_error unless ok().
std::string load_yaml(const IdentifyReport& report, const IdentifyOptions& options);

/// Writes load_yaml() to path; throws std::runtime_error if it cannot.
void write_load_yaml(const IdentifyReport& report, const IdentifyOptions& options,
                     const std::string& path);

/// Rows, status, condition number, excitation, residual RMS per axis, consistency, the table
/// of Φ with σ (and the unconstrained fit), the derived com and I_c with σ, the offset. When
/// !ok(), what was not excited and what to do.
void print_identification_summary(const IdentifyReport& report, const IdentifyOptions& options,
                                  std::ostream& out);

}  // namespace loadcomp::identification
