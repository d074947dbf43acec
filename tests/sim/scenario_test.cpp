// Scenario files: parsing and validation, and the open-loop built-ins (the paper's free-motion
// test, Fig. 7's thresholds, the estimator comparison) run end to end.

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "loadcomp/contact/uncertainty_threshold.hpp"
#include "loadcomp/sim/scenario.hpp"

namespace loadcomp::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "s.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, BuiltinsParseAndMatchTheSourceFiles) {
  const auto names = builtin_scenario_names();
  ASSERT_EQ(names.size(), 4u);
  for (const std::string& name : names) {
    const Scenario sc = builtin_scenario(name);
    EXPECT_EQ(sc.name, name);
    EXPECT_EQ(sc.loop.mode == LoopMode::kOpen, sc.trajectory != nullptr) << name;
    const Scenario file = load_scenario(std::string(LOADCOMP_SOURCE_DIR) + "/sim/scenarios/" + name + ".yaml");
    EXPECT_EQ(file.loop.duration, sc.loop.duration);
  }
  const Scenario hg = builtin_scenario("hand_guiding");
  EXPECT_EQ(hg.loop.human.pushes.size(), 4u);
  EXPECT_EQ(hg.loop.human.impacts.size(), 2u);
  EXPECT_EQ(hg.loop.robot.quaternion_sign, QuaternionSign::kRandom);
  EXPECT_DOUBLE_EQ(hg.loop.robot.flange_to_sensor.p.z(), 0.03);
  EXPECT_THROW(builtin_scenario("nope"), std::invalid_argument);
}

TEST(Scenario, ErrorsNameTheLineAndTheKey) {
  EXPECT_EQ(error_of("mode: closed_loop\nrobot:\n  bandwith: 15\n").rfind("s.yaml:3: robot.bandwith: unknown key", 0), 0u)
      << error_of("robot:\n  bandwith: 15\n");
  EXPECT_NE(error_of("sensor:\n  offset: [1, 2]\n").find("s.yaml:2: sensor.offset: expected a sequence of 6"), std::string::npos);
  EXPECT_NE(error_of("human:\n  pushes:\n    - {start: 1, ramp: -1}\n").find("human.pushes[0].ramp: must be positive"), std::string::npos);
  EXPECT_NE(error_of("mode: open_loop\n").find("trajectory"), std::string::npos);
  EXPECT_NE(error_of("faults:\n  - {kind: pose_missing, start: 2, end: 1}\n").find("faults[0]"), std::string::npos);
  EXPECT_NE(error_of("mode: sideways\n").find("s.yaml:1: mode: expected one of closed_loop, open_loop"), std::string::npos);
  // A key that is a sequence (found by the fuzz target): an error, not YAML's own exception.
  EXPECT_NE(error_of("robot:\n  flange_to_sensor: {translation o:, [0, 0.03]: 1}\n")
                .find("s.yaml:2: robot.flange_to_sensor: keys must be names"),
            std::string::npos)
      << error_of("robot:\n  flange_to_sensor: {translation o:, [0, 0.03]: 1}\n");
  // A load whose inertia about the centre of mass is not positive definite (found by the fuzz
  // target): the error names the file and the section's line.
  EXPECT_EQ(error_of("name: x\nload: {mass: 1, com: [1e60, 0, 0]}\n").rfind("s.yaml:2: load.inertia: must be positive definite", 0), 0u)
      << error_of("name: x\nload: {mass: 1, com: [1e60, 0, 0]}\n");
  EXPECT_EQ(error_of(""), "");  // everything defaulted: closed loop, no operator
}

