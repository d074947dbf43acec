// The demo's replay section: a log that carries its truth (sim::generate_log) replayed and
// scored against it; it passes with the right configuration, fails with a wrong mounting, and
// sees the pushes.

#include "loadcomp/demo/replay_score.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/sim/generate.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::demo {
namespace {

using sim::GenerateOptions;
using sim::TrajectoryKind;
using sim::generate_log;

std::string temp_path(const std::string& name) { return loadcomp::test::temp_path("replay_score_test", name); }

/// A minimum-jerk log with the wrench columns (default: 1 s rest, untared sensor).
std::string contact_log(const std::string& name, GenerateOptions gen = {}) {
  gen.seconds = 6.0;
  const auto log = temp_path(name);
  generate_log(gen, log);
  return log;
}

TEST(ReplayScore, GeneratedLogRoundTripTracksTheTruth) {
  GenerateOptions gen;
  gen.trajectory = TrajectoryKind::kSinusoid;
  gen.seconds = 6.0;
  gen.flip_sign_every = 700;
  gen.seed = 11;
  gen.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.0, 0.05);
  gen.flange_to_sensor.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  gen.rest = 0.0;  // the sinusoid from t = 0: the offset cannot be estimated, it is given
  const auto log = temp_path("generated.csv");
  ASSERT_EQ(generate_log(gen, log), 3000u);

  ReplayScoreOptions demo;
  demo.in_path = log;
  demo.out_dir = temp_path("generated_report");
  demo.differentiator.flange_to_sensor = gen.flange_to_sensor;
  demo.contact.offset_mode = contact::OffsetMode::kFixed;
  demo.contact.compensation.offset = gen.ft_offset;
  std::ostringstream progress;
  const ReplayScore result = score_replay(demo, progress);
  EXPECT_TRUE(result.passed()) << result.failures.front();
  EXPECT_EQ(result.replay.rows_written, 3000u);
  EXPECT_EQ(result.replay.sign_flips, 4u);  // toggles at rows 700, 1400, 2100, 2800
  EXPECT_EQ(result.rows_compared, 2500u);
  EXPECT_TRUE(result.contact.present);
  EXPECT_EQ(result.contact.false_detections, 0u);
  // The exact truth, independently of the demo's reading: sinusoid at t = 5 s.
  const trajectory::TrajectoryPoint truth = trajectory::SinusoidTrajectory::standard(6.0).at(5.0);
  io::CsvReader out(result.out_csv, {"t", "vx", "vy", "vz", "wx", "wy", "wz"});
  std::array<double, 7> v{};
  while (out.next(v) && v[0] < 5.0) {}
  ASSERT_EQ(v[0], 5.0);
  std::printf("at t = 5 s: |dv| %.2e m/s, |dw| %.2e rad/s (largest axis)\n",
              (Eigen::Vector3d(v[1], v[2], v[3]) - truth.v_base).cwiseAbs().maxCoeff(),
              (Eigen::Vector3d(v[4], v[5], v[6]) - truth.omega_body).cwiseAbs().maxCoeff());
  // Measured (one sample; the default differentiator): |Δv| ≤ 5.0e-4 m/s, |Δω| ≤ 2.6e-3 rad/s.
  EXPECT_NEAR(v[1], truth.v_base.x(), 0.004);
  EXPECT_NEAR(v[2], truth.v_base.y(), 0.004);
  EXPECT_NEAR(v[3], truth.v_base.z(), 0.004);
  EXPECT_NEAR(v[4], truth.omega_body.x(), 0.004);
  EXPECT_NEAR(v[5], truth.omega_body.y(), 0.004);
  EXPECT_NEAR(v[6], truth.omega_body.z(), 0.004);
  std::filesystem::remove(log);
  std::filesystem::remove_all(demo.out_dir);
}

TEST(ReplayScore, WrongFlangeToSensorFailsTheDemo) {
  GenerateOptions gen;
  gen.seconds = 5.0;
  gen.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.0, 0.3);
  const auto log = temp_path("offset.csv");
  generate_log(gen, log);
  ReplayScoreOptions demo;  // identity flange_to_sensor: the lever arm is ignored
  demo.in_path = log;
  demo.out_dir = temp_path("offset_report");
  std::ostringstream progress;
  EXPECT_FALSE(score_replay(demo, progress).passed());
  std::filesystem::remove(log);
  std::filesystem::remove_all(demo.out_dir);
}

TEST(ReplayScore, PushesAreDetected) {
  GenerateOptions gen;
  gen.push_every = 3.0;
  const auto log = contact_log("push.csv", gen);
  ReplayScoreOptions demo;
  demo.in_path = log;
  demo.out_dir = temp_path("push_report");
  std::ostringstream progress;
  const ReplayScore result = score_replay(demo, progress);
  EXPECT_TRUE(result.passed()) << result.failures.front();
  EXPECT_GT(result.contact.push_rows, 900u);
  EXPECT_GT(result.contact.push_rows_detected, result.contact.push_rows * 3 / 4);
  std::filesystem::remove(log);
  std::filesystem::remove_all(demo.out_dir);
}

}  // namespace
}  // namespace loadcomp::demo
