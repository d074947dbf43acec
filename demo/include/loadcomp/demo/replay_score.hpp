#pragma once
/// @file The replay section of `loadcomp demo` (report.hpp runs the rest): replay a log that
/// carries its truth (sim::generate_log) and score the estimates against it.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "loadcomp/io/replay.hpp"

namespace loadcomp::demo {

struct ReplayScoreOptions {
  std::string in_path;             ///< a log with the truth columns of sim/generate.hpp
  std::string out_dir = "report";  ///< created if missing; gets replay.csv and summary.txt
  double convergence_time = 1.0;   ///< s after the first row before errors are counted
  estimation::PoseDifferentiatorParams differentiator;
  contact::ContactEstimatorParams contact = io::default_contact_params();  ///< as io::ReplayOptions
  /// Sanity bounds: an RMS error on any axis above these fails the demo. About 3× what the
  /// paper's filters reach on the bundled log at the paper's noise (the default reaches less),
  /// so they catch a broken filter, not a retuned one.
  double max_rms_v = 0.005;  ///< m/s    (bundled log, paper's filters: 1.4e-3; default 9.2e-4)
  double max_rms_a = 0.5;    ///< m/s²   (0.15; 0.081)
  double max_rms_w = 0.01;   ///< rad/s  (2.8e-3; 1.5e-3)
  double max_rms_dw = 1.5;   ///< rad/s² (0.44; 0.17)
  /// Contact (logs with the wrench columns), during free motion: no push for kSettle s, offset
  /// known, after the convergence time. RMS of contact − truth on any axis above these, or any
  /// nonzero human output (a false detection), fails the demo.
  double max_rms_contact_force = 0.5;    ///< N    (bundled log: see data/README.md)
  double max_rms_contact_torque = 0.02;  ///< N·m
  std::uint64_t max_false_detections = 0;
  static constexpr double kSettle = 1.0;  ///< s after a push before free motion counts
};

/// Residual of the contact outputs against the truth during free motion, per axis
/// fx fy fz tx ty tz (N, N·m).
struct ContactStats {
  bool present = false;               ///< the log had the wrench columns
  std::uint64_t rows = 0;             ///< free-motion rows compared
  Vector6d contact_rms = Vector6d::Zero(), contact_peak = Vector6d::Zero();  ///< contact − true_contact
  Vector6d human_rms = Vector6d::Zero(), human_peak = Vector6d::Zero();      ///< human − true_contact
  std::uint64_t false_detections = 0;  ///< free-motion rows with any human component ≠ 0
  std::uint64_t push_rows = 0, push_rows_detected = 0;  ///< rows with a true push; human ≠ 0
};

/// Error of one quantity (v, a, ω or ω̇) per axis, over the compared rows.
struct ErrorStats {
  Eigen::Vector3d rms = Eigen::Vector3d::Zero();        ///< of estimate − truth
  Eigen::Vector3d max = Eigen::Vector3d::Zero();        ///< of |estimate − truth|
  Eigen::Vector3d truth_rms = Eigen::Vector3d::Zero();  ///< of the truth, for scale
};

struct ReplayScore {
  io::ReplayReport replay;
  std::string out_csv, summary_txt;
  std::uint64_t rows_compared = 0;
  std::array<ErrorStats, 4> errors;   ///< v (m/s), a (m/s²), ω (rad/s), ω̇ (rad/s²)
  ContactStats contact;
  std::vector<std::string> failures;  ///< what went wrong; empty when the demo passed
  bool passed() const noexcept { return failures.empty(); }
};

/// Replays options.in_path into <out_dir>/replay.csv (io::replay), reads both files back,
/// compares the estimates with the truth after the convergence time, writes
/// <out_dir>/summary.txt and reports its steps on `progress`. Failures to meet the bounds,
/// rejected rows, or an empty comparison are recorded in ReplayScore::failures; a malformed or
/// unreadable file throws (io::CsvError, std::runtime_error) as io::replay does.
ReplayScore score_replay(const ReplayScoreOptions& options, std::ostream& progress);

/// The summary table: RMS and max error of v, a, ω, ω̇ per axis with units, rows rejected,
/// sign flips absorbed, step time, the contact section (free-motion residuals of contact and
/// human output, false detections), verdict.
void print_replay_score(const ReplayScore& result, const ReplayScoreOptions& options,
                        std::ostream& out);

}  // namespace loadcomp::demo
