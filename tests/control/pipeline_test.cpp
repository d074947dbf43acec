#include "loadcomp/control/pipeline.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/load/regressor.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::control {
namespace {

constexpr double kDt = 0.002;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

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

// The wrench the sensor applies to the load (Eq. 28) for this motion of the sensor frame.
Vector6d non_contact(const load::InertialParameters& load, const Eigen::Quaterniond& q_base_sensor,
                     const Eigen::Vector3d& a_base, const Eigen::Vector3d& omega_sensor,
                     const Eigen::Vector3d& domega_sensor) {
  const load::SensorMotion m = load::to_sensor_motion(
      q_base_sensor.toRotationMatrix(), a_base, omega_sensor, domega_sensor, kGravity);
  return load::non_contact_wrench(m, load.vector());
}

// A stiff robot (sensor = flange) that is at each reference one step after it was sent and
// moves only when the pipeline moves it, unless `held` (then it stays where it is); it carries
// the cylinder on a sensor with an offset; a human wrench on the load, and holds the enabling
// input. The reading is F_nc − W_env + F_o (sensor-on-load convention), F_nc with the
// reference's acceleration.
struct Cell {
  Pose pose;
  Vector6d offset = (Vector6d() << 1.5, -0.7, 3.0, 0.02, -0.05, 0.01).finished();
  Vector6d push = Vector6d::Zero();  // W_env in sensor axes
  Eigen::Vector3d a_base = Eigen::Vector3d::Zero();
  double t = 0.0;
  bool held = false;
  bool enabled = true;

  estimation::FlangePoseSample pose_sample() const { return {t, pose.p, pose.q}; }
  WrenchSample wrench_sample() const {
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    return {t, non_contact(cylinder(), pose.q, held ? zero : a_base, zero, zero) - push + offset};
  }
  void follow(const Pipeline& pipeline) {
    const PipelineOutput& out = pipeline.output();
    if (!out.ready || held) return;
    pose = out.base_flange_ref;
    a_base = pipeline.admittance().reference().acceleration.head<3>();
  }
};

// One step of the cell: time, measurements, the pipeline, the robot.
const PipelineOutput& tick(Pipeline& pipeline, Cell& cell) {
  cell.t += kDt;
  const auto pose = cell.pose_sample();
  const auto wrench = cell.wrench_sample();
  pipeline.step(cell.t, &pose, &wrench, cell.enabled);
  cell.follow(pipeline);
  return pipeline.output();
}

// Steps the pipeline on the cell for `seconds`; returns the last output.
const PipelineOutput& run(Pipeline& pipeline, Cell& cell, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int k = 0; k < steps; ++k) tick(pipeline, cell);
  return pipeline.output();
}

double speed(const Pipeline& pipeline) {
  return pipeline.admittance().reference().twist.head<3>().norm();
}

// The offset estimated at rest (1 s), then a 12 N push along x for 1 s: 0.25 m/s.
void push_to_full_speed(Pipeline& pipeline, Cell& cell) {
  run(pipeline, cell, 1.0);
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
}

TEST(Pipeline, HoldsExactlyStillWithoutInput) {
  Pipeline pipeline(params());
  Cell cell;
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
  EXPECT_EQ(out.fault_log.latches, 0u);
}

TEST(Pipeline, FollowsAPushWithinTheSpeedLimit) {
  Pipeline pipeline(params());
  Cell cell;
  run(pipeline, cell, 1.0);  // offset estimation
  const Eigen::Vector3d p0 = pipeline.output().base_sensor_ref.p;
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 2.0);
  EXPECT_EQ(pipeline.output().faults, kFaultNone);
  EXPECT_GT(pipeline.output().base_sensor_ref.p.x() - p0.x(), 0.2);
  EXPECT_LE(speed(pipeline), 0.25 + 1e-12);
  EXPECT_NEAR(pipeline.output().base_sensor_ref.p.y(), p0.y(), 1e-9);
}

// Pushes to full speed, injects a fault for 0.5 s, and checks the stop, the latch and the
// resume: from rest, at the measured pose. The fault must be flagged from the step `grace` on.
void check_fault(const std::function<void(Pipeline&, Cell&)>& faulty_step, std::uint32_t expected,
                 int grace = 0, PipelineParams p = params()) {
  Pipeline pipeline(p);
  Cell cell;
  push_to_full_speed(pipeline, cell);
  ASSERT_GT(speed(pipeline), 0.2);
  const double a_max = p.admittance.max_linear_acceleration;
  double v_prev = speed(pipeline);
  for (int k = 0; k < 250 + grace; ++k) {
    cell.t += kDt;
    faulty_step(pipeline, cell);
    cell.follow(pipeline);
    if (k < grace) {
      ASSERT_EQ(pipeline.output().faults, kFaultNone) << k;
      v_prev = speed(pipeline);
      continue;
    }
    ASSERT_NE(pipeline.output().faults & expected, 0u) << k;
    ASSERT_TRUE(pipeline.output().latched);
    const double v = speed(pipeline);
    ASSERT_LE(v_prev - v, a_max * kDt + 1e-12) << k;  // decelerates within the limit
    ASSERT_LE(v, v_prev + 1e-15) << k;
    v_prev = v;
  }
  EXPECT_EQ(v_prev, 0.0);  // 0.25 m/s at 1 m/s² stops in 0.25 s
  EXPECT_NE(pipeline.output().fault_log.first & expected, 0u);
  // The fault clears while the human still pushes: no motion.
  run(pipeline, cell, 0.5);
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_EQ(pipeline.admittance().reference().twist.norm(), 0.0);
  // The push ends; once the filtered input is back inside the dead-zone, motion may resume,
  // from rest at the measured pose.
  cell.push.setZero();
  Eigen::Vector3d robot = cell.pose.p;
  for (int k = 0; pipeline.output().held && k < 1000; ++k) {
    robot = cell.pose.p;
    tick(pipeline, cell);
  }
  ASSERT_FALSE(pipeline.output().held);
  EXPECT_FALSE(pipeline.output().latched);
  EXPECT_EQ(pipeline.admittance().reference().twist.norm(), 0.0);
  EXPECT_LT((pipeline.output().base_flange_ref.p - robot).norm(), 1e-9);
  cell.push << 0, 12.0, 0, 0, 0, 0;
  double v = 0.0;
  for (int j = 0; j < 500; ++j) {
    tick(pipeline, cell);
    ASSERT_LE(speed(pipeline) - v, a_max * kDt + 1e-12) << j;  // accelerates within the limit
    v = speed(pipeline);
  }
  EXPECT_GT(pipeline.admittance().reference().twist.y(), 0.1);
}

