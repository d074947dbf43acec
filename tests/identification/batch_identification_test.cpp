// Payload identification on synthetic data: the excitation trajectory, batch weighted
// least squares with the offset, zero-lag (RTS-smoothed) vs causal pose derivatives, physical
// consistency, conditioning, and the free-motion residual with identified parameters.

#include "loadcomp/identification/batch_identification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/identification/excitation.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::identification {
namespace {

using estimation::PoseDerivativeTrack;
using estimation::smooth_pose_derivatives;
using estimation::filter_pose_derivatives;
using load::to_sensor_motion;

constexpr double kRate = 500.0;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
const Vector6d kTrueOffset = (Vector6d() << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02).finished();

/// The paper's aluminium cylinder (1.042 kg, 3.6 cm, ⌀ 11.5 cm), 2 cm above the sensor.
InertialParameters cylinder() {
  return InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.02 + 0.018),
      InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

/// A load with every entry of Φ non-zero.
InertialParameters generic_load() {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  return InertialParameters::from_com_inertia(
      1.7, Eigen::Vector3d(0.012, -0.021, 0.055),
      R * Eigen::Vector3d(2e-3, 3e-3, 4e-3).asDiagonal() * R.transpose());
}

const identification::ExcitationTrajectory& excitation() {
  static const identification::ExcitationTrajectory traj{identification::ExcitationParams{}};
  return traj;
}

struct Log {
  std::vector<trajectory::TrajectoryPoint> truth;
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<Vector6d> readings;
};

/// Samples traj at 500 Hz. noisy: pose σ 10 µm / 1e-5 rad and the FtSensor twin's default
/// noise and quantisation (Mini45); otherwise exact poses and readings. Offset kTrueOffset.
Log simulate(const trajectory::Trajectory& traj, const InertialParameters& load, bool noisy,
             unsigned seed = 3) {
  sim::FtSensorParams sp;
  sp.offset = kTrueOffset;
  sp.seed = seed;
  if (!noisy) {
    sp.noise_std.setZero();
    sp.resolution.setZero();
  }
  sim::FtSensor sensor(sp, load);
  sim::PoseNoise noise(noisy ? 1e-5 : 0.0, noisy ? 1e-5 : 0.0, seed + 100);
  Log log;
  const int n = static_cast<int>(traj.duration() * kRate);
  for (int k = 0; k <= n; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k / kRate);
    log.truth.push_back(x);
    estimation::FlangePoseSample pose;
    pose.t = x.t;
    pose.p_base_flange = noisy ? noise.position(x.p_base) : x.p_base;
    pose.q_base_flange = noisy ? noise.orientation(x.q_base) : x.q_base;
    log.poses.push_back(pose);
    log.readings.push_back(sensor.read(x));
    EXPECT_FALSE(sensor.saturated()) << x.t;
  }
  return log;
}

SensorMotion exact_motion(const trajectory::TrajectoryPoint& x) {
  return to_sensor_motion(x.q_base.toRotationMatrix(), x.a_base, x.omega_body, x.domega_body,
                          kGravity);
}

IdentificationResult identify_exact(const Log& log, const IdentificationParams& params = {}) {
  BatchIdentification id(params);
  for (std::size_t k = 0; k < log.truth.size(); ++k)
    EXPECT_EQ(id.add(exact_motion(log.truth[k]), log.readings[k]), Status::kOk);
  return id.solve();
}

IdentificationResult identify_from(const PoseDerivativeTrack& track, const Log& log,
                                   const IdentificationParams& params = {}) {
  BatchIdentification id(params);
  for (std::size_t k = 0; k < log.readings.size(); ++k)
    if (accepted(track.status[k]))
      id.add(to_sensor_motion(track.estimates[k], kGravity), log.readings[k]);
  return id.solve();
}

