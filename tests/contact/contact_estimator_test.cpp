#include "loadcomp/contact/contact_estimator.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/motion.hpp"

namespace loadcomp::contact {
namespace {

load::InertialParameters cylinder() {
  return load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

ContactEstimatorParams default_params() {
  ContactEstimatorParams p;
  p.compensation.load = cylinder();
  return p;
}

/// Exact pose derivatives of a trajectory point, with small σ.
MotionEstimate exact(const trajectory::TrajectoryPoint& x) { return test::exact_motion(x); }

sim::FtSensorParams sensor_params(load::ReadingConvention reading) {
  sim::FtSensorParams p;
  p.reading = reading;
  p.offset << 0.5, -0.4, 1.0, 0.01, -0.02, 0.005;
  return p;
}

/// The sensor of sensor_params(kSensorOnLoad) without noise and quantisation.
sim::FtSensor noiseless_sensor() {
  sim::FtSensorParams sp = sensor_params(load::ReadingConvention::kSensorOnLoad);
  sp.noise_std.setZero();
  sp.resolution.setZero();
  return sim::FtSensor(sp, cylinder());
}

TEST(ContactEstimator, ValidatesParams) {
  ContactEstimatorParams p;  // no load
  try {
    ContactEstimator e(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("load.mass"), std::string::npos);
  }
  p = default_params();
  p.sensor_range(2) = 0.0;
  EXPECT_THROW(ContactEstimator{p}, std::invalid_argument);
  p = default_params();
  p.low_pass.cutoff = 300.0;
  EXPECT_THROW(ContactEstimator{p}, std::invalid_argument);
  p = default_params();
  p.offset_estimation.duration = -1.0;
  EXPECT_THROW(ContactEstimator{p}, std::invalid_argument);
}

TEST(ContactEstimator, PaperChainKeepsTheRateAndTheLoadsUncertainty) {
  ContactEstimatorParams p = default_params();
  p.low_pass.sample_rate = 1000.0;
  p.threshold.load_relative = 0.05;
  p.threshold.f_min(0) = 0.7;
  const ContactEstimatorParams paper = p.with_paper_chain();
  EXPECT_EQ(paper.low_pass.type, LowPassParams::Type::kButterworth);
  EXPECT_EQ(paper.low_pass.order, 4);
  EXPECT_EQ(paper.low_pass.cutoff, 2.5);
  EXPECT_EQ(paper.low_pass.sample_rate, 1000.0);
  EXPECT_EQ(paper.filter.median_window, 0.0);
  EXPECT_FALSE(paper.threshold_hold);
  EXPECT_FALSE(paper.threshold.relative_to_offset);
  EXPECT_EQ(paper.threshold.sensor_noise_std.norm(), 0.0);
  EXPECT_EQ(paper.threshold.orientation_std, 0.0);
  EXPECT_EQ(paper.threshold.load_relative, 0.05);
  EXPECT_EQ(paper.threshold.f_min(0), 0.7);
  EXPECT_NO_THROW(ContactEstimator{paper});
}

TEST(ContactEstimator, StatusesThroughOffsetEstimationAndBothConventions) {
  for (auto conv : {load::ReadingConvention::kSensorOnLoad, load::ReadingConvention::kLoadOnSensor}) {
    ContactEstimatorParams p = default_params();
    p.compensation.reading = conv;
    ContactEstimator est(p);
    sim::FtSensor sensor(sensor_params(conv), cylinder());
    trajectory::TrajectoryPoint rest;
    rest.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
    Status s = Status::kOk;
    int k = 0;
    for (; k < 1000; ++k) {
      rest.t = k * 0.002;
      s = est.update(rest.t, sensor.read(rest), exact(rest));
      if (s != Status::kNotReady) break;
      EXPECT_FALSE(est.estimate().offset_ready);
      EXPECT_EQ(est.estimate().human.norm(), 0.0);
    }
    EXPECT_EQ(s, Status::kInitialized);
    EXPECT_NEAR(k * 0.002, p.offset_estimation.duration, 0.003);
    EXPECT_NEAR((est.compensation().offset() - sensor_params(conv).offset).head<3>().norm(), 0.0, 0.02);
    // A 5 N push along +z is returned as +5 N after the filter settles, whatever the convention.
    const Vector6d push = sim::FtSensor::contact_at(Eigen::Vector3d(0, 0, 5.0), Eigen::Vector3d(0, 0, 0.056));
    for (int j = 0; j < 1500; ++j) {
      rest.t += 0.002;
      ASSERT_EQ(est.update(rest.t, sensor.read(rest, push), exact(rest)), Status::kOk);
    }
    EXPECT_NEAR(est.estimate().filtered(2), 5.0, 0.03);
    EXPECT_NEAR(est.estimate().human(2), 5.0 - est.estimate().threshold(2), 0.03);
    EXPECT_GT(est.estimate().threshold(2), 0.4);
  }
}

TEST(ContactEstimator, RefusesAnOffsetWindowWhileMoving) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  ContactEstimator est(default_params());
  sim::FtSensor sensor(sensor_params(load::ReadingConvention::kSensorOnLoad), cylinder());
  int refused = 0;
  for (double t = 0.6; t < 1.4; t += 0.002) {  // inside the first move
    const trajectory::TrajectoryPoint x = traj.at(t);
    const Status s = est.update(t, sensor.read(x), exact(x));
    EXPECT_NE(s, Status::kInitialized);
    refused += s == Status::kNotAtRest;
    EXPECT_FALSE(est.estimate().offset_ready);
  }
  EXPECT_GT(refused, 300);

  // Still motion (exact derivatives zero) but someone touching the load: refused on the spread.
  ContactEstimator touched(default_params());
  trajectory::TrajectoryPoint rest;
  int spread_refusals = 0;
  for (int k = 0; k < 1000; ++k) {  // 2 s: several windows
    rest.t = k * 0.002;
    const Vector6d w = sim::FtSensor::contact_at(
        Eigen::Vector3d(2.0 * std::sin(2 * std::numbers::pi * 2.0 * rest.t), 0, 0), Eigen::Vector3d(0, 0, 0.05));
    const Status s = touched.update(rest.t, sensor.read(rest, w), exact(rest));
    EXPECT_NE(s, Status::kInitialized);
    spread_refusals += s == Status::kNotAtRest;
  }
  EXPECT_GE(spread_refusals, 2);
}

TEST(ContactEstimator, SaturationNonFiniteAndTime) {
  ContactEstimatorParams p = default_params();
  p.offset_mode = OffsetMode::kFixed;
  ContactEstimator est(p);
  trajectory::TrajectoryPoint rest;
  sim::FtSensorParams sp = sensor_params(load::ReadingConvention::kSensorOnLoad);
  sp.offset.setZero();
  sim::FtSensor sensor(sp, cylinder());
  ASSERT_EQ(est.update(0.0, sensor.read(rest), exact(rest)), Status::kOk);
  const ContactEstimate before = est.estimate();
  ContactEstimator twin = est;  // sees none of the bad samples below

  Vector6d bad = sensor.read(rest);
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(est.update(0.002, bad, exact(rest)), Status::kNonFinite);
  MotionEstimate d = exact(rest);
  d.a_base_sensor_std(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(est.update(0.002, sensor.read(rest), d), Status::kNonFinite);
  EXPECT_EQ(est.update(0.0, sensor.read(rest), exact(rest)), Status::kTimeNotIncreasing);
  MotionEstimate not_unit = exact(rest);
  not_unit.q_base_sensor.coeffs() *= 1.01;
  EXPECT_EQ(est.update(0.002, sensor.read(rest), not_unit), Status::kBadQuaternion);
  EXPECT_EQ(est.estimate().t, before.t);
  EXPECT_EQ(est.estimate().filtered, before.filtered);
  // The next good sample gives bit for bit what it gives to an estimator that saw no bad one.
  const Vector6d pushed = sensor.read(
      rest, sim::FtSensor::contact_at(Eigen::Vector3d(3.0, 0, 0), Eigen::Vector3d::Zero()));
  ASSERT_EQ(est.update(0.001, pushed, exact(rest)), Status::kOk);
  ASSERT_EQ(twin.update(0.001, pushed, exact(rest)), Status::kOk);
  EXPECT_EQ(est.estimate().contact, twin.estimate().contact);
  EXPECT_EQ(est.estimate().filtered, twin.estimate().filtered);
  EXPECT_EQ(est.estimate().threshold, twin.estimate().threshold);
  EXPECT_EQ(est.estimate().human, twin.estimate().human);

  // Pushing 150 N along −x: the sensor holds +150 N on x, beyond its ±145 N range.
  const Vector6d hard = sim::FtSensor::contact_at(Eigen::Vector3d(-150.0, 0, 0), Eigen::Vector3d::Zero());
  const Vector6d reading = sensor.read(rest, hard);
  EXPECT_TRUE(sensor.saturated());
  EXPECT_DOUBLE_EQ(reading(0), 145.0);
  EXPECT_EQ(est.update(0.002, reading, exact(rest)), Status::kSaturated);
  EXPECT_TRUE(est.estimate().saturated);
  EXPECT_EQ(est.estimate().human.norm(), 0.0);
  EXPECT_NEAR(est.estimate().contact(0), -145.0, 0.1);
  EXPECT_EQ(est.update(0.004, sensor.read(rest), exact(rest)), Status::kOk);
  EXPECT_FALSE(est.estimate().saturated);
}

TEST(ContactEstimator, TareAtRestMatchesKnownOffset) {
  // The sensor's own tare at a tilted rest, then set_tared_at(): contact ≈ 0 at another pose.
  ContactEstimatorParams p = default_params();
  p.offset_mode = OffsetMode::kFixed;
  ContactEstimator est(p);
  sim::FtSensor sensor = noiseless_sensor();
  trajectory::TrajectoryPoint init;
  init.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
  const Vector6d tare = sensor.read(init);
  est.set_tared_at(init.q_base);
  trajectory::TrajectoryPoint other;
  other.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitY()));
  ASSERT_EQ(est.update(0.0, sensor.read(other) - tare, exact(other)), Status::kOk);
  EXPECT_NEAR(est.estimate().contact.norm(), 0.0, 1e-10);
}

TEST(ContactEstimator, HeavyLoadThresholdCountsTheParameterErrorFromTheOffsetPose) {
  // 25 kg, centre of mass 15 cm out, its model 2 % off; exact motion with σ_a = 0.01 m/s².
  const load::InertialParameters heavy = load::InertialParameters::from_com_inertia(
      25.0, Eigen::Vector3d(0, 0, 0.15), load::InertialParameters::solid_cylinder_inertia(25.0, 0.15, 0.2));
  Vector10d phi_model = heavy.vector();
  for (int j = 0; j < 10; ++j) phi_model(j) *= (j % 2 == 0) ? 1.02 : 0.98;
  ContactEstimatorParams p;
  p.compensation.load = load::InertialParameters::from_vector(phi_model);
  p.sensor_range << 2500, 2500, 2500, 400, 400, 400;
  ContactEstimatorParams paper = p;
  paper.threshold.relative_to_offset = false;
  sim::FtSensorParams sp = sensor_params(load::ReadingConvention::kSensorOnLoad);
  sp.range = p.sensor_range;
  for (const ContactEstimatorParams& params : {p, paper}) {
    ContactEstimator est(params);
    sim::FtSensor sensor(sp, heavy);
    trajectory::TrajectoryPoint x;
    int k = 0;
    for (; k < 400 && est.update(k * 0.002, sensor.read(x), exact(x)) != Status::kInitialized; ++k) {
    }
    const ContactEstimate& e = est.estimate();
    ASSERT_TRUE(e.offset_ready);
    // Rest at the offset's pose: the 2 % of 245 N is part of the offset, and the residual is
    // the sensor's noise; Eq. 31 alone still charges Δm·g = 4.9 N to f_z. (After the filter's
    // memory: until then the threshold holds the larger one from before the offset.)
    for (int j = 0; j < 100; ++j, ++k) est.update(k * 0.002, sensor.read(x), exact(x));
    EXPECT_NEAR((e.threshold - (params.threshold.scale.cwiseProduct(e.uncertainty) + params.threshold.f_min)).norm(),
                0.0, 1e-12);
    const double f_min = params.threshold.f_min(2);
    if (params.threshold.relative_to_offset) {
      EXPECT_LT(e.threshold(2), f_min + 0.6);
      EXPECT_LT(std::abs(e.contact(2)), 0.2);
    } else {
      EXPECT_GT(e.threshold(2), f_min + 0.02 * 25 * 9.81);
    }
    // Tilted by 40°: the contact error is (V(g) − V(g_ref))·ΔΦ and stays inside the threshold.
    x.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()));
    for (int j = 0; j < 200; ++j, ++k) {
      ASSERT_EQ(est.update(k * 0.002, sensor.read(x), exact(x)), Status::kOk);
      ASSERT_TRUE((e.contact.cwiseAbs().array() < e.threshold.array()).all()) << e.contact.transpose();
    }
    EXPECT_GT(e.threshold(1), f_min + 1.0);  // Δm·g·sin 40° ≈ 3.2 N now counts on f_y
  }
  // A tare at a pose is a reference too; a given offset is none.
  ContactEstimatorParams fixed = p;
  fixed.offset_mode = OffsetMode::kFixed;
  ContactEstimator est(fixed);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  trajectory::TrajectoryPoint at_q0;
  at_q0.q_base = q0;
  est.set_tared_at(q0);
  sim::FtSensor sensor(sp, heavy);
  ASSERT_EQ(est.update(0.0, sensor.read(at_q0), exact(at_q0)), Status::kOk);
  const double tared = est.estimate().threshold(2);
  est.set_offset(Vector6d::Zero());
  ASSERT_EQ(est.update(0.002, sensor.read(at_q0), exact(at_q0)), Status::kOk);
  EXPECT_GT(est.estimate().threshold(2), tared + 3.0);
}