TEST(Pipeline, MissingPoseStopsSmoothly) {
  check_fault([](Pipeline& p, Cell& c) {
    const auto w = c.wrench_sample();
    p.step(c.t, nullptr, &w);
  }, kFaultPoseMissing);
}

TEST(Pipeline, StalePoseStopsSmoothly) {
  // The robot keeps reporting its first sample of the fault: stale once older than
  // max_input_age.
  double frozen = -1.0;
  const int grace = static_cast<int>(std::floor(params().max_input_age / kDt + 1e-9)) + 1;
  check_fault([&](Pipeline& p, Cell& c) {
    if (frozen < 0.0) frozen = c.t;
    const estimation::FlangePoseSample pose{frozen, c.pose.p, c.pose.q};
    const auto w = c.wrench_sample();
    p.step(c.t, &pose, &w);
  }, kFaultPoseStale, grace);
}

TEST(Pipeline, InvalidReadingStopsSmoothly) {
  check_fault([](Pipeline& p, Cell& c) {
    const auto pose = c.pose_sample();
    auto w = c.wrench_sample();
    w.reading_sensor(2) = std::numeric_limits<double>::quiet_NaN();
    p.step(c.t, &pose, &w);
  }, kFaultWrenchInvalid);
}

TEST(Pipeline, SaturatedSensorStopsSmoothly) {
  check_fault([](Pipeline& p, Cell& c) {
    const auto pose = c.pose_sample();
    auto w = c.wrench_sample();
    w.reading_sensor(0) = 200.0;  // beyond the ±145 N range
    p.step(c.t, &pose, &w);
  }, kFaultSaturated);
}

TEST(Pipeline, MissingReadingStopsSmoothly) {
  check_fault([](Pipeline& p, Cell& c) {
    const auto pose = c.pose_sample();
    p.step(c.t, &pose, nullptr);
  }, kFaultWrenchMissing);
}

TEST(Pipeline, StuckClockDeceleratesAndResumesFromRest) {
  // The clock stops: every step carries the same time (the inputs are stamped after it).
  double frozen = -1.0;
  check_fault([&](Pipeline& p, Cell& c) {
    if (frozen < 0.0) frozen = c.t - kDt;
    const auto pose = c.pose_sample();
    const auto w = c.wrench_sample();
    p.step(frozen, &pose, &w);
  }, kFaultTime);
}

TEST(Pipeline, NonFiniteTimeDeceleratesAndResumesFromRest) {
  check_fault([](Pipeline& p, Cell& c) {
    const auto pose = c.pose_sample();
    const auto w = c.wrench_sample();
    p.step(std::numeric_limits<double>::quiet_NaN(), &pose, &w);
  }, kFaultTime);
}

TEST(Pipeline, TimeThatDoesNotAdvanceIsAFault) {
  Pipeline pipeline(params());
  Cell cell;
  run(pipeline, cell, 1.0);
  const auto pose = cell.pose_sample();
  const auto w = cell.wrench_sample();
  EXPECT_EQ(pipeline.step(cell.t, &pose, &w).faults, kFaultTime);
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_EQ(pipeline.output().t, cell.t);
}

TEST(Pipeline, StalledLoopMovesTheReferenceByOnePeriodOnly) {
  Pipeline pipeline(params());
  Cell cell;
  push_to_full_speed(pipeline, cell);
  const Eigen::Vector3d before = pipeline.output().base_sensor_ref.p;
  const double v = speed(pipeline);
  cell.t += 0.5;  // the loop did not run for half a second
  const PipelineOutput& out = tick(pipeline, cell);
  EXPECT_NE(out.faults & kFaultTime, 0u);
  EXPECT_TRUE(out.latched);
  // Integrated over the nominal period with the stop in force, not over 0.5 s.
  EXPECT_LE((out.base_sensor_ref.p - before).norm(), v * kDt + 1e-12);
  EXPECT_NEAR(speed(pipeline), v - kDt * 1.0, 1e-12);
}

TEST(Pipeline, InputStampedAfterTheStepIsAFault) {
  Pipeline pipeline(params());
  Cell cell;
  run(pipeline, cell, 1.0);
  cell.t += kDt;
  const estimation::FlangePoseSample future{cell.t + 0.01, cell.pose.p, cell.pose.q};
  const auto w = cell.wrench_sample();
  const PipelineOutput& out = pipeline.step(cell.t, &future, &w);
  EXPECT_NE(out.faults & kFaultTime, 0u);
  EXPECT_LT(pipeline.differentiator().estimate().t, cell.t);  // not fed
}

