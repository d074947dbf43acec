// The excitation file is the flange's motion of the trajectory that sim::generate_log
// simulates, and its rates are the derivatives of its poses.

#include "loadcomp/identification/excitation_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/sim/generate.hpp"
#include "mounting.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::identification {
namespace {

using test::mounting;

std::string temp_path(const std::string& name) { return loadcomp::test::temp_path("excitation_file_test", name); }

TEST(Excite, WritesTheFlangeMotionOfTheTrajectoryThatGenerateSimulates) {
  ExciteOptions e;
  e.flange_to_sensor = mounting();
  const std::string traj = temp_path("traj.csv");
  const ExciteReport report = write_excitation(e, traj);
  EXPECT_EQ(report.rows, 12001u);
  EXPECT_LT(report.excitation.condition_number, 10.0);
  EXPECT_LE(report.excitation.peak_speed, e.excitation.max_speed);
  EXPECT_GT(report.flange_peak_speed, 0.0);

  // The same trajectory through generate, exact and 1 s later: the same flange poses.
  sim::GenerateOptions g;
  g.trajectory = sim::TrajectoryKind::kExcitation;
  g.seconds = 25.0;
  g.rest = 1.0;
  g.flange_to_sensor = mounting();
  g.noise_position = g.noise_rotation = 0.0;
  const std::string log = temp_path("exact_log.csv");
  sim::generate_log(g, log);

  std::vector<std::string> cols(io::kPoseColumns.begin(), io::kPoseColumns.end());
  io::CsvReader a(traj, cols);
  for (const auto c : io::kEstimateColumns) cols.emplace_back(c);
  io::CsvReader a_rates(traj, cols), b(log, std::vector<std::string>(cols.begin(), cols.begin() + 8));
  std::vector<double> x(8), y(8), r(20);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(b.next(y));  // the rest
  double max_dp = 0.0, max_dq = 0.0;
  std::vector<std::vector<double>> rows;
  while (a.next(x)) {
    ASSERT_TRUE(a_rates.next(r));
    rows.push_back(r);
    if (!b.next(y)) break;
    EXPECT_NEAR(y[0] - 1.0, x[0], 1e-9);
    for (int k = 1; k < 4; ++k) max_dp = std::max(max_dp, std::abs(x[k] - y[k]));
    const Eigen::Quaterniond qa(x[4], x[5], x[6], x[7]), qb(y[4], y[5], y[6], y[7]);
    max_dq = std::max(max_dq, qa.normalized().angularDistance(qb.normalized()));
  }
  EXPECT_LT(max_dp, 1e-8);  // the 9 significant digits
  EXPECT_LT(max_dq, 1e-7);
  ASSERT_EQ(rows.size(), 12001u);
  // The flange's v and ω against central differences of its pose (2 ms steps).
  for (std::size_t i : {1000u, 5000u, 9000u}) {
    const std::vector<double>&p0 = rows[i - 1], &p = rows[i], &p1 = rows[i + 1];
    const double h = p1[0] - p0[0];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[8 + k], (p1[1 + k] - p0[1 + k]) / h, 2e-3) << i;
    const Eigen::Quaterniond q0(p0[4], p0[5], p0[6], p0[7]), q1(p1[4], p1[5], p1[6], p1[7]);
    const Eigen::AngleAxisd d(q0.conjugate() * q1);  // flange-axes rotation
    const Eigen::Vector3d w = d.angle() * d.axis() / h;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[14 + k], w(k), 2e-2) << i;
  }
  std::filesystem::remove(traj);
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace loadcomp::identification
