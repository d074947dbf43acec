// The servo model against the simulator's robot, and the pose differentiator with the references
// sent to a robot as its known input: exact, ±30 % off in natural frequency, 1–2 cycles of
// unknown delay.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "estimation/variants.hpp"
#include "loadcomp/estimation/servo_model.hpp"
#include "loadcomp/sim/robot.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/tracking.hpp"

namespace loadcomp::estimation {
namespace {

constexpr double kDt = 0.002;

Pose pose_at(const trajectory::Trajectory& t, double time) {
  const trajectory::TrajectoryPoint m = t.at(std::clamp(time, 0.0, t.duration()));
  return {m.p_base, m.q_base};
}

TEST(ServoModel, ValidatesItsParameters) {
  ServoModelParams p;
  p.natural_frequency = 0.0;
  EXPECT_THROW(ServoModel{p}, std::invalid_argument);
  p = {};
  p.delay = 0.2;
  try {
    ServoModel m(p);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("servo.delay"), std::string::npos) << e.what();
  }
}

TEST(ServoModel, StepResponseIsTheSecondOrderLoopsAfterTheDelay) {
  // Critically damped: p(t) = 1 − (1 + ω_n s)e^(−ω_n s), s = t − τ, for a unit step sent at 0.
  ServoModelParams p;
  p.natural_frequency = 10.0;
  p.delay = 0.004;
  ServoModel m(p);
  m.reset(0.0, Pose{});
  ASSERT_TRUE(m.command(0.0, {Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Quaterniond::Identity()}));
  const double wn = 2.0 * M_PI * 10.0;
  double max_error = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double t = k * 0.001;
    m.advance(t);
    const double s = std::max(0.0, t - p.delay);
    const double expected = 1.0 - (1.0 + wn * s) * std::exp(-wn * s);
    max_error = std::max(max_error, std::abs(m.motion().p_base_sensor.x() - expected));
    EXPECT_LE(m.motion().p_base_sensor.x(), 1.0 + 1e-12);  // no overshoot at ζ = 1
  }
  EXPECT_LT(max_error, 5e-3);  // the step lands on a substep end: RK4 sees it in its last stage
  // A reference before the newest is refused; one at the same time replaces it.
  EXPECT_TRUE(m.command(0.25, Pose{}));
  EXPECT_FALSE(m.command(0.24, Pose{}));
  EXPECT_TRUE(m.command(0.25, {Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Quaterniond::Identity()}));
  // The interpolator moves toward it over the interval since the one before, after τ.
  EXPECT_NEAR(m.input(0.3).p.x(), 1.0 + (0.3 - 0.004 - 0.25) / 0.25, 1e-12);
  EXPECT_EQ(m.input(0.6).p.x(), 2.0);
}

TEST(ServoModel, ReproducesTheSimulatedRobot) {
  // The simulator's robot: critically damped 15 Hz, each reference reached over the next cycle
  // (linear interpolation) — the model with τ = 0.
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  sim::RobotParams rp;
  rp.position_noise = rp.rotation_noise = 0.0;
  sim::Robot robot(rp);
  robot.reset(pose_at(traj, 0.0));
  ServoModel model(ServoModelParams{true, 15.0, 1.0, 0.0});
  model.reset(0.0, pose_at(traj, 0.0));
  double ea = 0.0, edw = 0.0;
  for (int k = 0; k * kDt < 12.0; ++k) {
    const double t = k * kDt;
    const Pose ref = pose_at(traj, t);
    model.command(t, ref);
    for (int j = 1; j <= 4; ++j) {  // the robot's FOH from the last reference, in substeps
      const double s = 0.25 * j;
      robot.step({pose_at(traj, t - kDt).p + s * (ref.p - pose_at(traj, t - kDt).p),
                  pose_at(traj, t - kDt).q.slerp(s, ref.q)}, 0.25 * kDt);
    }
    model.advance(t + kDt);
    ea = std::max(ea, (model.motion().a_base_sensor - robot.motion().a_base).norm());
    edw = std::max(edw, (model.motion().domega_sensor - robot.motion().domega_body).norm());
  }
  std::printf("model vs simulated robot, largest error: a %.4f m/s², ω̇ %.4f rad/s²\n", ea, edw);
  EXPECT_LT(ea, 0.02);
  EXPECT_LT(edw, 0.05);
}

/// A robot (the simulator's) follows the references `late` cycles after they were sent; the
/// differentiator sees the noisy flange pose and, with `servo`, the references. Errors of a and
/// ω̇ after 1.5 s.
struct Errors {
  test::ErrorStats a, domega;
};
Errors follow(const trajectory::Trajectory& traj, const PoseDifferentiatorParams& params, int late,
              double bandwidth = 15.0) {
  sim::RobotParams rp;
  rp.bandwidth = bandwidth;
  rp.position_noise = 10e-6;
  rp.rotation_noise = 1e-5;
  sim::Robot robot(rp);
  robot.reset(pose_at(traj, 0.0));
  PoseDifferentiator diff(params);
  Errors e;
  for (int k = 0; k * kDt < traj.duration(); ++k) {
    const double t = k * kDt;
    diff.update(robot.measure(t));
    if (t >= 1.5) {
      e.a.add(diff.estimate().a_base_sensor - robot.motion().a_base);
      e.domega.add(diff.estimate().domega_sensor - robot.motion().domega_body);
    }
    const Pose ref = pose_at(traj, t);
    diff.command({t, ref.p, ref.q});
    robot.step(pose_at(traj, t - late * kDt), kDt);
  }
  return e;
}