TEST(ContactEstimator, ThresholdIsHeldOverTheFiltersMemory) {
  // A burst of large σ for one sample: the held threshold keeps it for the filter's memory (the
  // filtered estimate still holds that sample's error), the paper's returns at once.
  for (bool hold : {true, false}) {
    ContactEstimatorParams p = default_params();
    p.offset_mode = OffsetMode::kFixed;
    p.threshold_hold = hold;
    ContactEstimator est(p);
    const int memory = ContactFilter(p.filter, p.low_pass).memory_samples();
    trajectory::TrajectoryPoint rest;
    sim::FtSensor sensor(sensor_params(load::ReadingConvention::kSensorOnLoad), cylinder());
    int k = 0;
    for (; k < 100; ++k) ASSERT_EQ(est.update(k * 0.002, sensor.read(rest), exact(rest)), Status::kOk);
    const double quiet = est.estimate().threshold(0);
    MotionEstimate burst = exact(rest);
    burst.a_base_sensor_std.setConstant(5.0);
    ASSERT_EQ(est.update(k * 0.002, sensor.read(rest), burst), Status::kOk);
    const double high = est.estimate().threshold(0);
    EXPECT_GT(high, quiet + 5.0);
    int held = 0;
    for (++k; est.estimate().threshold(0) > quiet + 1e-9 && held < 1000; ++k, ++held)
      ASSERT_EQ(est.update(k * 0.002, sensor.read(rest), exact(rest)), Status::kOk);
    EXPECT_EQ(held, hold ? memory : 1) << hold;  // the burst's sample, then memory − 1 more
  }
}