TEST(Pipeline, FlangeReferenceUndoesTheSensorTransform) {
  PipelineParams p = params();
  p.differentiator.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.01, 0.05);
  p.differentiator.flange_to_sensor.q =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Pipeline pipeline(p);
  Cell cell;
  cell.pose.p = Eigen::Vector3d(0.4, 0.0, 0.3);
  run(pipeline, cell, 0.1);
  const PipelineOutput& out = pipeline.output();
  // The flange reference is the flange pose that was measured.
  EXPECT_LT((out.base_flange_ref.p - cell.pose.p).norm(), 1e-9);
  EXPECT_LT(out.base_flange_ref.q.angularDistance(cell.pose.q), 1e-9);
  const Pose& fs = p.differentiator.flange_to_sensor;
  EXPECT_LT((out.base_sensor_ref.p - (cell.pose.p + cell.pose.q * fs.p)).norm(), 1e-9);
}

// The sensor was zeroed at rest with the load on it: it reads 0 there. Before the offset mode
// reached the pipeline, it took F_o = 0 and the load's weight for a push: the reference ran
// away at 0.23 m/s with nobody touching.
TEST(Pipeline, TaredSensorHoldsStillWithNobodyTouching) {
  for (const double tilt : {0.0, 0.4}) {
    Cell cell;
    cell.pose.p = Eigen::Vector3d(0.5, 0.1, 0.4);
    cell.pose.q =
        Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d(1, 1, 0).normalized()));
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    cell.offset = -non_contact(cylinder(), cell.pose.q, zero, zero, zero);  // the sensor's tare

    PipelineParams p = params();
    p.contact.offset_mode = contact::OffsetMode::kTare;
    Pipeline tared(p);
    Cell a = cell;
    const Pose start = run(tared, a, kDt).base_sensor_ref;
    run(tared, a, 20.0);
    EXPECT_EQ(tared.output().faults, kFaultNone);
    EXPECT_TRUE(tared.contact_estimator().estimate().offset_ready);
    EXPECT_EQ(tared.output().base_sensor_ref.p, start.p);
    EXPECT_EQ(tared.output().base_sensor_ref.q.coeffs(), start.q.coeffs());
    EXPECT_EQ(tared.contact_estimator().estimate().human.norm(), 0.0);

    // The same tared sensor taken for an untared one with a zero offset (mode fixed, value 0).
    p.contact.offset_mode = contact::OffsetMode::kFixed;
    Pipeline fixed(p);
    Cell b = cell;
    run(fixed, b, 2.0);
    std::printf("tared sensor, tilted %.1f rad: reference speed %.4f m/s (tare) vs %.4f m/s "
                "(offset 0); moved %.3g m vs %.3f m in 2 s\n",
                tilt, speed(tared), speed(fixed), (a.pose.p - cell.pose.p).norm(),
                (b.pose.p - cell.pose.p).norm());
    EXPECT_GT(speed(fixed), 0.2);  // the runaway the mode prevents
  }
}

TEST(Pipeline, TrackingErrorFaultsAndTheHeldReferenceMovesToTheRobot) {
  Pipeline pipeline(params());
  Cell cell;
  push_to_full_speed(pipeline, cell);
  ASSERT_EQ(pipeline.output().faults, kFaultNone);
  // The robot stops following (blocked), the reference runs on: a fault once 25 mm ahead.
  cell.held = true;
  const Eigen::Vector3d blocked = cell.pose.p;
  int k = 0;
  while ((pipeline.output().faults & kFaultTrackingPosition) == 0 && k++ < 1000)
    tick(pipeline, cell);
  const double error = pipeline.output().tracking_error_position;
  EXPECT_GT(error, 0.025);
  EXPECT_LT(error, 0.025 + 0.25 * kDt + 1e-9);
  EXPECT_EQ(pipeline.output().fault_log.first, kFaultTrackingPosition);
  // It decelerates at the limit, ahead of the robot, and stops: the lead grows by v²/2a. (The
  // default differentiator's error σ raises the threshold at the blocked robot's stop, which is
  // a deceleration the filters see; the push's output fades and the speed at the fault is lower
  // than the limit.)
  const double v_fault = speed(pipeline);
  const double lead_fault = (pipeline.output().base_flange_ref.p - blocked).norm();
  double v_prev = v_fault, lead = 0.0;
  for (int j = 0; j < 300; ++j) {  // the stop (0.25 s), then resume_delay at rest
    tick(pipeline, cell);
    ASSERT_LE(v_prev - speed(pipeline), 1.0 * kDt + 1e-12);
    v_prev = speed(pipeline);
    lead = std::max(lead, (pipeline.output().base_flange_ref.p - blocked).norm());
  }
  EXPECT_EQ(v_prev, 0.0);
  EXPECT_NEAR(lead, lead_fault + v_fault * v_fault / (2.0 * 1.0), v_fault * kDt);
  // Both at rest for resume_delay, the held reference has moved to the robot as estimated (the
  // filtered pose, which converges on the blocked robot's: 2.1e-9 m measured): it does not
  // press on, and its tracking fault has cleared; the push keeps the latch.
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_EQ(pipeline.output().faults, kFaultNone);
  EXPECT_LT((pipeline.output().base_flange_ref.p - blocked).norm(), 1e-7);
  // The robot can move again: it stays where it is; the human lets go; motion resumes there.
  cell.held = false;
  run(pipeline, cell, 0.5);
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_LT((cell.pose.p - blocked).norm(), 1e-7);
  cell.push.setZero();
  k = 0;
  while (pipeline.output().latched && k++ < 2000) tick(pipeline, cell);
  ASSERT_FALSE(pipeline.output().latched);
  EXPECT_LT((cell.pose.p - blocked).norm(), 1e-7);
  std::printf("tracking fault at %.4f m at %.4f m/s; the reference led the blocked robot by up to %.4f m, "
              "then moved to it: %.3g m\n",
              error, v_fault, lead, (pipeline.output().base_flange_ref.p - blocked).norm());
  run(pipeline, cell, 1.0);
  EXPECT_EQ(pipeline.output().faults, kFaultNone);
  EXPECT_FALSE(pipeline.output().latched);
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
  EXPECT_GT(speed(pipeline), 0.2);
}

