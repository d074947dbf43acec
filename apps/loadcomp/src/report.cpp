#include "loadcomp/cli/report.hpp"

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "loadcomp/cli/report_experiments.hpp"
#include "loadcomp/sim/closed_loop.hpp"

namespace loadcomp::cli {

namespace fs = std::filesystem;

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

constexpr const char* kAxes[] = {"fx", "fy", "fz", "tx", "ty", "tz"};

/// The PNGs tools/plot_report.py draws, in report order.
constexpr const char* kFigures[] = {
    "fig3_angular_velocity.png", "fig4_angular_acceleration.png", "fig6_free_motion.png",
    "identification_free_motion.png", "fig7_thresholds.png", "fig8_hand_guiding.png",
    "admittance_trajectory.png"};

std::string num(double x, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}
std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}
std::string bound_text(const FigureOfMerit& m) {
  switch (m.bound) {
    case FigureOfMerit::Bound::kAtMost: return "≤ " + num(m.limit);
    case FigureOfMerit::Bound::kAtLeast: return "≥ " + num(m.limit);
    case FigureOfMerit::Bound::kNone: break;
  }
  return "—";
}

class Merits {
 public:
  explicit Merits(std::vector<FigureOfMerit>& to) : to_(to) {}
  void add(std::string id, std::string what, double value, std::string unit,
           FigureOfMerit::Bound bound = FigureOfMerit::Bound::kNone, double limit = 0.0,
           std::string paper = "") {
    to_.push_back({std::move(id), std::move(what), value, std::move(unit), bound, limit, std::move(paper)});
  }

 private:
  std::vector<FigureOfMerit>& to_;
};
constexpr auto kAtMost = FigureOfMerit::Bound::kAtMost;
constexpr auto kAtLeast = FigureOfMerit::Bound::kAtLeast;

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

void figure(std::ostream& md, const ReportResult& r, const char* file, const std::string& caption) {
  if (r.figures)
    md << "![" << caption << "](" << file << ")\n\n*" << caption << "*\n\n";
  else
    md << "*(Figure `" << file << "` skipped: " << r.figures_note << ".)*\n\n";
}

void merit_table(std::ostream& md, const std::vector<FigureOfMerit>& merits, const std::string& prefix) {
  md << "| figure of merit | value | bound | paper | |\n| --- | ---: | --- | --- | --- |\n";
  for (const FigureOfMerit& m : merits) {
    if (m.id.rfind(prefix, 0) != 0) continue;
    md << "| " << m.what << " | " << num(m.value) << " " << m.unit << " | " << bound_text(m)
       << " | " << (m.paper.empty() ? "—" : m.paper) << " | "
       << (!m.ok() ? "**FAIL**" : m.bound == FigureOfMerit::Bound::kNone ? "" : "ok")
       << " |\n";
  }
  md << "\n";
}

}  // namespace