TEST(ContactEstimator, UpdateDoesNotAllocate) {
  ContactEstimator est(default_params());
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  sim::FtSensor sensor(sensor_params(load::ReadingConvention::kSensorOnLoad), cylinder());
  // Precompute the inputs: the simulator may allocate, the estimator must not.
  std::vector<Vector6d> readings;
  std::vector<MotionEstimate> motions;
  for (int k = 0; k < 1500; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k * 0.002);
    readings.push_back(sensor.read(x));
    motions.push_back(exact(x));
  }
  int initialized = 0;
  test::AllocationCounter c;
  for (int k = 0; k < 1500; ++k)
    initialized += est.update(k * 0.002, readings[k], motions[k]) == Status::kInitialized;
  est.reset();
  est.set_offset(Vector6d::Zero());
  EXPECT_EQ(c.count(), 0u);
  EXPECT_EQ(initialized, 1);
}

TEST(ContactEstimator, TareModeTaresAtTheFirstSampleAndKeepsItOverAReset) {
  ContactEstimatorParams p = default_params();
  p.offset_mode = OffsetMode::kTare;
  ContactEstimator est(p);
  sim::FtSensor sensor = noiseless_sensor();
  trajectory::TrajectoryPoint init, other;
  init.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
  other.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitY()));
  const Vector6d tare = sensor.read(init);  // the sensor zeroed itself here
  EXPECT_FALSE(est.estimating_offset());
  ASSERT_EQ(est.update(0.0, sensor.read(init) - tare, exact(init)), Status::kInitialized);
  EXPECT_TRUE(est.estimate().offset_ready);
  EXPECT_NEAR(est.estimate().contact.norm(), 0.0, 1e-12);
  ASSERT_EQ(est.update(0.002, sensor.read(other) - tare, exact(other)), Status::kOk);
  EXPECT_NEAR(est.estimate().contact.norm(), 0.0, 1e-10);
  est.reset();  // the tare belongs to the sensor: kept
  ASSERT_EQ(est.update(0.0, sensor.read(other) - tare, exact(other)), Status::kOk);
  EXPECT_NEAR(est.estimate().contact.norm(), 0.0, 1e-10);
}

