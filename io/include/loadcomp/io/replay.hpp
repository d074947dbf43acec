#pragma once
/// @file The replay of a log: a logged flange-pose trajectory through the PoseDifferentiator
/// (and, with the F/T reading, the ContactEstimator) into a table of estimates.
///
/// Input: a CSV log (csv.hpp, log_format.hpp) with the columns `t` (s), `px, py, pz` (m),
/// `qw, qx, qy, qz` — the flange pose in the robot base frame, quaternion of either sign — in
/// any order, among any others.
/// Output: one row per accepted input row with the same `t` (written exactly), then
/// `vx vy vz` (m/s) and `ax ay az` (m/s²) of the sensor origin in base axes, `wx wy wz` (rad/s)
/// and `dwx dwy dwz` (rad/s²) of the sensor frame in sensor axes, then `<name>_std` of each of
/// these twelve (√diag P of the filters), all with 9 significant digits.
///
/// Two kinds of bad rows, handled differently:
///  - a *malformed* row (wrong field count, a required field that is not a number) means the
///    file is not what it claims to be: replay stops, deletes the partial output and throws
///    CsvError naming the line and the column (the CLI exits with code 2);
///  - a *rejected* row parses but the differentiator refuses it (NaN or infinity, quaternion
///    not unit, time not increasing — the Status it returns): it is skipped, counted per reason
///    with its first line numbers, and the filters carry on. A row whose estimate came out
///    non-finite is skipped the same way, so the output never holds NaN.
///
/// Contact estimation: when the input also has ALL of `fx, fy, fz, tx, ty, tz` (the F/T reading,
/// N and N·m, sensor frame, in the configured reading convention), every accepted row also goes
/// through a contact::ContactEstimator fed with the differentiator's estimate of the same row,
/// and the output gains, after the columns above, `nc_*` (Eq. 28, the sensor's wrench on the
/// load), `contact_*` (Eq. 30, the environment's wrench on the load), `filtered_*`,
/// `threshold_*` (Eq. 32) and `human_*` (Eq. 33) for each of `fx fy fz tx ty tz`, then
/// `saturated` and `offset_ready` (0 or 1). Some but not all six columns: CsvError naming the
/// first missing one. Rows before the offset is known are written with nc_* and threshold_*
/// computed and contact_* … human_* zero (offset_ready 0). With offset estimation
/// (contact.offset_mode kEstimate), the first contact.offset_estimation.duration seconds must be at
/// rest without contact: otherwise replay throws std::runtime_error saying how long the robot
/// must rest and which threshold the row exceeded (contact::OffsetEstimator::refusal(); no
/// output file is left behind).
///
/// Reading, parsing and filtering run on the calling thread, formatting and writing on a second
/// one; the rows go across in preallocated blocks: nothing is allocated per row.

#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/io/log_format.hpp"

namespace loadcomp::io {

struct ReplayOptions {
  estimation::PoseDifferentiatorParams differentiator;  ///< the filters' tuning
  /// Used when the input has the wrench columns (io::Config::contact); with
  /// contact.offset_mode kTare the sensor was tared at the pose of the first accepted row.
  contact::ContactEstimatorParams contact = default_contact_params();
  /// Called from the calling thread after every few thousand rows and once at the end with
  /// (input bytes done, input file size). Optional.
  std::function<void(std::uint64_t bytes_done, std::uint64_t bytes_total)> progress;
};

/// Rows skipped for one reason.
struct RejectedRows {
  static constexpr std::size_t kLinesKept = 5;
  std::string reason;
  std::uint64_t count = 0;
  std::vector<std::uint64_t> first_lines;  ///< file line numbers (1-based) of the first few
};

struct ReplayReport {
  std::string in_path, out_path;
  std::uint64_t rows_read = 0;     ///< data rows parsed
  std::uint64_t rows_written = 0;  ///< rows_read − rows_rejected()
  std::uint64_t initializations = 0;  ///< first sample, plus restarts after gaps > max_dt
  std::uint64_t sign_flips = 0;  ///< accepted rows whose quaternion has the opposite sign of the previous one
  std::vector<RejectedRows> rejected;  ///< one entry per reason that occurred
  double elapsed = 0.0;           ///< s, wall time of the whole replay
  double step_time_mean = 0.0;    ///< s, PoseDifferentiator::update, mean
  double step_time_max = 0.0;     ///< s, PoseDifferentiator::update, worst
  bool contact = false;           ///< the input had the wrench columns
  std::uint64_t rows_before_offset = 0;  ///< written with zero contact outputs
  std::uint64_t rows_saturated = 0;      ///< written with saturated = 1 (human forced to 0)
  bool offset_known = false;      ///< the offset became known (false: the log ended first)
  double offset_time = 0.0;       ///< s, t of the row where the offset became known
  Vector6d offset = Vector6d::Zero();  ///< N, N·m: F_o used (reading sign)
  double contact_time_mean = 0.0;  ///< s, ContactEstimator::update, mean

  std::uint64_t rows_rejected() const noexcept;
};

/// Replays in_path into out_path (created or truncated). Throws CsvError for a missing column
/// or a malformed row (no output file is left behind), std::runtime_error when a file cannot
/// be read or written, std::invalid_argument for invalid differentiator parameters.
ReplayReport replay(const std::string& in_path, const std::string& out_path,
                    const ReplayOptions& options = {});

/// The human-readable summary: rows read, written, rejected per reason with first lines.
void print_summary(const ReplayReport& report, std::ostream& out);

}  // namespace loadcomp::io