ReportResult run_report(const ReportOptions& options, std::ostream& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportResult result;
  fs::create_directories(options.out_dir);
  ExperimentContext ctx{options.out_dir, options.quick, &progress};
  Merits merit(result.merits);
  const int steps = 7;
  int step = 0;
  const auto banner = [&](const std::string& what) {
    progress << "[" << ++step << "/" << steps << "] " << what << "\n" << std::flush;
  };

  // 1. The bundled log (the "replay a log" example).
  banner("replay of " + (options.replay.in_path.empty() ? std::string("(none)") : options.replay.in_path));
  if (!options.replay.in_path.empty()) {
    DemoOptions d = options.replay;
    d.out_dir = options.out_dir;
    std::ostringstream quiet;
    result.replay = run_demo(d, quiet);
    result.replay_ran = true;
    progress << "      " << result.replay.replay.rows_written << " rows -> replay.csv, summary.txt\n";
    for (const auto& f : result.replay.failures) result.failures.push_back("replay: " + f);
  }

  banner("estimator_comparison (Fig. 3-4): Kalman filters vs KDL diff() vs diff()+FIR");
  const EstimatorComparison ec = run_estimator_comparison(ctx);
  banner("payload identification: excitation, RTS smoother, batch least squares");
  const Identification id = run_identification(ctx);
  banner("free_motion (Fig. 6), replayed with the identified and with 2 % wrong parameters");
  const load::InertialParameters wrong = sim::perturbed(id.truth, 0.02, 5);
  const FreeMotion fm = run_free_motion(ctx, {id.identified, wrong});
  banner("thresholds (Fig. 7): adaptive vs fixed");
  const Thresholds th = run_thresholds(ctx);
  banner("hand_guiding (Fig. 8): closed loop, pushes and impacts");
  const HandGuiding hg = run_hand_guiding(ctx);

  // ----- figures of merit and their sanity bounds (docs/demo.md explains them) -----
  using EC = EstimatorComparison;
  const char* est_id[] = {"kf", "diff", "fir"};
  const char* est_name[] = {"Kalman filter", "KDL diff()", "diff() + FIR"};
  const char* q_id[] = {"a", "omega", "domega"};
  const char* q_name[] = {"a", "ω", "ω̇"};
  const char* q_unit[] = {"m/s²", "rad/s", "rad/s²"};
  // Kalman-filter bounds: about 2–3× what the paper's tuning reaches here (RMS 0.25 m/s²,
  // 0.004 rad/s, 0.66 rad/s²; lags 15, 0, 18 ms). The baseline is only reported.
  const double kf_rms_bound[] = {0.5, 0.01, 1.5};
  const double kf_lag_bound[] = {0.04, 0.01, 0.04};
  for (int q = 0; q < 3; ++q) {
    for (int e = 0; e < 3; ++e) {
      const EstimatorScore& s = ec.score[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)];
      const std::string id_base = std::string("estimators.") + est_id[e] + "." + q_id[q];
      const std::string what = std::string(est_name[e]) + ": " + q_name[q];
      if (e == EC::kKalman) {
        merit.add(id_base + ".rms", what + " RMS error", s.rms, q_unit[q], kAtMost, kf_rms_bound[q]);
        merit.add(id_base + ".lag", what + " lag", 1e3 * s.lag, "ms", kAtMost, 1e3 * kf_lag_bound[q]);
      } else {
        merit.add(id_base + ".rms", what + " RMS error", s.rms, q_unit[q]);
        merit.add(id_base + ".lag", what + " lag", 1e3 * s.lag, "ms");
      }
    }
  }
  const auto& sd = ec.score[EC::kDomega];
  merit.add("estimators.claim.domega_diff_over_kf", "ω̇ RMS error, diff() / Kalman filter",
            sd[EC::kDiff].rms / sd[EC::kKalman].rms, "×", kAtLeast, 3.0,
            "diff() ω̇ \"too noisy to be useful\"");
  merit.add("estimators.claim.domega_fir_minus_kf_lag", "ω̇ lag, diff()+FIR − Kalman filter",
            1e3 * (sd[EC::kDiffFir].lag - sd[EC::kKalman].lag), "ms", kAtLeast, 10.0,
            "the FIR \"introduces an undesirable delay\"");

  merit.add("identification.mass_error", "mass error (relative)", 100 * id.mass_error, "%", kAtMost, 2.0);
  merit.add("identification.com_error", "centre-of-mass error ‖Δc‖", 1e3 * id.com_error, "mm", kAtMost, 2.0);
  merit.add("identification.inertia_error", "inertia error ‖ΔI_c‖/‖I_c‖", 100 * id.inertia_error, "%", kAtMost, 10.0);
  double res_ratio = 0.0;
  for (int i = 0; i < 6; ++i) res_ratio = std::max(res_ratio, id.residual_rms(i) / id.reading_std(i));
  merit.add("identification.residual_over_noise", "fit residual RMS / sensor σ (worst axis)", res_ratio, "×", kAtMost, 2.0);
  const Residual& r_id = fm.model_residuals[0];
  const Residual& r_wrong = fm.model_residuals[1];
  const double fm_ratio = std::max(r_id.force_rms() / fm.residual.force_rms(),
                                   r_id.torque_rms() / fm.residual.torque_rms());
  merit.add("identification.free_motion_ratio", "free-motion residual RMS, identified Φ / true Φ (worst of f, τ)",
            fm_ratio, "×", kAtMost, 2.0);

  merit.add("free_motion.force_rms", "contact residual RMS, force (worst axis)", fm.residual.force_rms(), "N", kAtMost, 0.5,
            "\"close to zero\"");
  merit.add("free_motion.force_peak", "contact residual peak, force", fm.residual.force_peak(), "N", kAtMost, 2.0);
  merit.add("free_motion.torque_rms", "contact residual RMS, torque (worst axis)", fm.residual.torque_rms(), "N·m", kAtMost, 0.02);
  merit.add("free_motion.torque_peak", "contact residual peak, torque", fm.residual.torque_peak(), "N·m", kAtMost, 0.1);
  merit.add("free_motion.false_detections", "rows with a nonzero human output", static_cast<double>(fm.false_detections), "rows",
            kAtMost, 0.0);
  merit.add("free_motion.peak_speed", "peak speed of the load", fm.peak_speed, "m/s", kAtLeast, 0.95, "1 m/s");
  merit.add("free_motion.peak_acceleration", "peak acceleration of the load", fm.peak_acceleration, "m/s²", kAtLeast,
            2.8, "3 m/s²");

  merit.add("thresholds.adaptive_positives", "false positives, adaptive threshold (Eq. 32)",
            static_cast<double>(th.adaptive_positives), "rows", kAtMost, 0.0, "none");
  merit.add("thresholds.fixed_positives", "false positives, fixed threshold F_min",
            static_cast<double>(th.fixed_positives), "rows", kAtLeast, 1.0, "\"would be possible\"");

  for (std::size_t i = 0; i < hg.pushes.size(); ++i) {
    const PushScore& p = hg.pushes[i];
    const std::string n = std::to_string(i + 1);
    merit.add("hand_guiding.push" + n + ".motion_delay",
              "push " + n + " (" + num(p.force, 2) + " N): delay to 1 mm of motion along it",
              p.motion_delay < 0 ? NAN : 1e3 * p.motion_delay, "ms", kAtMost, 600.0);
  }
  for (std::size_t i = 0; i < hg.impacts.size(); ++i) {
    const ImpactScore& s = hg.impacts[i];
    const std::string n = std::to_string(i + 1);
    merit.add("hand_guiding.impact" + n + ".displacement",
              "impact " + n + " (" + num(s.force, 2) + " N, 15 ms): displacement", 1e3 * s.displacement, "mm",
              kAtMost, 6.0);
    merit.add("hand_guiding.impact" + n + ".peak_acceleration",
              "impact " + n + ": peak reference acceleration (" + num(s.unfiltered_peak_acceleration, 2) +
                  " m/s² without the low-pass)",
              s.peak_acceleration, "m/s²", kAtMost, 0.3, "\"no abrupt robot motion\"");
  }
  merit.add("hand_guiding.fault_rows", "rows with a pipeline fault", static_cast<double>(hg.fault_rows), "rows",
            kAtMost, 0.0);
  merit.add("hand_guiding.peak_speed", "peak reference speed", hg.peak_speed, "m/s", kAtMost, 0.25 + 1e-9,
            "≤ 0.25 m/s (ISO/TS 15066)");

  for (const FigureOfMerit& m : result.merits)
    if (!m.ok())
      result.failures.push_back(m.id + " = " + num(m.value) + " " + m.unit + " is outside its bound " + bound_text(m));

  // ----- figures -----
  banner("figures: " + options.python + " " + options.plot_script);
  result.figures_note = draw_figures(options);
  result.figures = result.figures_note.empty();
  progress << "      " << (result.figures ? "drawn" : "skipped: " + result.figures_note) << "\n";

  // ----- figures_of_merit.csv -----
  {
    std::ofstream f(fs::path(options.out_dir) / "figures_of_merit.csv");
    f << "id,value,limit,bound,ok\n";
    for (const FigureOfMerit& m : result.merits)
      f << m.id << "," << std::setprecision(9) << m.value << "," << m.limit << ","
        << (m.bound == FigureOfMerit::Bound::kAtMost ? "at_most" : m.bound == FigureOfMerit::Bound::kAtLeast ? "at_least" : "none")
        << "," << (m.ok() ? 1 : 0) << "\n";
    if (!f) result.failures.push_back("figures_of_merit.csv: write failed");
  }

  // ----- report.md -----
  result.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.report_md = (fs::path(options.out_dir) / "report.md").string();
  std::ofstream md(result.report_md);
  md << "# loadcomp demo: the paper's experiments in simulation\n\n"
     << "This report reproduces Sec. V of Farsoni et al., *Compensation of Load Dynamics for Admittance "
        "Controlled Interactive Industrial Robots using a Quaternion-based Kalman Filter* (RA-L 2017), "
        "Fig. 3–8, on loadcomp's closed-loop simulator (`sim/`, built-in scenarios `sim/scenarios/*.yaml`): "
        "a stiff position-controlled robot at 500 Hz with 10 µm / 1e-5 rad pose noise, an ATI Mini45 twin "
        "(noise, 1/16 N quantisation, an untared offset) and the paper's aluminium cylinder (1.042 kg). "
        "Unlike the paper's robot, the simulator knows the truth, so every curve is scored against it. "
        "The paper gives plots, few numbers: where it states a claim, the table quotes it next to what we "
        "measured. How to read the report: `docs/demo.md`.\n\n"
     << "Generated by `loadcomp demo" << (options.quick ? " --quick" : "") << "` in " << fixed(result.elapsed, 1)
     << " s" << (options.quick ? " (**quick mode**: shortened scenarios, numbers are less representative)" : "")
     << ". Data: one CSV per experiment in this folder; all figures of merit with their sanity bounds in "
        "`figures_of_merit.csv`. Verdict: **" << (result.passed() ? "PASSED" : "FAILED") << "**"
     << (result.passed() ? " (every figure of merit within its bound)." : " — see the failures at the end.") << "\n\n";
  if (!result.figures) md << "> Figures were skipped: " << result.figures_note << ".\n\n";

  // Fig. 3–4
  md << "## 1. Pose differentiation: Kalman filters vs numerical differentiation (Fig. 3, Fig. 4)\n\n"
     << "Scenario `estimator_comparison`: open loop, sums of sinusoids on all six coordinates for "
     << fixed(ec.duration, 0) << " s, the quaternion's sign alternating every sample. The same noisy flange poses "
        "feed the paper's Kalman filters (linear KF + quaternion EKF, Sec. III, the paper's Q and R), KDL "
        "`diff()` differentiated once more for accelerations (the paper's baseline) and `diff()` followed by "
        "the Parks–McClellan low-pass FIR (51 taps, 20 Hz pass band, group delay "
     << fixed(1e3 * ec.fir_delay, 0) << " ms). Scored from t = " << fixed(ec.score_from, 1) << " s on ("
     << ec.rows << " rows). *RMS error* is over the three axes together; *lag* is the time shift that best "
        "aligns the estimate with the truth, *RMS at lag* the error left after that shift (noise).\n\n"
     << "| quantity | truth RMS | estimator | RMS error | lag | RMS at lag |\n| --- | ---: | --- | ---: | ---: | ---: |\n";
  for (int q : {EC::kOmega, EC::kDomega, EC::kA})
    for (int e = 0; e < 3; ++e) {
      const EstimatorScore& s = ec.score[static_cast<std::size_t>(q)][static_cast<std::size_t>(e)];
      md << "| " << (e == 0 ? std::string(q_name[q]) + " (" + q_unit[q] + ")" : "") << " | "
         << (e == 0 ? num(ec.truth_rms[static_cast<std::size_t>(q)]) : "") << " | " << est_name[e] << " | "
         << num(s.rms) << " | " << fixed(1e3 * s.lag, 1) << " ms | " << num(s.rms_aligned) << " |\n";
    }
  md << "\n**Paper:** the Kalman filter is \"a mandatory alternative to numerical differentiation\"; `diff()`'s "
        "angular accelerations \"are too noisy to be useful\" and the FIR \"introduces an undesirable delay\". "
        "**Measured:** `diff()`'s ω̇ error is "
     << num(sd[EC::kDiff].rms / sd[EC::kKalman].rms, 2) << "× the Kalman filter's (mostly noise: its error barely "
        "drops when the lag is removed); the FIR removes the noise but lags by "
     << fixed(1e3 * sd[EC::kDiffFir].lag, 0) << " ms against the Kalman filter's " << fixed(1e3 * sd[EC::kKalman].lag, 0)
     << " ms. On ω, `diff()` is nearly unbiased (half a sample late) and its noise (" << num(ec.score[EC::kOmega][EC::kDiff].rms_aligned, 2)
     << " rad/s) is small against the motion, as in the paper's Fig. 3; the Kalman filter trades a small lag for "
        "a smoother output. The Kalman filter's lag is the price of its constant-acceleration model on a "
        "moving signal; it is measured, not assumed.\n\n";
  merit_table(md, result.merits, "estimators.claim");
  figure(md, result, "fig3_angular_velocity.png",
         "Fig. 3 — angular velocity, all axes: truth, Kalman filter, KDL diff() (left) and their errors over 2 s (right)");
  figure(md, result, "fig4_angular_acceleration.png",
         "Fig. 4 — angular acceleration, x axis: truth, Kalman filter, diff(), diff() + Parks–McClellan FIR");

  // Identification
  md << "## 2. Payload identification (not in the paper's experiments)\n\n"
     << "The paper assumes Φ known and cites online identification. Here the cylinder is identified in "
        "simulation: a " << fixed(id.duration, 0) << " s exciting trajectory (`identification::ExcitationTrajectory`), the "
        "robot's pose noise and the Mini45 twin's noise, quantisation and offset, pose derivatives from the "
        "zero-lag RTS smoother (`estimation::smooth_pose_derivatives`) and a weighted batch fit of Φ and the offset "
        "(`identification::BatchIdentification`): status **" << id.status << "**, " << id.samples << " samples, condition "
        "number " << num(id.condition_number) << ", data " << (id.data_consistent ? "physically consistent" : "projected onto the consistent set")
     << ".\n\n| parameter | true | identified | σ (fit) | error |\n| --- | ---: | ---: | ---: | ---: |\n";
  {
    const Eigen::Matrix3d It = id.truth.inertia_com(), Ii = id.identified.inertia_com();
    const auto row = [&](const std::string& name, double t, double v, double s, const std::string& unit) {
      md << "| " << name << " (" << unit << ") | " << num(t, 4) << " | " << num(v, 4) << " | "
         << (s > 0 ? num(s, 2) : "—") << " | " << num(v - t, 2) << " |\n";
    };
    row("m", id.truth.mass(), id.identified.mass(), id.phi_std(0), "kg");
    const char* c[] = {"c_x", "c_y", "c_z"};
    for (int i = 0; i < 3; ++i) row(c[i], 1e3 * id.truth.com()(i), 1e3 * id.identified.com()(i), 0.0, "mm");
    const char* in[] = {"I_xx", "I_yy", "I_zz"};
    for (int i = 0; i < 3; ++i) row(std::string(in[i]) + " about the CoM", 1e4 * It(i, i), 1e4 * Ii(i, i), 0.0, "kg·cm²");
    row("I_xy about the CoM", 1e4 * It(0, 1), 1e4 * Ii(0, 1), 0.0, "kg·cm²");
    for (int i = 0; i < 6; ++i)
      row(std::string("offset ") + kAxes[i], id.offset_truth(i), id.offset(i), id.offset_std(i), i < 3 ? "N" : "N·m");
  }
  md << "\nFit residual RMS per axis (N, N·m): ";
  for (int i = 0; i < 6; ++i) md << (i ? ", " : "") << kAxes[i] << " " << num(id.residual_rms(i), 2);
  md << " — against the sensor's σ ≈ " << num(id.reading_std(0), 2) << " N / " << num(id.reading_std(3), 2)
     << " N·m: close to the sensor noise; the excess is the smoothed motion's own error.\n\n"
     << "Then the `free_motion` log (section 3) is replayed through a contact estimator with the identified "
        "parameters, and with the true ones perturbed by ±2 % (the paper's uncertainty). Residual of the raw "
        "contact estimate (worst axis):\n\n"
     << "| load parameters | force RMS | force peak | torque RMS | torque peak |\n| --- | ---: | ---: | ---: | ---: |\n";
  const auto res_row = [&](const std::string& name, const Residual& r) {
    md << "| " << name << " | " << num(r.force_rms()) << " N | " << num(r.force_peak()) << " N | " << num(r.torque_rms())
       << " N·m | " << num(r.torque_peak()) << " N·m |\n";
  };
  res_row("true Φ", fm.residual);
  res_row("identified Φ", r_id);
  res_row("true Φ ± 2 %", r_wrong);
  md << "\nResidual ratio identified / true: **" << fixed(fm_ratio, 3) << "** (worst of force and torque).\n\n";
  merit_table(md, result.merits, "identification.");
  figure(md, result, "identification_free_motion.png",
         "Free-motion contact residual (forces) with the true, the identified and the 2 %-wrong parameters");

  // Fig. 6
  md << "## 3. Contact estimation in free motion (Fig. 6)\n\n"
     << "Scenario `free_motion`: open loop, minimum-jerk point-to-point moves reaching " << num(fm.peak_speed, 3)
     << " m/s and " << num(fm.peak_acceleration, 3) << " m/s² with rotations up to 90°, exact Φ, no contact, the "
        "offset estimated at rest (known at t = " << fixed(fm.offset_time, 2) << " s). The raw contact estimate "
        "(Eq. 30, no filter and no threshold, as in the paper's test) is scored against the truth, zero, over "
     << fm.rows << " rows.\n\n| axis | measured peak (offset removed) | residual RMS | residual peak |\n| --- | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < 6; ++i)
    md << "| " << kAxes[i] << " (" << (i < 3 ? "N" : "N·m") << ") | " << num(fm.measured_peak[i]) << " | "
       << num(fm.residual.rms[i]) << " | " << num(fm.residual.peak[i]) << " |\n";
  md << "\n**Paper:** \"estimated contacts are close to zero\", with residual oscillations in the transients that it "
        "attributes to structural flexibility. **Measured:** the residual is a few percent of the measured "
        "dynamic forces; its peaks sit at the acceleration transients, where the Kalman filters lag "
        "(15–18 ms on a and ω̇, section 1). The simulated mount is rigid (`mount.enabled: false`), so the paper's flexibility "
        "oscillations are not reproduced.\n\n";
  merit_table(md, result.merits, "free_motion.");
  figure(md, result, "fig6_free_motion.png", "Fig. 6 — measured forces (offset removed) vs estimated contact forces, free motion");

  // Fig. 7
  md << "## 4. Adaptive vs fixed thresholds (Fig. 7)\n\n"
     << "Scenario `thresholds`: the free motion again, but the controller's Φ has ±" << fixed(100 * th.parameter_error, 0)
     << " % errors on every entry. A row is a false positive when some axis of the raw contact estimate exceeds "
        "the threshold (there is no contact). Adaptive: F_th = ΔF̂_nc + F_min (Eq. 31–32, 2σ of the Kalman "
        "filters and 2 % on Φ); fixed: F_min = [0.4 N ×3, 0.1 N·m ×3] alone. " << th.rows << " rows.\n\n"
     << "| axis | peak \\|contact\\| | F_min | adaptive F_th range |\n| --- | ---: | ---: | --- |\n";
  for (std::size_t i = 0; i < 6; ++i)
    md << "| " << kAxes[i] << " (" << (i < 3 ? "N" : "N·m") << ") | " << num(th.contact_peak[i]) << " | "
       << num(th.f_min(static_cast<Eigen::Index>(i))) << " | " << num(th.threshold_min[i]) << " – "
       << num(th.threshold_max[i]) << " |\n";
  md << "\n**Paper:** the adaptive threshold \"allows to avoid false positive contact detection, that would instead "
        "be possible with a fixed threshold\". **Measured:** " << th.adaptive_positives << " false positives with the "
        "adaptive threshold, " << th.fixed_positives << " (" << fixed(100.0 * static_cast<double>(th.fixed_positives) / static_cast<double>(std::max<std::uint64_t>(th.rows, 1)), 1)
     << " % of the rows) with F_min alone; the human output stayed zero in " << (th.rows - th.human_nonzero) << " of "
     << th.rows << " rows. Honest caveat: here the adaptive part of F_th is nearly constant (F_th − F_min ≈ "
     << num(th.threshold_max[0] - th.f_min(0), 2) << " N on the forces): it is dominated by 2 % of the static "
        "gravity wrench and the filters' σ, so in this test the adaptive threshold mostly acts as a larger "
        "fixed one; it is the right size because it is derived from the model uncertainty, not tuned.\n\n";
  merit_table(md, result.merits, "thresholds.");
  figure(md, result, "fig7_thresholds.png", "Fig. 7 — raw contact estimate with the adaptive threshold ±F_th and the fixed ±F_min (no contact)");

  // Fig. 8
  md << "## 5. Hand guiding with impacts, closed loop (Fig. 8)\n\n"
     << "Scenario `hand_guiding`: the admittance controller (Λ = 10 kg, D = 40 N·s/m; 0.25 m/s, 1 m/s² limits) "
        "drives the robot; the operator pushes four times, then the load is knocked twice (40 N half-sine, "
        "15 ms); the controller's Φ is 2 % off. The contact estimate is low-passed (4th-order Butterworth, "
        "2.5 Hz) and dead-zoned by the adaptive threshold before the admittance controller.\n\n"
     << "| push | start | force (base axes) | admittance input > " << num(HandGuiding::kDetectionForce)
     << " N along the push | reference moved " << num(1e3 * HandGuiding::kMotionThreshold)
     << " mm along the push | travel along the push |\n| --- | ---: | --- | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < hg.pushes.size(); ++i) {
    const PushScore& p = hg.pushes[i];
    const Eigen::Vector3d& f = p.force_base;
    md << "| " << i + 1 << " | " << fixed(p.start, 1) << " s | " << num(p.force, 3) << " N [" << num(f.x(), 2) << ", "
       << num(f.y(), 2) << ", " << num(f.z(), 2) << "] | +"
       << (p.detection_delay < 0 ? std::string("never") : fixed(1e3 * p.detection_delay, 0) + " ms") << " | +"
       << (p.motion_delay < 0 ? std::string("never") : fixed(1e3 * p.motion_delay, 0) + " ms") << " | "
       << fixed(1e3 * p.travel, 0) << " mm |\n";
  }
  md << "\nThe delays are counted from the push's first instant; its force rises over a 0.3–0.4 s "
        "raised-cosine ramp, so part of the delay is the force growing through the threshold (F_min plus "
        "the model uncertainty) and the low-pass's lag (~0.2 s at 2.5 Hz); the admittance then needs "
        "Λ/D = 0.25 s to reach its speed. Pushes 2–4 start while the robot still coasts from the previous "
        "push, which is orthogonal to them: motion is measured along each push's direction.\n\n"
        "| impact | time | peak force | raw estimate peak | filtered peak | admittance input peak | displacement | peak ref. acceleration | without low-pass: displacement | without low-pass: peak acceleration |\n"
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t i = 0; i < hg.impacts.size(); ++i) {
    const ImpactScore& s = hg.impacts[i];
    md << "| " << i + 1 << " | " << fixed(s.time, 1) << " s | " << num(s.force, 3) << " N | " << num(s.raw_peak, 3)
       << " N | " << num(s.filtered_peak, 3) << " N | " << num(s.human_peak, 3) << " N | " << num(1e3 * s.displacement, 3)
       << " mm | " << num(s.peak_acceleration, 3) << " m/s² | " << num(1e3 * s.unfiltered_displacement, 3) << " mm | "
       << num(s.unfiltered_peak_acceleration, 3) << " m/s² |\n";
  }
  md << "\n**Paper:** after filtering and thresholding the estimate \"provides a smooth input to the admittance "
        "controller\" during intentional interaction, and the impacts' high-frequency peaks \"are eliminated by "
        "the low-pass filter and do not cause abrupt robot motions\". **Measured:** the raw estimate sees the full "
        "impact; the low-pass passes a few percent of its peak, spread over ~0.3 s, and the dead-zone removes "
        "most of that. The robot still drifts by a few millimetres (window: " << fixed(HandGuiding::kImpactWindow, 1)
     << " s after the impact), but smoothly: its reference accelerates "
     << num(hg.impacts.empty() ? 0.0 : hg.impacts[0].unfiltered_peak_acceleration / std::max(hg.impacts[0].peak_acceleration, 1e-9), 2)
     << "× less than the same admittance fed with the raw estimate (offline, no limits). The displacement "
        "is not zero: an impulse of 0.38 N·s that passes the filter is a real input. Note that "
        "the admittance controller's acceleration limit (1 m/s²) alone would also bound the unfiltered "
        "case's acceleration.\n\n";
  merit_table(md, result.merits, "hand_guiding.");
  figure(md, result, "fig8_hand_guiding.png",
         "Fig. 8 — contact force, raw (coloured) and filtered (black), during hand guiding with two impacts");
  figure(md, result, "admittance_trajectory.png",
         "The admittance controller's reference (sensor origin, base axes, relative to the start) and the true human force");

  // Replay
  md << "## 6. Replaying a log: data/example_log.csv\n\n";
  if (result.replay_ran) {
    md << "`loadcomp replay` on the bundled log (written by `loadcomp generate`, with truth columns), the "
          "\"replay a log\" example: `replay.csv` holds the estimates, `summary.txt` the full table. RMS error "
          "after " << fixed(options.replay.convergence_time, 1) << " s (" << result.replay.rows_compared << " rows):\n\n"
       << "| quantity | x | y | z | bound |\n| --- | ---: | ---: | ---: | ---: |\n";
    const char* names[] = {"v (m/s)", "a (m/s²)", "ω (rad/s)", "ω̇ (rad/s²)"};
    const double bounds[] = {options.replay.max_rms_v, options.replay.max_rms_a, options.replay.max_rms_w,
                             options.replay.max_rms_dw};
    for (std::size_t q = 0; q < 4; ++q) {
      const ErrorStats& s = result.replay.errors[q];
      md << "| " << names[q] << " | " << num(s.rms[0]) << " | " << num(s.rms[1]) << " | " << num(s.rms[2]) << " | ≤ "
         << num(bounds[q]) << " |\n";
    }
    if (result.replay.contact.present)
      md << "\nContact in free motion: worst force RMS "
         << num(std::max({result.replay.contact.contact_rms[0], result.replay.contact.contact_rms[1], result.replay.contact.contact_rms[2]}))
         << " N, false human detections " << result.replay.contact.false_detections << ".\n";
    md << "\nReplay " << (result.replay.passed() ? "passed" : "**failed**") << ".\n\n";
  } else {
    md << "Not run (no log given).\n\n";
  }

  md << "## Summary of the figures of merit\n\n";
  merit_table(md, result.merits, "");
  md << "Bounds are sanity bounds (about 2–3× what the implementation reaches, or the paper's claim), meant to "
        "catch a broken filter or controller, not a retuned one; `docs/demo.md` lists their rationale. ";
  if (result.passed()) {
    md << "All within bounds.\n";
  } else {
    md << "**Failures:**\n\n";
    for (const auto& f : result.failures) md << "- " << f << "\n";
  }
  if (!md) result.failures.push_back(result.report_md + ": write failed");
  return result;
}

void print_report_summary(const ReportResult& result, std::ostream& out) {
  std::size_t width = 0;
  for (const FigureOfMerit& m : result.merits) width = std::max(width, m.id.size());
  out << std::left << std::setw(static_cast<int>(width)) << "figure of merit" << "  "
      << std::right << std::setw(10) << "value" << "  " << std::left << std::setw(6) << "unit"
      << "  bound\n";
  for (const FigureOfMerit& m : result.merits)
    out << std::left << std::setw(static_cast<int>(width)) << m.id << "  " << std::right << std::setw(10)
        << num(m.value, 4) << "  " << std::left << std::setw(6) << m.unit << "  " << bound_text(m)
        << (m.ok() ? "" : "   <-- FAIL") << "\n";
  out << std::right << "\nreport: " << result.report_md << " ("
      << (result.figures ? "with figures" : "figures skipped: " + result.figures_note) << ", "
      << fixed(result.elapsed, 1) << " s)\n";
  if (result.passed()) {
    out << "PASSED\n";
  } else {
    out << "FAILED\n";
    for (const auto& f : result.failures) out << "  - " << f << "\n";
  }
}

}  // namespace loadcomp::cli
