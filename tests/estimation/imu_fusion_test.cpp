// The IMU in the pose differentiator: a gyro and an accelerometer with biases as further
// measurements of both filters, against the exact motion of the project's test trajectories
// and against the same filters on the pose alone.

#include <cmath>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/estimation/imu_fusion.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/tracking.hpp"

namespace loadcomp::estimation {
namespace {

const Eigen::Vector3d kG(0.0, 0.0, -9.81);

/// What an IMU mounted at `mount` (the IMU frame in the sensor frame) reads along the exact
/// motion of the sensor frame: the rate and the specific force at its origin, its axes,
/// plus biases (sensor axes) and white noise of the given σ per sample.
struct ImuTwin {
  Pose mount;
  Eigen::Vector3d gyro_bias_sensor = Eigen::Vector3d(0.005, -0.003, 0.004);
  Eigen::Vector3d accel_bias_sensor = Eigen::Vector3d(0.08, -0.05, 0.10);
  double gyro_std = 0.0, accel_std = 0.0;
  sim::RandomStream rng{11};

  ImuSample read(const trajectory::TrajectoryPoint& m) {
    const Eigen::Matrix3d R_bs = m.q_base.toRotationMatrix();
    const Eigen::Matrix3d R_si = mount.q.toRotationMatrix();
    const Eigen::Vector3d& w = m.omega_body;
    const Eigen::Vector3d lever = m.domega_body.cross(mount.p) + w.cross(w.cross(mount.p));
    ImuSample s;
    s.t = m.t;
    s.gyro_imu = R_si.transpose() * (w + gyro_bias_sensor) + gyro_std * rng.normal_vector<3>();
    s.specific_force_imu =
        R_si.transpose() * (R_bs.transpose() * (m.a_base - kG) + lever + accel_bias_sensor) +
        accel_std * rng.normal_vector<3>();
    return s;
  }
};

PoseDifferentiatorParams with_imu(PoseDifferentiatorParams p, const Pose& mount = {}) {
  p.imu.enabled = true;
  if (p.angular.filter == AngularFilter::kEkf) p.angular.filter = AngularFilter::kEskf;
  p.imu.sensor_to_imu = mount;
  p.imu.rate = 500.0;
  return p;
}

FlangePoseSample pose_sample(const trajectory::TrajectoryPoint& m, sim::PoseNoise& noise) {
  return {m.t, noise.position(m.p_base), noise.orientation(m.q_base)};
}

/// The errors of the fused estimate along a trajectory: poses at 500 Hz with the paper's noise,
/// IMU samples at imu_rate with `twin`'s noise.
struct FusedRun {
  test::ErrorStats a, omega, domega, pose_a, pose_domega;
  Eigen::Vector3d gyro_bias_error = Eigen::Vector3d::Zero(), accel_bias_error = Eigen::Vector3d::Zero();
  int fused = 0, samples = 0;
};

FusedRun run_fused(PoseDifferentiator& diff, ImuTwin& twin, const trajectory::Trajectory& traj,
                   double imu_rate, double settle = 1.5) {
  sim::PoseNoise noise(1e-5, 1e-5, 3);
  PoseDifferentiatorParams pose_only_params = diff.params();
  pose_only_params.imu.enabled = false;
  PoseDifferentiator pose_only(pose_only_params);
  FusedRun r;
  int next_imu = 0;
  for (int k = 0; k * 0.002 <= traj.duration(); ++k) {
    const double t = k * 0.002;
    for (; next_imu / imu_rate <= t; ++next_imu) {
      const Status s = diff.imu(twin.read(traj.at(next_imu / imu_rate)));
      EXPECT_TRUE(accepted(s) || (s == Status::kNotReady && !diff.initialized())) << t;
    }
    const trajectory::TrajectoryPoint truth = traj.at(t);
    const FlangePoseSample pose = pose_sample(truth, noise);
    EXPECT_TRUE(accepted(diff.update(pose)));
    EXPECT_TRUE(accepted(pose_only.update(pose)));
    if (t < settle) continue;
    const PoseDerivatives& e = diff.estimate();
    ++r.samples;
    r.fused += e.imu ? 1 : 0;
    r.a.add(e.a_base_sensor - truth.a_base);
    r.omega.add(e.omega_sensor - truth.omega_body);
    r.domega.add(e.domega_sensor - truth.domega_body);
    r.pose_a.add(pose_only.estimate().a_base_sensor - truth.a_base);
    r.pose_domega.add(pose_only.estimate().domega_sensor - truth.domega_body);
  }
  r.gyro_bias_error = diff.imu_fusion().gyro_bias_sensor() - twin.gyro_bias_sensor;
  r.accel_bias_error = diff.imu_fusion().accel_bias_sensor() - twin.accel_bias_sensor;
  return r;
}

ImuTwin bmi088_twin(const ImuFusionParams& p, const Pose& mount = {}) {
  ImuTwin twin{mount};
  twin.gyro_std = p.gyro.noise_density * std::sqrt(p.rate / 2.0);
  twin.accel_std = p.accel.noise_density * std::sqrt(p.rate / 2.0);
  return twin;
}

TEST(ImuFusion, ValidatesItsParametersByName) {
  const auto message = [](const ImuFusionParams& p) -> std::string {
    try {
      ImuFusion f(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ImuFusionParams p;
  p.rate = 0.0;
  EXPECT_NE(message(p).find("imu.rate"), std::string::npos);
  p = {};
  p.sensor_to_imu.q = Eigen::Quaterniond(0.9, 0.0, 0.0, 0.0);
  EXPECT_NE(message(p).find("imu.sensor_to_imu.rotation"), std::string::npos);
  p = {};
  p.accel.bias_walk = -1.0;
  EXPECT_NE(message(p).find("imu.accel.bias_walk"), std::string::npos);
  PoseDifferentiatorParams d;
  d.imu.accel.noise_density = std::nan("");
  EXPECT_THROW(PoseDifferentiator{d}, std::invalid_argument);
  d = PoseDifferentiatorParams::paper();
  d.imu.enabled = true;  // with the paper's ekf
  try {
    PoseDifferentiator diff(d);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angular.filter"), std::string::npos) << e.what();
  }
}

TEST(ImuFusion, RejectsBadSamplesAndLeavesTheStateUntouched) {
  PoseDifferentiator diff(with_imu(PoseDifferentiatorParams::paper()));
  ImuTwin twin;
  trajectory::TrajectoryPoint rest;
  EXPECT_EQ(diff.imu(twin.read(rest)), Status::kNotReady);  // no pose yet
  sim::PoseNoise exact(0.0, 0.0, 1);
  ASSERT_EQ(diff.update(pose_sample(rest, exact)), Status::kInitialized);
  EXPECT_FALSE(diff.estimate().imu);
  rest.t = 0.001;
  EXPECT_EQ(diff.imu(twin.read(rest)), Status::kOk);
  const ImuFusion before = diff.imu_fusion();

  ImuSample bad = twin.read(rest);
  bad.t = 0.0015;
  bad.gyro_imu.y() = std::nan("");
  EXPECT_EQ(diff.imu(bad), Status::kNonFinite);
  bad = twin.read(rest);  // t = 0.001 again
  EXPECT_EQ(diff.imu(bad), Status::kTimeNotIncreasing);
  EXPECT_EQ(diff.imu_fusion().t_last(), before.t_last());
  // Only the good sample is in the interval.
  ImuFusion fusion = diff.imu_fusion();
  ImuMeasurement m;
  ASSERT_TRUE(fusion.take(0.002, m));
  EXPECT_EQ(m.samples, 1);
  EXPECT_EQ(m.t, 0.001);
  rest.t = 0.002;
  ASSERT_TRUE(accepted(diff.update(pose_sample(rest, exact))));
  EXPECT_TRUE(diff.estimate().imu);

  // Disabled, samples are ignored.
  PoseDifferentiator plain(PoseDifferentiatorParams::paper());
  EXPECT_EQ(plain.imu(bad), Status::kOk);
  rest.t = 0.0;
  ASSERT_TRUE(accepted(plain.update(pose_sample(rest, exact))));
  rest.t = 0.002;
  EXPECT_EQ(plain.imu(twin.read(rest)), Status::kOk);
  ASSERT_TRUE(accepted(plain.update(pose_sample(rest, exact))));
  EXPECT_FALSE(plain.estimate().imu);
}

TEST(ImuFusion, TakesTheMeanOfAnIntervalWithItsVariance) {
  ImuFusionParams p;
  p.sensor_to_imu.q = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  ImuFusion fusion(p);
  ImuMeasurement m;
  EXPECT_FALSE(fusion.take(0.0, m));  // nothing yet
  for (int k = 1; k <= 4; ++k) {
    ImuSample s;
    s.t = 0.001 * k;
    s.gyro_imu = Eigen::Vector3d(k, 0.0, 0.0);            // IMU x is sensor y
    s.specific_force_imu = Eigen::Vector3d(0.0, 2.0 * k, 9.81);  // IMU y is sensor −x
    ASSERT_EQ(fusion.add(s), Status::kOk);
  }
  ASSERT_TRUE(fusion.take(0.004, m));
  EXPECT_EQ(m.samples, 4);
  EXPECT_NEAR(m.t, 0.0025, 1e-15);
  EXPECT_TRUE(m.omega_sensor.isApprox(Eigen::Vector3d(0.0, 2.5, 0.0), 1e-12)) << m.omega_sensor.transpose();
  EXPECT_TRUE(m.specific_force_sensor.isApprox(Eigen::Vector3d(-5.0, 0.0, 9.81), 1e-12));
  const double var = p.gyro.noise_density * p.gyro.noise_density * p.rate / 2.0;
  EXPECT_NEAR(m.omega_variance, var / 4.0, 1e-18);
  EXPECT_FALSE(fusion.take(0.005, m));  // the interval restarted
  ImuSample late;
  late.t = 0.005;
  ASSERT_EQ(fusion.add(late), Status::kOk);
  EXPECT_FALSE(fusion.take(0.005 + p.max_age + 1e-6, m));  // too old for this update
}

TEST(ImuFusion, AtRestTheBiasesConvergeToThePosesAccuracy) {
  const PoseDifferentiatorParams p = with_imu(PoseDifferentiatorParams::paper());
  PoseDifferentiator diff(p);
  ImuTwin twin = bmi088_twin(p.imu);
  trajectory::MinimumJerkTrajectory::Params rest;
  rest.q_start = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0).normalized());
  rest.rest = 2.0;
  const trajectory::MinimumJerkTrajectory still(rest);
  // Two seconds at a tilted pose: a = 0, ω = 0.
  const FusedRun r = run_fused(diff, twin, still, 500.0, 0.5);
  EXPECT_LT(r.accel_bias_error.norm(), 0.01) << r.accel_bias_error.transpose();
  EXPECT_LT(r.gyro_bias_error.norm(), 1e-3) << r.gyro_bias_error.transpose();
  // The reported σ covers the error.
  EXPECT_LT(r.accel_bias_error.cwiseAbs().maxCoeff(),
            3.0 * std::sqrt(diff.imu_fusion().accel_bias_variance().maxCoeff()));
  EXPECT_EQ(r.fused, r.samples);
  EXPECT_LT(r.a.rms, 0.06);  // from 0.5 s on: the biases still converge
  EXPECT_LT(r.omega.rms, 3e-3);
}

/// Exact readings (no bias, almost no noise) of an IMU mounted at `mount`, fused along the
/// standard sinusoid; the filter assumes the IMU at `assumed`.
FusedRun exact_imu_run(const Pose& mount, const Pose& assumed) {
  PoseDifferentiatorParams p = with_imu(PoseDifferentiatorParams::paper(), assumed);
  p.imu.gyro.noise_density = p.imu.accel.noise_density = 1e-6;
  PoseDifferentiator diff(p);
  ImuTwin twin{mount};
  twin.gyro_bias_sensor.setZero();
  twin.accel_bias_sensor.setZero();
  return run_fused(diff, twin, trajectory::SinusoidTrajectory::standard(), 500.0);
}

TEST(ImuFusion, ARotatedMountIsExactAndALeverArmCostsItsAngularAccelerationError) {
  Pose mount;
  mount.q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const FusedRun at_origin = exact_imu_run(mount, mount);
  // What is left is the accelerometer bias's estimate: its pose-only reference lags in this
  // continuous motion (the bias error stays below 0.01 m/s²).
  EXPECT_LT(at_origin.a.rms, 0.015) << "pose alone " << at_origin.pose_a.rms;
  EXPECT_LT(at_origin.accel_bias_error.norm(), 0.01);
  EXPECT_LT(at_origin.omega.rms, 2e-4);
  EXPECT_LT(at_origin.domega.rms, at_origin.pose_domega.rms);

  // 15 cm out: the tangential term ω̇ × r uses the estimated ω̇, so a is off by about
  // |r|·(ω̇'s error), still far better than the pose alone.
  mount.p = Eigen::Vector3d(0.12, -0.05, 0.08);
  const FusedRun lever = exact_imu_run(mount, mount);
  EXPECT_LT(lever.a.rms, 1.2 * mount.p.norm() * lever.domega.rms + at_origin.a.rms);
  EXPECT_LT(lever.a.rms, 0.3 * lever.pose_a.rms);
  // Without the lever-arm terms the same run is far off.
  EXPECT_GT(exact_imu_run(mount, {Eigen::Vector3d::Zero(), mount.q}).a.rms, 10.0 * lever.a.rms);
}

TEST(ImuFusion, BeatsThePoseAloneOnTheMinimumJerkMoves) {
  // BMI088-class noise and biases, the paper's pose noise; the IMU at 1 kHz, poses at 500 Hz.
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  for (const PoseDifferentiatorParams& base :
       {PoseDifferentiatorParams::paper(), test::constant_jerk_params()}) {
    PoseDifferentiatorParams p = with_imu(base);
    p.imu.rate = 1000.0;
    PoseDifferentiator diff(p);
    ImuTwin twin = bmi088_twin(p.imu);
    const FusedRun r = run_fused(diff, twin, traj, 1000.0);
    std::printf("model %-21s a %.4f (pose %.4f) m/s², ω %.5f rad/s, ω̇ %.4f (pose %.4f) rad/s², "
                "bias errors %.4f m/s², %.5f rad/s\n",
                std::string(to_string(base.model)).c_str(), r.a.rms, r.pose_a.rms, r.omega.rms,
                r.domega.rms, r.pose_domega.rms, r.accel_bias_error.norm(), r.gyro_bias_error.norm());
    EXPECT_EQ(r.fused, r.samples);
    EXPECT_LT(r.a.rms, 0.065);
    EXPECT_LT(r.a.rms, 0.3 * r.pose_a.rms);
    EXPECT_LT(r.omega.rms, 4e-3);
    // The pose's 10 µrad noise differentiated twice is still the better source of ω̇ than a
    // MEMS gyro differentiated once: the gyro adds little.
    EXPECT_LT(r.domega.rms, r.pose_domega.rms);
    EXPECT_LT(r.accel_bias_error.norm(), 0.02);
    EXPECT_LT(r.gyro_bias_error.norm(), 5e-4);
  }
}

TEST(ImuFusion, ASlowerImuIsCarriedBetweenItsSamples) {
  PoseDifferentiatorParams p = with_imu(PoseDifferentiatorParams::paper());
  p.imu.rate = 400.0;
  PoseDifferentiator diff(p);
  ImuTwin twin = bmi088_twin(p.imu);
  const FusedRun r = run_fused(diff, twin, trajectory::MinimumJerkTrajectory::standard(), 400.0);
  EXPECT_GT(r.fused, 0.75 * r.samples);  // 4 of 5 updates have a new sample
  EXPECT_LT(r.a.rms, 0.065);
  EXPECT_LT(r.a.rms, 0.3 * r.pose_a.rms);
}

TEST(ImuFusion, AnUpdateWithoutARecentSampleIsThePosesAlone) {
  PoseDifferentiator diff(with_imu(PoseDifferentiatorParams::paper()));
  ImuTwin twin;
  sim::PoseNoise exact(0.0, 0.0, 1);
  trajectory::TrajectoryPoint m;
  for (int k = 0; k <= 20; ++k) {
    m.t = k * 0.002;
    if (k <= 10) {
      ASSERT_TRUE(accepted(diff.imu(twin.read(m))) || k == 0);
    }
    ASSERT_TRUE(accepted(diff.update(pose_sample(m, exact))));
    EXPECT_EQ(diff.estimate().imu, k >= 1 && k <= 10) << m.t;  // one sample per update
  }
}

TEST(ImuFusion, UpdatesWithoutAllocating) {
  for (const PoseDifferentiatorParams& base : {PoseDifferentiatorParams::paper(), test::constant_jerk_params()}) {
  const PoseDifferentiatorParams p = with_imu(base);
  PoseDifferentiator diff(p);
  ImuTwin twin = bmi088_twin(p.imu);
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  sim::PoseNoise noise(1e-5, 1e-5, 3);
  std::vector<ImuSample> imu;
  std::vector<FlangePoseSample> poses;
  for (int k = 0; k < 2000; ++k) {
    imu.push_back(twin.read(traj.at(k * 0.002)));
    poses.push_back(pose_sample(traj.at(k * 0.002 + 1e-4), noise));
  }
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    diff.imu(imu[static_cast<std::size_t>(k)]);
    diff.update(poses[static_cast<std::size_t>(k)]);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(diff.estimate().imu);
  }
}

}  // namespace
}  // namespace loadcomp::estimation
