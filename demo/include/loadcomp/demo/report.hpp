#pragma once
/// @file `loadcomp demo`: runs the paper's experiments (Sec. V, Fig. 3–8) and payload
/// identification on the simulator (experiments.hpp), scores them against its ground truth and
/// writes a report folder: report.md, one CSV per experiment, figures_of_merit.csv and the PNG
/// figures that tools/plot_report.py draws from the CSVs. See docs/demo.md.

#include <iosfwd>
#include <string>
#include <vector>

#include "loadcomp/demo/experiments.hpp"
#include "loadcomp/demo/replay_score.hpp"

namespace loadcomp::demo {

struct ReportOptions {
  std::string out_dir = "report";  ///< created if missing
  bool quick = false;              ///< shorter runs (tests): fewer seconds per scenario
  /// tools/plot_report.py; empty: no figures. Run as `<python> <plot_script> <out_dir>`.
  std::string plot_script;
  std::string python = "/usr/bin/python3";
  /// The "replay a log" section (the bundled example log); its out_dir is replaced by out_dir.
  /// in_path empty: the section is left out.
  ReplayScoreOptions replay;
};

/// One figure of merit with its sanity bound. A value outside the bound fails the demo.
struct FigureOfMerit {
  enum class Bound { kNone, kAtMost, kAtLeast };
  std::string id;       ///< short, stable key, e.g. "estimators.kf.domega.rms"
  std::string what;     ///< human-readable
  double value = 0.0;
  std::string unit;
  Bound bound = Bound::kNone;
  double limit = 0.0;
  std::string paper;    ///< what the paper reports, if anything
  bool ok() const noexcept;
};

/// The experiments' results, in the report's order.
struct Experiments {
  EstimatorComparison estimators;
  Identification identification;
  /// model_residuals: [0] with the identified Φ, [1] with the true Φ perturbed by 2 %.
  FreeMotion free_motion;
  Thresholds thresholds;
  HandGuiding hand_guiding;
  HeavyPayloads heavy_payloads;
};

struct ReportResult {
  Experiments experiments;
  std::vector<FigureOfMerit> merits;
  std::vector<std::string> failures;  ///< bounds missed and other problems; empty: passed
  bool figures = false;               ///< the PNGs were drawn
  std::string figures_note;           ///< why not, when !figures
  std::string report_md;              ///< path
  ReplayScore replay;
  bool replay_ran = false;
  double elapsed = 0.0;               ///< s, wall clock
  bool passed() const noexcept { return failures.empty(); }
};

/// Runs every experiment (progress on `progress`), writes the report folder and returns the
/// figures of merit. Throws on unwritable files and malformed replay input (as score_replay).
ReportResult run_report(const ReportOptions& options, std::ostream& progress);

/// The figures of merit of the experiments with their sanity bounds (docs/demo.md gives their
/// rationale); the same bounds with --quick.
std::vector<FigureOfMerit> figures_of_merit(const Experiments& experiments);

/// Writes report.md for a result whose experiments, merits, figures and replay are filled in.
/// Throws std::runtime_error if the file cannot be written.
void write_report_md(const ReportResult& result, const ReportOptions& options,
                     const std::string& path);

/// The figures of merit as a text table, then PASSED or FAILED with the failures.
void print_report_summary(const ReportResult& result, std::ostream& out);

}  // namespace loadcomp::demo
