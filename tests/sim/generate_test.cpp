// sim::generate_log: the rest and the smooth start, the truth columns, continuous repetitions
// of the minimum-jerk moves, the IMU columns, named option errors.

#include "loadcomp/sim/generate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/sim/imu.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::sim {
namespace {

using io::CsvReader;

std::string temp_path(const std::string& name) { return loadcomp::test::temp_path("generate_test", name); }

TEST(Generate, RestThenSmoothStartAndTruthColumns) {
  GenerateOptions gen;
  gen.trajectory = TrajectoryKind::kSinusoid;
  gen.seconds = 3.0;
  gen.rest = 0.5;
  gen.noise_position = gen.noise_rotation = 0.0;
  gen.ft_noise = false;
  const auto log = temp_path("rest.csv");
  generate_log(gen, log);
  CsvReader reader(log, {"t", "true_vx", "true_ax", "fz", "true_contact_fx", "px"});
  std::array<double, 6> v{}, prev{};
  bool first = true;
  while (reader.next(v)) {
    if (v[0] <= 0.5) {  // at rest: no motion, a constant (exact) reading
      EXPECT_EQ(v[1], 0.0);
      EXPECT_EQ(v[2], 0.0);
      if (!first) {
        EXPECT_EQ(v[3], prev[3]);
      }
    }
    EXPECT_EQ(v[4], 0.0);
    if (!first) {  // velocity and position continuous through the start
      EXPECT_LT(std::abs(v[1] - prev[1]), 0.01) << v[0];
      EXPECT_NEAR(v[5] - prev[5], 0.5 * (v[1] + prev[1]) * 0.002, 2e-5) << v[0];
    }
    prev = v;
    first = false;
  }
  std::filesystem::remove(log);
}

TEST(Generate, MinimumJerkRepetitionsAreContinuous) {
  GenerateOptions gen;
  gen.seconds = 12.0;
  gen.noise_position = gen.noise_rotation = 0.0;
  const auto log = temp_path("minjerk.csv");
  generate_log(gen, log);
  CsvReader reader(log, {"t", "px", "py", "pz", "qw", "qx", "qy", "qz"});
  std::array<double, 8> prev{}, v{};
  ASSERT_TRUE(reader.next(prev));
  while (reader.next(v)) {
    for (int i = 1; i < 4; ++i) ASSERT_LT(std::abs(v[i] - prev[i]), 0.003) << "t = " << v[0];
    double dot = 0.0;
    for (int i = 4; i < 8; ++i) dot += v[i] * prev[i];
    ASSERT_GT(dot, 0.9999) << "t = " << v[0];
    prev = v;
  }
  std::filesystem::remove(log);
}

TEST(Generate, ImuColumnsAfterThePoseAgreeWithSimImu) {
  GenerateOptions gen;
  gen.trajectory = TrajectoryKind::kSinusoid;
  gen.seconds = 3.0;
  gen.rest = 0.5;
  gen.rate = 250.0;
  gen.seed = 4;
  gen.noise_position = gen.noise_rotation = 0.0;  // the pose columns are the sensor's exact pose
  gen.imu = true;
  gen.imu_params.p_sensor_imu = Eigen::Vector3d(0.03, -0.02, 0.06);
  gen.imu_params.q_sensor_imu = Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 2).normalized()));
  gen.imu_params.accel_bias_walk = 0.01;
  const auto log = temp_path("imu.csv");
  ASSERT_EQ(generate_log(gen, log), 750u);
  CsvReader reader(log, {"t", "px", "py", "pz", "qw", "qx", "qy", "qz", "true_vx", "true_vy",
                         "true_vz", "true_ax", "true_ay", "true_az", "true_wx", "true_wy", "true_wz",
                         "true_dwx", "true_dwy", "true_dwz", "imu_gx", "imu_gy", "imu_gz",
                         "imu_ax", "imu_ay", "imu_az"});
  const std::vector<std::string> expected_head = {"t", "px", "py", "pz", "qw", "qx", "qy", "qz",
                                                  "imu_gx", "imu_gy", "imu_gz", "imu_ax", "imu_ay",
                                                  "imu_az", "true_vx"};
  ASSERT_GE(reader.header().size(), expected_head.size());
  EXPECT_TRUE(std::equal(expected_head.begin(), expected_head.end(), reader.header().begin()));

  // The same IMU (the log's rate, seed + 2000) along the motion the log's own columns give.
  ImuParams params = gen.imu_params;
  params.rate = gen.rate;
  params.seed = gen.seed + 2000;
  Imu twin(params, gen.g_base);
  std::array<double, 26> v{};
  double worst_gyro = 0.0, worst_force = 0.0, largest_rate = 0.0;
  while (reader.next(v)) {
    trajectory::TrajectoryPoint m;
    m.t = v[0];
    m.p_base = Eigen::Vector3d(v[1], v[2], v[3]);
    m.q_base = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    m.v_base = Eigen::Vector3d(v[8], v[9], v[10]);
    m.a_base = Eigen::Vector3d(v[11], v[12], v[13]);
    m.omega_body = Eigen::Vector3d(v[14], v[15], v[16]);
    m.domega_body = Eigen::Vector3d(v[17], v[18], v[19]);
    const ImuSample& s = twin.sample_at(m.t, [&m](double) { return m; });
    ASSERT_EQ(s.t, m.t);
    worst_gyro = std::max(worst_gyro, (s.gyro_imu - Eigen::Vector3d(v[20], v[21], v[22])).norm());
    worst_force = std::max(worst_force, (s.specific_force_imu - Eigen::Vector3d(v[23], v[24], v[25])).norm());
    largest_rate = std::max(largest_rate, m.omega_body.norm());
    if (m.t < gen.rest) {  // at rest: +g up in the IMU's axes plus the bias, within noise (σ 0.021)
      const Eigen::Vector3d up_imu =
          gen.imu_params.q_sensor_imu.conjugate() * (m.q_base.conjugate() * Eigen::Vector3d(0.0, 0.0, 9.81));
      EXPECT_NEAR((Eigen::Vector3d(v[23], v[24], v[25]) - up_imu - gen.imu_params.accel_bias).norm(), 0.0, 0.15)
          << m.t;
    }
  }
  std::printf("IMU columns vs sim::Imu: worst |dgyro| %.2e rad/s, |dforce| %.2e m/s^2\n", worst_gyro,
              worst_force);
  EXPECT_LT(worst_gyro, 1e-7);   // 9 significant digits in the log
  EXPECT_LT(worst_force, 1e-6);
  EXPECT_GT(largest_rate, 0.5);
  std::filesystem::remove(log);

  gen.imu = false;
  generate_log(gen, log);
  CsvReader plain(log, {"t"});
  for (const std::string& name : plain.header()) EXPECT_EQ(name.rfind("imu_", 0), std::string::npos) << name;
  std::filesystem::remove(log);
}

TEST(Generate, InvalidOptionsAreNamed) {
  GenerateOptions gen;
  gen.rate = 0.0;
  try {
    gen.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate"), std::string::npos);
  }
  EXPECT_THROW(parse_trajectory_kind("circle"), std::invalid_argument);
  gen = GenerateOptions{};
  gen.imu_params.gyro_noise_density = -1.0;
  try {
    gen.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("imu_params.gyro_noise_density:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace loadcomp::sim