// A robot whose own program moves it 0.3 m along y (minimum jerk, 1 s) under the pipeline's
// reference, as RSI superposes corrections on a KRL motion: p = p_ref + Δp_program.
TEST(Pipeline, TheRobotsOwnProgramIsNeitherATrackingErrorNorWhereAHeldReferenceGoes) {
  Pipeline pipeline(params());
  Cell cell;
  cell.pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  ProgramMotion program{cell.pose, cell.pose};
  const Eigen::Vector3d travel(0.0, 0.3, 0.0);
  const double t_move = 1.0, t_end = 2.0;
  Pose reference;
  const auto step = [&](double dt) {
    cell.t += dt;
    const double tau = std::clamp(cell.t - t_move, 0.0, t_end - t_move);
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const double s_dd = 60.0 * tau - 180.0 * tau * tau + 120.0 * tau * tau * tau;
    program.base_flange_now.p = program.base_flange_start.p + s * travel;
    const Pose& ref = pipeline.output().ready ? pipeline.output().base_flange_ref : cell.pose;
    const Pose robot{ref.p + s * travel, ref.q};
    const estimation::FlangePoseSample pose{cell.t, robot.p, robot.q};
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    const WrenchSample wrench{cell.t, non_contact(cylinder(), robot.q, s_dd * travel, zero, zero) + cell.offset};
    return pipeline.step(cell.t, &pose, &wrench, true, &program);
  };
  while (cell.t < t_move - 1e-9) step(kDt);
  ASSERT_TRUE(pipeline.contact_estimator().estimate().offset_ready);
  reference = pipeline.output().base_flange_ref;
  double error = 0.0;
  while (cell.t < t_move + 0.5) error = std::max(error, step(kDt).tracking_error_position);
  EXPECT_FALSE(pipeline.output().latched);
  EXPECT_LT(error, 1e-3);  // the estimate's lag at 0.56 m/s, not the 0.15 m travelled
  // A stalled loop mid-move latches; the program moves on while the reference is held.
  EXPECT_NE(step(0.04).faults & kFaultTime, 0u);
  double t_released = -1.0;
  while (cell.t < t_end + 0.6) {
    step(kDt);
    if (t_released < 0.0 && !pipeline.output().latched) t_released = cell.t;
  }
  // Released once the robot stood still for resume_delay (below the rest speed of 0.01 m/s
  // from t ≈ 1.966 s on); the held reference stayed where loadcomp had left it, the robot where
  // its program took it.
  EXPECT_GT(t_released, 1.96 + 0.2);
  EXPECT_LT((pipeline.output().base_flange_ref.p - reference.p).norm(), 1e-4);
  EXPECT_LT(pipeline.output().base_flange_ref.q.angularDistance(reference.q), 1e-4);
  EXPECT_EQ(pipeline.output().faults, kFaultNone);
  // Without the program the same robot is 0.3 m off its reference.
  cell.t += kDt;
  const Pose robot{reference.p + travel, reference.q};
  const estimation::FlangePoseSample pose{cell.t, robot.p, robot.q};
  const WrenchSample wrench{cell.t, non_contact(cylinder(), robot.q, Eigen::Vector3d::Zero(),
                                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()) +
                                        cell.offset};
  EXPECT_NE(pipeline.step(cell.t, &pose, &wrench, true).faults & kFaultTrackingPosition, 0u);
}

