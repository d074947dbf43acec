#include "loadcomp/baseline/kdl_differentiator.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::baseline {
namespace {

using estimation::FlangePoseSample;
using estimation::PoseDifferentiator;

constexpr double kDt = 0.002;  // s, 500 Hz

FlangePoseSample sample_at(const trajectory::TrajectoryPoint& x) {
  return FlangePoseSample{x.t, x.p_base, x.q_base};
}

TEST(KdlDifferentiator, RejectsBadParams) {
  KdlDifferentiatorParams p;
  p.max_dt = 0.0;
  EXPECT_THROW(KdlDifferentiator{p}, std::invalid_argument);
  p = {};
  p.flange_to_sensor.q.coeffs() << 0.0, 0.0, 0.0, 2.0;
  EXPECT_THROW(KdlDifferentiator{p}, std::invalid_argument);
}

TEST(KdlDifferentiator, FirstSampleInitialisesThenVelocityThenAcceleration) {
  const auto traj = trajectory::SinusoidTrajectory::standard();
  KdlDifferentiator d({});
  EXPECT_FALSE(d.initialized());
  EXPECT_EQ(d.update(sample_at(traj.at(0.0))), Status::kInitialized);
  EXPECT_TRUE(d.estimate().v_base_sensor.isZero());
  EXPECT_TRUE(d.estimate().omega_sensor.isZero());
  EXPECT_EQ(d.update(sample_at(traj.at(kDt))), Status::kOk);
  EXPECT_TRUE(d.has_velocity());
  EXPECT_FALSE(d.has_acceleration());
  EXPECT_GT(d.estimate().omega_sensor.norm(), 0.0);
  EXPECT_TRUE(d.estimate().domega_sensor.isZero());
  EXPECT_EQ(d.update(sample_at(traj.at(2 * kDt))), Status::kOk);
  EXPECT_TRUE(d.has_acceleration());
  EXPECT_GT(d.estimate().domega_sensor.norm(), 0.0);
  // A gap longer than max_dt restarts.
  EXPECT_EQ(d.update(sample_at(traj.at(1.0))), Status::kInitialized);
  EXPECT_FALSE(d.has_velocity());
}

TEST(KdlDifferentiator, BadInputLeavesStateUntouched) {
  const auto traj = trajectory::SinusoidTrajectory::standard();
  KdlDifferentiator d({});
  for (int k = 0; k < 3; ++k) d.update(sample_at(traj.at(k * kDt)));
  const KdlDerivatives before = d.estimate();

  FlangePoseSample bad = sample_at(traj.at(3 * kDt));
  bad.p_base_flange.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.update(bad), Status::kNonFinite);
  bad = sample_at(traj.at(3 * kDt));
  bad.q_base_flange.coeffs() *= 1.1;
  EXPECT_EQ(d.update(bad), Status::kBadQuaternion);
  EXPECT_EQ(d.update(sample_at(traj.at(2 * kDt))), Status::kTimeNotIncreasing);
  EXPECT_EQ(d.estimate().t, before.t);
  EXPECT_EQ(d.estimate().omega_sensor, before.omega_sensor);
  EXPECT_EQ(d.estimate().domega_sensor, before.domega_sensor);

  // The next good sample continues as if nothing had happened.
  KdlDifferentiator clean({});
  for (int k = 0; k < 4; ++k) clean.update(sample_at(traj.at(k * kDt)));
  EXPECT_EQ(d.update(sample_at(traj.at(3 * kDt))), Status::kOk);
  EXPECT_EQ(d.estimate().domega_sensor, clean.estimate().domega_sensor);
}

TEST(KdlDifferentiator, NegatedQuaternionGivesSameRates) {
  const auto traj = trajectory::SinusoidTrajectory::standard();
  KdlDifferentiator a({}), b({});
  for (int k = 0; k < 5; ++k) {
    FlangePoseSample s = sample_at(traj.at(k * kDt));
    a.update(s);
    if (k % 2 == 1) s.q_base_flange.coeffs() *= -1.0;
    b.update(s);
  }
  EXPECT_LT((a.estimate().omega_sensor - b.estimate().omega_sensor).norm(), 1e-9);
  EXPECT_LT((a.estimate().domega_sensor - b.estimate().domega_sensor).norm(), 1e-6);
}

