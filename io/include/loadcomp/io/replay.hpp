#pragma once
/// @file The replay of a log: a logged flange-pose trajectory through the PoseDifferentiator
/// (and, with the F/T reading, the ContactEstimator) into a table of estimates.
///
/// Input: a CSV log (csv.hpp, log_format.hpp) with the columns `t` (s), `px, py, pz` (m),
/// `qw, qx, qy, qz` — the flange pose in the robot base frame, quaternion of either sign — in
/// any order, among any others; or the same in another LogFormat (names, units, zyx angles).
/// Output: one row per accepted input row with the same `t` (written exactly), then
/// `vx vy vz` (m/s) and `ax ay az` (m/s²) of the sensor origin in base axes, `wx wy wz` (rad/s)
/// and `dwx dwy dwz` (rad/s²) of the sensor frame in sensor axes, then `<name>_std` of each of
/// these twelve (the published σ, differentiator.sigma), all with 9 significant digits.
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
/// Logs from real robots: names, units and angles are converted as each row is read
/// (ReplayOptions::log); the log's rate (median time step of its first
/// kRateRows rows) must match the configured one (RateMismatch) unless adapted to; motion beyond
/// PlausibilityLimits and filter restarts are reported, not refused (the caller decides).
///
/// Reading, parsing and filtering run on the calling thread, formatting and writing on a second
/// one; the rows go across in preallocated blocks: nothing is allocated per row.

#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <stdexcept>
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

/// Limits beyond any industrial robot's motion: a log exceeding them has wrong units or a broken
/// pose stream. Each row counts at most once per limit, after the differentiator's start-up.
struct PlausibilityLimits {
  double max_speed = 10.0;              ///< m/s, |v| of the sensor origin
  double max_acceleration = 200.0;      ///< m/s², |a| of the sensor origin
  double max_angular_speed = 20.0;      ///< rad/s, |ω|
  double max_orientation_step = 0.35;   ///< rad (20°), rotation between consecutive rows
};

struct ReplayOptions {
  estimation::PoseDifferentiatorParams differentiator;  ///< the filters' tuning
  /// The log's column names, units and orientation convention (log_format.hpp), converted to
  /// loadcomp's as each row is read.
  LogFormat log;
  /// The log's rate, 1 / (median Δt of its first kRateRows rows), must be within this relative
  /// tolerance of 1 / differentiator.nominal_dt; otherwise replay throws RateMismatch, unless
  /// adapt_rate: then the filters and the low-pass run at the measured rate.
  double rate_tolerance = 0.1;
  bool adapt_rate = false;
  PlausibilityLimits plausibility;
  /// A log with the IMU columns imu_gx … imu_az and differentiator.imu not enabled: true fuses
  /// them with differentiator.imu's settings at the log's rate (by default a BMI088-class IMU
  /// at the sensor origin in sensor axes), and an ekf orientation filter becomes the eskf;
  /// false ignores them (the configuration said `differentiator.imu.enabled: false`).
  bool imu_from_columns = true;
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

/// Rows that exceeded one plausibility limit.
struct ImplausibleRows {
  std::string what;  ///< "|v| > 10 m/s", …
  std::uint64_t count = 0;
  std::uint64_t first_line = 0;
  double worst = 0.0;  ///< the largest value seen, in the limit's unit
  double limit = 0.0;  ///< the limit exceeded (m/s, m/s², rad/s or rad)
};

struct ReplayReport {
  std::string in_path, out_path;
  /// The log's columns read, by their header names: t and the pose, then the wrench, the
  /// reference and the IMU's if read.
  std::vector<std::string> columns;
  double measured_rate = 0.0;     ///< Hz, 1 / median Δt of the first rows (0: fewer than 2)
  double configured_rate = 0.0;   ///< Hz, 1 / differentiator.nominal_dt as configured
  bool rate_adapted = false;      ///< the filters ran at measured_rate
  /// t of every filter restart after the first sample (gaps > max_dt, time going back), up to
  /// kRestartsKept; initializations counts them all.
  static constexpr std::size_t kRestartsKept = 20;
  std::vector<double> restart_times;
  std::vector<ImplausibleRows> implausible;  ///< one entry per limit exceeded
  std::uint64_t rows_read = 0;     ///< data rows parsed
  std::uint64_t rows_written = 0;  ///< rows_read − rows_rejected()
  std::uint64_t initializations = 0;  ///< first sample, plus restarts after gaps > max_dt
  std::uint64_t sign_flips = 0;  ///< accepted rows whose quaternion has the opposite sign of the previous one
  std::vector<RejectedRows> rejected;  ///< one entry per reason that occurred
  double elapsed = 0.0;           ///< s, wall time of the whole replay
  double step_time_mean = 0.0;    ///< s, PoseDifferentiator::update, mean
  double step_time_max = 0.0;     ///< s, PoseDifferentiator::update, worst
  bool contact = false;           ///< the input had the wrench columns
  /// The servo model took the reference columns (differentiator.servo.enabled).
  bool references = false;
  /// Rows whose reference was not used: non-finite, not a unit quaternion, or older than the last.
  std::uint64_t references_ignored = 0;
  /// The IMU columns were fused; imu_from_columns switched the IMU on for them.
  bool imu = false, imu_from_columns = false;
  /// Rows whose IMU sample was not used: partly empty or non-finite, or not after the last.
  std::uint64_t imu_ignored = 0;
  std::uint64_t rows_before_offset = 0;  ///< written with zero contact outputs
  std::uint64_t rows_saturated = 0;      ///< written with saturated = 1 (human forced to 0)
  bool offset_known = false;      ///< the offset became known (false: the log ended first)
  double offset_time = 0.0;       ///< s, t of the row where the offset became known
  Vector6d offset = Vector6d::Zero();  ///< N, N·m: F_o used (reading sign)
  double contact_time_mean = 0.0;  ///< s, ContactEstimator::update, mean

  std::uint64_t rows_rejected() const noexcept;
  /// The share of rows_read whose pose was refused (every reason but kNoReading: rows without
  /// an F/T reading, as a recording has before its sensor streams, are not dropped poses).
  double pose_rejected_share() const noexcept;
  std::uint64_t rows_implausible() const noexcept;  ///< over all limits (a row may count twice)
};

/// The rejection reason of a row whose F/T reading is not finite (none that cycle).
inline constexpr std::string_view kNoReading = "non-finite wrench";

/// Rows the rate is measured over.
inline constexpr std::size_t kRateRows = 1000;

/// The log's rate differs from the configured one (ReplayOptions::rate_tolerance).
class RateMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Replays in_path into out_path (created or truncated). Throws CsvError for a missing column,
/// a malformed row or a log without data rows, RateMismatch (both: no output file is left
/// behind), std::runtime_error when a file cannot be read or written, std::invalid_argument for
/// invalid parameters.
ReplayReport replay(const std::string& in_path, const std::string& out_path,
                    const ReplayOptions& options = {});

/// The human-readable summary: rows read, written, rejected per reason with first lines.
void print_summary(const ReplayReport& report, std::ostream& out);

}  // namespace loadcomp::io
