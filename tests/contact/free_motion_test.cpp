// The paper's free-motion test (Sec. V-B, V-C) on synthetic data: the 1.042 kg aluminium
// cylinder on an ATI Mini45-like sensor, moved along MinimumJerkTrajectory::standard() (1 m/s,
// 3 m/s², rotations up to 90°) at 500 Hz; the robot reports the pose with σ = 10 µm / 1e-5 rad
// noise, a real PoseDifferentiator with the paper's filters (PoseDifferentiatorParams::paper())
// differentiates it, and the ContactEstimator starts from an untared sensor whose offset it
// estimates at the initial rest. The chain and threshold are the paper's (config/paper.yaml:
// 4th-order 2.5 Hz Butterworth, Eq. 31–32 as printed); tests/contact/detection_chain_test.cpp
// measures the defaults.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/demo/scoring.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::contact {
namespace {

constexpr double kRate = 500.0;

load::InertialParameters cylinder() {
  return load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.02 + 0.018),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

/// Φ with every entry off by ±2 % (alternating signs, mass +2 %).
load::InertialParameters cylinder_with_errors() {
  Vector10d phi = cylinder().vector();
  for (int j = 0; j < 10; ++j) phi(j) *= (j % 2 == 0) ? 1.02 : 0.98;
  return load::InertialParameters::from_vector(phi);
}

struct Sample {
  double t;
  Status status;
  ContactEstimate est;
  Vector6d truth;  // the environment's wrench on the load
};

using ContactFn = std::function<Vector6d(double)>;

const Vector6d kTrueOffset = (Vector6d() << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02).finished();

std::vector<Sample> run(const load::InertialParameters& model, const ContactFn& contact,
                        Vector6d* offset_estimate = nullptr) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  sim::PoseNoise noise(1e-5, 1e-5, 42);
  estimation::PoseDifferentiator diff(estimation::PoseDifferentiatorParams::paper());
  sim::FtSensorParams sp;
  sp.offset = kTrueOffset;
  sp.seed = 7;
  sim::FtSensor sensor(sp, cylinder());
  ContactEstimatorParams ep;
  ep.compensation.load = model;
  ContactEstimator est(ep.with_paper_chain());

  std::vector<Sample> out;
  const int n = static_cast<int>(traj.duration() * kRate);
  for (int k = 0; k <= n; ++k) {
    const double t = k / kRate;
    const trajectory::TrajectoryPoint x = traj.at(t);
    estimation::FlangePoseSample pose;
    pose.t = t;
    pose.p_base_flange = noise.position(x.p_base);
    pose.q_base_flange = noise.orientation(x.q_base);
    diff.update(pose);
    const Vector6d w = contact(t);
    const Status s = est.update(t, sensor.read(x, w), diff.estimate());
    out.push_back({t, s, est.estimate(), w});
  }
  if (offset_estimate) *offset_estimate = est.compensation().offset();
  return out;
}

Vector6d no_contact(double) { return Vector6d::Zero(); }

struct Stats {
  Vector6d rms = Vector6d::Zero(), peak = Vector6d::Zero();
  int n = 0;
};

Stats error_stats(const std::vector<Sample>& run, const std::function<Vector6d(const Sample&)>& e,
                  double t_from = 0.0) {
  Stats s;
  for (const Sample& x : run) {
    if (!x.est.offset_ready || x.t < t_from) continue;
    const Vector6d v = e(x);
    s.rms += v.cwiseAbs2();
    s.peak = s.peak.cwiseMax(v.cwiseAbs());
    ++s.n;
  }
  s.rms = (s.rms / std::max(s.n, 1)).cwiseSqrt();
  return s;
}

std::string format(const Vector6d& v) {
  char b[160];
  std::snprintf(b, sizeof b, "%.4f %.4f %.4f N, %.5f %.5f %.5f Nm", v(0), v(1), v(2), v(3), v(4),
                v(5));
  return b;
}

void print(const char* what, const Stats& s) {
  std::printf("%s (n=%d)\n  rms  %s\n  peak %s\n", what, s.n, format(s.rms).c_str(),
              format(s.peak).c_str());
}

int count_exceeding(const std::vector<Sample>& run, const std::function<Vector6d(const Sample&)>& value,
                    const std::function<Vector6d(const Sample&)>& threshold) {
  int n = 0;
  for (const Sample& x : run)
    if (x.est.offset_ready && (value(x).cwiseAbs().array() > threshold(x).array()).any()) ++n;
  return n;
}

