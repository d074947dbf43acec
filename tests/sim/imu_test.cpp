// sim::Imu: gravity at rest, the mount's rotation, the lever arm's centripetal and tangential
// terms against finite differences of the IMU origin, the noise's σ from its density, the bias
// walk, the zero-order hold at the IMU's own rate; sim::ClosedLoop's IMU samples, recorded and
// fused by the pipeline.

#include "loadcomp/sim/imu.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/scenario.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::sim {
namespace {

const Eigen::Vector3d kGravityBase(0.0, 0.0, -9.81);

ImuParams exact_params() {
  ImuParams p;
  p.gyro_noise_density = p.accel_noise_density = 0.0;
  p.gyro_bias.setZero();
  p.accel_bias.setZero();
  return p;
}

trajectory::TrajectoryPoint at_rest(const Eigen::Quaterniond& q_base_sensor) {
  trajectory::TrajectoryPoint m;
  m.p_base = Eigen::Vector3d(0.5, 0.1, 0.4);
  m.q_base = q_base_sensor;
  return m;
}

// Sample std of one component over the samples.
double sample_std(const std::vector<Eigen::Vector3d>& x, int axis) {
  double mean = 0.0, sq = 0.0;
  for (const auto& v : x) mean += v(axis);
  mean /= static_cast<double>(x.size());
  for (const auto& v : x) sq += (v(axis) - mean) * (v(axis) - mean);
  return std::sqrt(sq / static_cast<double>(x.size() - 1));
}

TEST(Imu, AtRestLevelReadsGravityUpPlusBias) {
  ImuParams p;
  p.gyro_noise_density = p.accel_noise_density = 0.0;
  p.p_sensor_imu = Eigen::Vector3d(0.03, -0.02, 0.05);  // a lever arm changes nothing at rest
  Imu imu(p, kGravityBase);
  const ImuSample& s = imu.sample_at(0.0, [](double) { return at_rest(Eigen::Quaterniond::Identity()); });
  EXPECT_EQ(s.t, 0.0);
  EXPECT_NEAR((s.gyro_imu - Eigen::Vector3d(0.005, -0.003, 0.004)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s.specific_force_imu - Eigen::Vector3d(0.08, -0.05, 9.81 + 0.10)).norm(), 0.0, 1e-14);

  // Tilted by 30° about base x: "up" in sensor axes is (0, sin 30°, cos 30°)·9.81.
  Imu tilted(exact_params(), kGravityBase);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitX()));
  const ImuSample& r = tilted.sample_at(0.0, [&q](double) { return at_rest(q); });
  EXPECT_NEAR((r.specific_force_imu - 9.81 * Eigen::Vector3d(0.0, 0.5, std::sqrt(0.75))).norm(), 0.0, 1e-13);
  EXPECT_EQ(r.gyro_imu.norm(), 0.0);
}

TEST(Imu, RotatedMountRotatesBothReadings) {
  // IMU axes: x_imu = y_sensor, y_imu = −x_sensor, z_imu = z_sensor (90° about sensor z).
  ImuParams p = exact_params();
  p.q_sensor_imu = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  Imu mounted(p, kGravityBase), aligned(exact_params(), kGravityBase);
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  for (const double t : {0.3, 1.7, 4.2}) {
    const trajectory::TrajectoryPoint m = traj.at(t);
    const ImuSample a = aligned.ideal(m), b = mounted.ideal(m);
    ASSERT_GT(a.gyro_imu.norm(), 0.1);
    for (const auto& [va, vb] : {std::pair{a.gyro_imu, b.gyro_imu},
                                 std::pair{a.specific_force_imu, b.specific_force_imu}}) {
      EXPECT_NEAR(vb.x(), va.y(), 1e-12) << t;
      EXPECT_NEAR(vb.y(), -va.x(), 1e-12) << t;
      EXPECT_NEAR(vb.z(), va.z(), 1e-12) << t;
    }
  }
}