// A robot that stands 0.1 m along y from its reference, where its own program took it.
TEST(Pipeline, AnInvalidProgramIsAFaultAndTheProgramInForceStays) {
  Pipeline pipeline(params());
  Cell cell;
  cell.pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  ProgramMotion program{cell.pose, cell.pose};
  program.base_flange_now.p.y() += 0.1;
  const auto step = [&cell](Pipeline& p, const ProgramMotion* given) -> const PipelineOutput& {
    const auto pose = cell.pose_sample();
    const auto wrench = cell.wrench_sample();
    return p.step(cell.t, &pose, &wrench, true, given);
  };
  while (cell.t < 1.0) {
    cell.t += kDt;
    step(pipeline, &program);
  }
  ASSERT_TRUE(pipeline.contact_estimator().estimate().offset_ready);  // running: faults latch
  ASSERT_EQ(pipeline.output().faults, kFaultNone);
  ASSERT_LT(pipeline.output().tracking_error_position, 1e-6);
  cell.t += kDt;
  const double t = cell.t;
  Pipeline valid = pipeline;
  const PipelineOutput& expected = step(valid, &program);
  EXPECT_EQ(expected.program_status, Status::kOk);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<ProgramMotion, Status>> rejected(4, {program, Status::kNonFinite});
  rejected[0].first.base_flange_now.p.x() = nan;
  rejected[1].first.base_flange_start.q.w() = nan;
  rejected[2].first.base_flange_start.q.coeffs() *= 1.002;  // 2e-3 off unit
  rejected[2].second = Status::kBadQuaternion;
  rejected[3].first.base_flange_now.q.coeffs() *= 0.998;
  rejected[3].second = Status::kBadQuaternion;
  for (const auto& [bad, status] : rejected) {
    Pipeline given = pipeline;
    const PipelineOutput& out = step(given, &bad);
    EXPECT_EQ(out.program_status, status);
    EXPECT_EQ(out.faults, expected.faults | kFaultProgramInvalid);
    EXPECT_TRUE(out.latched);
    EXPECT_STREQ(fault_name(kFaultProgramInvalid), "program_invalid");
    // The program in force is the one accepted before, not none (0.1 m off) nor the bad one.
    EXPECT_EQ(out.tracking_error_position, expected.tracking_error_position);
    EXPECT_EQ(out.tracking_error_orientation, expected.tracking_error_orientation);
    cell.t = t + kDt;
    EXPECT_EQ(step(given, &program).faults, kFaultNone);
    EXPECT_EQ(given.output().program_status, Status::kOk);
    cell.t = t;
  }

  // Within kQuaternionNormTolerance a quaternion is accepted and normalised.
  ProgramMotion off = program;
  off.base_flange_start.q.coeffs() *= 1.0005;
  off.base_flange_now.q.coeffs() *= 0.9995;
  Pipeline given = pipeline;
  const PipelineOutput& out = step(given, &off);
  EXPECT_EQ(out.program_status, Status::kOk);
  EXPECT_EQ(out.faults, expected.faults);
  EXPECT_NEAR(out.tracking_error_position, expected.tracking_error_position, 1e-12);
  EXPECT_NEAR(out.tracking_error_orientation, expected.tracking_error_orientation, 1e-12);
}

TEST(Pipeline, TrackingOrientationFault) {
  PipelineParams p = params();
  p.max_tracking_error_orientation = 0.01;
  Pipeline pipeline(p);
  Cell cell;
  run(pipeline, cell, 1.0);
  cell.push << 0, 0, 0, 0, 0, 0.8;  // a twist about z
  run(pipeline, cell, 1.0);
  ASSERT_EQ(pipeline.output().faults, kFaultNone);
  cell.held = true;
  run(pipeline, cell, 0.2);
  EXPECT_EQ(pipeline.output().fault_log.first, kFaultTrackingOrientation);
}

TEST(Pipeline, EnablingInputMustBeHeld) {
  PipelineParams p = params();
  p.enabling_input = true;
  {  // Configured but never given: nothing moves.
    Pipeline pipeline(p);
    Cell cell;
    for (int k = 0; k < 1000; ++k) {
      cell.t += kDt;
      if (k == 500) cell.push << 12.0, 0, 0, 0, 0, 0;
      const auto pose = cell.pose_sample();
      const auto w = cell.wrench_sample();
      pipeline.step(cell.t, &pose, &w);
    }
    EXPECT_NE(pipeline.output().faults & kFaultNotEnabled, 0u);
    EXPECT_EQ(speed(pipeline), 0.0);
  }
  // Held, released while moving (0.5 s), pressed again while still pushing, then the push
  // ends: the rules of a fault.
  check_fault([](Pipeline& pl, Cell& c) {
    const auto pose = c.pose_sample();
    const auto w = c.wrench_sample();
    pl.step(c.t, &pose, &w, false);
  }, kFaultNotEnabled, 0, p);
}

TEST(Pipeline, AcknowledgeModeWaitsForTheAcknowledgement) {
  PipelineParams p = params();
  p.resume = ResumeMode::kAcknowledge;
  Pipeline pipeline(p);
  Cell cell;
  run(pipeline, cell, 1.0);
  EXPECT_FALSE(pipeline.acknowledge());  // nothing latched
  for (int k = 0; k < 20; ++k) {  // the robot's pose is lost for 40 ms
    cell.t += kDt;
    const auto w = cell.wrench_sample();
    pipeline.step(cell.t, nullptr, &w);
  }
  ASSERT_TRUE(pipeline.output().latched);
  EXPECT_TRUE(pipeline.output().awaiting_acknowledge);
  EXPECT_FALSE(pipeline.acknowledge());  // the fault is still there
  run(pipeline, cell, 2.0);  // clear and quiet for ten times resume_delay: still latched
  EXPECT_TRUE(pipeline.output().latched);
  EXPECT_TRUE(pipeline.output().awaiting_acknowledge);
  ASSERT_TRUE(pipeline.acknowledge());
  EXPECT_FALSE(pipeline.output().awaiting_acknowledge);
  // A new fault voids the acknowledgement.
  cell.t += kDt;
  const auto w = cell.wrench_sample();
  pipeline.step(cell.t, nullptr, &w);
  run(pipeline, cell, 1.0);
  EXPECT_TRUE(pipeline.output().awaiting_acknowledge);
  ASSERT_TRUE(pipeline.acknowledge());
  // The release still waits resume_delay, counted from the acknowledgement.
  const double t_ack = cell.t;
  while (pipeline.output().latched && cell.t < t_ack + 1.0) tick(pipeline, cell);
  EXPECT_FALSE(pipeline.output().latched);
  EXPECT_GE(cell.t - t_ack, p.resume_delay - 1e-9);
  EXPECT_LE(cell.t - t_ack, p.resume_delay + kDt + 1e-9);
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
  EXPECT_GT(speed(pipeline), 0.2);
}

