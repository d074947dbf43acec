// The offset estimator on the paper's setup and on a 50 kg payload on a large sensor: the pose
// through a real PoseDifferentiator (pose noise 10 µm / 1e-5 rad, 500 Hz), the reading from a
// simulated sensor; still windows are accepted, pushes and motion are refused.

#include "loadcomp/contact/offset_estimator.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/motion.hpp"

namespace loadcomp::contact {
namespace {

constexpr double kRate = 500.0;

struct Rig {
  load::InertialParameters load;
  sim::FtSensorParams sensor;
};

Rig paper_setup() {
  Rig s;
  s.load = load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0, 0, 0.038),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
  s.sensor.offset << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
  return s;
}

/// 50 kg, centre of mass 15 cm out, on a ±2500 N / ±400 N·m sensor with σ 0.2 N / 0.01 N·m.
Rig heavy_setup(double mass = 50.0) {
  Rig s;
  s.load = load::InertialParameters::from_com_inertia(
      mass, Eigen::Vector3d(0.02, -0.01, 0.15),
      load::InertialParameters::solid_cylinder_inertia(mass, 0.15, 0.25));
  s.sensor.noise_std << 0.2, 0.2, 0.2, 0.01, 0.01, 0.01;
  s.sensor.range << 2500, 2500, 2500, 400, 400, 400;
  s.sensor.offset << 4.0, -3.0, 6.0, 0.2, -0.15, 0.1;
  return s;
}

load::CompensationParams model_of(const Rig& s) {
  load::CompensationParams m;
  m.load = s.load;
  return m;
}

/// s: the differentiator's first estimates (its priors) are refused as motion; loadcomp replay
/// lets this much pass before it calls a refusal an error.
constexpr double kStartUp = 0.1;

struct Result {
  Status status = Status::kNotReady;  ///< the last add(): kOk, or the first refusal after start-up
  int refusals = 0;                   ///< after start-up
  double t = 0.0;                     ///< of the last add()
};

using Contact = std::function<Vector6d(double)>;
Vector6d none(double) { return Vector6d::Zero(); }

/// Rest (or the trajectory) at pose q_rest, pose noise through a PoseDifferentiator, until the
/// estimator finishes, refuses a window after kStartUp, or `seconds` pass.
Result run(OffsetEstimator& est, const Rig& setup, std::uint64_t seed, double seconds,
           const Contact& contact = none, const trajectory::Trajectory* motion = nullptr,
           const Eigen::Quaterniond& q_rest = Eigen::Quaterniond::Identity(),
           bool exact_pose = false) {
  sim::PoseNoise noise(1e-5, 1e-5, seed);
  estimation::PoseDifferentiator diff(estimation::PoseDifferentiatorParams{});
  sim::FtSensorParams sp = setup.sensor;
  sp.seed = seed + 1;
  sim::FtSensor sensor(sp, setup.load);
  Result r;
  for (int k = 0; k <= static_cast<int>(seconds * kRate); ++k) {
    const double t = k / kRate;
    trajectory::TrajectoryPoint x;
    if (motion != nullptr) {
      x = motion->at(t);
    } else {
      x.t = t;
      x.p_base = Eigen::Vector3d(0.5, 0.0, 0.4);
      x.q_base = q_rest;
    }
    diff.update({t, noise.position(x.p_base), noise.orientation(x.q_base)});
    const MotionEstimate exact = test::exact_motion(x, 0.0, 0.0, 0.0);
    r.status = est.add(t, sensor.read(x, contact(t)), exact_pose ? exact : static_cast<const MotionEstimate&>(diff.estimate()));
    r.t = t;
    if (r.status == Status::kNotAtRest && t < kStartUp) continue;
    r.refusals += r.status == Status::kNotAtRest;
    if (r.status == Status::kOk || r.status == Status::kNotAtRest) break;
  }
  return r;
}

/// A push along sensor x with raised-cosine ramps of `ramp` s over [start, end].
Contact push(double force, double start, double end, double ramp = 0.3,
             const Eigen::Vector3d& point = Eigen::Vector3d(0, 0.1, 0.1)) {
  return [=](double t) {
    if (t <= start || t >= end) return Vector6d::Zero().eval();
    const double u = std::min({1.0, (t - start) / ramp, (end - t) / ramp});
    return sim::FtSensor::contact_at(
        Eigen::Vector3d(force * (0.5 - 0.5 * std::cos(std::numbers::pi * u)), 0, 0),
        point);
  };
}

TEST(OffsetEstimator, AcceptsThePapersFirstWindow) {
  const Rig s = paper_setup();
  OffsetEstimator est(OffsetEstimatorParams{}, model_of(s));
  const Result r = run(est, s, 42, 2.0);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_EQ(r.refusals, 0);
  EXPECT_GT(r.t, 0.5);
  EXPECT_LT(r.t, 0.5 + kStartUp);
  // σ 0.03 N over 251 samples: the mean is within a few mN (quantisation 1/16 N dithered).
  EXPECT_LT((est.offset() - s.sensor.offset).head<3>().cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((est.offset() - s.sensor.offset).tail<3>().cwiseAbs().maxCoeff(), 4e-4);
  EXPECT_NEAR(est.offset_std()(0), est.residual_std()(0) / std::sqrt(251.0), 1e-12);
  EXPECT_NEAR((est.gravity_sensor() - Eigen::Vector3d(0, 0, -9.81)).norm(), 0.0, 1e-3);
}

TEST(OffsetEstimator, AcceptsAStillFiftyKilogramPayloadOnALargeSensor) {
  // 20 draws of the noise, tilted by 0.6 rad: never refused. The offset carries the mean of the
  // sensor's noise over the window (σ/√n = 0.013 N; one of these draws is 4.6σ off by itself)
  // and almost nothing of the pose differentiator's: the same window with the exact pose gives
  // the same offset within a few mN.
  const Rig s = heavy_setup();
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()));
  Vector6d worst = Vector6d::Zero(), worst_pose = Vector6d::Zero();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    OffsetEstimator est(OffsetEstimatorParams{}, model_of(s)), twin(OffsetEstimatorParams{}, model_of(s));
    const Result r = run(est, s, seed, 2.0, none, nullptr, tilted);
    ASSERT_EQ(r.status, Status::kOk) << seed << " " << to_string(est.refusal().reason);
    ASSERT_EQ(r.refusals, 0) << seed;
    ASSERT_EQ(run(twin, s, seed, 2.0, none, nullptr, tilted, true).status, Status::kOk);
    worst = worst.cwiseMax((est.offset() - s.sensor.offset).cwiseAbs());
    worst_pose = worst_pose.cwiseMax((est.offset() - twin.offset()).cwiseAbs());
  }
  EXPECT_LT(worst.head<3>().maxCoeff(), 5 * 0.2 / std::sqrt(251.0));
  EXPECT_LT(worst.tail<3>().maxCoeff(), 5 * 0.01 / std::sqrt(251.0));
  EXPECT_LT(worst_pose.head<3>().maxCoeff(), 0.015);
  EXPECT_LT(worst_pose.tail<3>().maxCoeff(), 1e-3);
}

