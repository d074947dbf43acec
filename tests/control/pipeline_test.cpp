#include "loadcomp/control/pipeline.hpp"

#include <functional>

#include <gtest/gtest.h>

#include "loadcomp/load/regressor.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::control {
namespace {

constexpr double kDt = 0.002;

load::InertialParameters cylinder() {
  return load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

PipelineParams params() {
  PipelineParams p;
  p.contact.compensation.load = cylinder();
  return p;
}

// A robot standing still at `pose` (sensor = flange), with an offset sensor and a human
// wrench on the load: reading = F_nc − W_env + F_o (sensor-on-load convention).
struct StaticCell {
  Pose pose;
  Vector6d offset = (Vector6d() << 1.5, -0.7, 3.0, 0.02, -0.05, 0.01).finished();
  Vector6d push = Vector6d::Zero();  // W_env in sensor axes
  double t = 0.0;

  estimation::FlangePoseSample pose_sample() const { return {t, pose.p, pose.q}; }
  WrenchSample wrench_sample() const {
    load::SensorMotion rest;
    rest.g_sensor = pose.q.conjugate() * Eigen::Vector3d(0.0, 0.0, -9.81);
    return {t, load::non_contact_wrench(rest, cylinder().vector()) - push + offset};
  }
};

// Steps the pipeline on a static cell for `seconds`; returns the last output.
const PipelineOutput& run(Pipeline& pipeline, StaticCell& cell, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int k = 0; k < steps; ++k) {
    cell.t += kDt;
    const auto pose = cell.pose_sample();
    const auto wrench = cell.wrench_sample();
    pipeline.step(cell.t, &pose, &wrench);
  }
  return pipeline.output();
}

TEST(Pipeline, HoldsExactlyStillWithoutInput) {
  Pipeline pipeline(params());
  StaticCell cell;
  cell.pose.p = Eigen::Vector3d(0.5, 0.1, 0.4);
  cell.pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const auto& first = run(pipeline, cell, kDt);
  ASSERT_TRUE(first.ready);
  const Pose start = first.base_sensor_ref;
  const auto& out = run(pipeline, cell, 20.0);
  EXPECT_EQ(out.faults, kFaultNone);
  EXPECT_FALSE(out.latched);
  EXPECT_TRUE(pipeline.contact_estimator().estimate().offset_ready);
  EXPECT_EQ(out.base_sensor_ref.p, start.p);
  EXPECT_EQ(out.base_sensor_ref.q.coeffs(), start.q.coeffs());
}

TEST(Pipeline, FollowsAPushWithinTheSpeedLimit) {
  Pipeline pipeline(params());
  StaticCell cell;
  run(pipeline, cell, 1.0);  // offset estimation
  const Eigen::Vector3d p0 = pipeline.output().base_sensor_ref.p;
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 2.0);
  const auto& ref = pipeline.admittance().reference();
  EXPECT_GT(pipeline.output().base_sensor_ref.p.x() - p0.x(), 0.2);
  EXPECT_LE(ref.twist.head<3>().norm(), 0.25 + 1e-12);
  EXPECT_NEAR(pipeline.output().base_sensor_ref.p.y(), p0.y(), 1e-9);
}

// Pushes, injects a fault for 0.5 s, and checks the stop, the latch and the resume. The fault
// must be flagged from the step `grace` on.
void check_fault(const std::function<void(Pipeline&, StaticCell&)>& faulty_step,
                 std::uint32_t expected, int grace = 0) {
  Pipeline pipeline(params());
  StaticCell cell;
  run(pipeline, cell, 1.0);
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
  ASSERT_GT(pipeline.admittance().reference().twist.norm(), 0.2);
  const double a_max = params().admittance.max_linear_acceleration;
  double v_prev = pipeline.admittance().reference().twist.head<3>().norm();
  for (int k = 0; k < 250 + grace; ++k) {
    cell.t += kDt;
    faulty_step(pipeline, cell);
    if (k < grace) {
      ASSERT_EQ(pipeline.output().faults, kFaultNone) << k;
      v_prev = pipeline.admittance().reference().twist.head<3>().norm();
      continue;
    }
    ASSERT_NE(pipeline.output().faults & expected, 0u) << k;
    ASSERT_TRUE(pipeline.output().latched);
    const double v = pipeline.admittance().reference().twist.head<3>().norm();
    ASSERT_LE(v_prev - v, a_max * kDt + 1e-12) << k;  // decelerates within the limit
    ASSERT_LE(v, v_prev + 1e-15) << k;
    v_prev = v;
  }
  EXPECT_EQ(v_prev, 0.0);  // 0.25 m/s at 1 m/s² stops in 0.25 s
  // The fault clears while the human still pushes: no motion.
  run(pipeline, cell, 0.5);
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_EQ(pipeline.admittance().reference().twist.norm(), 0.0);
  // The push ends; once the filtered input is back inside the dead-zone, motion may resume.
  cell.push.setZero();
  run(pipeline, cell, 1.0);
  EXPECT_FALSE(pipeline.output().latched);
  cell.push << 0, 12.0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
  EXPECT_GT(pipeline.admittance().reference().twist.y(), 0.1);
}