TEST(Pipeline, FaultLogSaysWhatLatchedFirstSinceWhenAndHowOften) {
  Pipeline pipeline(params());
  Cell cell;
  run(pipeline, cell, 1.0);
  const double t_first = cell.t + kDt;
  for (int k = 0; k < 25; ++k) {  // 25 steps without a reading (missing, so not also stale)
    cell.t += kDt;
    const auto pose = cell.pose_sample();
    pipeline.step(cell.t, &pose, nullptr);
  }
  run(pipeline, cell, 0.1);
  cell.t += kDt;
  const auto pose = cell.pose_sample();
  pipeline.step(cell.t, &pose, nullptr);  // a second event, inside the same latch
  const FaultLog& log = pipeline.output().fault_log;
  EXPECT_EQ(log.first, kFaultWrenchMissing);
  EXPECT_EQ(log.t_latched, t_first);
  EXPECT_EQ(log.since_latch, kFaultWrenchMissing);
  EXPECT_EQ(log.latches, 1u);
  EXPECT_EQ(log.events[3], 2u);  // kFaultWrenchMissing = 1 << 3
  EXPECT_EQ(log.steps[3], 26u);
  EXPECT_EQ(log.events[4], 0u);
  EXPECT_STREQ(fault_name(kFaultWrenchStale), "wrench_stale");
  run(pipeline, cell, 1.0);
  ASSERT_FALSE(pipeline.output().latched);
  EXPECT_EQ(pipeline.output().fault_log.first, kFaultWrenchMissing);  // kept after the release
  cell.t += kDt;
  auto w = cell.wrench_sample();
  w.reading_sensor(2) = 500.0;
  const auto pose2 = cell.pose_sample();
  pipeline.step(cell.t, &pose2, &w);
  EXPECT_EQ(pipeline.output().fault_log.first, kFaultSaturated);
  EXPECT_EQ(pipeline.output().fault_log.t_latched, cell.t);
  EXPECT_EQ(pipeline.output().fault_log.latches, 2u);
  pipeline.reset();
  EXPECT_EQ(pipeline.output().fault_log.latches, 0u);
}

// The offset drifts by 2 N after the start (temperature): the pipeline takes it for a push and
// moves. A re-estimation during a pause stops that.
TEST(Pipeline, ReestimatesADriftedOffsetDuringAPause) {
  Pipeline pipeline(params());
  Cell cell;
  EXPECT_FALSE(pipeline.request_offset_estimation());  // not running yet
  run(pipeline, cell, 1.0);
  const Vector6d first = pipeline.contact_estimator().compensation().offset();
  EXPECT_LT((first - cell.offset).norm(), 0.05);
  const Vector6d drift = (Vector6d() << 2.0, -1.5, 0.0, 0.0, 0.08, 0.0).finished();
  cell.offset += drift;
  run(pipeline, cell, 2.0);
  const double drifting = speed(pipeline);
  EXPECT_GT(drifting, 0.02);  // nobody touches it, yet it moves

  ASSERT_TRUE(pipeline.request_offset_estimation());
  EXPECT_TRUE(pipeline.output().estimating_offset);
  double v_prev = speed(pipeline);
  int held_steps = 0;
  while (pipeline.output().estimating_offset && held_steps < 5000) {
    tick(pipeline, cell);
    ++held_steps;
    ASSERT_LE(v_prev - speed(pipeline), 1.0 * kDt + 1e-12);
    ASSERT_LE(speed(pipeline), v_prev + 1e-15);  // held: never speeds up
    v_prev = speed(pipeline);
  }
  ASSERT_FALSE(pipeline.output().estimating_offset);
  EXPECT_FALSE(pipeline.output().latched);  // not a fault
  // At least the deceleration and one rest window.
  EXPECT_GE(held_steps * kDt, params().contact.offset_estimation.duration);
  const Vector6d second = pipeline.contact_estimator().compensation().offset();
  EXPECT_LT((second - cell.offset).norm(), 0.05);
  run(pipeline, cell, 0.5);  // resume_delay, then the reference restarts at the robot
  const Pose still = pipeline.output().base_sensor_ref;
  run(pipeline, cell, 10.0);
  std::printf("drifted offset: %.4f m/s before the re-estimation, held %d steps, reference "
              "moved %.3g m in 10 s after it\n",
              drifting, held_steps, (pipeline.output().base_sensor_ref.p - still.p).norm());
  EXPECT_EQ(pipeline.output().base_sensor_ref.p, still.p);
  EXPECT_EQ(pipeline.output().faults, kFaultNone);
  cell.push << 12.0, 0, 0, 0, 0, 0;
  run(pipeline, cell, 1.0);
  EXPECT_GT(speed(pipeline), 0.2);
}

