// The pose differentiator's variants in the closed-loop simulator: what their errors do to the
// contact estimate of a heavy payload (residual ∝ m·(â − a)), on a rigid and on a compliant
// mount, and the comparison table of docs/estimation.md.

#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/estimation/frequency_response.hpp"
#include "loadcomp/sim/scenario.hpp"
#include "support/tracking.hpp"

namespace loadcomp::estimation {
namespace {

using test::Variant;
using test::variants;

/// RMS of the force part of the contact estimate's error (raw, before the low-pass) after
/// 1.5 s, for a built-in scenario with the load scaled to `mass`, exact Φ, known offset.
double residual(const std::string& scenario, const PoseDifferentiatorParams& differentiator,
                double mass, bool compliant, bool imu = false) {
  sim::Scenario s = sim::builtin_scenario(scenario);
  s.loop.imu.enabled = imu;
  s.loop.load = load::InertialParameters::from_vector(s.loop.load.vector() * (mass / s.loop.load.mass()));
  s.loop.parameter_error = 0.0;
  s.loop.mount.enabled = compliant;
  s.loop.sensor.range.setConstant(1e4);  // a sensor sized for the payload
  s.loop.sensor.offset_drift.setZero();
  s.loop.pipeline.differentiator = differentiator;
  s.loop.pipeline.contact.sensor_range = s.loop.sensor.range;
  s.loop.pipeline.contact.offset_mode = contact::OffsetMode::kFixed;
  s.loop.pipeline.contact.compensation.offset = s.loop.sensor.offset;
  sim::ClosedLoop loop = sim::make_closed_loop(s);
  double e2 = 0.0;
  int n = 0;
  for (const sim::StepRecord& r : loop.run()) {
    if (r.t < 1.5) continue;
    e2 += (r.contact.contact.head<3>() - r.human.head<3>()).squaredNorm();
    ++n;
  }
  return std::sqrt(e2 / n);
}

PoseDifferentiatorParams paper() {
  return test::variant_params(DifferentiatorModel::kPaper, AngularFilter::kEkf);
}

TEST(PoseDifferentiatorInSimulation, HeavyPayloadResidualFollowsTheAccelerationError) {
  // The paper's free-motion test (open loop, minimum-jerk moves) with 1 kg and 25 kg loads.
  const double paper_1 = residual("free_motion", paper(), 1.042, false);
  const double jerk_1 = residual("free_motion", test::constant_jerk_params(), 1.042, false);
  const double paper_25 = residual("free_motion", paper(), 25.0, false);
  const double jerk_25 = residual("free_motion", test::constant_jerk_params(), 25.0, false);
  std::printf("free motion, force residual RMS: 1.042 kg paper %.3f N, constant_jerk %.3f N; "
              "25 kg paper %.2f N, constant_jerk %.2f N\n", paper_1, jerk_1, paper_25, jerk_25);
  EXPECT_LT(jerk_1, 0.75 * paper_1);
  EXPECT_LT(jerk_25, 0.6 * paper_25);
}

TEST(PoseDifferentiatorInSimulation, CompliantMountAndTheJerkModelsOvershoot) {
  // The mount rings at 20 Hz (translation) and 30 Hz (rotation). Open loop (free motion) the
  // ringing adds about the same to every variant: the robot's programmed motion has no content
  // near 10 Hz. Closed loop (hand guiding, the default contact chain) the reference the
  // admittance commands carries the ringing back, and the jerk model's +6.5 dB near 10 Hz
  // amplifies it: the mount adds more to it than to the paper's model, though in total it stays
  // below the paper's; the tuning that bounds the peak at +2 dB (white jerk) adds less.
  const auto added = [](double rigid, double compliant) {
    return std::sqrt(std::max(0.0, compliant * compliant - rigid * rigid));
  };
  for (const char* scenario : {"free_motion", "hand_guiding"}) {
    const double p_rigid = residual(scenario, paper(), 25.0, false);
    const double p_mount = residual(scenario, paper(), 25.0, true);
    const double d_rigid = residual(scenario, test::constant_jerk_params(), 25.0, false);
    const double d_mount = residual(scenario, test::constant_jerk_params(), 25.0, true);
    const double b_rigid = residual(scenario, test::bounded_peak_params(), 25.0, false);
    const double b_mount = residual(scenario, test::bounded_peak_params(), 25.0, true);
    const double p_added = added(p_rigid, p_mount), d_added = added(d_rigid, d_mount);
    const double b_added = added(b_rigid, b_mount);
    std::printf("%s, 25 kg, force residual RMS rigid / compliant (added by the mount): paper "
                "%.2f / %.2f N (%.2f N), constant_jerk %.2f / %.2f N (%.2f N), +2 dB tuning %.2f / %.2f N "
                "(%.2f N)\n", scenario, p_rigid, p_mount, p_added, d_rigid, d_mount, d_added,
                b_rigid, b_mount, b_added);
    EXPECT_LT(d_rigid, 0.7 * p_rigid) << scenario;
    EXPECT_LT(b_mount, p_mount) << scenario;
    EXPECT_LT(b_added, d_added) << scenario;
    EXPECT_LT(d_mount, p_mount) << scenario;
    if (std::string(scenario) == "free_motion") {
      EXPECT_LT(d_added, 1.1 * p_added);
    } else {
      // Measured: 4.33 N against 4.96 N; the mount adds 3.93 N against 3.28 N.
      EXPECT_GT(d_added, 1.1 * p_added);
    }
  }
}

TEST(PoseDifferentiatorInSimulation, TheLoopsOwnCommandLowersTheHandGuidingResidual) {
  // Hand guiding in closed loop: the Pipeline hands its references to the servo model. The
  // simulated robot is a 15 Hz critically damped loop; the model is exact or 30 % off. At 1 kg
  // the servo leaves the sensor's floor (the same run with a 1 g load: its noise and
  // resolution); at 25 kg about a quarter of the jerk model's residual, within the 0.8 N floor
  // set for the loop's own command.
  const double sensor_floor = residual("hand_guiding", test::servo_params(15.0), 1e-3, false);
  for (const double mass : {1.042, 25.0}) {
    const double paper_r = residual("hand_guiding", paper(), mass, false);
    const double jerk_r = residual("hand_guiding", test::constant_jerk_params(), mass, false);
    const double exact = residual("hand_guiding", test::servo_params(15.0), mass, false);
    const double slow = residual("hand_guiding", test::servo_params(10.5), mass, false);
    const double fast = residual("hand_guiding", test::servo_params(19.5), mass, false);
    std::printf("hand guiding, %.3f kg, force residual RMS: paper %.3f N, constant_jerk %.3f N, "
                "servo exact %.3f N, f_n -30 %% %.3f N, +30 %% %.3f N (1 g load: %.3f N)\n",
                mass, paper_r, jerk_r, exact, slow, fast, sensor_floor);
    const double worst = std::max(slow, fast);
    if (mass < 2.0) {
      EXPECT_LT(worst, 1.05 * sensor_floor);
    } else {  // measured 0.453 N, 0.25 of the jerk model's 1.81 N
      EXPECT_LT(worst, 0.8);
      EXPECT_LT(worst, 0.27 * jerk_r);
    }
    EXPECT_LE(exact, worst) << mass;
  }
}

PoseDifferentiatorParams with_imu(PoseDifferentiatorParams p) {
  p.imu.enabled = true;
  if (p.angular.filter == AngularFilter::kEkf) p.angular.filter = AngularFilter::kEskf;
  return p;
}

TEST(PoseDifferentiatorInSimulation, AnImuOnTheSensorLowersTheResidual) {
  // A BMI088-class IMU at the sensor origin (its biases estimated), in the paper's free motion
  // (open loop) and in hand guiding (closed loop), alone and with the loop's own command. The
  // accelerometer removes the lag of a; ω̇ still comes mostly from the pose (the gyro's noise
  // differentiated is no better than 10 µrad poses differentiated twice), so with the servo
  // model at 25 kg the IMU adds little.
  const double floor = residual("hand_guiding", with_imu(test::servo_params(15.0)), 1e-3, false, true);
  for (const char* scenario : {"free_motion", "hand_guiding"}) {
    const bool closed = std::string(scenario) == "hand_guiding";
    for (const double mass : {1.042, 25.0}) {
      const double jerk = residual(scenario, test::constant_jerk_params(), mass, false);
      const double paper_imu = residual(scenario, with_imu(paper()), mass, false, true);
      const double jerk_imu = residual(scenario, with_imu(test::constant_jerk_params()), mass, false, true);
      const double servo_imu =
          closed ? residual(scenario, with_imu(test::servo_params(10.5)), mass, false, true) : 0.0;
      std::printf("%s, %.3f kg, force residual RMS: constant_jerk %.3f N; with the IMU: paper "
                  "%.3f N, constant_jerk %.3f N, servo f_n -30 %% %.3f N (1 g load: %.3f N)\n",
                  scenario, mass, jerk, paper_imu, jerk_imu, servo_imu, floor);
      if (mass < 2.0) {  // down to the sensor's own floor
        EXPECT_LT(jerk_imu, 1.12 * floor) << scenario;
      } else {  // a third to a half of the pose alone's; even the paper's model beats the jerk's
        EXPECT_LT(jerk_imu, 0.45 * jerk) << scenario;
        EXPECT_LT(paper_imu, jerk) << scenario;
      }
      if (closed && mass > 2.0) {
        EXPECT_LT(servo_imu, 0.8);
      }
    }
  }
}

struct Row {
  std::string name;
  test::TrackingErrors sinusoid, min_jerk;
  double sigma_a = 0, sigma_domega = 0;          // published σ at rest (x axis)
  double noise_a = 0, noise_domega = 0;          // measured RMS error at rest, mean of the axes
  GainPeak peak_a, peak_domega;
  double residual_25 = 0;                        // N, free motion, 25 kg
};

/// The published σ of a and ω̇ and the RMS of their actual error at rest (8 s, after 1.5 s).
void rest_checks(const PoseDifferentiatorParams& params, Row& row) {
  PoseDifferentiator diff(params);
  sim::PoseNoise noise(10e-6, 1e-5, 3);
  Eigen::Array<double, 2, 3> e2 = Eigen::Array<double, 2, 3>::Zero();
  int n = 0;
  for (int k = 0; k * 0.002 <= 8.0; ++k) {
    diff.update({k * 0.002, noise.position(Eigen::Vector3d(0.5, 0.0, 0.4)),
                 noise.orientation(Eigen::Quaterniond::Identity())});
    if (k * 0.002 < 1.5) continue;
    e2.row(0) += diff.estimate().a_base_sensor.array().square().transpose();
    e2.row(1) += diff.estimate().domega_sensor.array().square().transpose();
    ++n;
  }
  row.sigma_a = diff.estimate().a_base_sensor_std.x();
  row.sigma_domega = diff.estimate().domega_sensor_std.x();
  row.noise_a = std::sqrt(e2.row(0).mean() / n);
  row.noise_domega = std::sqrt(e2.row(1).mean() / n);
}

/// Share of the samples after 1.5 s of a built-in scenario in which |estimate − truth| ≤ 2σ,
/// per axis, for a, ω and ω̇; and the RMS of the published σ_a.
struct Coverage {
  double a = 0.0, omega = 0.0, domega = 0.0, sigma_a = 0.0;
};
Coverage coverage(const std::string& scenario, const PoseDifferentiatorParams& differentiator) {
  sim::Scenario s = sim::builtin_scenario(scenario);
  s.loop.pipeline.differentiator = differentiator;
  sim::ClosedLoop loop = sim::make_closed_loop(s);
  Coverage c;
  int n = 0;
  for (const sim::StepRecord& r : loop.run()) {
    if (r.t < 1.5) continue;
    const PoseDerivatives& e = r.estimate;
    const auto within = [](const Eigen::Vector3d& error, const Eigen::Vector3d& sigma) {
      return static_cast<double>((error.cwiseAbs().array() <= 2.0 * sigma.array()).count());
    };
    c.a += within(e.a_base_sensor - r.truth.a_base, e.a_base_sensor_std);
    c.omega += within(e.omega_sensor - r.truth.omega_body, e.omega_sensor_std);
    c.domega += within(e.domega_sensor - r.truth.domega_body, e.domega_sensor_std);
    c.sigma_a += e.a_base_sensor_std.squaredNorm();
    n += 3;
  }
  return {c.a / n, c.omega / n, c.domega / n, std::sqrt(c.sigma_a / n)};
}

TEST(PoseDifferentiatorInSimulation, TheErrorSigmaCoversTheErrorInMotionAndAtRest) {
  // The paper's free-motion moves (open loop, minimum jerk, rotations up to 90°). Eq. 31 takes
  // 2σ as the 95 % bound of each estimate's error. The constant-jerk filters' own σ (√P) is
  // exceeded by more than 5 % of the samples (their lag is not in it); sigma error covers
  // 95 % with a σ_a far below the paper's.
  PoseDifferentiatorParams error = test::constant_jerk_params();
  error.sigma = DifferentiatorSigma::kError;
  const Coverage p = coverage("free_motion", paper());
  const Coverage f = coverage("free_motion", test::constant_jerk_params());
  const Coverage e = coverage("free_motion", error);
  error.motion_bandwidth = 2.0;  // below the moves' content
  const Coverage e2 = coverage("free_motion", error);
  for (const auto& [name, c] : {std::pair{"paper/ekf", p}, std::pair{"constant_jerk, sigma filter", f},
                                std::pair{"constant_jerk, sigma error", e},
                                std::pair{"the same, bandwidth 2 Hz", e2}})
    std::printf("%-28s 2σ covers a %.3f, ω %.3f, ω̇ %.3f of the samples; RMS σ_a %.3f m/s²\n", name,
                c.a, c.omega, c.domega, c.sigma_a);
  EXPECT_GE(e.a, 0.95);
  EXPECT_GE(e.omega, 0.95);
  EXPECT_GE(e.domega, 0.95);
  EXPECT_LT(f.a, 0.95);
  EXPECT_LT(f.domega, 0.95);
  EXPECT_LT(p.domega, 0.95);  // the paper's ω̇ lags 18 ms beyond its σ
  EXPECT_LT(e.sigma_a, 0.5 * p.sigma_a);
  EXPECT_LT(e2.a, 0.95);
}

TEST(PoseDifferentiatorInSimulation, VariantTable) {
  // Every variant side by side (docs/estimation.md). The constant-jerk error-state filter has the
  // smallest heavy-payload residual.
  std::vector<double> frequencies;
  for (double f = 0.0; f <= 20.0; f += 0.5) frequencies.push_back(f);
  for (double f : {25.0, 30.0, 40.0, 50.0}) frequencies.push_back(f);
  const trajectory::SinusoidTrajectory sinusoid = trajectory::SinusoidTrajectory::standard();
  const trajectory::MinimumJerkTrajectory min_jerk = trajectory::MinimumJerkTrajectory::standard();
  std::vector<Row> rows;
  for (const Variant& v : variants()) {
    Row row;
    row.name = v.name;
    PoseDifferentiator a(v.params), b(v.params);
    row.sinusoid = test::track(a, {.trajectory = &sinusoid, .settle = 1.5, .position_noise = 10e-6, .rotation_noise = 1e-5});
    row.min_jerk = test::track(b, {.trajectory = &min_jerk, .settle = 1.5, .position_noise = 10e-6, .rotation_noise = 1e-5});
    rest_checks(v.params, row);
    const std::vector<FrequencyPoint> response = frequency_response(v.params, frequencies);
    row.peak_a = linear_peak(response);
    row.peak_domega = angular_peak(response);
    row.residual_25 = residual("free_motion", v.params, 25.0, false);
    rows.push_back(row);
  }
  std::printf("| variant | a RMS sin / mj (m/s²) | a lag sin / mj (ms) | ω̇ RMS sin / mj (rad/s²) | "
              "ω̇ lag sin / mj (ms) | at rest σ a, ω̇ (actual RMS) | gain peak a, ω̇ (dB @ Hz) | "
              "25 kg residual (N) |\n");
  for (const Row& r : rows) {
    std::printf("| %s | %.3f / %.3f | %.0f / %.0f | %.3f / %.3f | %.0f / %.0f | %.3f, %.3f (%.3f, %.3f) "
                "| %+.1f @ %.1f, %+.1f @ %.1f | %.2f |\n", r.name.c_str(), r.sinusoid.a.rms,
                r.min_jerk.a.rms, 1e3 * r.sinusoid.a_lag, 1e3 * r.min_jerk.a_lag, r.sinusoid.domega.rms,
                r.min_jerk.domega.rms, 1e3 * r.sinusoid.domega_lag, 1e3 * r.min_jerk.domega_lag,
                r.sigma_a, r.sigma_domega, r.noise_a, r.noise_domega, r.peak_a.gain_db,
                r.peak_a.frequency, r.peak_domega.gain_db, r.peak_domega.frequency, r.residual_25);
  }
  const std::string jerk_name = "constant_jerk/eskf";
  double best = 1e300;
  std::string best_name;
  for (const Row& r : rows)
    if (r.residual_25 < best) best = r.residual_25, best_name = r.name;
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.name == jerk_name; });
  ASSERT_NE(it, rows.end());
  EXPECT_LE(it->residual_25, 1.001 * best) << "lowest: " << best_name;
}

}  // namespace
}  // namespace loadcomp::estimation