TEST(ContactEstimator, RestartedEstimationReplacesADriftedOffsetInEveryMode) {
  for (const OffsetMode mode : {OffsetMode::kEstimate, OffsetMode::kTare, OffsetMode::kFixed}) {
    ContactEstimatorParams p = default_params();
    p.offset_mode = mode;
    ContactEstimator est(p);
    sim::FtSensorParams sp = sensor_params(load::ReadingConvention::kSensorOnLoad);
    sim::FtSensor sensor(sp, cylinder());
    trajectory::TrajectoryPoint rest;
    double t = 0.0;
    for (int k = 0; k < 400; ++k, t += 0.002) est.update(t, sensor.read(rest), exact(rest));
    ASSERT_TRUE(est.estimate().offset_ready);
    const Vector6d before = est.compensation().offset();
    // The offset drifts by 2 N on x.
    sp.offset(0) += 2.0;
    sim::FtSensor drifted(sp, cylinder());
    est.restart_offset_estimation();
    EXPECT_TRUE(est.estimating_offset());
    Status s = Status::kNotReady;
    int samples = 0;
    while (s != Status::kInitialized && samples < 1000) {
      s = est.update(t, drifted.read(rest), exact(rest));
      t += 0.002;
      ++samples;
      if (s != Status::kInitialized) {
        ASSERT_FALSE(est.estimate().offset_ready);
        ASSERT_EQ(est.estimate().human.norm(), 0.0);
        ASSERT_EQ(est.compensation().offset(), before);  // kept until the new one is known
      }
    }
    ASSERT_EQ(s, Status::kInitialized) << static_cast<int>(mode);
    EXPECT_FALSE(est.estimating_offset());
    EXPECT_NEAR(samples * 0.002, p.offset_estimation.duration, 0.005);
    EXPECT_NEAR(est.compensation().offset()(0) - sp.offset(0), 0.0, 0.02) << static_cast<int>(mode);
    EXPECT_NEAR(est.estimate().contact(0), 0.0, 0.2);
  }
}

}  // namespace
}  // namespace loadcomp::contact