struct Errors {
  double mass_rel, com_mm, inertia_rel;  // |Δm|/m, ‖Δc‖ (mm), ‖ΔI_c‖_F/‖I_c‖_F
  Eigen::Vector3d inertia_diag_rel;      // per diagonal entry of I_c
};
Errors errors(const InertialParameters& est, const InertialParameters& truth) {
  Errors e;
  e.mass_rel = std::abs(est.mass() - truth.mass()) / truth.mass();
  e.com_mm = 1e3 * (est.com() - truth.com()).norm();
  e.inertia_rel = (est.inertia_com() - truth.inertia_com()).norm() / truth.inertia_com().norm();
  e.inertia_diag_rel = ((est.inertia_com() - truth.inertia_com()).diagonal().array() /
                        truth.inertia_com().diagonal().array())
                           .abs();
  return e;
}
void print(const char* what, const IdentificationResult& r, const InertialParameters& truth) {
  const Errors e = errors(r.load, truth);
  std::printf(
      "%s: status %s cond %.1f, mass %.3f %%, com %.3f mm, I_c %.2f %% (diag %.2f %.2f %.2f %%), "
      "consistent %d\n  residual rms %.4f %.4f %.4f N, %.5f %.5f %.5f Nm; offset err %.4f N "
      "%.5f Nm\n",
      what, to_string(r.status).c_str(), r.condition_number, 100 * e.mass_rel, e.com_mm,
      100 * e.inertia_rel, 100 * e.inertia_diag_rel(0), 100 * e.inertia_diag_rel(1),
      100 * e.inertia_diag_rel(2), r.data_consistent, r.residual_rms(0), r.residual_rms(1),
      r.residual_rms(2), r.residual_rms(3), r.residual_rms(4), r.residual_rms(5),
      (r.offset - kTrueOffset).head<3>().cwiseAbs().maxCoeff(),
      (r.offset - kTrueOffset).tail<3>().cwiseAbs().maxCoeff());
}

// ---------------------------------------------------------------------------------------------
// Excitation trajectory

TEST(Excitation, StartsAndEndsAtRestAtTheCentre) {
  const identification::ExcitationTrajectory& traj = excitation();
  const identification::ExcitationParams& p = traj.params();
  for (double t : {0.0, traj.duration()}) {
    const trajectory::TrajectoryPoint x = traj.at(t);
    EXPECT_LT((x.p_base - p.p_center).norm(), 1e-12) << t;
    EXPECT_LT(x.q_base.angularDistance(p.q_center), 1e-12) << t;
    EXPECT_LT(x.v_base.norm() + x.a_base.norm(), 1e-12) << t;
    EXPECT_LT(x.omega_body.norm() + x.domega_body.norm(), 1e-12) << t;
  }
}

TEST(Excitation, LimitsHoldOnADenseGrid) {
  const identification::ExcitationTrajectory& traj = excitation();
  const identification::ExcitationParams& p = traj.params();
  double v = 0, a = 0, w = 0, dw = 0;
  Eigen::Vector3d dev = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 2000 * traj.duration(); ++k) {  // 2 kHz, 8× check_rate
    const trajectory::TrajectoryPoint x = traj.at(k / 2000.0);
    v = std::max(v, x.v_base.norm());
    a = std::max(a, x.a_base.norm());
    w = std::max(w, x.omega_body.norm());
    dw = std::max(dw, x.domega_body.norm());
    dev = dev.cwiseMax((x.p_base - p.p_center).cwiseAbs());
  }
  const identification::ExcitationReport& r = traj.report();
  // Measured (default params, seed 1): candidate 0 of 12, cond 3.19 (16 unknowns, exact
  // motion); peaks 0.443 m/s, 2.04 m/s², 2.49 rad/s, 8.46 rad/s², 1.15 rad, excursion
  // 0.062 0.198 0.095 m: the workspace in y and ω bind.
  std::printf("excitation: candidate %d, cond %.2f; peaks %.3f m/s %.3f m/s^2 %.3f rad/s "
              "%.3f rad/s^2 %.3f rad, excursion %.3f %.3f %.3f m\n",
              r.candidate, r.condition_number, v, a, w, dw, r.peak_angle, dev(0), dev(1), dev(2));
  EXPECT_LE(v, p.max_speed);
  EXPECT_LE(a, p.max_acceleration);
  EXPECT_LE(w, p.max_angular_speed);
  EXPECT_LE(dw, p.max_angular_acceleration);
  EXPECT_LE(r.peak_angle, p.max_angle);
  EXPECT_TRUE((dev.array() <= p.workspace_half_extent.array()).all());
  // The tightest limit is reached (the scaling uses the room it has), within the 1 % margin.
  const double use = std::max({v / p.max_speed, a / p.max_acceleration,
                               (dev.array() / p.workspace_half_extent.array()).maxCoeff()});
  EXPECT_GT(use, 0.97);
  EXPECT_GT(std::max({w / p.max_angular_speed, dw / p.max_angular_acceleration,
                      r.peak_angle / p.max_angle}),
            0.97);
  EXPECT_NEAR(r.peak_speed, v, 0.01 * v);
}

