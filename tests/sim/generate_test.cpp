// sim::generate_log: the rest and the smooth start, the truth columns, continuous repetitions
// of the minimum-jerk moves, named option errors.

#include "loadcomp/sim/generate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include "loadcomp/io/csv.hpp"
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
}

}  // namespace
}  // namespace loadcomp::sim