TEST(KdlDifferentiator, UpdateDoesNotAllocate) {
  const auto traj = trajectory::SinusoidTrajectory::standard();
  std::vector<FlangePoseSample> samples;
  for (int k = 0; k < 50; ++k) samples.push_back(sample_at(traj.at(k * kDt)));
  KdlDifferentiator d({});
  test::AllocationCounter counter;
  for (const auto& s : samples) d.update(s);
  EXPECT_EQ(counter.count(), 0u);
}

// Noise-free 500 Hz sinusoid. A backward difference is the rate at the middle of the step, so
// against the truth at t_k the error is the lag: ≈ |ω̇|·Δt/2 for ω and v, |ω̈|·Δt for ω̇ and a.
// Against the truth at the matching instants (t_k − Δt/2, t_k − Δt) it is O(Δt²).
// Measured (max over 4 s, |ω̇| up to 8.98 rad/s²): ω error 8.98e-3 rad/s at t_k (= |ω̇|max·Δt/2),
// 1.04e-5 rad/s at t_k − Δt/2; ω̇ error 0.119 rad/s² at t_k, 1.45e-4 rad/s² at t_k − Δt;
// v error 3.5e-6 m/s at t_k − Δt/2, a error 5.0e-5 m/s² at t_k − Δt.
TEST(KdlDifferentiator, ApproachesTruthOnNoiseFreeSinusoid) {
  const auto traj = trajectory::SinusoidTrajectory::standard(4.0);
  // A sensor offset from the flange, so that the flange→sensor composition is exercised too.
  KdlDifferentiatorParams params;
  params.flange_to_sensor.p = Eigen::Vector3d(0.01, -0.02, 0.05);
  params.flange_to_sensor.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  KdlDifferentiator d(params);
  const Eigen::Quaterniond q_sf = params.flange_to_sensor.q.conjugate();
  const Eigen::Vector3d p_fs = params.flange_to_sensor.p;
  // The flange pose that puts the sensor frame on the trajectory.
  auto flange_sample = [&](const trajectory::TrajectoryPoint& x) {
    const Eigen::Quaterniond q_bf = x.q_base * q_sf;
    return FlangePoseSample{x.t, x.p_base - q_bf * p_fs, q_bf};
  };

  double w_now = 0, w_mid = 0, dw_now = 0, dw_lag = 0, v_mid = 0, a_lag = 0, dw_max = 0;
  const int n = static_cast<int>(traj.duration() / kDt);
  for (int k = 0; k <= n; ++k) {
    const double t = k * kDt;
    d.update(flange_sample(traj.at(t)));
    if (!d.has_acceleration()) continue;
    const KdlDerivatives& e = d.estimate();
    const auto now = traj.at(t), mid = traj.at(t - 0.5 * kDt), lag = traj.at(t - kDt);
    w_now = std::max(w_now, (e.omega_sensor - now.omega_body).norm());
    w_mid = std::max(w_mid, (e.omega_sensor - mid.omega_body).norm());
    dw_now = std::max(dw_now, (e.domega_sensor - now.domega_body).norm());
    dw_lag = std::max(dw_lag, (e.domega_sensor - lag.domega_body).norm());
    v_mid = std::max(v_mid, (e.v_base_sensor - mid.v_base).norm());
    a_lag = std::max(a_lag, (e.a_base_sensor - lag.a_base).norm());
    dw_max = std::max(dw_max, now.domega_body.norm());
  }
  std::printf("noise-free: |dw|max %.3g; omega err %.3g (t_k) %.3g (t_k-dt/2); "
              "domega err %.3g (t_k) %.3g (t_k-dt); v err %.3g, a err %.3g (matching instants)\n",
              dw_max, w_now, w_mid, dw_now, dw_lag, v_mid, a_lag);
  EXPECT_LT(w_now, 0.55 * dw_max * kDt);  // the half-step lag, nothing more
  EXPECT_LT(w_now, 1e-2);
  EXPECT_LT(w_mid, 2e-5);
  EXPECT_LT(dw_now, 0.15);
  EXPECT_LT(dw_lag, 3e-4);
  EXPECT_LT(v_mid, 1e-5);
  EXPECT_LT(a_lag, 1e-4);
}