TEST(PoseDifferentiatorWithServo, TheReferencesRemoveTheLagEvenWithTheModelOff) {
  // The standard minimum-jerk moves, pose noise 10 µm / 1e-5 rad, a 15 Hz robot.
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  for (const PoseDifferentiatorParams& base : {test::constant_jerk_params(),
                                               test::variant_params(DifferentiatorModel::kPaper,
                                                                    AngularFilter::kEkf)}) {
    const Errors pose_only = follow(traj, base, 0);
    std::printf("%s/%s pose only: a %.3f m/s², ω̇ %.3f rad/s² RMS\n", to_string(base.model).data(),
                to_string(base.angular.filter).data(), pose_only.a.rms, pose_only.domega.rms);
    struct Case {
      const char* name;
      double natural_frequency;
      int late;  // cycles the robot's delay exceeds the model's
    };
    for (const Case c : {Case{"exact", 15.0, 0}, Case{"f_n -30 %", 10.5, 0},
                         Case{"f_n +30 %", 19.5, 0}, Case{"1 cycle late", 15.0, 1},
                         Case{"2 cycles late", 15.0, 2}, Case{"-30 %, 2 late", 10.5, 2},
                         Case{"+30 %, 2 late", 19.5, 2}}) {
      PoseDifferentiatorParams p = base;
      p.servo = {true, c.natural_frequency, 1.0, 0.0};
      const Errors with = follow(traj, p, c.late);
      const Errors without = c.late == 0 ? pose_only : follow(traj, base, c.late);
      std::printf("  servo %-16s a %.3f m/s², ω̇ %.3f rad/s² RMS\n", c.name, with.a.rms, with.domega.rms);
      EXPECT_LT(with.a.rms, 0.7 * without.a.rms) << c.name;
      EXPECT_LT(with.domega.rms, 0.7 * without.domega.rms) << c.name;
    }
  }
}

TEST(PoseDifferentiatorWithServo, TheResidualTuningHalvesTheErrorOfThePoseOnlyJerkModel) {
  // test::servo_params: constant acceleration with low white jerk on the residual motion.
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  const Errors jerk = follow(traj, test::constant_jerk_params(), 0);
  struct Case {
    const char* name;
    double natural_frequency;
    int late;
  };
  for (const Case c : {Case{"exact", 15.0, 0}, Case{"f_n -30 %, 2 late", 10.5, 2},
                       Case{"f_n +30 %, 2 late", 19.5, 2}}) {
    const Errors with = follow(traj, test::servo_params(c.natural_frequency), c.late);
    const Errors jerk_late = c.late == 0 ? jerk : follow(traj, test::constant_jerk_params(), c.late);
    std::printf("residual tuning, servo %-18s a %.3f m/s², ω̇ %.3f rad/s² RMS (constant_jerk pose "
                "only: %.3f, %.3f)\n", c.name, with.a.rms, with.domega.rms, jerk_late.a.rms,
                jerk_late.domega.rms);
    EXPECT_LT(with.a.rms, 0.5 * jerk_late.a.rms) << c.name;
    EXPECT_LT(with.domega.rms, 0.6 * jerk_late.domega.rms) << c.name;
  }
}

TEST(PoseDifferentiatorWithServo, AnUnfittedModelAgainstRobotsItDoesNotDescribe) {
  // The default model (15 Hz, ζ 1, τ 0) on slower, faster and later robots: with the jerk
  // model's filters it stays about as good as no model at worst; with the residual tuning a
  // model half as fast and 10 cycles late is worse than none (docs/estimation.md).
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  PoseDifferentiatorParams jerk_servo = test::constant_jerk_params();
  jerk_servo.servo = {true, 15.0, 1.0, 0.0};
  struct Case {
    double bandwidth;
    int late;
  };
  for (const Case c : {Case{7.5, 0}, Case{7.5, 5}, Case{7.5, 10}, Case{15.0, 5}, Case{15.0, 10},
                       Case{30.0, 5}}) {
    const Errors none = follow(traj, test::constant_jerk_params(), c.late, c.bandwidth);
    const Errors tuned = follow(traj, test::servo_params(15.0), c.late, c.bandwidth);
    const Errors jerk = follow(traj, jerk_servo, c.late, c.bandwidth);
    std::printf("robot %.1f Hz, %d cycles late: pose only %.3f / %.3f, servo + residual tuning "
                "%.3f / %.3f, servo + jerk filters %.3f / %.3f (a m/s², ω̇ rad/s²)\n", c.bandwidth,
                c.late, none.a.rms, none.domega.rms, tuned.a.rms, tuned.domega.rms, jerk.a.rms,
                jerk.domega.rms);
    EXPECT_LT(jerk.a.rms, 1.2 * none.a.rms);
    EXPECT_LT(jerk.domega.rms, 1.25 * none.domega.rms);
    if (c.bandwidth == 7.5 && c.late == 10) {
      EXPECT_GT(tuned.a.rms, none.a.rms);
    }
  }
}

}  // namespace
}  // namespace loadcomp::estimation
