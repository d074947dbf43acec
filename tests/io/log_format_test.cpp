#include "loadcomp/io/log_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace loadcomp::io {
namespace {

using Names = std::vector<std::string>;

std::string rejection(const LogFormat& format) {
  try {
    format.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(LogFormat, PresetsNameTheColumnsOfTheirRobots) {
  EXPECT_EQ(LogFormat::preset("loadcomp").pose_columns(),
            (Names{"t", "px", "py", "pz", "qw", "qx", "qy", "qz"}));
  const LogFormat kuka = LogFormat::preset("kuka");
  EXPECT_EQ(kuka.pose_columns(), (Names{"t", "X", "Y", "Z", "A", "B", "C"}));
  EXPECT_EQ(kuka.reference_columns(),
            (Names{"ref_px", "ref_py", "ref_pz", "ref_a", "ref_b", "ref_c"}));
  EXPECT_EQ(kuka.pose_values(), 6u);
  EXPECT_EQ(kuka.position_scale, 1e-3);
  const LogFormat abb = LogFormat::preset("abb");
  EXPECT_EQ(abb.pose_columns(), (Names{"t", "x", "y", "z", "q1", "q2", "q3", "q4"}));
  EXPECT_EQ(abb.columns_of(kWrenchColumns), (Names{"fx", "fy", "fz", "tx", "ty", "tz"}));
  for (const char* name : {"loadcomp", "kuka", "abb"})
    EXPECT_EQ(rejection(LogFormat::preset(name)), "accepted") << name;
  try {
    LogFormat::preset("fanuc");
    FAIL() << "an unknown preset was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "log format 'fanuc': expected one of loadcomp, kuka, abb");
  }
}

TEST(LogFormat, KukaAnglesTurnAboutZThenTheNewYThenTheNewestX) {
  const LogFormat kuka = LogFormat::preset("kuka");
  const auto rotated = [&](double a, double b, double c, const Eigen::Vector3d& v) {
    const double values[] = {1000.0, -500.0, 250.0, a, b, c};
    const Pose pose = kuka.pose(values);
    EXPECT_TRUE(pose.p.isApprox(Eigen::Vector3d(1.0, -0.5, 0.25), 1e-15));
    EXPECT_NEAR(pose.q.norm(), 1.0, 1e-15);
    return Eigen::Vector3d(pose.q * v);
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  EXPECT_LT((rotated(90, 0, 0, x) - y).norm(), 1e-15);  // A about z
  EXPECT_LT((rotated(0, 90, 0, z) - x).norm(), 1e-15);  // B about y
  EXPECT_LT((rotated(0, 0, 90, y) - z).norm(), 1e-15);  // C about x
  // B about the y that A turned: A = 90° takes y to −x, so B = 90° then takes z to y.
  EXPECT_LT((rotated(90, 90, 0, z) - y).norm(), 1e-15);
  LogFormat radians = kuka;
  radians.orientation = LogOrientation::kZyxRadians;
  const double values[] = {0, 0, 0, M_PI / 2, 0, 0};
  EXPECT_LT((radians.pose(values).q * x - y).norm(), 1e-15);
}

TEST(LogFormat, QuaternionsAreReadAsTheyAreForTheReaderToCheck) {
  const LogFormat abb = LogFormat::preset("abb");
  const double values[] = {100.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.6};
  const Pose pose = abb.pose(values);
  EXPECT_DOUBLE_EQ(pose.p.x(), 0.1);
  EXPECT_EQ(pose.q.coeffs(), Eigen::Vector4d(0.5, 0.5, 0.6, 0.5));  // x y z w, not normalised
}

TEST(LogFormat, ColumnMapIsCheckedOnce) {
  LogFormat f;
  f.columns = {{"t", "time_ns"}, {"fx", "Fx"}};
  EXPECT_EQ(rejection(f), "accepted");
  EXPECT_EQ(f.column("fx"), "Fx");
  EXPECT_EQ(f.column("fy"), "fy");
  // The other orientation's names may stay mapped (a preset changed to quaternions).
  f.columns.emplace_back("a", "A");
  EXPECT_EQ(rejection(f), "accepted");
  f.columns = {{"time", "t"}};
  EXPECT_NE(rejection(f).find("columns.time: not a column loadcomp reads (expected one of: t, px"),
            std::string::npos) << rejection(f);
  f.columns = {{"px", ""}};
  EXPECT_EQ(rejection(f), "columns.px: must name a column of the log");
  f.columns = {{"imu_gx", "fx"}};
  EXPECT_EQ(rejection(f), "columns: two of loadcomp's columns would be read from the log's column 'fx'");
  f.columns = {{"ref_px", "X"}, {"px", "X"}};
  EXPECT_NE(rejection(f).find("column 'X'"), std::string::npos);
  f.columns.clear();
  f.time_scale = 0.0;
  EXPECT_EQ(rejection(f), "time_scale: must be positive");
}

}  // namespace
}  // namespace loadcomp::io