struct Rms {
  double a = 0, omega = 0, domega = 0;
};

struct Comparison {
  Rms kf, kdl;
};

// Both differentiators on the same noisy pose stream; RMS of the error norms after 1 s.
Comparison compare(const trajectory::Trajectory& traj, std::uint64_t seed) {
  sim::PoseNoise noise(10e-6, 1e-5, seed);
  estimation::PoseDifferentiatorParams kf_params = estimation::PoseDifferentiatorParams::paper();
  kf_params.nominal_dt = kDt;
  PoseDifferentiator kf(kf_params);
  KdlDifferentiator kdl({});
  Comparison c;
  int count = 0;
  const int n = static_cast<int>(traj.duration() / kDt);
  for (int k = 0; k <= n; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k * kDt);
    const FlangePoseSample s{x.t, noise.position(x.p_base), noise.orientation(x.q_base)};
    kf.update(s);
    kdl.update(s);
    if (x.t < 1.0) continue;
    const auto& e = kf.estimate();
    const auto& b = kdl.estimate();
    c.kf.a += (e.a_base_sensor - x.a_base).squaredNorm();
    c.kf.omega += (e.omega_sensor - x.omega_body).squaredNorm();
    c.kf.domega += (e.domega_sensor - x.domega_body).squaredNorm();
    c.kdl.a += (b.a_base_sensor - x.a_base).squaredNorm();
    c.kdl.omega += (b.omega_sensor - x.omega_body).squaredNorm();
    c.kdl.domega += (b.domega_sensor - x.domega_body).squaredNorm();
    ++count;
  }
  for (Rms* r : {&c.kf, &c.kdl}) {
    r->a = std::sqrt(r->a / count);
    r->omega = std::sqrt(r->omega / count);
    r->domega = std::sqrt(r->domega / count);
  }
  return c;
}

void print(const char* name, const Comparison& c) {
  std::printf("%s RMS after 1 s   a (m/s^2)   omega (rad/s)   domega (rad/s^2)\n", name);
  std::printf("  Kalman filter   %10.4g  %14.4g  %16.4g\n", c.kf.a, c.kf.omega, c.kf.domega);
  std::printf("  KDL diff()      %10.4g  %14.4g  %16.4g\n", c.kdl.a, c.kdl.omega, c.kdl.domega);
  std::printf("  ratio KDL/KF    %10.3g  %14.3g  %16.3g\n", c.kdl.a / c.kf.a,
              c.kdl.omega / c.kf.omega, c.kdl.domega / c.kf.domega);
}

// Pose noise σ = 10 µm and 1e-5 rad at 500 Hz, RMS of the error norm after 1 s (seed 7).
// The paper's filters (PoseDifferentiatorParams::paper(), Δt_nom = 0.002 s) against the raw KDL
// baseline (no FIR), as in the paper's Fig. 3–4.
// Measured:                   a (m/s²)   ω (rad/s)   ω̇ (rad/s²)
//   sinusoid        KF        0.247      0.00439     0.690
//                   KDL       10.53      0.0134      10.50     ratios 42.6, 3.06, 15.2
//   minimum jerk    KF        0.223      0.00417     0.650
//                   KDL       10.57      0.0133      10.49     ratios 47.3, 3.19, 16.1
// The floors asserted below sit about a third under the measured ratios.
TEST(KdlDifferentiator, KalmanFilterBeatsKdlOnNoisyPoses) {
  const Comparison sin = compare(trajectory::SinusoidTrajectory::standard(), 7);
  print("sinusoid", sin);
  const Comparison mj = compare(trajectory::MinimumJerkTrajectory::standard(), 7);
  print("minimum jerk", mj);
  for (const Comparison* c : {&sin, &mj}) {
    EXPECT_GE(c->kdl.domega / c->kf.domega, 10.0);
    EXPECT_GE(c->kdl.a / c->kf.a, 25.0);
    EXPECT_GE(c->kdl.omega / c->kf.omega, 2.0);
  }
}

}  // namespace
}  // namespace loadcomp::baseline
