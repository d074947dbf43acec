#include <cmath>
#include <string>

#include "loadcomp/demo/report.hpp"
#include "text.hpp"

namespace loadcomp::demo {

namespace {

using detail::num;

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
constexpr auto kNone = FigureOfMerit::Bound::kNone;

}  // namespace

std::vector<FigureOfMerit> figures_of_merit(const Experiments& experiments) {
  std::vector<FigureOfMerit> merits;
  Merits merit(merits);
  const EstimatorComparison& ec = experiments.estimators;
  const Identification& id = experiments.identification;
  const FreeMotion& fm = experiments.free_motion;
  const Thresholds& th = experiments.thresholds;
  const HandGuiding& hg = experiments.hand_guiding;
  using EC = EstimatorComparison;
  const char* est_id[] = {"kf", "diff", "fir"};
  const char* q_id[] = {"a", "omega", "domega"};
  // Kalman-filter bounds: about 2–3× what the paper's tuning reaches here (RMS 0.25 m/s²,
  // 0.004 rad/s, 0.66 rad/s²; lags 15, 0, 18 ms). The baseline is only reported.
  const double kf_rms_bound[] = {0.5, 0.01, 1.5};
  const double kf_lag_bound[] = {0.04, 0.01, 0.04};
  for (std::size_t q = 0; q < 3; ++q) {
    for (std::size_t e = 0; e < 3; ++e) {
      const LagScore& s = ec.score[q][e];
      const std::string id_base = std::string("estimators.") + est_id[e] + "." + q_id[q];
      const std::string what =
          std::string(EC::kEstimatorNames[e]) + ": " + EC::kQuantityNames[q];
      const char* unit = EC::kQuantityUnits[q];
      if (e == EC::kKalman) {
        merit.add(id_base + ".rms", what + " RMS error", s.rms, unit, kAtMost, kf_rms_bound[q]);
        merit.add(id_base + ".lag", what + " lag", 1e3 * s.lag, "ms", kAtMost, 1e3 * kf_lag_bound[q]);
      } else {
        merit.add(id_base + ".rms", what + " RMS error", s.rms, unit);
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
  merit.add("identification.free_motion_ratio", "free-motion residual RMS, identified Φ / true Φ (worst of f, τ)",
            fm.model_ratio(0), "×", kAtMost, 2.0);

  merit.add("free_motion.force_rms", "contact residual RMS, force (worst axis)", fm.residual.force_rms(), "N", kAtMost, 0.5,
            "\"close to zero\"");
  merit.add("free_motion.force_peak", "contact residual peak, force", fm.residual.force_peak(), "N", kAtMost, 2.0);
  merit.add("free_motion.torque_rms", "contact residual RMS, torque (worst axis)", fm.residual.torque_rms(), "N·m", kAtMost, 0.02);
  merit.add("free_motion.torque_peak", "contact residual peak, torque", fm.residual.torque_peak(), "N·m", kAtMost, 0.1);
  merit.add("free_motion.false_detections", "rows with a nonzero human output", static_cast<double>(fm.false_detections), "rows",
            kAtMost, 0.0);
  merit.add("fig5.filter_omega", "filter's ω error RMS (‖·‖)", fm.filter_omega_rms, "rad/s", kAtMost,
            0.01);
  merit.add("fig5.filter_vs_gyro", "filter's ω against the raw gyro, RMS (‖·‖)", fm.filter_vs_gyro_rms,
            "rad/s", kAtMost, 0.03, "\"very close\"");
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
            "≤ 0.25 m/s (ISO 10218-1 reduced speed)");

  // Heavy payloads: on the rigid mount no row may have a false positive and the servo rows meet
  // the floors; the compliant mount's rows are reported.
  for (const HeavyPayloadRow& row : experiments.heavy_payloads.rows) {
    const scenarios::Scores& s = row.scores;
    const bool rigid = !row.key.starts_with("heavy_compliant.");
    const bool servo = rigid && (row.key.ends_with(".servo") || row.key.ends_with(".servo_imu"));
    const bool heavy = row.key.starts_with("heavy");
    const std::string what = row.payload + ", " + row.differentiator + ": ";
    const auto bound = [&](FigureOfMerit::Bound b) { return servo ? b : kNone; };
    merit.add("heavy_payloads." + row.key + ".detection", what + "push detection share",
              s.detection_share, "1", bound(kAtLeast), heavy ? 0.70 : 0.82);
    merit.add("heavy_payloads." + row.key + ".delay", what + "mean delay to the first detection",
              s.delay_mean < 0 ? NAN : 1e3 * s.delay_mean, "ms", bound(kAtMost), 140.0);
    merit.add("heavy_payloads." + row.key + ".false_positives",
              what + "human output outside the pushes and their guards",
              static_cast<double>(s.hand_guiding_false), "rows", rigid ? kAtMost : kNone, 0.0);
    merit.add("heavy_payloads." + row.key + ".residual",
              what + "raw contact force error RMS (worst axis), exact parameters", row.exact_residual,
              "N", bound(kAtMost), heavy ? 0.8 : 0.065);
  }
  return merits;
}

}  // namespace loadcomp::demo
