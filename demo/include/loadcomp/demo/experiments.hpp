#pragma once
/// @file The experiments of `loadcomp demo`'s report (paper Sec. V, Fig. 3–8, and payload
/// identification), each run on the simulator and scored against its ground truth. Each
/// writes its CSV into the report folder and returns plain numbers; report.hpp turns them into
/// report.md and the figures of merit.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "loadcomp/core/types.hpp"
#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/demo/payload_scenarios.hpp"
#include "loadcomp/demo/scoring.hpp"

namespace loadcomp::demo {

/// Where and how long the experiments run.
struct ExperimentContext {
  std::string out_dir;               ///< the report folder (exists)
  bool quick = false;                ///< shorter runs, for tests
  std::ostream* progress = nullptr;  ///< progress lines (scenario, % of steps); may be null
};

// -------------------------------------------------------------------------------------------
// Fig. 3–4: estimator_comparison

/// Estimators: 0 the Kalman filters (PoseDifferentiator), 1 KDL diff() (baseline), 2 diff()
/// followed by the paper's Parks–McClellan FIR (51 taps, 20 Hz). Quantities: 0 a (m/s², base
/// axes), 1 ω (rad/s, sensor axes), 2 ω̇ (rad/s²).
struct EstimatorComparison {
  static constexpr int kKalman = 0, kDiff = 1, kDiffFir = 2;
  static constexpr int kA = 0, kOmega = 1, kDomega = 2;
  static constexpr std::array<const char*, 3> kEstimatorNames = {"Kalman filter", "KDL diff()",
                                                                 "diff() + FIR"};
  static constexpr std::array<const char*, 3> kQuantityNames = {"a", "ω", "ω̇"};
  static constexpr std::array<const char*, 3> kQuantityUnits = {"m/s²", "rad/s", "rad/s²"};
  std::array<std::array<LagScore, 3>, 3> score{};  ///< [quantity][estimator] (scoring.hpp)
  std::array<double, 3> truth_rms{};                     ///< √(mean ‖x‖²) per quantity
  double duration = 0.0;      ///< s simulated
  double score_from = 0.0;    ///< s, rows from here on are scored
  std::uint64_t rows = 0;     ///< rows scored
  double fir_delay = 0.0;     ///< s, the FIR's group delay
  std::string csv;            ///< estimator_comparison.csv
};
EstimatorComparison run_estimator_comparison(const ExperimentContext& ctx);

// -------------------------------------------------------------------------------------------
// Payload identification

struct Identification {
  std::string status;                  ///< identification::IdentificationStatus as text
  load::InertialParameters truth, identified;
  Vector10d phi_std = Vector10d::Zero();
  Eigen::Vector3d com_std = Eigen::Vector3d::Zero();  ///< m, σ of c (first-order from Φ's covariance)
  Vector6d inertia_com_std = Vector6d::Zero();        ///< kg·m², σ of I_c's xx xy xz yy yz zz
  Vector6d offset_truth = Vector6d::Zero(), offset = Vector6d::Zero(), offset_std = Vector6d::Zero();
  Vector6d residual_rms = Vector6d::Zero();  ///< N, N·m: reading − model over the data set
  Vector6d reading_std = Vector6d::Zero();   ///< the σ the fit assumes (sensor noise)
  double condition_number = 0.0;
  double duration = 0.0;                     ///< s of excitation
  int samples = 0;
  bool data_consistent = false;
  double mass_error = 0.0;     ///< |Δm|/m
  double com_error = 0.0;      ///< m, ‖Δc‖
  double inertia_error = 0.0;  ///< ‖ΔI_c‖_F/‖I_c‖_F
  std::string csv;             ///< identification.csv
};
Identification run_identification(const ExperimentContext& ctx);

// -------------------------------------------------------------------------------------------
// Fig. 6: free_motion (and the identified parameters replayed on it)

/// Residual of the raw contact estimate (Eq. 30) against the truth (zero: no contact) per axis
/// fx fy fz tx ty tz, over the rows with the offset known and the script started.
struct Residual {
  Vector6d rms = Vector6d::Zero(), peak = Vector6d::Zero();
  static Residual of(const RmsPeak<6>& errors) { return {errors.rms(), errors.peak()}; }
  double force_rms() const;    ///< max over fx fy fz, N
  double force_peak() const;   ///< N
  double torque_rms() const;   ///< max over tx ty tz, N·m
  double torque_peak() const;  ///< N·m
};

struct FreeMotion {
  Residual residual;                       ///< the pipeline's, exact Φ
  std::array<double, 6> measured_peak{};   ///< |reading − true offset| peak, for scale
  std::uint64_t rows = 0;
  std::uint64_t false_detections = 0;      ///< rows with a nonzero human output
  double peak_speed = 0.0, peak_acceleration = 0.0;  ///< m/s, m/s² of the true motion
  double offset_time = 0.0;                ///< s, when the contact offset became known
  /// The same log replayed through a ContactEstimator with each of `models` (same order).
  std::vector<Residual> model_residuals;
  /// model_residuals[i]'s RMS over the exact Φ's, the worse of force and torque.
  double model_ratio(std::size_t i) const;
  /// Fig. 5: rad/s, RMS of ‖·‖ after 1.5 s of the filter's ω against the truth, of a
  /// simulated BMI088-class gyro on the sensor (recorded, not fused) against the truth, and of
  /// the filter against the gyro (what the paper could measure).
  double filter_omega_rms = 0.0, gyro_omega_rms = 0.0, filter_vs_gyro_rms = 0.0;
  std::string csv;                         ///< free_motion.csv (with gyro_*, omega_*, true_omega_*)
};
/// models: other load parameters to replay the log with (e.g. the identified ones); their
/// contact estimates go to free_motion.csv as model<i>_f*.
FreeMotion run_free_motion(const ExperimentContext& ctx,
                           const std::vector<load::InertialParameters>& models);

// -------------------------------------------------------------------------------------------
// Fig. 7: thresholds

struct Thresholds {
  std::uint64_t rows = 0;              ///< rows with the offset known
  std::uint64_t adaptive_positives = 0;  ///< rows with some |contact_i| > F_th,i (Eq. 32)
  std::uint64_t fixed_positives = 0;     ///< rows with some |contact_i| > F_min,i
  std::uint64_t human_nonzero = 0;       ///< rows with a nonzero human output
  double parameter_error = 0.0;          ///< relative error of the controller's Φ
  Vector6d f_min = Vector6d::Zero();
  std::array<double, 6> contact_peak{};  ///< peak |contact_i|
  std::array<double, 6> threshold_min{}, threshold_max{};  ///< range of F_th,i
  std::string csv;                       ///< thresholds.csv
};
Thresholds run_thresholds(const ExperimentContext& ctx);

// -------------------------------------------------------------------------------------------
// Fig. 8 and the admittance trajectory: hand_guiding (closed loop)

struct PushScore {
  double start = 0.0;            ///< s, the push starts (its force starts rising)
  double force = 0.0;            ///< N, plateau
  Eigen::Vector3d force_base = Eigen::Vector3d::Zero();  ///< N, base axes, plateau
  /// s until the admittance input along the push (base axes) exceeds kDetectionForce (−1: never)
  double detection_delay = 0.0;
  /// s until the reference has moved kMotionThreshold along the push's direction (−1: never).
  /// Along the push, because the pushes follow each other while the robot still coasts from
  /// the previous one (each push is orthogonal to the one before).
  double motion_delay = 0.0;
  double travel = 0.0;           ///< m the reference moved along the push until the next event
};
struct ImpactScore {
  double time = 0.0;             ///< s
  double force = 0.0;            ///< N, peak
  double raw_peak = 0.0;         ///< N, peak ‖raw contact force‖ in the window
  double filtered_peak = 0.0;    ///< N, peak ‖filtered contact force‖
  double human_peak = 0.0;       ///< N, peak ‖human output force‖
  double displacement = 0.0;     ///< m, peak ‖P_ref(t) − P_ref(time)‖ over the window
  double peak_acceleration = 0.0;  ///< m/s², peak ‖reference acceleration‖ over the window
  /// The same admittance (Λ, D of the scenario, from rest) driven by the dead-zoned RAW
  /// estimate, without the low-pass and without the speed and acceleration limits, integrated
  /// offline over the window: what the filter prevents.
  double unfiltered_displacement = 0.0;       ///< m
  double unfiltered_peak_acceleration = 0.0;  ///< m/s²
};
struct HandGuiding {
  static constexpr double kMotionThreshold = 1e-3;  ///< m: "the reference moves"
  static constexpr double kDetectionForce = 0.5;    ///< N: "the controller feels the push"
  static constexpr double kImpactWindow = 1.0;      ///< s after an impact
  std::vector<PushScore> pushes;
  std::vector<ImpactScore> impacts;
  std::uint64_t fault_rows = 0;    ///< rows with a pipeline fault bit
  double peak_speed = 0.0;         ///< m/s of the reference
  double duration = 0.0;
  std::string csv;                 ///< hand_guiding.csv
};
HandGuiding run_hand_guiding(const ExperimentContext& ctx);

// -------------------------------------------------------------------------------------------
// Beyond the paper: heavy payloads (payload_scenarios.hpp)

/// Hand guiding of the 1 kg cylinder and of the 25 kg payload on a large sensor (rigidly and on
/// the simulator's compliant mount), the default contact chain, with seven differentiators: the
/// paper's, the constant-jerk model with the error-state filter and the error σ (the default),
/// the same with the filters' σ and with the unscented orientation filter, the loop's own
/// command (the servo model, exact for the simulated robot, with the residual tuning of
/// PoseDifferentiatorParams::with_servo), and the jerk model and the servo model each with a
/// simulated BMI088-class IMU on the sensor, fused.
struct HeavyPayloadRow {
  std::string payload;         ///< "1 kg", "25 kg", "25 kg, compliant mount"
  std::string differentiator;  ///< "paper/ekf", "constant_jerk/eskf, sigma error (default)", …
  std::string key;             ///< for the figures of merit: "light.paper", "heavy_compliant.servo", …
  scenarios::Scores scores;
  /// N, the residual (Scores::hand_guiding_residual) of the same run with exact parameters:
  /// the differentiator's part (with 2 % error, ≈ 0.02·m·g more at rest)
  double exact_residual = 0.0;
};
struct HeavyPayloads {
  std::vector<HeavyPayloadRow> rows;
  /// heavy_payloads.csv: payload_kg, compliant, variant (0 paper/ekf, 1 constant_jerk/eskf
  /// with sigma filter, 2 the same with sigma error (the default), 3 constant_jerk/ukf, 4 servo
  /// model, 5 constant_jerk/eskf + IMU, 6 servo model + IMU), then the scores of each row and
  /// exact_residual_rms_n
  std::string csv;
};
HeavyPayloads run_heavy_payloads(const ExperimentContext& ctx);

}  // namespace loadcomp::demo