TEST(Imu, SpinGivesCentripetalAndTangentialTerms) {
  // Level, spinning about sensor z at ω = 3 rad/s and ω̇ = 2 rad/s², r = 0.1 m along sensor x:
  // a = ω×(ω×r) + ω̇×r = (−ω²·0.1, ω̇·0.1, 0).
  ImuParams p = exact_params();
  p.p_sensor_imu = Eigen::Vector3d(0.1, 0.0, 0.0);
  Imu imu(p, kGravityBase);
  trajectory::TrajectoryPoint m = at_rest(Eigen::Quaterniond::Identity());
  m.omega_body = Eigen::Vector3d(0.0, 0.0, 3.0);
  m.domega_body = Eigen::Vector3d(0.0, 0.0, 2.0);
  const ImuSample s = imu.ideal(m);
  EXPECT_NEAR((s.specific_force_imu - Eigen::Vector3d(-0.9, 0.2, 9.81)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((s.gyro_imu - m.omega_body).norm(), 0.0, 1e-15);
}

TEST(Imu, LeverArmMatchesFiniteDifferencesOfTheImuOrigin) {
  // p_base_imu(t) = p_base(t) + R_base_sensor(t)·r; a = its second central difference,
  // ω_sensor from the rotation between q(t − h) and q(t + h).
  ImuParams p = exact_params();
  p.p_sensor_imu = Eigen::Vector3d(0.05, -0.03, 0.12);
  p.q_sensor_imu = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  Imu imu(p, kGravityBase);
  ImuParams centred = p;
  centred.p_sensor_imu.setZero();
  Imu at_origin(centred, kGravityBase);
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  const Eigen::Quaterniond q_imu_sensor = p.q_sensor_imu.conjugate();
  const auto p_imu = [&](double t) {
    const trajectory::TrajectoryPoint m = traj.at(t);
    return Eigen::Vector3d(m.p_base + m.q_base * p.p_sensor_imu);
  };
  const double h = 1e-3;
  double largest_lever_term = 0.0;
  for (double t = 0.25; t < 10.0; t += 0.25) {
    const trajectory::TrajectoryPoint m = traj.at(t);
    const Eigen::Vector3d a_fd = (p_imu(t + h) - 2.0 * p_imu(t) + p_imu(t - h)) / (h * h);
    const Eigen::Vector3d f_fd = q_imu_sensor * (m.q_base.conjugate() * (a_fd - kGravityBase));
    const Eigen::Vector3d w_fd =
        q_imu_sensor * math::rotation_vector(traj.at(t - h).q_base.conjugate() * traj.at(t + h).q_base) / (2.0 * h);
    const ImuSample s = imu.ideal(m);
    EXPECT_NEAR((s.specific_force_imu - f_fd).norm(), 0.0, 1e-3) << t;
    EXPECT_NEAR((s.gyro_imu - w_fd).norm(), 0.0, 1e-4) << t;
    largest_lever_term = std::max(largest_lever_term, (s.specific_force_imu - at_origin.ideal(m).specific_force_imu).norm());
  }
  std::printf("largest lever-arm term %.3f m/s^2\n", largest_lever_term);
  EXPECT_GT(largest_lever_term, 0.3);  // the check above sees the lever arm
}

TEST(Imu, NoiseSigmaIsDensityTimesRootHalfRate) {
  for (const double rate : {1000.0, 200.0}) {
    ImuParams p;
    p.rate = rate;
    p.seed = 3;
    Imu imu(p, kGravityBase);
    const int n = 20000;
    std::vector<Eigen::Vector3d> gyro, accel;
    Eigen::Vector3d mean_gyro = Eigen::Vector3d::Zero(), mean_accel = Eigen::Vector3d::Zero();
    double lag1 = 0.0, var0 = 0.0;
    for (int k = 0; k < n; ++k) {
      const ImuSample& s = imu.sample_at(k / rate, [](double) { return at_rest(Eigen::Quaterniond::Identity()); });
      gyro.push_back(s.gyro_imu);
      accel.push_back(s.specific_force_imu - Eigen::Vector3d(0.0, 0.0, 9.81));
      mean_gyro += s.gyro_imu / n;
      mean_accel += accel.back() / n;
      const double e = accel.back().x() - p.accel_bias.x();
      if (k > 0) lag1 += e * (accel[k - 1].x() - p.accel_bias.x());
      var0 += e * e;
    }
    const double sg = 2.4e-4 * std::sqrt(rate / 2.0), sa = 1.9e-3 * std::sqrt(rate / 2.0);
    EXPECT_DOUBLE_EQ(imu.gyro_std(), sg);
    EXPECT_DOUBLE_EQ(imu.accel_std(), sa);
    // The std of a sample std is σ/√(2n) = 0.5 % of σ: 3 % is six of them.
    for (int i = 0; i < 3; ++i) {
      std::printf("rate %.0f Hz axis %d: gyro std %.4e (expected %.4e), accel std %.4e (%.4e)\n",
                  rate, i, sample_std(gyro, i), sg, sample_std(accel, i), sa);
      EXPECT_NEAR(sample_std(gyro, i) / sg, 1.0, 0.03) << rate << " axis " << i;
      EXPECT_NEAR(sample_std(accel, i) / sa, 1.0, 0.03) << rate << " axis " << i;
      // The mean is the bias within 5 σ/√n.
      EXPECT_NEAR(mean_gyro(i), p.gyro_bias(i), 5.0 * sg / std::sqrt(n)) << i;
      EXPECT_NEAR(mean_accel(i), p.accel_bias(i), 5.0 * sa / std::sqrt(n)) << i;
    }
    EXPECT_LT(std::abs(lag1 / var0), 5.0 / std::sqrt(n));  // white
  }
}

TEST(Imu, BiasWalksWithItsDensity) {
  // Without white noise, consecutive samples differ by the bias increment, σ = walk·√(1/rate).
  ImuParams p = exact_params();
  p.gyro_bias_walk = 1e-4;
  p.accel_bias_walk = 2e-3;
  Imu imu(p, kGravityBase);
  const int n = 20000;
  std::vector<Eigen::Vector3d> dg, da;
  ImuSample prev = imu.sample_at(0.0, [](double) { return at_rest(Eigen::Quaterniond::Identity()); });
  EXPECT_EQ(prev.gyro_imu.norm(), 0.0);  // b[0] is the configured bias
  for (int k = 1; k < n; ++k) {
    const ImuSample s = imu.sample_at(k / p.rate, [](double) { return at_rest(Eigen::Quaterniond::Identity()); });
    dg.push_back(s.gyro_imu - prev.gyro_imu);
    da.push_back(s.specific_force_imu - prev.specific_force_imu);
    prev = s;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sample_std(dg, i) / (1e-4 / std::sqrt(p.rate)), 1.0, 0.03) << i;
    EXPECT_NEAR(sample_std(da, i) / (2e-3 / std::sqrt(p.rate)), 1.0, 0.03) << i;
  }
  // gyro_bias() is the next tick's: one increment from the last sample's.
  EXPECT_NEAR((imu.sample().gyro_imu - imu.gyro_bias()).norm(), 0.0, 6.0 * 1e-4 / std::sqrt(p.rate));
}

TEST(Imu, ZeroOrderHoldAtItsOwnRate) {
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  const auto motion = [&traj](double t) { return traj.at(t); };
  // 1000 Hz IMU in a 500 Hz loop: every loop period gets tick 2i, measured at t_k.
  {
    Imu imu(exact_params(), kGravityBase);
    for (int i = 0; i < 500; ++i) {
      const double t = i / 500.0;
      ASSERT_TRUE(imu.due(t));
      const ImuSample& s = imu.sample_at(t, motion);
      EXPECT_NEAR(s.t, (2 * i) / 1000.0, 1e-15) << i;
      ASSERT_FALSE(imu.due(t));
    }
  }
  // 400 Hz IMU in a 500 Hz loop: the newest tick k/400 ≤ t, one in five loop periods holds.
  {
    ImuParams p = exact_params();
    p.rate = 400.0;
    Imu imu(p, kGravityBase);
    int held = 0;
    double last_t = -1.0;
    for (int i = 0; i < 1000; ++i) {
      const double t = i / 500.0;
      const bool due = imu.due(t);
      const ImuSample& s = imu.sample_at(t, motion);
      const double expected_t = std::floor(i * 400.0 / 500.0 + 1e-9) / 400.0;
      ASSERT_NEAR(s.t, expected_t, 1e-15) << i;
      ASSERT_LE(s.t, t + 1e-15);
      ASSERT_GT(s.t, t - 1.0 / 400.0);
      ASSERT_EQ(due, s.t != last_t) << i;
      held += due ? 0 : 1;
      // Measured at its own time, not the loop's.
      const ImuSample exact = imu.ideal(traj.at(s.t));
      ASSERT_NEAR((s.gyro_imu - exact.gyro_imu).norm(), 0.0, 1e-15) << i;
      ASSERT_NEAR((s.specific_force_imu - exact.specific_force_imu).norm(), 0.0, 1e-13) << i;
      last_t = s.t;
    }
    EXPECT_EQ(held, 200);
  }
}

TEST(Imu, SamplesDoNotDependOnHowOftenTheImuIsQueried) {
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  const auto motion = [&traj](double t) { return traj.at(t); };
  ImuParams p;
  p.gyro_bias_walk = 1e-3;
  Imu every_tick(p, kGravityBase), every_third(p, kGravityBase);
  for (int k = 0; k < 3000; ++k) {
    const ImuSample a = every_tick.sample_at(k / 1000.0, motion);
    if (k % 3 != 0) continue;
    const ImuSample& b = every_third.sample_at(k / 1000.0, motion);
    ASSERT_EQ(a.t, b.t);
    ASSERT_EQ(a.gyro_imu, b.gyro_imu) << k;
    ASSERT_EQ(a.specific_force_imu, b.specific_force_imu) << k;
  }
  // Time going backwards holds the sample.
  const ImuSample last = every_third.sample();
  EXPECT_FALSE(every_third.due(1.0));
  EXPECT_EQ(every_third.sample_at(1.0, motion).t, last.t);
}

TEST(Imu, SamplingDoesNotAllocate) {
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  ImuParams p;
  p.gyro_bias_walk = 1e-3;
  p.accel_bias_walk = 1e-2;
  Imu imu(p, kGravityBase);
  const trajectory::TrajectoryPoint m = traj.at(1.0);
  double sum = 0.0;
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) sum += imu.sample_at(i / 500.0, [&m](double) { return m; }).gyro_imu.x();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(Imu, InvalidParamsAreNamed) {
  const auto message = [](ImuParams p) {
    try {
      Imu imu(p, kGravityBase);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ImuParams p;
  p.rate = 0.0;
  EXPECT_EQ(message(p).rfind("rate:", 0), 0u) << message(p);
  p = ImuParams{};
  p.q_sensor_imu.coeffs() << 0.0, 0.0, 0.0, 2.0;
  EXPECT_EQ(message(p).rfind("q_sensor_imu:", 0), 0u) << message(p);
  p = ImuParams{};
  p.accel_noise_density = -1.0;
  EXPECT_EQ(message(p).rfind("accel_noise_density:", 0), 0u) << message(p);
  p = ImuParams{};
  p.gyro_bias_walk = std::nan("");
  EXPECT_EQ(message(p).rfind("gyro_bias_walk:", 0), 0u) << message(p);
  p = ImuParams{};
  p.p_sensor_imu.x() = INFINITY;
  EXPECT_EQ(message(p).rfind("p_sensor_imu:", 0), 0u) << message(p);
  EXPECT_THROW(Imu(ImuParams{}, Eigen::Vector3d(0.0, 0.0, NAN)), std::invalid_argument);
}

// ClosedLoop: each record holds the IMU's newest sample of the sensor frame's true motion.
TEST(ClosedLoopImu, RecordsTheSampleOfTheTrueSensorMotion) {
  for (const bool compliant : {false, true}) {
    Scenario sc = builtin_scenario("hand_guiding");
    sc.loop.duration = 3.0;
    sc.loop.mount.enabled = compliant;
    sc.loop.imu.enabled = true;
    sc.loop.imu.p_sensor_imu = Eigen::Vector3d(0.02, 0.03, -0.01);
    sc.loop.imu.q_sensor_imu = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
    sc.loop.imu.gyro_bias_walk = 1e-3;
    ClosedLoop loop = make_closed_loop(sc);
    const std::vector<StepRecord>& log = loop.run();
    // 1000 Hz IMU at the 500 Hz loop: tick 2i at loop time i/500 is measured from the truth there.
    Imu twin(sc.loop.imu, sc.loop.sensor.g_base);
    double largest_rate = 0.0;
    for (const StepRecord& r : log) {
      ASSERT_TRUE(r.has_imu);
      ASSERT_NEAR(r.imu.t, r.t, 1e-12);
      const ImuSample& s = twin.sample_at(r.t, [&r](double) { return r.truth; });
      ASSERT_NEAR((r.imu.gyro_imu - s.gyro_imu).norm(), 0.0, 1e-9) << r.t;
      ASSERT_NEAR((r.imu.specific_force_imu - s.specific_force_imu).norm(), 0.0, 1e-9) << r.t;
      largest_rate = std::max(largest_rate, r.truth.omega_body.norm());
    }
    EXPECT_GT(largest_rate, 0.0);
  }
}

TEST(ClosedLoopImu, ASlowerImuIsHeldAndMeasuredAtItsOwnTicks) {
  // Open loop on a sinusoid script: the sensor frame's motion is known at every time.
  Scenario sc = builtin_scenario("free_motion");
  auto script = std::make_shared<trajectory::SinusoidTrajectory>(trajectory::SinusoidTrajectory::standard(2.0));
  sc.trajectory = script;
  sc.loop.imu = exact_params();
  sc.loop.imu.enabled = true;
  sc.loop.imu.rate = 400.0;
  sc.loop.imu.p_sensor_imu = Eigen::Vector3d(0.0, 0.05, 0.1);
  ClosedLoop loop = make_closed_loop(sc);
  const std::vector<StepRecord>& log = loop.run();
  Imu reference(sc.loop.imu, sc.loop.sensor.g_base);
  int held = 0;
  double worst_f = 0.0, worst_w = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const StepRecord& r = log[i];
    ASSERT_TRUE(r.has_imu);
    ASSERT_LE(r.imu.t, r.t + 1e-12);
    ASSERT_GT(r.imu.t, r.t - 1.0 / 400.0);
    if (i > 0 && r.imu.t == log[i - 1].imu.t) ++held;
    const double tau = std::clamp(r.imu.t - sc.loop.script_delay, 0.0, script->duration());
    const ImuSample exact = reference.ideal(script->at(tau));  // what ClosedLoop's script gives
    worst_f = std::max(worst_f, (r.imu.specific_force_imu - exact.specific_force_imu).norm());
    worst_w = std::max(worst_w, (r.imu.gyro_imu - exact.gyro_imu).norm());
  }
  std::printf("400 Hz IMU in open loop: worst |Δf| %.2e m/s^2, |Δω| %.2e rad/s, %d held\n",
              worst_f, worst_w, held);
  EXPECT_LT(worst_f, 1e-5);
  EXPECT_LT(worst_w, 1e-6);
  EXPECT_NEAR(held, static_cast<double>(log.size()) / 5.0, 1.0);
}

TEST(ClosedLoopImu, ThePipelineFusesTheSamplesWithoutAFault) {
  // With differentiator.imu.enabled the pipeline needs a sample every period (kFaultImu
  // otherwise): ClosedLoop hands each new one over before the step.
  for (const double imu_rate : {1000.0, 400.0, 0.0}) {
    Scenario sc = builtin_scenario("hand_guiding");
    sc.loop.duration = 3.0;
    sc.loop.pipeline.differentiator.imu.enabled = true;
    sc.loop.pipeline.differentiator.angular.filter = estimation::AngularFilter::kEskf;
    sc.loop.imu.enabled = imu_rate > 0.0;
    if (imu_rate > 0.0) sc.loop.imu.rate = imu_rate;
    sc.loop.imu.p_sensor_imu = Eigen::Vector3d(0.0, 0.04, 0.02);
    ClosedLoop loop = make_closed_loop(sc);
    int imu_faults = 0, fused = 0, fresh = 0, ready = 0;
    double t_last = -1.0;
    for (const StepRecord& r : loop.run()) {
      imu_faults += (r.faults & control::kFaultImu) ? 1 : 0;
      fused += r.estimate.imu ? 1 : 0;
      fresh += r.has_imu && r.imu.t != t_last ? 1 : 0;  // periods with a new sample
      t_last = r.imu.t;
      ready += r.ready ? 1 : 0;
    }
    std::printf("IMU at %.0f Hz: %d of %zu periods with the IMU fault, %d with a new sample, %d "
                "fused, %d ready\n", imu_rate, imu_faults, loop.log().size(), fresh, fused, ready);
    if (imu_rate > 0.0) {
      EXPECT_EQ(imu_faults, 0) << imu_rate;
      EXPECT_EQ(fresh, static_cast<int>(3.0 * std::min(imu_rate, 500.0)) + 1);  // ticks in 3 s
      EXPECT_GE(fused, fresh - 2) << imu_rate;  // every period with a new sample but the first
      EXPECT_LE(fused, fresh) << imu_rate;
      EXPECT_GE(ready, static_cast<int>(loop.log().size()) - 2) << imu_rate;
    } else {  // no IMU: the fault, every period once the differentiator runs
      EXPECT_GE(imu_faults, static_cast<int>(loop.log().size()) - 2);
      EXPECT_EQ(fused, 0);
    }
  }
}

TEST(ClosedLoopImu, TheRecordHoldsWhatTheFaultyImuReported) {
  // imu_missing: the last sample reported stays in the record; imu_stale: the sample at the
  // fault's start repeats; imu_nan: NaN. Outside the faults, the IMU's own samples.
  Scenario sc = builtin_scenario("hand_guiding");
  sc.loop.duration = 1.0;
  sc.loop.imu.enabled = true;
  const std::array<std::tuple<FaultInjection::Kind, double, double>, 3> faults = {
      {{FaultInjection::kImuMissing, 0.2, 0.3},
       {FaultInjection::kImuStale, 0.4, 0.5},
       {FaultInjection::kImuNan, 0.6, 0.7}}};
  for (const auto& [kind, start, end] : faults) {
    FaultInjection f;
    f.kind = kind;
    f.start = start;
    f.end = end;
    sc.loop.faults.push_back(f);
  }
  ClosedLoop loop = make_closed_loop(sc);
  const std::vector<StepRecord>& log = loop.run();
  const auto at = [&log](double t) -> const StepRecord& {
    return log[static_cast<std::size_t>(std::lround(t * 500.0))];
  };
  for (const StepRecord& r : log) {
    const bool missing = r.t >= 0.2 && r.t < 0.3, stale = r.t >= 0.4 && r.t < 0.5;
    const bool nan = r.t >= 0.6 && r.t < 0.7;
    if (missing) {
      EXPECT_EQ(r.imu.t, at(0.198).imu.t) << r.t;
    } else if (stale) {
      EXPECT_EQ(r.imu.t, 0.4) << r.t;
      EXPECT_EQ(r.imu.gyro_imu, at(0.4).imu.gyro_imu) << r.t;
    } else if (nan) {
      EXPECT_FALSE(r.imu.gyro_imu.allFinite()) << r.t;
      EXPECT_FALSE(r.imu.specific_force_imu.allFinite()) << r.t;
    } else {
      EXPECT_NEAR(r.imu.t, r.t, 1e-12);
      EXPECT_TRUE(r.imu.all_finite()) << r.t;
    }
  }
}

TEST(ClosedLoopImu, StepDoesNotAllocate) {
  Scenario sc = builtin_scenario("hand_guiding");
  sc.loop.duration = 2.0;
  sc.loop.imu.enabled = true;
  sc.loop.imu.rate = 800.0;
  sc.loop.pipeline.differentiator.imu.enabled = true;  // the samples are fused
  sc.loop.pipeline.differentiator.angular.filter = estimation::AngularFilter::kEskf;
  ClosedLoop loop = make_closed_loop(sc);
  for (int i = 0; i < 100; ++i) loop.step();
  test::AllocationCounter counter;
  while (loop.step()) {
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(loop.log().back().has_imu);
  EXPECT_TRUE(loop.log().back().estimate.imu);
}

}  // namespace
}  // namespace loadcomp::sim