TEST(Excitation, DerivativesMatchFiniteDifferences) {
  const identification::ExcitationTrajectory& traj = excitation();
  const double h = 1e-5;
  for (double t : {0.7, 1.9, 5.3, 12.1, 22.9}) {
    const trajectory::TrajectoryPoint x0 = traj.at(t - h), x = traj.at(t), x1 = traj.at(t + h);
    // Measured (worst of the five times): 9.5e-11, 8.6e-10, 3.5e-10, 3.6e-9.
    EXPECT_LT((x.v_base - (x1.p_base - x0.p_base) / (2 * h)).norm(), 3e-10) << t;
    EXPECT_LT((x.a_base - (x1.v_base - x0.v_base) / (2 * h)).norm(), 2.5e-9) << t;
    const Eigen::AngleAxisd d(x0.q_base.conjugate() * x1.q_base);  // body-frame rotation
    EXPECT_LT((x.omega_body - d.angle() * d.axis() / (2 * h)).norm(), 1e-9) << t;
    EXPECT_LT((x.domega_body - (x1.omega_body - x0.omega_body) / (2 * h)).norm(), 1e-8) << t;
  }
}

TEST(Excitation, TheSearchKeepsTheBestConditionedCandidate) {
  identification::ExcitationParams one;
  one.candidates = 1;
  const identification::ExcitationTrajectory first(one);
  EXPECT_LE(excitation().report().condition_number, first.report().condition_number);
  EXPECT_LT(excitation().report().condition_number, 8.0);  // measured 3.19
}