// A 10 kg tool with its centre of mass 10 cm off the sensor, on a trajectory; readings exact,
// the load model exact. Reading k is measured at τ_k = 1 s + k·Δt and handed over with the pose
// of the same step, which was measured at τ_k + delay: delay > 0, the reading arrives later than
// the pose; delay < 0, earlier. Stamped, the reading carries τ_k; unstamped, its pose's time (so
// the pipeline takes it with whatever pose came last). Returns the raw contact estimate
// (Eq. 30, the compensation's error) of every reading.
std::vector<Vector6d> contact_estimates(const trajectory::Trajectory& trajectory, double delay,
                                        bool stamped) {
  const load::InertialParameters tool = load::InertialParameters::from_com_inertia(
      10.0, Eigen::Vector3d(0.05, 0.0, 0.1),
      load::InertialParameters::solid_cylinder_inertia(10.0, 0.06, 0.15));
  PipelineParams p;
  p.contact.compensation.load = tool;
  p.contact.offset_mode = contact::OffsetMode::kFixed;
  p.contact.sensor_range.setConstant(1e4);
  p.max_tracking_error_position = p.max_tracking_error_orientation = kNoLimit;  // open loop
  Pipeline pipeline(p);
  std::vector<Vector6d> out;
  for (int k = 0; k * kDt < trajectory.duration() - 0.1; ++k) {
    const double t_reading = 1.0 + k * kDt, t_pose = t_reading + delay;
    const trajectory::TrajectoryPoint x = trajectory.at(std::max(t_pose - 1.0, 0.0));
    const trajectory::TrajectoryPoint y = trajectory.at(t_reading - 1.0);
    const estimation::FlangePoseSample pose{t_pose, x.p_base, x.q_base};
    const WrenchSample reading{stamped ? t_reading : t_pose,
                               non_contact(tool, y.q_base, y.a_base, y.omega_body, y.domega_body)};
    if (pipeline.step(std::max(t_pose, t_reading), &pose, &reading).faults != kFaultNone) break;
    out.push_back(pipeline.contact_estimator().estimate().contact);
  }
  return out;
}

struct Residual {
  double rms = 0.0;    ///< N, RMS of the force residual
  double added = 0.0;  ///< N, RMS of its difference from the residual without delay
};

Residual residual(const std::vector<Vector6d>& c, const std::vector<Vector6d>& no_delay) {
  Residual r;
  const std::size_t skip = static_cast<std::size_t>(1.0 / kDt);  // the differentiator's start
  EXPECT_EQ(c.size(), no_delay.size());
  for (std::size_t k = skip; k < c.size(); ++k) {
    r.rms += c[k].head<3>().squaredNorm();
    r.added += (c[k] - no_delay[k]).head<3>().squaredNorm();
  }
  const double n = static_cast<double>(c.size() - skip);
  return {std::sqrt(r.rms / n), std::sqrt(r.added / n)};
}

// Measured (min-jerk): a reading older than its pose (interpolated motion) gets exactly the
// residual it has without delay, where the latest pose adds 0.61 N at 4 ms and 1.53 N at 10 ms;
// a reading newer than its pose (motion carried forward, the linear acceleration held) loses
// about a sixth of what the delay adds (0.52 vs 0.61 N at 4 ms). The residual without delay
// (1.07 N; 0.58 N on the sines) is the differentiator's own error.
TEST(Pipeline, AligningTheReadingWithItsPoseRemovesWhatTheDelayAdds) {
  const trajectory::MinimumJerkTrajectory moves = trajectory::MinimumJerkTrajectory::standard();
  const trajectory::SinusoidTrajectory sines = trajectory::SinusoidTrajectory::standard(6.0);
  for (const trajectory::Trajectory* trajectory :
       {static_cast<const trajectory::Trajectory*>(&moves),
        static_cast<const trajectory::Trajectory*>(&sines)}) {
    const std::vector<Vector6d> no_delay = contact_estimates(*trajectory, 0.0, true);
    for (const double delay : {0.004, 0.010, -0.004, -0.010}) {
      const Residual aligned = residual(contact_estimates(*trajectory, delay, true), no_delay);
      const Residual latest = residual(contact_estimates(*trajectory, delay, false), no_delay);
      std::printf("%s, reading %.0f ms %s than its pose: residual RMS %.4f N aligned, %.4f N "
                  "with the latest pose (%.4f N without delay); added by the delay %.4f N vs "
                  "%.4f N\n",
                  trajectory == &moves ? "min-jerk" : "sines", std::abs(delay) * 1e3,
                  delay > 0 ? "older" : "newer", aligned.rms, latest.rms,
                  residual(no_delay, no_delay).rms, aligned.added, latest.added);
      EXPECT_GT(latest.added, 0.3) << delay;
      if (delay > 0) {
        EXPECT_LT(aligned.added, 1e-3) << delay;
      } else {
        EXPECT_LT(aligned.added, 0.9 * latest.added) << delay;
      }
    }
  }
}