TEST(OffsetEstimator, RefusesAPushThatStartsOrEndsInTheWindow) {
  for (const Rig& s : {paper_setup(), heavy_setup()}) {
    for (const auto& [what, contact] :
         {std::pair<const char*, Contact>{"starts", push(1.0, 0.2, 5.0)},
          std::pair<const char*, Contact>{"ends", push(1.0, -1.0, 0.3)},
          std::pair<const char*, Contact>{"wobbles", [](double t) {
            return sim::FtSensor::contact_at(Eigen::Vector3d(0, 0, 5.0 + 0.3 * std::sin(2 * std::numbers::pi * 1.5 * t)),
                                             Eigen::Vector3d(0, 0, 0.1));
          }}}) {
      OffsetEstimator est(OffsetEstimatorParams{}, model_of(s));
      const Result r = run(est, s, 7, 0.7, contact);
      EXPECT_EQ(r.status, Status::kNotAtRest) << what << " " << s.load.mass() << " kg";
      EXPECT_EQ(est.refusal().reason, OffsetRefusal::kResidualDrift) << what;
      EXPECT_FALSE(est.done());
    }
  }
}

TEST(OffsetEstimator, RefusesAPushHeldThroughTheWindowUnlessItIsATare) {
  // 10 N held on the 1 kg load, 20 N on the 50 kg one: constant, only the size gives it away.
  for (const auto& [s, force] : {std::pair{paper_setup(), 10.0}, std::pair{heavy_setup(), 20.0}}) {
    OffsetEstimator est(OffsetEstimatorParams{}, model_of(s));
    const Result r = run(est, s, 3, 0.7, push(force, -5.0, 5.0, 0.3, Eigen::Vector3d::Zero()));
    EXPECT_EQ(r.status, Status::kNotAtRest);
    EXPECT_EQ(est.refusal().reason, OffsetRefusal::kOffset);
    EXPECT_EQ(est.refusal().component, 0);
    EXPECT_NEAR(est.refusal().value, std::abs(s.sensor.offset(0) - force), 0.1);  // reading sign: −push
    EXPECT_EQ(est.refusal().limit, OffsetEstimatorParams{}.max_offset(0));
    EXPECT_STREQ(to_string(est.refusal().reason), "max_offset");
  }
  // The 50 kg sensor was tared with the load on at another pose: its offset is −s·F_g(R₀), about
  // 490 N. Refused by default; accepted with tare_under_load (plus the sensor's own newtons),
  // while the held push on it is still refused.
  Rig tared = heavy_setup();
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const load::Compensation model(model_of(tared));
  tared.sensor.offset += -model.sign() * model.pseudo_gravity(R0);
  OffsetEstimator strict(OffsetEstimatorParams{}, model_of(tared));
  EXPECT_EQ(run(strict, tared, 4, 1.0).status, Status::kNotAtRest);
  EXPECT_EQ(strict.refusal().reason, OffsetRefusal::kOffset);
  OffsetEstimatorParams p;
  p.tare_under_load = true;
  OffsetEstimator est(p, model_of(tared));
  const Result r = run(est, tared, 4, 1.0);
  ASSERT_EQ(r.status, Status::kOk) << to_string(est.refusal().reason);
  EXPECT_GT(est.offset().head<3>().norm(), 400.0);
  EXPECT_LT((est.offset() - tared.sensor.offset).head<3>().cwiseAbs().maxCoeff(), 0.1);
  // The tare check on the sphere does not allocate either.
  sim::FtSensorParams quiet = tared.sensor;
  quiet.noise_std.setZero();
  sim::FtSensor still(quiet, tared.load);
  const Vector6d reading = still.read(trajectory::TrajectoryPoint{});
  OffsetEstimator counted(p, model_of(tared));
  int accepted = 0;
  {
    test::AllocationCounter c;
    for (int k = 0; k <= 250; ++k) accepted += counted.add(k / kRate, reading, MotionEstimate{}) == Status::kOk;
    EXPECT_EQ(c.count(), 0u);
  }
  EXPECT_EQ(accepted, 1);
  const Rig h = heavy_setup();
  OffsetEstimator pushed(p, model_of(h));
  EXPECT_EQ(run(pushed, h, 3, 0.7, push(20.0, -5.0, 5.0, 0.3, Eigen::Vector3d::Zero())).status,
            Status::kNotAtRest);
  EXPECT_EQ(pushed.refusal().reason, OffsetRefusal::kOffset);
}

