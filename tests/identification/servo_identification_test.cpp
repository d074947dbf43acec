// The position-loop fit: the simulator's robot (critically damped, given bandwidth, the
// references a given number of cycles late) is recovered from its references and reported
// poses; the written section reads back; a log without motion is refused with the reason.

#include "loadcomp/identification/servo_identification.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "loadcomp/io/config.hpp"
#include "loadcomp/sim/robot.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::identification {
namespace {

constexpr double kDt = 0.002;

/// The standard minimum-jerk moves as the references; the robot follows them `late` cycles after
/// they are sent and reports its flange pose with 10 µm / 1e-5 rad noise (flange = sensor).
std::vector<ServoSample> follow(double bandwidth, int late) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  const auto pose_at = [&](double t) {
    const trajectory::TrajectoryPoint m = traj.at(std::clamp(t, 0.0, traj.duration()));
    return Pose{m.p_base, m.q_base};
  };
  sim::RobotParams rp;
  rp.bandwidth = bandwidth;
  rp.position_noise = 10e-6;
  rp.rotation_noise = 1e-5;
  sim::Robot robot(rp);
  robot.reset(pose_at(0.0));
  std::vector<ServoSample> samples;
  for (int k = 0; k * kDt < 8.0; ++k) {
    const double t = k * kDt;
    const estimation::FlangePoseSample m = robot.measure(t);
    samples.push_back({t, {m.p_base_flange, m.q_base_flange}, pose_at(t)});
    // The robot's interpolation to the reference, in substeps of 0.25 ms (its integration).
    const Pose from = pose_at(t - (late + 1) * kDt), to = pose_at(t - late * kDt);
    for (int j = 1; j <= 8; ++j)
      robot.step({from.p + (j / 8.0) * (to.p - from.p), from.q.slerp(j / 8.0, to.q)}, kDt / 8);
  }
  return samples;
}

TEST(ServoIdentification, RecoversTheSimulatedRobotsLoopAndDelay) {
  struct Case {
    double bandwidth;
    int late;
  };
  for (const Case c : {Case{15.0, 0}, Case{8.0, 2}, Case{25.0, 5}}) {
    const ServoFitReport r = fit_servo(follow(c.bandwidth, c.late), {});
    ASSERT_TRUE(r.ok) << r.why;
    std::printf("robot %.0f Hz, %d cycles late: fitted %.3f Hz, zeta %.3f, %.3f ms; RMS %.4f mm, "
                "%.4f mrad (default model %.4f mm, %.4f mrad), %d runs\n",
                c.bandwidth, c.late, r.fitted.natural_frequency, r.fitted.damping_ratio,
                1e3 * r.fitted.delay, 1e3 * r.position_rms, 1e3 * r.rotation_rms,
                1e3 * r.default_position_rms, 1e3 * r.default_rotation_rms, r.evaluations);
    EXPECT_NEAR(r.fitted.natural_frequency, c.bandwidth, 0.03 * c.bandwidth);
    EXPECT_NEAR(r.fitted.damping_ratio, 1.0, 0.03);
    EXPECT_NEAR(r.fitted.delay, c.late * kDt, 0.3e-3);
    EXPECT_LT(r.position_rms, 3e-5);  // the pose noise, 10 µm per axis
    EXPECT_LE(std::hypot(r.position_rms, r.rotation_rms),
              std::hypot(r.default_position_rms, r.default_rotation_rms));
  }
}

TEST(ServoIdentification, ALongLogIsFittedOnItsWindowWithTheMostMotion) {
  // 8 s of motion between 20 s of rest before and after, fitted on 10 s: the window holds
  // the whole motion.
  std::vector<ServoSample> moving = follow(8.0, 2), samples;
  const auto rest = [&](double t0, const ServoSample& at) {
    for (int k = 0; k < 10000; ++k) samples.push_back({t0 + k * kDt, at.measured, at.reference});
  };
  rest(0.0, moving.front());
  for (ServoSample s : moving) {
    s.t += 20.0;
    samples.push_back(s);
  }
  rest(samples.back().t + kDt, moving.back());
  ServoFitOptions options;
  options.max_duration = 10.0;
  const ServoFitReport r = fit_servo(samples, options);
  ASSERT_TRUE(r.ok) << r.why;
  EXPECT_EQ(r.rows_read, samples.size());
  EXPECT_LE(r.t_last - r.t_first, 10.0);
  double travel = 0.0;  // of the whole log: all in the moving part
  for (std::size_t k = 1; k < moving.size(); ++k)
    travel += (moving[k].reference.p - moving[k - 1].reference.p).norm();
  EXPECT_NEAR(r.reference_travel, travel, 1e-9 * travel);  // the window holds all of it
  EXPECT_NEAR(r.fitted.natural_frequency, 8.0, 0.24);
  EXPECT_NEAR(r.fitted.delay, 2 * kDt, 0.3e-3);
}

