#include "loadcomp/estimation/pose_differentiator.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/random.hpp"
#include "support/allocation_counter.hpp"
#include "support/tracking.hpp"

namespace loadcomp::estimation {
namespace {

using test::track;
using test::TrackingErrors;
using test::TrackingRun;

void print(const char* name, const TrackingErrors& e) {
  std::printf("%-34s rms/max  v %.2e/%.2e  a %.2e/%.2e  w %.2e/%.2e  dw %.2e/%.2e"
              "  | a lag %.0f ms rms %.2e  dw lag %.0f ms rms %.2e\n",
              name, e.v.rms, e.v.max, e.a.rms, e.a.max, e.omega.rms, e.omega.max, e.domega.rms,
              e.domega.max, 1e3 * e.a_lag, e.a_rms_after_lag, 1e3 * e.domega_lag,
              e.domega_rms_after_lag);
}

// Bounds on the RMS of the error norms after 1 s of convergence, at the paper's tuning: the
// measured values (printed by each test; docs/estimation.md) rounded up by at most 25 %. With the
// paper's Q the filters lag fast changes by 15–20 ms, which dominates the noise-free errors.
struct Bounds {
  double v, a, omega, domega;  // m/s, m/s², rad/s, rad/s²
};

void expect_within(const TrackingErrors& e, const Bounds& b) {
  EXPECT_LT(e.v.rms, b.v);
  EXPECT_LT(e.a.rms, b.a);
  EXPECT_LT(e.omega.rms, b.omega);
  EXPECT_LT(e.domega.rms, b.domega);
}

const trajectory::SinusoidTrajectory kSinusoid = trajectory::SinusoidTrajectory::standard();
const trajectory::MinimumJerkTrajectory kMinJerk = trajectory::MinimumJerkTrajectory::standard();

TEST(PoseDifferentiator, TracksSinusoids) {
  PoseDifferentiator clean{PoseDifferentiatorParams{}}, noisy{PoseDifferentiatorParams{}};
  const TrackingErrors e0 = track(clean, {.trajectory = &kSinusoid});
  const TrackingErrors e1 = track(noisy, {.trajectory = &kSinusoid, .position_noise = 10e-6,
                                          .rotation_noise = 1e-5});
  print("sinusoid, no noise", e0);
  print("sinusoid, noise 10 um / 1e-5 rad", e1);
  // Measured: v 8.8e-4, a 0.200, w 4.1e-3, dw 0.685 (no noise); 2.4e-3, 0.247, 4.4e-3, 0.690.
  expect_within(e0, {1.1e-3, 0.25, 5.2e-3, 0.86});
  expect_within(e1, {3.1e-3, 0.31, 5.5e-3, 0.87});
  // The error is a delay: a lags by 15 ms, ω̇ by 18 ms; once shifted, the noise-free residual is
  // 6.3e-3 m/s² and 2.0e-2 rad/s², with noise 0.145 m/s² and 8.8e-2 rad/s².
  EXPECT_NEAR(e0.a_lag, 0.015, 0.0025);
  EXPECT_NEAR(e0.domega_lag, 0.018, 0.0025);
  EXPECT_LT(e0.a_rms_after_lag, 8e-3);
  EXPECT_LT(e0.domega_rms_after_lag, 2.6e-2);
  EXPECT_LT(e1.a_rms_after_lag, 0.19);
  EXPECT_LT(e1.domega_rms_after_lag, 0.11);
}

TEST(PoseDifferentiator, TracksMinimumJerkMovesWithAChangingRotationAxis) {
  PoseDifferentiator clean{PoseDifferentiatorParams{}}, noisy{PoseDifferentiatorParams{}};
  const TrackingErrors e0 = track(clean, {.trajectory = &kMinJerk});
  const TrackingErrors e1 = track(noisy, {.trajectory = &kMinJerk, .position_noise = 10e-6,
                                          .rotation_noise = 1e-5});
  print("min-jerk, no noise", e0);
  print("min-jerk, noise 10 um / 1e-5 rad", e1);
  // Measured: v 7.6e-4, a 0.172, w 3.9e-3, dw 0.645 (no noise); 2.4e-3, 0.223, 4.2e-3, 0.650.
  expect_within(e0, {9.5e-4, 0.215, 4.9e-3, 0.81});
  expect_within(e1, {3.0e-3, 0.29, 5.2e-3, 0.82});
  EXPECT_NEAR(e0.a_lag, 0.015, 0.0025);
  EXPECT_NEAR(e0.domega_lag, 0.018, 0.0025);
  EXPECT_LT(e0.a_rms_after_lag, 1.4e-2);
  EXPECT_LT(e0.domega_rms_after_lag, 4.5e-2);
}

TEST(PoseDifferentiator, ConvergesForSampleTimesFrom1To100ms) {
  // The paper: no convergence issue up to 100 ms. With Q scaled by Δt the tuning holds across
  // rates; the error grows with Δt (the delay reaches 60 ms at 100 ms) but stays bounded.
  struct Row {
    double dt;
    Bounds rms;  // measured RMS of v, a, ω, ω̇ rounded up by 25 %
  };
  const Row rows[] = {
      {0.001, {2.20e-3 * 1.25, 0.235 * 1.25, 3.74e-3 * 1.25, 0.648 * 1.25}},
      {0.002, {2.46e-3 * 1.25, 0.247 * 1.25, 4.34e-3 * 1.25, 0.682 * 1.25}},
      {0.005, {2.69e-3 * 1.25, 0.257 * 1.25, 5.07e-3 * 1.25, 0.722 * 1.25}},
      {0.010, {2.77e-3 * 1.25, 0.263 * 1.25, 5.61e-3 * 1.25, 0.755 * 1.25}},
      {0.020, {2.79e-3 * 1.25, 0.285 * 1.25, 7.12e-3 * 1.25, 0.851 * 1.25}},
      {0.050, {6.17e-3 * 1.25, 0.459 * 1.25, 1.86e-2 * 1.25, 1.36 * 1.25}},
      {0.100, {1.82e-2 * 1.25, 0.793 * 1.25, 5.54e-2 * 1.25, 2.33 * 1.25}},
  };
  for (const Row& row : rows) {
    PoseDifferentiatorParams params;
    params.max_dt = 0.2;
    PoseDifferentiator diff(params);
    const TrackingErrors e = track(diff, {.trajectory = &kSinusoid, .dt = row.dt, .settle = 3.0,
                                          .position_noise = 10e-6, .rotation_noise = 1e-5});
    char name[64];
    std::snprintf(name, sizeof name, "sinusoid dt %.3f s", row.dt);
    print(name, e);
    EXPECT_EQ(e.samples, static_cast<int>(std::floor(kSinusoid.duration() / row.dt + 1e-9)) + 1);
    expect_within(e, row.rms);
  }
}

TEST(PoseDifferentiator, HandlesJitterAndDroppedSamples) {
  // Timestamps jitter by ±0.4 ms around 500 Hz and one sample in ten is lost.
  sim::RandomStream rng(31);
  std::vector<double> times;
  for (int k = 0; k * 0.002 < kSinusoid.duration() + 0.01; ++k)
    if (k % 10 != 7) times.push_back(k * 0.002 + (k == 0 ? 0.0 : rng.uniform(-0.4e-3, 0.4e-3)));
  PoseDifferentiator diff{PoseDifferentiatorParams{}};
  const TrackingErrors e = track(
      diff, {.trajectory = &kSinusoid, .position_noise = 10e-6, .rotation_noise = 1e-5,
             .time_of = [&](int k) { return k < static_cast<int>(times.size()) ? times[k] : 1e9; }});
  print("sinusoid, jitter and drops", e);
  expect_within(e, {3.1e-3, 0.31, 5.5e-3, 0.87});
}

TEST(PoseDifferentiator, ComposesTheFlangeToSensorTransform) {
  // Feed the flange pose of a sensor trajectory: the estimates are those of the sensor frame.
  PoseDifferentiatorParams params;
  params.flange_to_sensor.p = Eigen::Vector3d(0.02, -0.01, 0.12);
  params.flange_to_sensor.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  PoseDifferentiator with_transform(params), reference{PoseDifferentiatorParams{}};
  const Eigen::Quaterniond q_sensor_flange = params.flange_to_sensor.q.conjugate();
  for (int k = 0; k * 0.002 <= 3.0; ++k) {
    const trajectory::TrajectoryPoint s = kMinJerk.at(k * 0.002);
    FlangePoseSample sensor{s.t, s.p_base, s.q_base};
    FlangePoseSample flange;
    flange.t = s.t;
    flange.q_base_flange = s.q_base * q_sensor_flange;
    flange.p_base_flange = s.p_base - flange.q_base_flange * params.flange_to_sensor.p;
    ASSERT_TRUE(accepted(with_transform.update(flange)));
    ASSERT_TRUE(accepted(reference.update(sensor)));
    const auto& a = with_transform.estimate();
    const auto& b = reference.estimate();
    // The same up to roundoff; measured 5.6e-12, 2.2e-13, 1.1e-11, 7.0e-16.
    ASSERT_LT((a.a_base_sensor - b.a_base_sensor).norm(), 1e-9) << s.t;
    ASSERT_LT((a.omega_sensor - b.omega_sensor).norm(), 1e-11) << s.t;
    ASSERT_LT((a.domega_sensor - b.domega_sensor).norm(), 1e-9) << s.t;
    ASSERT_LT(a.q_base_sensor.angularDistance(b.q_base_sensor), 1e-13) << s.t;
  }
}

TEST(PoseDifferentiator, SignFlipsInTheReportCauseNoSpike) {
  PoseDifferentiator plain{PoseDifferentiatorParams{}}, flipped{PoseDifferentiatorParams{}};
  sim::PoseNoise noise(10e-6, 1e-5, 3);
  for (int k = 0; k * 0.002 <= 4.0; ++k) {
    const trajectory::TrajectoryPoint s = kSinusoid.at(k * 0.002);
    FlangePoseSample sample{s.t, noise.position(s.p_base), noise.orientation(s.q_base)};
    ASSERT_TRUE(accepted(plain.update(sample)));
    if ((k / 50) % 2 == 1) sample.q_base_flange.coeffs() *= -1.0;  // −q for 100 ms at a time
    ASSERT_TRUE(accepted(flipped.update(sample)));
    ASSERT_EQ(plain.estimate().omega_sensor, flipped.estimate().omega_sensor) << s.t;
    ASSERT_EQ(plain.estimate().domega_sensor, flipped.estimate().domega_sensor) << s.t;
  }
}

// Bitwise comparison of the whole observable state.
bool same_state(const PoseDifferentiator& a, const PoseDifferentiator& b) {
  return a.initialized() == b.initialized() &&
         a.angular_filter().state() == b.angular_filter().state() &&
         a.angular_filter().covariance() == b.angular_filter().covariance() &&
         a.linear_filter().covariance() == b.linear_filter().covariance() &&
         a.linear_filter().position() == b.linear_filter().position() &&
         a.linear_filter().velocity() == b.linear_filter().velocity() &&
         a.linear_filter().acceleration() == b.linear_filter().acceleration() &&
         a.estimate().t == b.estimate().t;
}

TEST(PoseDifferentiator, RejectsBadInputAndLeavesTheStateUntouched) {
  PoseDifferentiator diff{PoseDifferentiatorParams{}};
  for (int k = 0; k < 100; ++k) {
    const trajectory::TrajectoryPoint s = kSinusoid.at(k * 0.002);
    ASSERT_TRUE(accepted(diff.update({s.t, s.p_base, s.q_base})));
  }
  const PoseDifferentiator before = diff;
  const trajectory::TrajectoryPoint s = kSinusoid.at(0.2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    FlangePoseSample sample;
    Status expected;
  };
  const Case cases[] = {
      {{nan, s.p_base, s.q_base}, Status::kNonFinite},
      {{s.t, Eigen::Vector3d(0.1, inf, 0.0), s.q_base}, Status::kNonFinite},
      {{s.t, s.p_base, Eigen::Quaterniond(nan, 0, 0, 0)}, Status::kNonFinite},
      {{s.t, s.p_base, Eigen::Quaterniond(1.01, 0, 0, 0)}, Status::kBadQuaternion},
      {{s.t, s.p_base, Eigen::Quaterniond(0, 0, 0, 0)}, Status::kBadQuaternion},
      {{0.198, s.p_base, s.q_base}, Status::kTimeNotIncreasing},  // last accepted t = 0.198
      {{0.1, s.p_base, s.q_base}, Status::kTimeNotIncreasing},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(diff.update(c.sample), c.expected) << to_string(c.expected);
    EXPECT_TRUE(same_state(diff, before)) << to_string(c.expected);
  }
  // A quaternion within the tolerance is accepted (and normalised).
  EXPECT_EQ(diff.update({s.t, s.p_base, Eigen::Quaterniond(s.q_base.coeffs() * 1.0005)}),
            Status::kOk);
}

TEST(PoseDifferentiator, FirstSampleGapAndResetInitialize) {
  PoseDifferentiator diff{PoseDifferentiatorParams{}};
  EXPECT_FALSE(diff.initialized());
  const trajectory::TrajectoryPoint s = kSinusoid.at(1.0);
  EXPECT_EQ(diff.update({1.0, s.p_base, s.q_base}), Status::kInitialized);
  EXPECT_EQ(diff.estimate().p_base_sensor, s.p_base);
  EXPECT_EQ(diff.estimate().v_base_sensor, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(diff.estimate().omega_sensor_std.x(), 1.0);   // initial_omega_std
  EXPECT_DOUBLE_EQ(diff.estimate().domega_sensor_std.z(), 10.0);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(diff.update({1.0 + 0.002 * k, s.p_base, s.q_base}), Status::kOk);
  EXPECT_LT(diff.estimate().a_base_sensor_std.x(), 10.0);
  EXPECT_EQ(diff.update({1.6, s.p_base, s.q_base}), Status::kInitialized);  // gap > max_dt
  diff.reset();
  EXPECT_FALSE(diff.initialized());
  EXPECT_EQ(diff.update({0.5, s.p_base, s.q_base}), Status::kInitialized);  // time may restart
}

TEST(PoseDifferentiator, StandardDeviationsSettleToSteadyState) {
  PoseDifferentiator diff{PoseDifferentiatorParams{}};
  track(diff, {.trajectory = &kSinusoid});
  const PoseDerivatives& e = diff.estimate();
  for (const Eigen::Vector3d* std : {&e.v_base_sensor_std, &e.a_base_sensor_std,
                                     &e.omega_sensor_std, &e.domega_sensor_std}) {
    EXPECT_TRUE(std->allFinite());
    EXPECT_GT(std->minCoeff(), 0.0);
    EXPECT_LT(std->maxCoeff(), 1.0);
  }
  // Identical tuning on all axes gives identical variances.
  EXPECT_DOUBLE_EQ(e.a_base_sensor_std.x(), e.a_base_sensor_std.z());
}

TEST(PoseDifferentiator, UpdateNeitherAllocatesNorThrows) {
  static_assert(noexcept(std::declval<PoseDifferentiator&>().update(std::declval<const FlangePoseSample&>())));
  PoseDifferentiator diff{PoseDifferentiatorParams{}};
  std::vector<FlangePoseSample> samples;
  for (int k = 0; k < 2000; ++k) {
    const trajectory::TrajectoryPoint s = kMinJerk.at(k * 0.002);
    samples.push_back({s.t, s.p_base, s.q_base});
  }
  samples[500].q_base_flange.coeffs() *= 2.0;  // a rejected sample on the way
  test::AllocationCounter allocations;
  int accepted_count = 0;
  for (const auto& sample : samples) accepted_count += accepted(diff.update(sample));
  diff.reset();
  accepted_count += accepted(diff.update(samples[0]));
  EXPECT_EQ(allocations.count(), 0u);
  EXPECT_EQ(accepted_count, 2000);
}

TEST(PoseDifferentiatorParams, RejectsInvalidValuesNamingTheField) {
  auto message = [](const PoseDifferentiatorParams& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PoseDifferentiatorParams p;
  EXPECT_EQ(message(p), "");
  p.max_dt = 0.001;
  EXPECT_NE(message(p).find("max_dt"), std::string::npos);
  p = {};
  p.flange_to_sensor.q = Eigen::Quaterniond(0.9, 0, 0, 0);
  EXPECT_NE(message(p).find("flange_to_sensor.rotation"), std::string::npos);
  p = {};
  p.angular.process_noise(5) = -1.0;
  EXPECT_NE(message(p).find("angular.process_noise"), std::string::npos);
  EXPECT_THROW(PoseDifferentiator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
