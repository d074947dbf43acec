#pragma once
/// @file The demo: replay a log that carries its truth (loadcomp generate) and score it.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "loadcomp/cli/replay.hpp"

namespace loadcomp::cli {

struct DemoOptions {
  std::string in_path;             ///< a log with the truth columns of generate.hpp
  std::string out_dir = "report";  ///< created if missing; gets replay.csv and summary.txt
  double convergence_time = 1.0;   ///< s after the first row before errors are counted
  estimation::PoseDifferentiatorParams differentiator;
  /// Sanity bounds: an RMS error on any axis above these fails the demo. About 3× what the
  /// paper's tuning reaches on the bundled log at the paper's noise, so they catch a broken
  /// filter, not a retuned one.
  double max_rms_v = 0.005;  ///< m/s    (bundled log: 1.4e-3)
  double max_rms_a = 0.5;    ///< m/s²   (0.15)
  double max_rms_w = 0.01;   ///< rad/s  (2.8e-3)
  double max_rms_dw = 1.5;   ///< rad/s² (0.44)
};

/// Error of one quantity (v, a, ω or ω̇) per axis, over the compared rows.
struct ErrorStats {
  std::array<double, 3> rms{};        ///< of estimate − truth
  std::array<double, 3> max{};        ///< of |estimate − truth|
  std::array<double, 3> truth_rms{};  ///< of the truth, for scale
};

struct DemoResult {
  ReplayReport replay;
  std::string out_csv, summary_txt;
  std::uint64_t rows_compared = 0;
  std::array<ErrorStats, 4> errors;   ///< v (m/s), a (m/s²), ω (rad/s), ω̇ (rad/s²)
  std::vector<std::string> failures;  ///< what went wrong; empty when the demo passed
  bool passed() const noexcept { return failures.empty(); }
};

/// Replays options.in_path into <out_dir>/replay.csv, reads both files back, compares the
/// estimates with the truth after the convergence time, writes <out_dir>/summary.txt and
/// reports its steps on `progress`. Failures to meet the bounds, rejected rows, or an empty
/// comparison are recorded in DemoResult::failures; a malformed or unreadable file throws
/// (CsvError, std::runtime_error) as replay does.
DemoResult run_demo(const DemoOptions& options, std::ostream& progress);

/// The summary table: RMS and max error of v, a, ω, ω̇ per axis with units, rows rejected,
/// sign flips absorbed, step time, verdict.
void print_demo_summary(const DemoResult& result, const DemoOptions& options, std::ostream& out);

}  // namespace loadcomp::cli