TEST(Excitation, RejectsBadConfiguration) {
  const auto bad = [](auto edit) {
    identification::ExcitationParams p;
    p.candidates = 1;
    edit(p);
    return [p] { identification::ExcitationTrajectory t(p); };
  };
  EXPECT_THROW(bad([](auto& p) { p.duration = 3.0; })(), std::invalid_argument);  // fade
  EXPECT_THROW(bad([](auto& p) { p.max_speed = 0.0; })(), std::invalid_argument);
  EXPECT_THROW(bad([](auto& p) { p.max_angle = -0.1; })(), std::invalid_argument);
  EXPECT_THROW(bad([](auto& p) { p.harmonics = 10; })(), std::invalid_argument);  // grid
  EXPECT_THROW(bad([](auto& p) { p.workspace_half_extent.x() = 0.0; })(), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Batch identification

TEST(BatchIdentification, RecoversExactParametersFromExactData) {
  const InertialParameters truth = generic_load();
  const IdentificationResult r = identify_exact(simulate(excitation(), truth, false));
  print("exact", r, truth);
  ASSERT_EQ(r.status, IdentificationStatus::kOk);
  EXPECT_TRUE(r.data_consistent);
  const Vector10d& phi = truth.vector();
  const double inertia_scale = truth.inertia_sensor().trace() / 3.0;
  for (int j = 0; j < 10; ++j) {
    const double scale = j < InertialParameters::kInertia ? std::abs(phi(j)) : inertia_scale;
    EXPECT_LT(std::abs(r.load.vector()(j) - phi(j)), 1e-11 * scale) << j;  // roundoff, 8e-14
  }
  // The readings come from the simulator's own Newton–Euler model, the fit from the regressor:
  // they agree to roundoff (measured 1.6e-14 of the offset, 8e-14 of Φ's scale).
  EXPECT_LT((r.offset - kTrueOffset).cwiseAbs().maxCoeff(),
            1e-12 * kTrueOffset.cwiseAbs().maxCoeff());
  // The residuals come from the accumulated sums (Σr² − 2xᵀb + xᵀNx, with Σr² ≈ 1e6): their
  // floor is cancellation, measured 1.4e-6 N, against readings of ~20 N.
  EXPECT_LT(r.residual_rms.maxCoeff(), 1e-5);
}

TEST(BatchIdentification, KnownOffsetLeavesTenUnknowns) {
  const InertialParameters truth = cylinder();
  IdentificationParams p;
  p.estimate_offset = false;
  p.offset = kTrueOffset;
  const IdentificationResult r = identify_exact(simulate(excitation(), truth, false), p);
  ASSERT_EQ(r.status, IdentificationStatus::kOk);
  EXPECT_LT((r.load.vector() - truth.vector()).cwiseAbs().maxCoeff(), 1e-13);  // measured 4.4e-16
  EXPECT_EQ(r.offset, kTrueOffset);
  EXPECT_EQ(r.offset_std, Vector6d::Zero());
}

TEST(BatchIdentification, ReadingConventionIsHonoured) {
  const InertialParameters truth = cylinder();
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  // The load-on-sensor twin reads −W_sl + F_o.
  sim::FtSensorParams sp;
  sp.reading = ReadingConvention::kLoadOnSensor;
  sp.noise_std.setZero();
  sp.resolution.setZero();
  sp.offset = kTrueOffset;
  sim::FtSensor sensor(sp, truth);
  IdentificationParams p;
  p.reading = ReadingConvention::kLoadOnSensor;
  BatchIdentification id(p);
  for (int k = 0; k <= traj.duration() * kRate; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k / kRate);
    id.add(exact_motion(x), sensor.read(x));
  }
  const IdentificationResult r = id.solve();
  ASSERT_EQ(r.status, IdentificationStatus::kOk) << to_string(r.status) << " " << r.condition_number;
  EXPECT_NEAR(r.load.mass(), truth.mass(), 1e-12);    // measured 6.0e-14
  EXPECT_LT((r.offset - kTrueOffset).norm(), 1e-11);  // measured 5.6e-13
}

struct NoisyFits {
  IdentificationResult smoothed, causal;
};
const NoisyFits& noisy_fits() {
  static const NoisyFits fits = [] {
    const Log log = simulate(excitation(), cylinder(), true);
    const estimation::PoseDifferentiatorParams dp;
    return NoisyFits{identify_from(smooth_pose_derivatives(log.poses, dp), log),
                     identify_from(filter_pose_derivatives(log.poses, dp), log)};
  }();
  return fits;
}

TEST(BatchIdentification, PaperNoiseLevelsThroughTheSmoother) {
  const InertialParameters truth = cylinder();
  const IdentificationResult& r = noisy_fits().smoothed;
  print("noisy, RTS-smoothed", r, truth);
  std::printf("  std: m %.2e kg, h %.2e %.2e %.2e kg m, I %.2e .. %.2e kg m^2; sigma^2 %.2f\n",
              r.phi_std(0), r.phi_std(1), r.phi_std(2), r.phi_std(3),
              r.phi_std.tail<6>().minCoeff(), r.phi_std.tail<6>().maxCoeff(), r.variance_factor);
  // Measured (24 s at 500 Hz, seeded, the default differentiator's smoother): mass 0.002 %, com
  // 0.001 mm, I_c 0.30 % (Frobenius; diagonal 0.22 0.24 0.03 %), offset within 0.3 mN /
  // 2e-5 N·m, residual rms 0.036 N, 9e-4 N·m (sensor σ 0.035 N, 8.9e-4 N·m), cond 4.3,
  // consistent without projection. σ from σ̂²(AᵀWA)⁻¹: m 5.2e-5 kg, σ̂² = 1.03. Bounds ≈ 2.5–3×
  // measured.
  ASSERT_EQ(r.status, IdentificationStatus::kOk);
  const Errors e = errors(r.load, truth);
  EXPECT_LT(e.mass_rel, 6e-5);
  EXPECT_LT(e.com_mm, 0.003);
  EXPECT_LT(e.inertia_rel, 0.008);
  EXPECT_LT((r.offset - kTrueOffset).head<3>().cwiseAbs().maxCoeff(), 8e-4);
  EXPECT_LT((r.offset - kTrueOffset).tail<3>().cwiseAbs().maxCoeff(), 4e-5);
  EXPECT_TRUE((r.phi_std.array() > 0.0).all());
  EXPECT_TRUE(r.phi_std.allFinite());
}

TEST(BatchIdentification, ZeroLagEstimatesBeatTheCausalFilter) {
  const InertialParameters truth = cylinder();
  const NoisyFits& f = noisy_fits();
  print("noisy, causal filter", f.causal, truth);
  // Measured, causal (the default PoseDifferentiator) vs RTS-smoothed: mass 0.077 % vs 0.002 %,
  // com 0.017 vs 0.001 mm, I_c 3.1 % vs 0.30 %, force residual rms 0.10 vs 0.036 N, torque
  // 0.0027 vs 0.0009 N·m. The causal error mostly corrupts the inertia (ω̇ is the noisiest input).
  ASSERT_EQ(f.causal.status, IdentificationStatus::kOk);
  const Errors s = errors(f.smoothed.load, truth), c = errors(f.causal.load, truth);
  EXPECT_LT(f.smoothed.residual_rms.head<3>().maxCoeff(), f.causal.residual_rms.head<3>().maxCoeff());
  EXPECT_LT(s.inertia_rel, c.inertia_rel);
  EXPECT_LT(s.mass_rel + s.com_mm / 10, c.mass_rel + c.com_mm / 10);
}

TEST(BatchIdentification, MotionWithoutRotationIsReportedIllConditioned) {
  identification::ExcitationParams p;
  p.max_angle = 0.0;
  p.candidates = 2;
  const identification::ExcitationTrajectory translation_only(p);
  EXPECT_FALSE(std::isfinite(translation_only.report().condition_number));
  const Log log = simulate(translation_only, cylinder(), true);
  // Exact motion: the inertia columns are zero.
  const IdentificationResult exact = identify_exact(log);
  EXPECT_EQ(exact.status, IdentificationStatus::kIllConditioned);
  EXPECT_FALSE(exact.load.mass() > 0.0);  // nothing fitted
  EXPECT_NEAR(exact.weakest_direction.segment<6>(InertialParameters::kInertia).norm(), 1.0, 1e-9);
  // Estimated motion: ω̇ is the filters' noise only; column scaling would call that well
  // conditioned, the excitation check does not.
  const IdentificationResult est =
      identify_from(smooth_pose_derivatives(log.poses, estimation::PoseDifferentiatorParams{}), log);
  std::printf("translation only, estimated motion: status %s, cond %.1f, rms |domega| %.4f\n",
              to_string(est.status).c_str(), est.condition_number, est.angular_acceleration_rms);
  // Measured: kNotExcited, cond 27.9 (looks fine), RMS ‖ω̇‖ 0.015 rad/s² < 0.5.
  EXPECT_EQ(est.status, IdentificationStatus::kNotExcited);
}

TEST(BatchIdentification, InconsistentDataAreReportedAndProjected) {
  // Readings of an impossible load (I_c with a principal moment above the other two's sum),
  // written directly since the sensor twin refuses it.
  const InertialParameters base = cylinder();
  Vector10d phi = base.vector();
  phi(InertialParameters::kIzz) += 2.5e-3;  // I_zz,c ≈ 4.2e-3 > 2 × 0.97e-3
  BatchIdentification id{IdentificationParams{}};
  for (int k = 0; k <= excitation().duration() * kRate; ++k) {
    const SensorMotion m = exact_motion(excitation().at(k / kRate));
    id.add(m, non_contact_wrench(m, phi) + kTrueOffset);
  }
  const IdentificationResult r = id.solve();
  std::printf("inconsistent: %s\n", r.consistency.c_str());
  ASSERT_EQ(r.status, IdentificationStatus::kOk);
  EXPECT_FALSE(r.data_consistent);
  EXPECT_FALSE(r.consistency.empty());
  EXPECT_LT((r.phi_unconstrained - phi).norm(), 1e-12);  // measured 1.5e-14
  EXPECT_NO_THROW(r.load.validate());
  EXPECT_NEAR(r.load.mass(), phi(0), 1e-12);
  // The projection moved only what it had to.
  EXPECT_LT((r.load.com() - base.com()).norm(), 1e-13);  // measured 6.7e-16
  EXPECT_GT(r.residual_rms.tail<3>().maxCoeff(), 1e-3);  // measured 2.5e-3 N·m
}

TEST(MakeConsistent, KeepsConsistentParametersAndClampsTheRest) {
  const Vector10d phi = cylinder().vector();
  const ConsistentParameters same = make_consistent(phi, 1e-3, 1e-3);
  EXPECT_TRUE(same.was_consistent);
  EXPECT_EQ(same.load.vector(), phi);
  Vector10d bad = phi;
  bad(0) = -0.2;
  const ConsistentParameters fixed = make_consistent(bad, 1e-3, 1e-3);
  EXPECT_FALSE(fixed.was_consistent);
  EXPECT_NO_THROW(fixed.load.validate());
  EXPECT_DOUBLE_EQ(fixed.load.mass(), 1e-3);
  // A negative principal moment: the result satisfies the margin and is a fixed point.
  Vector10d neg = phi;
  neg(InertialParameters::kIxx) -= 2e-3;
  const ConsistentParameters fixed2 = make_consistent(neg, 1e-3, 1e-2);
  EXPECT_FALSE(fixed2.was_consistent);
  EXPECT_TRUE(make_consistent(fixed2.load.vector(), 1e-3, 1e-2).was_consistent);
}

TEST(BatchIdentification, TooFewSamplesAndBadInput) {
  BatchIdentification id{IdentificationParams{}};
  SensorMotion m;
  m.g_sensor = kGravity;
  EXPECT_EQ(id.add(m, Vector6d::Zero()), Status::kOk);
  EXPECT_EQ(id.solve().status, IdentificationStatus::kTooFewSamples);
  m.omega_sensor.x() = NAN;
  EXPECT_EQ(id.add(m, Vector6d::Zero()), Status::kNonFinite);
  EXPECT_EQ(id.samples(), 1);
  IdentificationParams p;
  p.reading_std(2) = 0.0;
  EXPECT_THROW(BatchIdentification{p}, std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The identified parameters in the paper's free-motion test (tests/contact/free_motion_test.cpp)

contact::ContactEstimate last;
Vector6d free_motion_residual_rms(const InertialParameters& model) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  sim::PoseNoise noise(1e-5, 1e-5, 42);
  estimation::PoseDifferentiator diff(estimation::PoseDifferentiatorParams{});
  sim::FtSensorParams sp;
  sp.offset = kTrueOffset;
  sp.seed = 7;
  sim::FtSensor sensor(sp, cylinder());
  contact::ContactEstimatorParams ep;
  ep.compensation.load = model;
  contact::ContactEstimator est(ep);
  Vector6d sum = Vector6d::Zero();
  int n = 0;
  for (int k = 0; k <= traj.duration() * kRate; ++k) {
    const double t = k / kRate;
    const trajectory::TrajectoryPoint x = traj.at(t);
    estimation::FlangePoseSample pose;
    pose.t = t;
    pose.p_base_flange = noise.position(x.p_base);
    pose.q_base_flange = noise.orientation(x.q_base);
    diff.update(pose);
    est.update(t, sensor.read(x), diff.estimate());
    if (!est.estimate().offset_ready) continue;
    sum += est.estimate().contact.cwiseAbs2();
    ++n;
  }
  return (sum / n).cwiseSqrt();
}

TEST(BatchIdentification, FreeMotionResidualWithIdentifiedParameters) {
  const Vector6d with_true = free_motion_residual_rms(cylinder());
  const Vector6d with_identified = free_motion_residual_rms(noisy_fits().smoothed.load);
  std::printf("free-motion raw contact rms, true params:       %.4f %.4f %.4f N, %.5f %.5f %.5f Nm\n"
              "free-motion raw contact rms, identified params: %.4f %.4f %.4f N, %.5f %.5f %.5f Nm\n",
              with_true(0), with_true(1), with_true(2), with_true(3), with_true(4), with_true(5),
              with_identified(0), with_identified(1), with_identified(2), with_identified(3),
              with_identified(4), with_identified(5));
  // Measured: 0.0796 0.0819 0.0860 N, 0.00298 0.00285 0.00089 N·m with the identified Φ and with
  // the true one alike (to the printed digits): the residual is the differentiator's error, not
  // the parameters.
  for (int i = 0; i < 6; ++i) EXPECT_LE(with_identified(i), 1.02 * with_true(i)) << i;
}

TEST(DerivedStd, JacobianMatchesCentralDifferencesOfComAndInertiaAboutIt) {
  // A load with every entry of Φ nonzero: an off-centre, tilted cylinder.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, -2.0, 0.5).normalized())
                                .toRotationMatrix();
  const InertialParameters L = InertialParameters::from_com_inertia(
      2.3, Eigen::Vector3d(0.012, -0.03, 0.045),
      R * InertialParameters::solid_cylinder_inertia(2.3, 0.05, 0.12) * R.transpose());
  const auto derived = [](const Vector10d& phi) {
    const InertialParameters p = InertialParameters::from_vector(phi);
    const Eigen::Matrix3d I = p.inertia_com();
    Eigen::Matrix<double, 9, 1> out;
    out << p.com(), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
    return out;
  };
  const Vector10d phi = L.vector();
  const Eigen::Matrix<double, 9, 10> J = derived_jacobian(phi);
  for (int j = 0; j < 10; ++j) {
    const double h = 1e-6 * std::max(std::abs(phi(j)), 1e-3);
    Vector10d up = phi, down = phi;
    up(j) += h;
    down(j) -= h;
    const Eigen::Matrix<double, 9, 1> fd = (derived(up) - derived(down)) / (2.0 * h);
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(J(i, j), fd(i), 1e-6 * std::max(1.0, std::abs(fd(i)))) << i << ", " << j;
  }
  // σ: √diag(J Σ Jᵀ); with Σ = σ_m² e₀e₀ᵀ only the mass's column counts.
  Eigen::Matrix<double, 10, 10> cov = Eigen::Matrix<double, 10, 10>::Zero();
  cov(0, 0) = 1e-4;
  const DerivedStd s = derived_std(phi, cov);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.com(i), 1e-2 * std::abs(J(i, 0)), 1e-15);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.inertia_com(i), 1e-2 * std::abs(J(3 + i, 0)), 1e-15);
}

}  // namespace
}  // namespace loadcomp::identification