TEST(Pipeline, MissingPoseStopsSmoothly) {
  check_fault([](Pipeline& p, StaticCell& c) {
    const auto w = c.wrench_sample();
    p.step(c.t, nullptr, &w);
  }, kFaultPoseMissing);
}

TEST(Pipeline, StalePoseStopsSmoothly) {
  // The robot keeps reporting its first sample of the fault: stale once older than
  // max_input_age.
  double frozen = -1.0;
  const int grace = static_cast<int>(std::floor(params().max_input_age / kDt + 1e-9)) + 1;
  check_fault([&](Pipeline& p, StaticCell& c) {
    if (frozen < 0.0) frozen = c.t;
    const estimation::FlangePoseSample pose{frozen, c.pose.p, c.pose.q};
    const auto w = c.wrench_sample();
    p.step(c.t, &pose, &w);
  }, kFaultPoseStale, grace);
}

TEST(Pipeline, InvalidReadingStopsSmoothly) {
  check_fault([](Pipeline& p, StaticCell& c) {
    const auto pose = c.pose_sample();
    auto w = c.wrench_sample();
    w.reading_sensor(2) = std::numeric_limits<double>::quiet_NaN();
    p.step(c.t, &pose, &w);
  }, kFaultWrenchInvalid);
}

TEST(Pipeline, SaturatedSensorStopsSmoothly) {
  check_fault([](Pipeline& p, StaticCell& c) {
    const auto pose = c.pose_sample();
    auto w = c.wrench_sample();
    w.reading_sensor(0) = 200.0;  // beyond the ±145 N range
    p.step(c.t, &pose, &w);
  }, kFaultSaturated);
}

TEST(Pipeline, MissingReadingStopsSmoothly) {
  check_fault([](Pipeline& p, StaticCell& c) {
    const auto pose = c.pose_sample();
    p.step(c.t, &pose, nullptr);
  }, kFaultWrenchMissing);
}

TEST(Pipeline, TimeThatDoesNotAdvanceIsAFault) {
  Pipeline pipeline(params());
  StaticCell cell;
  run(pipeline, cell, 1.0);
  const auto pose = cell.pose_sample();
  const auto w = cell.wrench_sample();
  EXPECT_EQ(pipeline.step(cell.t, &pose, &w).faults, kFaultTime);
  EXPECT_TRUE(pipeline.output().latched);
}

TEST(Pipeline, FlangeReferenceUndoesTheSensorTransform) {
  PipelineParams p = params();
  p.differentiator.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.01, 0.05);
  p.differentiator.flange_to_sensor.q =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Pipeline pipeline(p);
  StaticCell cell;
  cell.pose.p = Eigen::Vector3d(0.4, 0.0, 0.3);
  run(pipeline, cell, 0.1);
  const PipelineOutput& out = pipeline.output();
  // The flange reference is the flange pose that was measured.
  EXPECT_LT((out.base_flange_ref.p - cell.pose.p).norm(), 1e-9);
  EXPECT_LT(out.base_flange_ref.q.angularDistance(cell.pose.q), 1e-9);
  const Pose& fs = p.differentiator.flange_to_sensor;
  EXPECT_LT((out.base_sensor_ref.p - (cell.pose.p + cell.pose.q * fs.p)).norm(), 1e-9);
}

TEST(Pipeline, StepNeitherAllocatesNorThrows) {
  static_assert(noexcept(std::declval<Pipeline&>().step(0.0, nullptr, nullptr)));
  Pipeline pipeline(params());
  StaticCell cell;
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<WrenchSample> wrenches;
  for (int k = 1; k <= 3000; ++k) {
    cell.t = k * kDt;
    cell.push.setZero();
    if (k > 1000) cell.push(0) = 10.0 * std::sin(0.003 * k);
    poses.push_back(cell.pose_sample());
    wrenches.push_back(cell.wrench_sample());
  }
  wrenches[2000].reading_sensor(1) = 1e3;  // a saturation on the way
  test::AllocationCounter allocations;
  for (std::size_t k = 0; k < poses.size(); ++k)
    pipeline.step(poses[k].t, k % 500 == 7 ? nullptr : &poses[k], &wrenches[k]);
  pipeline.reset();
  pipeline.step(10.0, &poses[0], &wrenches[0]);
  EXPECT_EQ(allocations.count(), 0u);
}

TEST(PipelineParams, RejectsAMismatchedLowPassRate) {
  PipelineParams p = params();
  p.contact.low_pass.sample_rate = 1000.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params();
  p.max_input_age = 0.0;
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::control