TEST(Pipeline, StepNeitherAllocatesNorThrows) {
  static_assert(noexcept(std::declval<Pipeline&>().step(0.0, nullptr, nullptr)));
  static_assert(noexcept(std::declval<Pipeline&>().step(0.0, nullptr, nullptr, true)));
  static_assert(noexcept(std::declval<Pipeline&>().acknowledge()));
  static_assert(noexcept(std::declval<Pipeline&>().request_offset_estimation()));
  for (const contact::OffsetMode mode : {contact::OffsetMode::kEstimate,
                                         contact::OffsetMode::kTare, contact::OffsetMode::kFixed}) {
    PipelineParams p = params();
    p.contact.offset_mode = mode;
    p.enabling_input = true;
    p.resume = ResumeMode::kAcknowledge;
    Pipeline pipeline(p);
    Cell cell;
    std::vector<estimation::FlangePoseSample> poses;
    std::vector<WrenchSample> wrenches;
    for (int k = 1; k <= 6000; ++k) {
      cell.t = k * kDt;
      cell.push.setZero();
      if (k > 1000) cell.push(0) = 10.0 * std::sin(0.003 * k);
      cell.pose.p.x() = k > 600 && k < 650 ? 0.1 : 0.0;  // the robot jumps: a tracking fault
      poses.push_back(cell.pose_sample());
      wrenches.push_back(cell.wrench_sample());
    }
    wrenches[2000].reading_sensor(1) = 1e3;                             // a saturation
    wrenches[2100].reading_sensor(1) = std::numeric_limits<double>::quiet_NaN();
    wrenches[2200].t += 0.5;                                            // stamped in the future
    poses[2300].q_base_flange.coeffs() *= 2.0;                          // not unit
    const ProgramMotion still{cell.pose, cell.pose};                    // a program at rest
    ProgramMotion invalid = still;
    invalid.base_flange_now.q.coeffs() *= 2.0;
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      double t = poses[k].t;
      if (k == 2500) t = std::numeric_limits<double>::quiet_NaN();
      if (k == 2600) t = poses[k - 1].t;                                // time not advancing
      if (k >= 2700 && k < 2710) t += 0.1;                              // a stall, then back
      const bool enabled = k < 3000 || k > 3100;
      pipeline.step(t, k > 1000 && k % 500 == 7 ? nullptr : &poses[k], &wrenches[k], enabled,
                    k == 4000 ? &invalid : k > 3500 ? &still : nullptr);
      if (k % 250 == 0) pipeline.acknowledge();
      if (k == 1500 || k == 5000) pipeline.request_offset_estimation();
    }
    const FaultLog log = pipeline.output().fault_log;
    pipeline.reset();
    pipeline.step(100.0, &poses[0], &wrenches[0], true);
    EXPECT_EQ(allocations.count(), 0u);
    // Every branch was taken.
    for (const std::uint32_t bit : {kFaultPoseMissing, kFaultPoseInvalid, kFaultWrenchInvalid,
                                    kFaultSaturated, kFaultTime, kFaultTrackingPosition,
                                    kFaultNotEnabled, kFaultProgramInvalid})
      EXPECT_GT(log.events[static_cast<std::size_t>(std::countr_zero(bit))], 0u) << fault_name(bit);
  }
}

TEST(Pipeline, AnImuThatFallsSilentOrIsRejectedIsAFault) {
  PipelineParams p = params();
  p.differentiator.imu.enabled = true;
  p.differentiator.angular.filter = estimation::AngularFilter::kEskf;
  Pipeline pipeline(p);
  Cell cell;
  // A resting IMU in sensor axes reads −g.
  const auto imu_at = [&cell](double t) {
    return ImuSample{t, Eigen::Vector3d::Zero(), cell.pose.q.conjugate() * -kGravity};
  };
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<WrenchSample> wrenches;
  std::vector<ImuSample> imus;
  for (int k = 1; k <= 1000; ++k) {  // a cell at rest
    cell.t = k * kDt;
    poses.push_back(cell.pose_sample());
    wrenches.push_back(cell.wrench_sample());
    imus.push_back(imu_at(cell.t));
  }
  imus[799].gyro_imu.x() = std::numeric_limits<double>::quiet_NaN();  // step 800
  std::vector<std::uint32_t> faults;
  faults.reserve(1000);
  test::AllocationCounter allocations;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const int k = static_cast<int>(i) + 1;
    if (k < 600 || k > 620) pipeline.imu(imus[i]);  // silent for 42 ms
    pipeline.step(poses[i].t, &poses[i], &wrenches[i], true);
    faults.push_back(pipeline.output().faults & kFaultImu);
  }
  EXPECT_EQ(allocations.count(), 0u);
  const auto imu_fault = [&faults](int k) { return faults[static_cast<std::size_t>(k - 1)] != 0; };
  for (int k = 1; k < 600; ++k) ASSERT_FALSE(imu_fault(k)) << k;
  EXPECT_FALSE(imu_fault(608));  // 18 ms since the last sample; max_input_age is 20 ms
  EXPECT_TRUE(imu_fault(611));
  EXPECT_TRUE(imu_fault(620));
  EXPECT_FALSE(imu_fault(621));
  EXPECT_TRUE(imu_fault(800));
  EXPECT_FALSE(imu_fault(801));
  EXPECT_TRUE(pipeline.differentiator().estimate().imu);
  EXPECT_GT(pipeline.output().fault_log.events[std::countr_zero(static_cast<std::uint32_t>(kFaultImu))], 0u);
  EXPECT_STREQ(fault_name(kFaultImu), "imu");
}

TEST(PipelineParams, RejectsBadSettings) {
  PipelineParams p = params();
  p.contact.low_pass.sample_rate = 1000.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = params();
  p.max_input_age = 0.0;
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
  p.max_input_age = kDt;  // not above the loop period
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
  p = params();
  p.max_tracking_error_position = 0.0;
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
  p.max_tracking_error_position = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
  p = params();
  p.max_tracking_error_orientation = -1.0;
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
  p.max_tracking_error_orientation = kNoLimit;
  EXPECT_NO_THROW(Pipeline{p});
  p = params();
  p.differentiator.imu.enabled = true;
  p.differentiator.angular.filter = estimation::AngularFilter::kEskf;
  p.differentiator.imu.g_base = Eigen::Vector3d(0.0, 0.0, -9.8);
  EXPECT_THROW(Pipeline{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::control
