#include "loadcomp/estimation/pose_differentiator.hpp"

#include <cstdio>
#include <type_traits>
#include <variant>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/estimation/steady_state.hpp"
#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/random.hpp"
#include "support/allocation_counter.hpp"
#include "support/tracking.hpp"

namespace loadcomp::estimation {
namespace {

using test::track;
using test::TrackingErrors;
using test::Variant;
using test::variants;

void print(const std::string& name, const TrackingErrors& e) {
  std::printf("%-30s rms v %.2e a %.4f w %.2e dw %.4f | lag a %2.0f ms dw %2.0f ms\n", name.c_str(),
              e.v.rms, e.a.rms, e.omega.rms, e.domega.rms, 1e3 * e.a_lag, 1e3 * e.domega_lag);
}

const trajectory::SinusoidTrajectory kSinusoid = trajectory::SinusoidTrajectory::standard();
const trajectory::MinimumJerkTrajectory kMinJerk = trajectory::MinimumJerkTrajectory::standard();

/// RMS of the error norms after 1.5 s, 500 Hz, pose noise 10 µm / 1e-5 rad.
TrackingErrors noisy(PoseDifferentiator& diff, const trajectory::Trajectory& trajectory) {
  return track(diff, {.trajectory = &trajectory, .settle = 1.5, .position_noise = 10e-6,
                      .rotation_noise = 1e-5});
}

TEST(PoseDifferentiator, DefaultIsTheJerkModelWithItsErrorSigma) {
  const PoseDifferentiator diff{PoseDifferentiatorParams{}};
  EXPECT_EQ(diff.params().model, DifferentiatorModel::kConstantJerk);
  EXPECT_EQ(diff.params().angular.filter, AngularFilter::kEskf);
  EXPECT_EQ(diff.params().sigma, DifferentiatorSigma::kError);
  EXPECT_TRUE(std::holds_alternative<LinearKalmanFilter<4>>(diff.linear_filter()));
  EXPECT_TRUE(std::holds_alternative<ErrorStateQuaternionFilter<4>>(diff.angular_filter()));
}

TEST(PoseDifferentiator, PaperIsThePapersFilterPair) {
  const PoseDifferentiator diff{PoseDifferentiatorParams::paper()};
  EXPECT_EQ(diff.params().model, DifferentiatorModel::kPaper);
  EXPECT_EQ(diff.params().angular.filter, AngularFilter::kEkf);
  EXPECT_EQ(diff.params().sigma, DifferentiatorSigma::kFilter);
  EXPECT_TRUE(std::holds_alternative<LinearKalmanFilter<3>>(diff.linear_filter()));
  EXPECT_TRUE(std::holds_alternative<QuaternionEkf>(diff.angular_filter()));
}

TEST(PoseDifferentiator, EachModelRunsItsFilters) {
  const PoseDifferentiator jerk{test::constant_jerk_params()};
  EXPECT_TRUE(std::holds_alternative<LinearKalmanFilter<4>>(jerk.linear_filter()));
  EXPECT_TRUE(std::holds_alternative<ErrorStateQuaternionFilter<4>>(jerk.angular_filter()));
  EXPECT_EQ(std::get<ErrorStateQuaternionFilter<4>>(jerk.angular_filter()).params().propagation,
            Propagation::kExtended);
  const PoseDifferentiator ca{test::variant_params(DifferentiatorModel::kConstantAcceleration,
                                                   AngularFilter::kUkf)};
  EXPECT_TRUE(std::holds_alternative<LinearKalmanFilter<3>>(ca.linear_filter()));
  EXPECT_EQ(std::get<ErrorStateQuaternionFilter<3>>(ca.angular_filter()).params().propagation,
            Propagation::kUnscented);
}

// Bounds on the RMS of the error norms, per variant and trajectory: the measured values
// (printed; docs/estimation.md) rounded up by at most 25 %.
struct Bounds {
  double a, domega;  // m/s², rad/s²
};
struct Expected {
  std::string variant;
  Bounds sinusoid, min_jerk;
};

TEST(PoseDifferentiator, EveryVariantTracksBothTrajectories) {
  // Measured (sinusoid a, ω̇; min-jerk a, ω̇): paper/ekf 0.246, 0.688; 0.222, 0.632;
  // paper/eskf and /ukf 0.246, 0.610; 0.222, 0.563; constant_acceleration 0.201, 0.434; 0.183,
  // 0.411; constant_jerk 0.0804, 0.146; 0.124, 0.253 (eskf and ukf alike to 4 digits).
  const Expected expected[] = {
      {"paper/ekf", {0.31, 0.86}, {0.28, 0.79}},
      {"paper/eskf", {0.31, 0.77}, {0.28, 0.71}},
      {"paper/ukf", {0.31, 0.77}, {0.28, 0.71}},
      {"constant_acceleration/eskf", {0.26, 0.55}, {0.24, 0.52}},
      {"constant_acceleration/ukf", {0.26, 0.55}, {0.24, 0.52}},
      {"constant_jerk/eskf", {0.1, 0.183}, {0.157, 0.32}},
      {"constant_jerk/ukf", {0.1, 0.183}, {0.157, 0.32}},
  };
  const std::vector<Variant> all = variants();
  ASSERT_EQ(all.size(), std::size(expected));
  for (std::size_t i = 0; i < all.size(); ++i) {
    ASSERT_EQ(all[i].name, expected[i].variant);
    PoseDifferentiator a(all[i].params), b(all[i].params);
    const TrackingErrors s = noisy(a, kSinusoid), m = noisy(b, kMinJerk);
    print(all[i].name + " sinusoid", s);
    print(all[i].name + " min-jerk", m);
    EXPECT_LT(s.a.rms, expected[i].sinusoid.a) << all[i].name;
    EXPECT_LT(s.domega.rms, expected[i].sinusoid.domega) << all[i].name;
    EXPECT_LT(m.a.rms, expected[i].min_jerk.a) << all[i].name;
    EXPECT_LT(m.domega.rms, expected[i].min_jerk.domega) << all[i].name;
  }
}

TEST(PoseDifferentiator, ConstantJerkHasLittleLagAndBeatsThePapersTuning) {
  const PoseDifferentiatorParams paper = PoseDifferentiatorParams::paper();
  for (const trajectory::Trajectory* trajectory :
       {static_cast<const trajectory::Trajectory*>(&kSinusoid),
        static_cast<const trajectory::Trajectory*>(&kMinJerk)}) {
    PoseDifferentiator d{test::constant_jerk_params()}, p{paper};
    const TrackingErrors e = noisy(d, *trajectory), ep = noisy(p, *trajectory);
    print("constant_jerk/eskf", e);
    print("paper", ep);
    EXPECT_LE(e.a_lag, 0.004);
    EXPECT_LE(e.domega_lag, 0.004);
    EXPECT_GE(ep.a_lag, 0.014);
    EXPECT_GE(ep.domega_lag, 0.014);
    EXPECT_LT(e.a.rms, 0.6 * ep.a.rms);
    EXPECT_LT(e.domega.rms, 0.45 * ep.domega.rms);
  }
}

TEST(PoseDifferentiator, PaperModelAt500HzIsThePapersFilter) {
  // Q per second × 2 ms = Sec. V's per-step Q: the paper model at 500 Hz reproduces the filters
  // of Eq. 14–27 with Q_l, Q_a per step (the additive EKF with its per-step Q, and the linear
  // filter of Eq. 15–19 written out).
  PoseDifferentiator diff(PoseDifferentiatorParams::paper());
  QuaternionEkf ekf(QuaternionEkfParams{}, 0.002);  // the paper's Q_a per 2 ms step
  Eigen::Matrix3d A;
  A << 1, 0.002, 0.5 * 0.002 * 0.002, 0, 1, 0.002, 0, 0, 1;
  const Eigen::Vector3d q_step(0.0, 1e-6, 1e-2);  // Q_l per step, one axis
  std::array<Eigen::Vector3d, 3> x{};
  std::array<Eigen::Matrix3d, 3> P{};
  sim::PoseNoise noise(10e-6, 1e-5, 17);
  double worst_a = 0.0, worst_domega = 0.0;
  for (int k = 0; k * 0.002 <= 4.0; ++k) {
    const trajectory::TrajectoryPoint s = kSinusoid.at(k * 0.002);
    const FlangePoseSample sample{s.t, noise.position(s.p_base), noise.orientation(s.q_base)};
    diff.update(sample);
    if (k == 0) {
      ekf.initialize(sample.q_base_flange);
      for (int i = 0; i < 3; ++i) {
        x[i] << sample.p_base_flange(i), 0, 0;
        P[i] = Eigen::Vector3d(1e-10, 1.0, 100.0).asDiagonal();
      }
      continue;
    }
    ekf.update(sample.q_base_flange, 0.002);
    for (int i = 0; i < 3; ++i) {
      x[i] = A * x[i];
      P[i] = A * P[i] * A.transpose() + Eigen::Matrix3d(q_step.asDiagonal());
      const Eigen::Vector3d K = P[i].col(0) / (P[i](0, 0) + 1e-10);
      x[i] += K * (sample.p_base_flange(i) - x[i](0));
      P[i] = (Eigen::Matrix3d::Identity() - K * Eigen::RowVector3d::UnitX()) * P[i];
      worst_a = std::max(worst_a, std::abs(diff.estimate().a_base_sensor(i) - x[i](2)));
    }
    worst_domega = std::max(worst_domega, (diff.estimate().domega_sensor - ekf.domega()).norm());
  }
  std::printf("paper model vs per-step paper filters: |da| %.1e m/s^2, |dw'| %.1e rad/s^2\n",
              worst_a, worst_domega);
  EXPECT_LT(worst_a, 1e-7);
  EXPECT_LT(worst_domega, 1e-7);
}

/// Every process noise of params times k: what a Q given per nominal step does when the rate
/// is multiplied by k.
PoseDifferentiatorParams scaled_noise(PoseDifferentiatorParams p, double k) {
  p.linear.paper.process_noise *= k;
  p.linear.constant_acceleration.jerk_psd *= k;
  p.linear.constant_jerk.snap_psd *= k;
  p.linear.constant_jerk.jerk_psd *= k;
  p.angular.paper.process_noise *= k;
  p.angular.constant_acceleration.jerk_psd *= k;
  p.angular.constant_jerk.snap_psd *= k;
  p.angular.constant_jerk.jerk_psd *= k;
  return p;
}

/// The filters' own σ of a and ω̇ (√diag P, x axis) after 3 s at rest at the step dt.
std::pair<double, double> filter_sigma_at_rest(const PoseDifferentiatorParams& params, double dt) {
  PoseDifferentiator diff(params);
  for (int k = 0; k * dt <= 3.0; ++k)
    diff.update({k * dt, Eigen::Vector3d(0.5, 0.0, 0.4), Eigen::Quaterniond::Identity()});
  const double a = std::visit([](const auto& f) { return std::sqrt(f.variance(2).x()); }, diff.linear_filter());
  const double domega = std::visit(
      [](const auto& f) {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, QuaternionEkf>)
          return std::sqrt(f.covariance()(QuaternionEkf::kDomega, QuaternionEkf::kDomega));
        else
          return std::sqrt(f.variance(2).x());
      },
      diff.angular_filter());
  return {a, domega};
}

TEST(PoseDifferentiator, TheRateDoesNotRetuneTheFilters) {
  // With Q per nominal step, 500 → 1000 Hz raised the paper filter's σ_a at rest from 0.28 to
  // 0.38 m/s²: the rate had re-tuned it. With Q per second and the same pose noise density
  // (R·Δt), the filter at 1 kHz is the same filter: its σ at rest stays within 3 % (the
  // discretisation of a filter of 10–20 Hz bandwidth), where the
  // per-step Q (every noise doubled) moves it by more than 10 %.
  for (const Variant& v : variants()) {
    PoseDifferentiatorParams p1000 = v.params;
    p1000.nominal_dt = 0.001;
    p1000.linear.measurement_noise *= 2.0;
    p1000.angular.measurement_noise *= 2.0;
    p1000.angular.rotation_noise *= 2.0;
    const auto [a500, w500] = filter_sigma_at_rest(v.params, 0.002);
    const auto [a1000, w1000] = filter_sigma_at_rest(p1000, 0.001);
    const auto [a_step, w_step] = filter_sigma_at_rest(scaled_noise(p1000, 2.0), 0.001);
    std::printf("%-28s filter sigma at rest 500 -> 1000 Hz: a %.3f -> %.3f (per-step Q %.3f), "
                "dw %.3f -> %.3f (%.3f)\n", v.name.c_str(), a500, a1000, a_step, w500, w1000, w_step);
    EXPECT_NEAR(a1000, a500, 0.03 * a500) << v.name;
    EXPECT_NEAR(w1000, w500, 0.03 * w500) << v.name;
    EXPECT_GT(a_step, 1.1 * a500) << v.name;
    EXPECT_GT(w_step, 1.1 * w500) << v.name;
  }
}

TEST(PoseDifferentiator, ConvergesForSampleTimesFrom1To100ms) {
  // The paper: no convergence issue up to 100 ms. The error grows with Δt but stays bounded.
  for (const Variant& v : variants()) {
    for (double dt : {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1}) {
      PoseDifferentiatorParams params = v.params;
      params.max_dt = 0.2;
      PoseDifferentiator diff(params);
      const TrackingErrors e = track(diff, {.trajectory = &kSinusoid, .dt = dt, .settle = 3.0,
                                            .position_noise = 10e-6, .rotation_noise = 1e-5});
      char name[96];
      std::snprintf(name, sizeof name, "%s dt %.3f s", v.name.c_str(), dt);
      print(name, e);
      EXPECT_EQ(e.samples, static_cast<int>(std::floor(kSinusoid.duration() / dt + 1e-9)) + 1);
      // Measured at 100 ms: a ≤ 0.88, ω̇ ≤ 2.6, v ≤ 0.024, ω ≤ 0.072 for every variant.
      EXPECT_LT(e.a.rms, 1.2) << name;
      EXPECT_LT(e.domega.rms, 3.0) << name;
      EXPECT_LT(e.v.rms, 0.05) << name;
      EXPECT_LT(e.omega.rms, 0.1) << name;
    }
  }
}

TEST(PoseDifferentiator, HandlesJitterAndDroppedSamples) {
  // Timestamps jitter by ±0.4 ms around 500 Hz and one sample in ten is lost.
  sim::RandomStream rng(31);
  std::vector<double> times;
  for (int k = 0; k * 0.002 < kSinusoid.duration() + 0.01; ++k)
    if (k % 10 != 7) times.push_back(k * 0.002 + (k == 0 ? 0.0 : rng.uniform(-0.4e-3, 0.4e-3)));
  PoseDifferentiator diff{test::constant_jerk_params()}, regular{test::constant_jerk_params()};
  const TrackingErrors e = track(
      diff, {.trajectory = &kSinusoid, .settle = 1.5, .position_noise = 10e-6, .rotation_noise = 1e-5,
             .time_of = [&](int k) { return k < static_cast<int>(times.size()) ? times[k] : 1e9; }});
  const TrackingErrors r = noisy(regular, kSinusoid);
  print("jitter and drops", e);
  EXPECT_LT(e.a.rms, 1.25 * r.a.rms);
  EXPECT_LT(e.domega.rms, 1.25 * r.domega.rms);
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

TEST(PoseDifferentiator, SignFlipsInTheReportChangeNothing) {
  for (const Variant& v : variants()) {
    PoseDifferentiator plain(v.params), flipped(v.params);
    sim::PoseNoise noise(10e-6, 1e-5, 3);
    for (int k = 0; k * 0.002 <= 4.0; ++k) {
      const trajectory::TrajectoryPoint s = kSinusoid.at(k * 0.002);
      FlangePoseSample sample{s.t, noise.position(s.p_base), noise.orientation(s.q_base)};
      ASSERT_TRUE(accepted(plain.update(sample)));
      if ((k / 50) % 2 == 1) sample.q_base_flange.coeffs() *= -1.0;  // −q for 100 ms at a time
      ASSERT_TRUE(accepted(flipped.update(sample)));
      const PoseDerivatives& a = plain.estimate();
      const PoseDerivatives& b = flipped.estimate();
      ASSERT_EQ(a.omega_sensor, b.omega_sensor) << v.name << " " << s.t;
      ASSERT_EQ(a.domega_sensor, b.domega_sensor) << v.name << " " << s.t;
      ASSERT_EQ(a.omega_sensor_std, b.omega_sensor_std) << v.name << " " << s.t;
      ASSERT_EQ(a.domega_sensor_std, b.domega_sensor_std) << v.name << " " << s.t;
    }
  }
}

// Bitwise comparison of the whole state of each filter.
template <int N>
bool same(const LinearKalmanFilter<N>& a, const LinearKalmanFilter<N>& b) {
  for (int axis = 0; axis < 3; ++axis)
    if (a.axis_state(axis) != b.axis_state(axis) || a.axis_covariance(axis) != b.axis_covariance(axis))
      return false;
  return true;
}
bool same(const QuaternionEkf& a, const QuaternionEkf& b) {
  return a.state() == b.state() && a.covariance() == b.covariance();
}
template <int N>
bool same(const ErrorStateQuaternionFilter<N>& a, const ErrorStateQuaternionFilter<N>& b) {
  return a.state().q.coeffs() == b.state().q.coeffs() && a.state().rates == b.state().rates &&
         a.covariance() == b.covariance();
}
template <typename Variant>
bool same_filter(const Variant& a, const Variant& b) {
  return a.index() == b.index() && std::visit(
                                       [&](const auto& fa) {
                                         return same(fa, std::get<std::decay_t<decltype(fa)>>(b));
                                       },
                                       a);
}
bool same_state(const PoseDifferentiator& a, const PoseDifferentiator& b) {
  const PoseDerivatives& ea = a.estimate();
  const PoseDerivatives& eb = b.estimate();
  return a.initialized() == b.initialized() && same_filter(a.linear_filter(), b.linear_filter()) &&
         same_filter(a.angular_filter(), b.angular_filter()) && ea.t == eb.t &&
         ea.a_base_sensor == eb.a_base_sensor && ea.a_base_sensor_std == eb.a_base_sensor_std &&
         ea.domega_sensor_std == eb.domega_sensor_std;
}

TEST(PoseDifferentiator, RejectsBadInputAndLeavesTheStateUntouched) {
  for (const Variant& v : variants()) {
    PoseDifferentiator diff(v.params);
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
      EXPECT_EQ(diff.update(c.sample), c.expected) << v.name << " " << to_string(c.expected);
      EXPECT_TRUE(same_state(diff, before)) << v.name << " " << to_string(c.expected);
    }
    // A quaternion within the tolerance is accepted (and normalised).
    EXPECT_EQ(diff.update({s.t, s.p_base, Eigen::Quaterniond(s.q_base.coeffs() * 1.0005)}),
              Status::kOk);
  }
}

TEST(PoseDifferentiator, FirstSampleGapAndResetInitialize) {
  PoseDifferentiator diff{test::constant_jerk_params()};
  EXPECT_FALSE(diff.initialized());
  const trajectory::TrajectoryPoint s = kSinusoid.at(1.0);
  EXPECT_EQ(diff.update({1.0, s.p_base, s.q_base}), Status::kInitialized);
  EXPECT_EQ(diff.estimate().p_base_sensor, s.p_base);
  EXPECT_EQ(diff.estimate().v_base_sensor, Eigen::Vector3d::Zero());
  // At a (re)start the σ are the priors (initial_omega_std = 1, initial_domega_std = 10).
  EXPECT_NEAR(diff.estimate().omega_sensor_std.x(), 1.0, 1e-12);
  EXPECT_NEAR(diff.estimate().domega_sensor_std.z(), 10.0, 1e-12);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(diff.update({1.0 + 0.002 * k, s.p_base, s.q_base}), Status::kOk);
  EXPECT_LT(diff.estimate().a_base_sensor_std.x(), 10.0);
  EXPECT_EQ(diff.update({1.6, s.p_base, s.q_base}), Status::kInitialized);  // gap > max_dt
  diff.reset();
  EXPECT_FALSE(diff.initialized());
  EXPECT_EQ(diff.update({0.5, s.p_base, s.q_base}), Status::kInitialized);  // time may restart
}

TEST(PoseDifferentiator, UpdateNeitherAllocatesNorThrows) {
  static_assert(noexcept(std::declval<PoseDifferentiator&>().update(std::declval<const FlangePoseSample&>())));
  std::vector<FlangePoseSample> samples;
  for (int k = 0; k < 2000; ++k) {
    const trajectory::TrajectoryPoint s = kMinJerk.at(k * 0.002);
    samples.push_back({s.t, s.p_base, s.q_base});
  }
  samples[500].q_base_flange.coeffs() *= 2.0;  // a rejected sample on the way
  samples[900].t += 0.0003;                    // a step of another length
  std::vector<Variant> all = variants();
  all.push_back({"constant_jerk/eskf, sigma error", test::constant_jerk_params()});
  all.back().params.sigma = DifferentiatorSigma::kError;
  for (const Variant& v : all) {
    PoseDifferentiator diff(v.params);
    test::AllocationCounter allocations;
    int accepted_count = 0;
    for (const auto& sample : samples) accepted_count += accepted(diff.update(sample));
    diff.reset();
    accepted_count += accepted(diff.update(samples[0]));
    EXPECT_EQ(allocations.count(), 0u) << v.name;
    EXPECT_EQ(accepted_count, 2000) << v.name;
  }
}

TEST(PoseDifferentiator, PublishedSigmaIsTheFiltersOwn) {
  // With sigma filter the *_std members are √diag(P) of the selected filters
  // (Eq. 31's input, as in the paper).
  sim::PoseNoise noise(10e-6, 1e-5, 8);
  for (const Variant& v : variants()) {
    PoseDifferentiator diff(v.params);
    for (int k = 0; k * 0.002 <= 2.0; ++k) {
      const trajectory::TrajectoryPoint s = kMinJerk.at(k * 0.002);
      diff.update({s.t, noise.position(s.p_base), noise.orientation(s.q_base)});
      const PoseDerivatives& e = diff.estimate();
      std::visit(
          [&](const auto& f) {
            EXPECT_EQ(e.v_base_sensor_std, f.variance(1).cwiseSqrt()) << v.name;
            EXPECT_EQ(e.a_base_sensor_std, f.variance(2).cwiseSqrt()) << v.name;
          },
          diff.linear_filter());
      std::visit(
          [&](const auto& f) {
            if constexpr (std::is_same_v<std::decay_t<decltype(f)>, QuaternionEkf>) {
              const Vector10d d = f.covariance().diagonal().cwiseSqrt();
              EXPECT_EQ(e.omega_sensor_std, d.segment<3>(QuaternionEkf::kOmega)) << v.name;
              EXPECT_EQ(e.domega_sensor_std, d.segment<3>(QuaternionEkf::kDomega)) << v.name;
            } else {
              EXPECT_EQ(e.omega_sensor_std, f.variance(1).cwiseSqrt()) << v.name;
              EXPECT_EQ(e.domega_sensor_std, f.variance(2).cwiseSqrt()) << v.name;
            }
          },
          diff.angular_filter());
    }
  }
}

TEST(PoseDifferentiator, ErrorSigmaIsTheNoiseShareTheLagBoundAndTheTransient) {
  // sigma error: σ_d² = max(P_dd − P∞_dd, 0) + P_n,dd + (τ_d·x̂⁽³⁾)² per axis, with the steady
  // state of each axis' chain; at rest it settles on the pose noise's share of P∞.
  PoseDifferentiatorParams p = test::constant_jerk_params();
  p.sigma = DifferentiatorSigma::kError;
  PoseDifferentiator diff(p), twin(test::constant_jerk_params());
  ChainNoise<4> linear_noise, angular_noise;
  linear_noise.psd(3) = p.linear.constant_jerk.snap_psd(0);
  angular_noise.psd(3) = p.angular.constant_jerk.snap_psd(0);
  const ChainSteadyState<4> sl = chain_steady_state<4>(linear_noise, p.linear.measurement_noise(0), p.nominal_dt);
  const ChainSteadyState<4> sa = chain_steady_state<4>(angular_noise, p.angular.rotation_noise(0), p.nominal_dt);
  const auto expected = [&](const ChainSteadyState<4>& s, int d, double variance, double third) {
    return std::sqrt(std::max(variance - s.covariance(d, d), 0.0) + s.noise_covariance(d, d) +
                     std::pow(s.lag_coefficient(d, 3, p.motion_bandwidth) * third, 2));
  };
  sim::PoseNoise noise(10e-6, 1e-5, 8);
  double worst = 0.0, rest_var_a = 0.0, rest_var_a_filter = 0.0;
  int rest = 0;
  for (int k = 0; k * 0.002 <= 8.0; ++k) {
    const double t = k * 0.002;
    const trajectory::TrajectoryPoint m = kMinJerk.at(std::min(t, kMinJerk.duration()));
    const FlangePoseSample sample{t, noise.position(m.p_base), noise.orientation(m.q_base)};
    diff.update(sample);
    twin.update(sample);
    const PoseDerivatives& e = diff.estimate();
    EXPECT_EQ(e.a_base_sensor, twin.estimate().a_base_sensor);  // the estimate is the same
    const auto& lf = std::get<LinearKalmanFilter<4>>(diff.linear_filter());
    const auto& af = std::get<ErrorStateQuaternionFilter<4>>(diff.angular_filter());
    const Eigen::Vector3d var_v = lf.variance(1), var_a = lf.variance(2);
    const Eigen::Vector3d var_w = af.variance(1), var_dw = af.variance(2);
    for (int i = 0; i < 3 && k % 50 == 0; ++i) {  // every 0.1 s (lag_coefficient takes 0.1 ms)
      worst = std::max({worst,
                        std::abs(e.v_base_sensor_std(i) - expected(sl, 1, var_v(i), lf.derivative(3)(i))),
                        std::abs(e.a_base_sensor_std(i) - expected(sl, 2, var_a(i), lf.derivative(3)(i))),
                        std::abs(e.omega_sensor_std(i) - expected(sa, 1, var_w(i), af.derivative(3)(i))),
                        std::abs(e.domega_sensor_std(i) - expected(sa, 2, var_dw(i), af.derivative(3)(i)))});
    }
    if (k == 1) {  // the transient: the prior's excess over the steady state is in σ
      EXPECT_GT(e.a_base_sensor_std(0), 1.0);
    }
    if (t > kMinJerk.duration() + 1.0) {  // at rest, settled
      rest_var_a += e.a_base_sensor_std.squaredNorm() / 3.0;
      rest_var_a_filter += twin.estimate().a_base_sensor_std.squaredNorm() / 3.0;
      ++rest;
    }
  }
  EXPECT_LT(worst, 1e-12);
  // At rest: the pose noise's share of a, and τ_a² times that of the jerk (ĵ is noise there).
  ASSERT_GT(rest, 400);
  const double tau_a = sl.lag_coefficient(2, 3, p.motion_bandwidth);
  const double at_rest = std::sqrt(sl.noise_covariance(2, 2) + tau_a * tau_a * sl.noise_covariance(3, 3));
  const double sigma_a = std::sqrt(rest_var_a / rest);
  std::printf("lag coefficients at %.0f Hz: τ_a %.1f ms, τ_ω̇ %.1f ms; at rest: σ_a %.4f (expected %.4f, "
              "noise share %.4f; filter %.4f)\n", p.motion_bandwidth, 1e3 * tau_a,
              1e3 * sa.lag_coefficient(2, 3, p.motion_bandwidth), sigma_a, at_rest,
              std::sqrt(sl.noise_covariance(2, 2)), std::sqrt(rest_var_a_filter / rest));
  EXPECT_NEAR(sigma_a, at_rest, 0.1 * at_rest);
  EXPECT_LT(sigma_a, 0.75 * std::sqrt(rest_var_a_filter / rest));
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
  p.angular.filter = AngularFilter::kEkf;  // the additive EKF is the paper's model only
  EXPECT_NE(message(p).find("angular.filter"), std::string::npos);
  EXPECT_EQ(message(PoseDifferentiatorParams::paper()), "");
  p = {};
  p.model = DifferentiatorModel::kConstantAcceleration;  // the lag bound needs the estimated jerk
  EXPECT_NE(message(p).find("sigma"), std::string::npos);
  p.sigma = DifferentiatorSigma::kFilter;
  EXPECT_EQ(message(p), "");
  p = {};
  p.motion_bandwidth = 250.0;  // half the rate
  EXPECT_NE(message(p).find("motion_bandwidth"), std::string::npos);
  p.sigma = DifferentiatorSigma::kFilter;  // unused then
  EXPECT_EQ(message(p), "");
  p = {};
  p.angular.paper.process_noise(5) = -1.0;
  EXPECT_NE(message(p).find("angular.paper.process_noise"), std::string::npos);
  p = {};
  p.linear.constant_jerk.snap_psd(1) = 0.0;
  EXPECT_NE(message(p).find("linear.constant_jerk.snap_psd"), std::string::npos);
  p = {};
  p.angular.constant_jerk.jerk_psd(1) = -1.0;
  EXPECT_NE(message(p).find("angular.constant_jerk.jerk_psd"), std::string::npos);
  p = {};
  p.linear.constant_acceleration.jerk_psd(2) = std::nan("");
  EXPECT_NE(message(p).find("linear.constant_acceleration.jerk_psd"), std::string::npos);
  p = {};
  p.angular.rotation_noise(2) = 0.0;
  EXPECT_NE(message(p).find("angular.rotation_noise"), std::string::npos);
  EXPECT_THROW(PoseDifferentiator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::estimation
