#include "loadcomp/demo/report.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "text.hpp"

namespace loadcomp::demo {

namespace fs = std::filesystem;
using detail::bound_text;
using detail::fixed;
using detail::display_width;
using detail::num;
using detail::padded;

bool FigureOfMerit::ok() const noexcept {
  if (!std::isfinite(value)) return false;
  switch (bound) {
    case Bound::kAtMost: return value <= limit;
    case Bound::kAtLeast: return value >= limit;
    case Bound::kNone: break;
  }
  return true;
}

namespace {

/// The PNGs tools/plot_report.py draws, in report order.
constexpr const char* kFigures[] = {
    "fig3_angular_velocity.png", "fig4_angular_acceleration.png", "fig5_gyro.png", "fig6_free_motion.png",
    "identification_free_motion.png", "fig7_thresholds.png", "fig8_hand_guiding.png",
    "admittance_trajectory.png"};

/// Runs tools/plot_report.py; returns "" when every figure was drawn, else why not.
std::string draw_figures(const ReportOptions& o) {
  for (const char* f : kFigures) fs::remove(fs::path(o.out_dir) / f);
  if (o.plot_script.empty()) return "no plot script configured";
  if (!fs::exists(o.plot_script)) return o.plot_script + " not found";
  if (!fs::exists(o.python)) return o.python + " not found";
  const std::string log = (fs::path(o.out_dir) / "plot.log").string();
  const std::string cmd = "'" + o.python + "' '" + o.plot_script + "' '" + o.out_dir + "' > '" +
                          log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const int code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  if (code == 3) return "matplotlib is not installed for " + o.python + " (see " + log + ")";
  if (code != 0) return o.plot_script + " failed with status " + std::to_string(code) + " (see " + log + ")";
  for (const char* f : kFigures)
    if (!fs::exists(fs::path(o.out_dir) / f)) return std::string(f) + " was not drawn (see " + log + ")";
  return "";
}

/// figures_of_merit.csv: id, value, limit, bound (at_most, at_least, none), ok (1 or 0).
void write_merits_csv(const std::vector<FigureOfMerit>& merits, const std::string& path) {
  io::CsvWriter csv(path, {"id", "value", "limit", "bound", "ok"});
  for (const FigureOfMerit& m : merits) {
    csv.text(m.id);
    csv.number(m.value);
    csv.number(m.limit);
    csv.text(m.bound == FigureOfMerit::Bound::kAtMost    ? "at_most"
             : m.bound == FigureOfMerit::Bound::kAtLeast ? "at_least"
                                                         : "none");
    csv.number(m.ok() ? 1.0 : 0.0);
    csv.end_row();
  }
  csv.close();
}

}  // namespace

ReportResult run_report(const ReportOptions& options, std::ostream& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportResult result;
  fs::create_directories(options.out_dir);
  const ExperimentContext ctx{options.out_dir, options.quick, &progress};
  const int steps = 8;
  int step = 0;
  const auto banner = [&](const std::string& what) {
    progress << "[" << ++step << "/" << steps << "] " << what << "\n" << std::flush;
  };

  // 1. The bundled log (the "replay a log" example).
  banner("replay of " + (options.replay.in_path.empty() ? std::string("(none)") : options.replay.in_path));
  if (!options.replay.in_path.empty()) {
    ReplayScoreOptions replay = options.replay;
    replay.out_dir = options.out_dir;
    std::ostringstream quiet;
    result.replay = score_replay(replay, quiet);
    result.replay_ran = true;
    progress << "      " << result.replay.replay.rows_written << " rows -> replay.csv, summary.txt\n";
    for (const auto& f : result.replay.failures) result.failures.push_back("replay: " + f);
  }

  Experiments& e = result.experiments;
  banner("estimator_comparison (Fig. 3-4): Kalman filters vs KDL diff() vs diff()+FIR");
  e.estimators = run_estimator_comparison(ctx);
  banner("payload identification: excitation, RTS smoother, batch least squares");
  e.identification = run_identification(ctx);
  banner("free_motion (Fig. 6), replayed with the identified and with 2 % wrong parameters");
  const load::InertialParameters wrong = sim::perturbed(e.identification.truth, 0.02, 5);
  e.free_motion = run_free_motion(ctx, {e.identification.identified, wrong});
  banner("thresholds (Fig. 7): adaptive vs fixed");
  e.thresholds = run_thresholds(ctx);
  banner("hand_guiding (Fig. 8): closed loop, pushes and impacts");
  e.hand_guiding = run_hand_guiding(ctx);
  banner("heavy payloads: 1 kg and 25 kg hand guiding, pose only and with the loop's own command");
  e.heavy_payloads = run_heavy_payloads(ctx);

  result.merits = figures_of_merit(e);
  for (const FigureOfMerit& m : result.merits)
    if (!m.ok())
      result.failures.push_back(m.id + " = " + num(m.value) + " " + m.unit + " is outside its bound " + bound_text(m));

  banner("figures: " + options.python + " " + options.plot_script);
  result.figures_note = draw_figures(options);
  result.figures = result.figures_note.empty();
  progress << "      " << (result.figures ? "drawn" : "skipped: " + result.figures_note) << "\n";

  write_merits_csv(result.merits, (fs::path(options.out_dir) / "figures_of_merit.csv").string());
  result.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.report_md = (fs::path(options.out_dir) / "report.md").string();
  write_report_md(result, options, result.report_md);
  return result;
}

void print_report_summary(const ReportResult& result, std::ostream& out) {
  std::size_t width = display_width("figure of merit"), unit_width = display_width("unit");
  for (const FigureOfMerit& m : result.merits) {
    width = std::max(width, display_width(m.id));
    unit_width = std::max(unit_width, display_width(m.unit));
  }
  out << padded("figure of merit", width) << "  " << padded("value", 10, true) << "  "
      << padded("unit", unit_width) << "  bound\n";
  for (const FigureOfMerit& m : result.merits)
    out << padded(m.id, width) << "  " << padded(num(m.value, 4), 10, true) << "  "
        << padded(m.unit, unit_width) << "  " << bound_text(m) << (m.ok() ? "" : "   <-- FAIL")
        << "\n";
  out << "\nreport: " << result.report_md << " ("
      << (result.figures ? "with figures" : "figures skipped: " + result.figures_note) << ", "
      << fixed(result.elapsed, 1) << " s)\n";
  if (result.passed()) {
    out << "PASSED\n";
  } else {
    out << "FAILED\n";
    for (const auto& f : result.failures) out << "  - " << f << "\n";
  }
}

}  // namespace loadcomp::demo