TEST(FreeMotion, ExactParametersLeaveAResidualNearZero) {
  Vector6d offset;
  const std::vector<Sample> r = run(cylinder(), no_contact, &offset);
  // The offset is estimated over the first rest window (0.5 s by default), then the outputs start.
  EXPECT_EQ(r[160].status, Status::kNotReady);
  int ready_at = -1;
  for (std::size_t k = 0; k < r.size() && ready_at < 0; ++k)
    if (r[k].status == Status::kInitialized) ready_at = static_cast<int>(k);
  ASSERT_GE(ready_at, 0);
  EXPECT_NEAR(r[ready_at].t, contact::OffsetEstimatorParams{}.duration, 0.03);
  // The window is the reading minus the load's gravity: after the differentiator's first
  // estimates (refused as motion) it ends 20 ms into the first move, whose inertial wrench it
  // then holds too (mostly I·ω̇ on τ_y). That part, from the true motion, plus the sensor's
  // noise averaged over the window (σ 0.03 N / 8e-4 N·m over 251 samples) is the error.
  const int n = 251;
  ASSERT_GE(ready_at, n - 1);
  sim::FtSensor truth(sim::FtSensorParams{}, cylinder());
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  Vector6d inertial = Vector6d::Zero();
  for (int k = ready_at - n + 1; k <= ready_at; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(r[k].t);
    trajectory::TrajectoryPoint still;
    still.q_base = x.q_base;
    inertial += (truth.non_contact(x) - truth.non_contact(still)) / n;
  }
  std::printf("offset error %s\n  of which the window's motion %s\n",
              format(offset - kTrueOffset).c_str(), format(inertial).c_str());
  // Measured 0.0137 N, of which 0.0132 N the window's part of the first move (when the
  // start-up refusals end, and so how far the window reaches into the move, follows the noise).
  EXPECT_LT((offset - kTrueOffset).head<3>().cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((offset - kTrueOffset - inertial).head<3>().cwiseAbs().maxCoeff(), 4 * 0.03 / std::sqrt(n));
  EXPECT_LT((offset - kTrueOffset - inertial).tail<3>().cwiseAbs().maxCoeff(), 4 * 8e-4 / std::sqrt(n));

  const Stats raw = error_stats(r, [](const Sample& x) { return x.est.contact; });
  const Stats filt = error_stats(r, [](const Sample& x) { return x.est.filtered; });
  print("raw contact, exact params", raw);
  print("filtered contact, exact params", filt);
  // Measured over 4.46 s of motion (seeded, 0.5 s offset window):
  //   raw      rms 0.136 0.134 0.154 N, 0.0051 0.0051 0.0010 N·m;
  //            peak 0.59 0.50 0.67 N, 0.021 0.021 0.0036 N·m (at the moves' jerk peaks, from the
  //            Kalman filter's acceleration lag);
  //   filtered rms 0.090 0.084 0.108 N, peak 0.24 0.20 0.24 N, 0.009 N·m.
  EXPECT_LT(raw.rms.head<3>().maxCoeff(), 0.17);
  EXPECT_LT(raw.rms.tail<3>().maxCoeff(), 0.006);
  EXPECT_LT(raw.peak.head<3>().maxCoeff(), 0.8);
  EXPECT_LT(raw.peak.tail<3>().maxCoeff(), 0.03);
  EXPECT_LT(filt.rms.head<3>().maxCoeff(), 0.12);
  EXPECT_LT(filt.peak.head<3>().maxCoeff(), 0.3);
  EXPECT_LT(filt.peak.tail<3>().maxCoeff(), 0.011);
  for (const Sample& x : r) ASSERT_EQ(x.est.human.cwiseAbs().maxCoeff(), 0.0) << x.t;
}

TEST(FreeMotion, AdaptiveThresholdAvoidsFalseDetectionsWithTwoPercentErrors) {
  const std::vector<Sample> r = run(cylinder_with_errors(), no_contact);
  const Stats raw = error_stats(r, [](const Sample& x) { return x.est.contact; });
  print("raw contact, 2% errors", raw);
  const Vector6d f_min = UncertaintyThresholdParams{}.f_min;
  const int adaptive = count_exceeding(r, [](const Sample& x) { return x.est.contact; },
                                       [](const Sample& x) { return x.est.threshold; });
  const int fixed = count_exceeding(r, [](const Sample& x) { return x.est.contact; },
                                    [&](const Sample&) { return f_min; });
  int human = 0;
  for (const Sample& x : r) human += x.est.human.cwiseAbs().maxCoeff() > 0.0;
  std::printf("false detections: adaptive %d fixed %d, human nonzero %d\n", adaptive, fixed, human);
  // Measured: raw rms 0.20 0.18 0.29 N, peak 0.61 0.65 0.76 N; F_th ≈ 1.0 N (mostly the 2σ of
  // the Kalman acceleration); samples with |F_c| > F_th: 0 adaptive, 501 of 2231 with F_min alone.
  EXPECT_EQ(adaptive, 0);
  EXPECT_GT(fixed, 100);
  EXPECT_EQ(human, 0);
  const Stats filt = error_stats(r, [](const Sample& x) { return x.est.filtered; });
  print("filtered, 2% errors", filt);
}

// A human push during the motion: 10 N ± 5 N at 1.2 Hz along sensor x, with 0.3 s raised-cosine
// ramps, on the cylinder's side (0, r, mid-height): it also makes τ_y and τ_z.
const Eigen::Vector3d kPushPoint(0.0, 0.0575, 0.038);
double ramp(double t, double t0, double t1, double edge) {
  if (t <= t0 || t >= t1) return 0.0;
  const double u = std::min({1.0, (t - t0) / edge, (t1 - t) / edge});
  return 0.5 - 0.5 * std::cos(std::numbers::pi * u);
}
Vector6d push(double t) {
  const double f = ramp(t, 1.0, 4.0, 0.3) * (10.0 + 5.0 * std::sin(2 * std::numbers::pi * 1.2 * (t - 1.0)));
  return sim::FtSensor::contact_at(Eigen::Vector3d(f, 0.0, 0.0), kPushPoint);
}

TEST(FreeMotion, HumanPushIsDetectedAndTracked) {
  const std::vector<Sample> r = run(cylinder(), push);
  // Raw and filtered errors against the true push over the push; the filtered x force's lag
  // behind the true one over 1.0 … 4.2 s (shifts up to 0.3 s).
  std::vector<Eigen::Vector3d> filtered_x, truth_x;
  std::size_t first = 0;
  for (const Sample& x : r) {
    if (x.t > 4.2) break;
    if (x.t < 1.0) first = filtered_x.size() + 1;
    filtered_x.emplace_back(x.est.filtered(0), 0.0, 0.0);
    truth_x.emplace_back(x.truth(0), 0.0, 0.0);
  }
  const demo::LagScore lag = demo::score_lag(filtered_x, truth_x, first, 1.0 / kRate, 0, 150);
  const double best_lag = lag.lag, best_rms = lag.rms_aligned;
  const Stats raw = error_stats(r, [](const Sample& x) { return x.est.contact - x.truth; }, 1.0);
  const Stats filt = error_stats(r, [](const Sample& x) { return x.est.filtered - x.truth; }, 1.0);
  print("raw - truth", raw);
  print("filtered - truth", filt);
  std::printf("best lag %.3f s, rms at best lag %.4f N\n", best_lag, best_rms);
  int detected = 0, n_mid = 0, wrong_sign = 0;
  for (const Sample& x : r) {
    if (x.t > 1.4 && x.t < 3.8) {
      ++n_mid;
      detected += x.est.human(0) > 0.0 && x.est.human(4) > 0.0 && x.est.human(5) < 0.0;
    }
    wrong_sign += x.est.human(0) < 0.0;
  }
  std::printf("detected %d / %d, wrong sign %d\n", detected, n_mid, wrong_sign);
  // Measured: detected on f_x, τ_y, τ_z in every sample of [1.4, 3.8] s, never with the wrong
  // sign; the filtered estimate lags the push by 0.175 s (the filter's group delay, ≈ 0.17 s
  // at low frequency) and then follows it with 0.35 N rms (raw − truth: 0.12–0.16 N rms).
  EXPECT_EQ(detected, n_mid);
  EXPECT_EQ(wrong_sign, 0);
  EXPECT_GT(best_lag, 0.12);
  EXPECT_LT(best_lag, 0.22);
  EXPECT_LT(best_rms, 0.45);
  EXPECT_LT(raw.rms.head<3>().maxCoeff(), 0.17);
}

// An accidental impact: a 15 ms, 40 N half-sine along −y on the cylinder's side, mid-motion.
Vector6d impact(double t) {
  const double t0 = 2.2, T = 0.015;
  const double f = (t > t0 && t < t0 + T) ? 40.0 * std::sin(std::numbers::pi * (t - t0) / T) : 0.0;
  return sim::FtSensor::contact_at(Eigen::Vector3d(0.0, -f, 0.0), Eigen::Vector3d(0.0575, 0, 0.038));
}

TEST(FreeMotion, ImpactIsSuppressedByTheLowPass) {
  const std::vector<Sample> r = run(cylinder(), impact);
  const Stats raw = error_stats(r, [](const Sample& x) { return x.est.contact; });
  const Stats filt = error_stats(r, [](const Sample& x) { return x.est.filtered; });
  const Stats human = error_stats(r, [](const Sample& x) { return x.est.human; });
  print("raw", raw);
  print("filtered", filt);
  print("human", human);
  // Measured: raw peak 40.0 N (f_y), 2.29 N·m (τ_z); filtered peak 2.36 N, 0.13 N·m;
  // human output peak 1.34 N, 0.030 N·m, against 39 N without the low-pass.
  EXPECT_GT(raw.peak(1), 35.0);
  EXPECT_LT(filt.peak(1), 2.6);
  EXPECT_LT(human.peak.head<3>().maxCoeff(), 1.6);
  EXPECT_LT(human.peak.tail<3>().maxCoeff(), 0.05);
}

}  // namespace
}  // namespace loadcomp::contact