TEST(ServoIdentification, AStillReferenceHasNothingToFit) {
  std::vector<ServoSample> samples = follow(15.0, 0);
  for (ServoSample& s : samples) s.reference = samples.front().reference;
  const ServoFitReport r = fit_servo(samples, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.why.find("the reference travels"), std::string::npos) << r.why;
  EXPECT_THROW(servo_yaml(r), std::logic_error);
}

TEST(ServoIdentification, TheLogFitWritesASectionThatReadsBack) {
  // A log in millimetres with a flange→sensor offset; rows before the first reference are
  // skipped (zero quaternion).
  const std::vector<ServoSample> samples = follow(12.0, 1);
  ServoFitOptions options;
  options.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.0, 0.05);
  options.log.position_scale = 1e-3;
  const std::string log = test::temp_path("servo_identification_test", "log.csv");
  {
    std::ofstream out(log);
    out.precision(17);
    out << "t,px,py,pz,qw,qx,qy,qz,ref_px,ref_py,ref_pz,ref_qw,ref_qx,ref_qy,ref_qz\n";
    out << "-0.002,0,0,0,1,0,0,0,0,0,0,0,0,0,0\n";
    for (const ServoSample& s : samples) {
      // The log holds flange poses: sensor pose ⊗ (flange→sensor)⁻¹.
      const auto flange = [&](const Pose& sensor) {
        return Pose{sensor.p - sensor.q * options.flange_to_sensor.p, sensor.q};
      };
      const Pose m = flange(s.measured), r = flange(s.reference);
      out << s.t << "," << 1e3 * m.p.x() << "," << 1e3 * m.p.y() << "," << 1e3 * m.p.z() << ","
          << m.q.w() << "," << m.q.x() << "," << m.q.y() << "," << m.q.z() << "," << 1e3 * r.p.x()
          << "," << 1e3 * r.p.y() << "," << 1e3 * r.p.z() << "," << r.q.w() << "," << r.q.x()
          << "," << r.q.y() << "," << r.q.z() << "\n";
    }
  }
  const ServoFitReport from_log = fit_servo_log(log, options);
  ASSERT_TRUE(from_log.ok) << from_log.why;
  EXPECT_EQ(from_log.rows_read, samples.size() + 1);
  EXPECT_NEAR(from_log.fitted.natural_frequency, 12.0, 0.36);
  EXPECT_NEAR(from_log.fitted.delay, kDt, 0.3e-3);
  const io::Config config = io::parse_config(servo_yaml(from_log), "servo.yaml");
  EXPECT_TRUE(config.differentiator.servo.enabled);
  EXPECT_EQ(config.differentiator.servo.natural_frequency, from_log.fitted.natural_frequency);
  EXPECT_EQ(config.differentiator.servo.damping_ratio, from_log.fitted.damping_ratio);
  EXPECT_EQ(config.differentiator.servo.delay, from_log.fitted.delay);
  const estimation::PoseDifferentiatorParams tuned =
      estimation::PoseDifferentiatorParams::with_servo(from_log.fitted);
  EXPECT_EQ(config.differentiator.model, tuned.model);
  EXPECT_EQ(config.differentiator.angular.filter, tuned.angular.filter);
  EXPECT_EQ(config.differentiator.linear.constant_acceleration.jerk_psd,
            tuned.linear.constant_acceleration.jerk_psd);
  EXPECT_EQ(config.differentiator.angular.constant_acceleration.jerk_psd,
            tuned.angular.constant_acceleration.jerk_psd);
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace loadcomp::identification