TEST(Scenario, ReadsTheImuAndEveryFaultKind) {
  const Scenario sc = parse_scenario(
      "imu:\n  enabled: true\n  fuse: true\n  rate: 400\n  translation: [0.01, 0, 0.02]\n"
      "  rotation: [0.7071, 0, 0, 0.7071]\n  gyro_noise_density: 1.0e-4\n"
      "  accel_noise_density: 2.0e-3\n  gyro_bias: [0.01, 0, 0]\n  accel_bias: [0, 0.1, 0]\n"
      "  gyro_bias_walk: 1.0e-5\n  accel_bias_walk: 1.0e-4\n  seed: 3\n"
      "faults:\n  - {kind: imu_missing, start: 1, end: 2}\n  - {kind: imu_stale, start: 2, end: 3}\n"
      "  - {kind: imu_nan, start: 3, end: 4}\n  - {kind: robot_held, start: 4, end: 5}\n"
      "  - {kind: clock_stuck, start: 5, end: 6}\n",
      "s.yaml");
  const ImuParams& imu = sc.loop.imu;
  EXPECT_TRUE(imu.enabled);
  EXPECT_TRUE(sc.loop.pipeline.differentiator.imu.enabled);
  EXPECT_EQ(imu.rate, 400.0);
  EXPECT_EQ(imu.p_sensor_imu, Eigen::Vector3d(0.01, 0.0, 0.02));
  EXPECT_NEAR(imu.q_sensor_imu.z(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(imu.q_sensor_imu.norm(), 1.0, 1e-15);
  EXPECT_EQ(imu.gyro_noise_density, 1.0e-4);
  EXPECT_EQ(imu.accel_noise_density, 2.0e-3);
  EXPECT_EQ(imu.gyro_bias, Eigen::Vector3d(0.01, 0.0, 0.0));
  EXPECT_EQ(imu.accel_bias, Eigen::Vector3d(0.0, 0.1, 0.0));
  EXPECT_EQ(imu.gyro_bias_walk, 1.0e-5);
  EXPECT_EQ(imu.accel_bias_walk, 1.0e-4);
  EXPECT_EQ(imu.seed, 3u);
  ASSERT_EQ(sc.loop.faults.size(), 5u);
  const FaultInjection::Kind kinds[] = {FaultInjection::kImuMissing, FaultInjection::kImuStale,
                                        FaultInjection::kImuNan, FaultInjection::kRobotHeld,
                                        FaultInjection::kClockStuck};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(sc.loop.faults[i].kind, kinds[i]) << i;
  // Left out: no IMU, and the pipeline fuses none.
  const Scenario plain = parse_scenario("imu: {enabled: true}\n", "s.yaml");
  EXPECT_TRUE(plain.loop.imu.enabled);
  EXPECT_FALSE(plain.loop.pipeline.differentiator.imu.enabled);
  EXPECT_FALSE(parse_scenario("", "s.yaml").loop.imu.enabled);
  EXPECT_EQ(error_of("imu:\n  rate: 0\n").rfind("s.yaml:2: imu.rate: must be positive", 0), 0u)
      << error_of("imu:\n  rate: 0\n");
  EXPECT_EQ(error_of("imu:\n  fuse: 2\n").rfind("s.yaml:2: imu.fuse: expected true or false", 0), 0u);
  EXPECT_EQ(error_of("imu:\n  rotation: [0.9, 0, 0, 0]\n").rfind("s.yaml:2: imu.rotation: must be a unit quaternion", 0), 0u);
  EXPECT_EQ(error_of("imu:\n  gyro_bias_walk: -1\n").rfind("s.yaml:2: imu.gyro_bias_walk: must be non-negative", 0), 0u);
  EXPECT_EQ(error_of("imu:\n  drift: 1\n").rfind("s.yaml:2: imu.drift: unknown key", 0), 0u);
  EXPECT_NE(error_of("faults:\n  - {kind: imu_drift, start: 1, end: 2}\n").find("faults[0].kind: expected one of"),
            std::string::npos);
}

TEST(Scenario, FreeMotionHasNoFalseHumanInputAndAStillReference) {
  ClosedLoop loop = make_closed_loop(builtin_scenario("free_motion"));
  int human = 0, faults = 0, ready = 0;
  double moved = 0.0, peak_speed = 0.0, peak_accel = 0.0;
  const auto& log = loop.run();
  for (const StepRecord& r : log) {
    human += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    faults += r.faults != 0;
    ready += r.contact.offset_ready;
    moved = std::max(moved, (r.reference.p - log.front().reference.p).norm());
    peak_speed = std::max(peak_speed, r.truth.v_base.norm());
    peak_accel = std::max(peak_accel, r.truth.a_base.norm());
  }
  std::printf("free_motion: %zu steps, peak %.3f m/s %.3f m/s², human nonzero %d, faults %d, "
              "reference moved %.3g m\n", log.size(), peak_speed, peak_accel, human, faults, moved);
  EXPECT_GT(peak_speed, 0.95);
  EXPECT_GT(peak_accel, 2.8);
  EXPECT_EQ(human, 0);
  EXPECT_EQ(faults, 0);
  EXPECT_EQ(moved, 0.0);
  // Measured: offset known at 0.55 s (one refused window, then 0.3 s), inside the 1 s rest.
  EXPECT_GT(ready, static_cast<int>(log.size()) - 400);
}

TEST(Scenario, ThresholdsAdaptiveAvoidsTheFalseDetectionsOfTheFixedOne) {
  ClosedLoop loop = make_closed_loop(builtin_scenario("thresholds"));
  const Vector6d f_min = contact::UncertaintyThresholdParams{}.f_min;
  int adaptive = 0, fixed = 0, n = 0;
  for (const StepRecord& r : loop.run()) {
    if (!r.contact.offset_ready) continue;
    ++n;
    adaptive += (r.contact.contact.cwiseAbs().array() > r.contact.threshold.array()).any();
    fixed += (r.contact.contact.cwiseAbs().array() > f_min.array()).any();
  }
  std::printf("thresholds: samples over F_th %d, over F_min %d, of %d\n", adaptive, fixed, n);
  EXPECT_NE(loop.model_load().vector(), loop.params().load.vector());
  EXPECT_EQ(adaptive, 0);
  EXPECT_GT(fixed, 100);
}

TEST(Scenario, EstimatorComparisonTracksTheTruthWithFlippingQuaternions) {
  ClosedLoop loop = make_closed_loop(builtin_scenario("estimator_comparison"));
  double ev = 0.0, ew = 0.0;
  int n = 0;
  for (const StepRecord& r : loop.run()) {
    if (r.t < 1.0) continue;
    ev += (r.estimate.v_base_sensor - r.truth.v_base).squaredNorm();
    ew += (r.estimate.omega_sensor - r.truth.omega_body).squaredNorm();
    ++n;
  }
  ev = std::sqrt(ev / n), ew = std::sqrt(ew / n);
  std::printf("estimator_comparison: rms error v %.4f m/s, ω %.4f rad/s\n", ev, ew);
  EXPECT_LT(ev, 0.02);
  EXPECT_LT(ew, 0.05);
}

}  // namespace
}  // namespace loadcomp::sim