TEST(OffsetEstimator, RefusesMotionNamingTheLimit) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  const Rig s = paper_setup();
  OffsetEstimator est(OffsetEstimatorParams{}, model_of(s));
  // From inside the first move (it starts at 0.5 s): refused on every sample of the move.
  sim::FtSensor sensor(s.sensor, s.load);
  int refused = 0;
  for (double t = 0.6; t < 1.4; t += 0.002) {
    const trajectory::TrajectoryPoint x = traj.at(t);
    const Status st = est.add(t, sensor.read(x), test::exact_motion(x, 0.0, 0.0, 0.0));
    refused += st == Status::kNotAtRest;
  }
  EXPECT_GT(refused, 390);
  EXPECT_EQ(est.refusal().reason, OffsetRefusal::kSpeed);
  EXPECT_STREQ(to_string(est.refusal().reason), "max_speed");
  EXPECT_GT(est.refusal().value, est.refusal().limit);
  // A slow creep below every motion limit on the 50 kg load: its acceleration shows in the
  // residual (m·a), which the window's drift refuses.
  const Rig h = heavy_setup();
  OffsetEstimator heavy(OffsetEstimatorParams{}, model_of(h));
  sim::FtSensor big(h.sensor, h.load);
  Status st = Status::kNotReady;
  for (int k = 0; k <= 300 && st == Status::kNotReady; ++k) {
    trajectory::TrajectoryPoint x;
    x.t = k / kRate;
    x.a_base = Eigen::Vector3d(0.03 * std::sin(2 * std::numbers::pi * 2.0 * x.t), 0, 0);  // 1.5 N
    st = heavy.add(x.t, big.read(x), test::exact_motion(x, 0.0, 0.0, 0.0));
  }
  EXPECT_EQ(st, Status::kNotAtRest);
  EXPECT_EQ(heavy.refusal().reason, OffsetRefusal::kResidualDrift);
}

TEST(OffsetEstimator, ValidatesIgnoresBadInputAndDoesNotAllocate) {
  const Rig s = paper_setup();
  OffsetEstimatorParams p;
  p.max_residual_drift(2) = 0.0;
  try {
    OffsetEstimator bad(p, model_of(s));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offset_estimation.max_residual_drift"), std::string::npos);
  }
  p = OffsetEstimatorParams{};
  p.max_offset(5) = -1.0;
  EXPECT_THROW(OffsetEstimator(p, model_of(s)), std::invalid_argument);
  EXPECT_THROW(OffsetEstimator(OffsetEstimatorParams{}, load::CompensationParams{}), std::invalid_argument);
  for (auto reason : {OffsetRefusal::kResidualSpread, OffsetRefusal::kResidualDrift})
    EXPECT_NE(std::string(to_string(reason)), "");
  EXPECT_STREQ(to_string(OffsetRefusal::kNone), "");

  OffsetEstimator est(OffsetEstimatorParams{}, model_of(s));
  sim::FtSensor sensor(s.sensor, s.load);
  std::vector<Vector6d> readings;
  trajectory::TrajectoryPoint rest;
  for (int k = 0; k < 300; ++k) readings.push_back(sensor.read(rest));
  Vector6d nan = readings[0];
  nan(4) = std::numeric_limits<double>::quiet_NaN();
  const MotionEstimate still;
  int ok = 0;
  test::AllocationCounter c;
  EXPECT_EQ(est.add(0.0, nan, still), Status::kNonFinite);
  EXPECT_EQ(est.samples(), 0);
  for (int k = 0; k < 300; ++k) ok += est.add(k / kRate, readings[k], still) == Status::kOk;
  est.reset();
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(ok, 300 - 250);  // done at 0.5 s, then every sample is ignored with kOk
  EXPECT_FALSE(est.done());
}

}  // namespace
}  // namespace loadcomp::contact
