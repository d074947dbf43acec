// loadcomp excite and identify: the excitation file is the flange's motion of the
// trajectory that generate simulates; identify recovers the load from a simulated log at the
// paper's noise levels, writes a `load` section that io::parse_config reads back to the fit, and
// refuses a log without rotation.

#include "loadcomp/cli/identify.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "loadcomp/cli/csv.hpp"
#include "loadcomp/cli/generate.hpp"
#include "loadcomp/cli/replay.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"

namespace loadcomp::cli {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("loadcomp_identify_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// A mounting with a lever arm and a rotation, so that the flange→sensor transform matters.
Pose mounting() {
  Pose f2s;
  f2s.p = Eigen::Vector3d(0.01, -0.02, 0.05);
  f2s.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 0.0, 2.0).normalized()));
  return f2s;
}

/// generate --trajectory excitation --seconds 25 --rest 1 with the mounting and the paper's
/// noise (pose 10 µm / 1e-5 rad, F/T 0.03 N / 8e-4 N·m and the Mini45's quantisation), once.
const std::string& excitation_log() {
  static const std::string path = [] {
    GenerateOptions g;
    g.trajectory = TrajectoryKind::kExcitation;
    g.seconds = 25.0;
    g.rest = 1.0;
    g.flange_to_sensor = mounting();
    g.seed = 5;
    const std::string p = temp_path("excitation_log.csv");
    generate_log(g, p);
    return p;
  }();
  return path;
}

IdentifyOptions options() {
  IdentifyOptions o;
  o.differentiator.flange_to_sensor = mounting();
  return o;
}

const IdentifyReport& fit() {
  static const IdentifyReport report = identify(excitation_log(), options());
  return report;
}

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
  GenerateOptions g;
  g.trajectory = TrajectoryKind::kExcitation;
  g.seconds = 25.0;
  g.rest = 1.0;
  g.flange_to_sensor = mounting();
  g.noise_position = g.noise_rotation = 0.0;
  const std::string log = temp_path("exact_log.csv");
  generate_log(g, log);

  std::vector<std::string> cols(kPoseColumns.begin(), kPoseColumns.end());
  CsvReader a(traj, cols);
  for (const auto c : kExcitationRateColumns) cols.emplace_back(c);
  CsvReader a_rates(traj, cols), b(log, std::vector<std::string>(cols.begin(), cols.begin() + 8));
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

TEST(Identify, RecoversTheLoadFromASimulatedExcitationLog) {
  const IdentifyReport& r = fit();
  std::ostringstream summary;
  print_identification_summary(r, options(), summary);
  std::printf("%s", summary.str().c_str());
  ASSERT_TRUE(r.ok()) << summary.str();
  EXPECT_EQ(r.rows_read, 12500u);
  EXPECT_EQ(r.rows_used, 12500u);
  const load::InertialParameters truth = io::default_load();
  const load::InertialParameters& est = r.result.load;
  // Measured (seed 5): mass 0.0090 %, com 0.0031 mm, I_c 0.77 % (Frobenius), offset within
  // 0.64 mN / 1.0e-5 N·m, cond 4.4. Bounds ≈ 2.5× measured.
  EXPECT_LT(std::abs(est.mass() - truth.mass()) / truth.mass(), 2.5e-4);
  EXPECT_LT((est.com() - truth.com()).norm(), 8e-6);
  EXPECT_LT((est.inertia_com() - truth.inertia_com()).norm() / truth.inertia_com().norm(), 0.02);
  const Vector6d offset = GenerateOptions{}.ft_offset;
  EXPECT_LT((r.result.offset - offset).head<3>().cwiseAbs().maxCoeff(), 1.6e-3);
  EXPECT_LT((r.result.offset - offset).tail<3>().cwiseAbs().maxCoeff(), 2.5e-5);
  EXPECT_TRUE(r.result.data_consistent);
  EXPECT_LT(r.result.condition_number, 10.0);
  EXPECT_LT(r.result.residual_rms.head<3>().maxCoeff(), 0.06);  // sensor σ 0.035 N
  EXPECT_TRUE((r.com_std.array() > 0.0).all() && r.com_std.allFinite());
  EXPECT_TRUE((r.inertia_com_std.array() > 0.0).all() && r.inertia_com_std.allFinite());
  EXPECT_NE(summary.str().find("residual RMS"), std::string::npos);
  EXPECT_NE(summary.str().find("physically consistent"), std::string::npos);
}

TEST(Identify, WrittenLoadSectionParsesBackToTheFit) {
  const IdentifyReport& r = fit();
  ASSERT_TRUE(r.ok());
  const IdentifyOptions o = options();
  const std::string path = temp_path("load.yaml");
  write_load_yaml(r, o, path);
  const io::Config config = io::load_config(path);
  const load::InertialParameters& parsed = config.contact.compensation.load;
  const Vector10d& phi = r.result.load.vector();
  for (int j = 0; j < 10; ++j)
    EXPECT_NEAR(parsed.vector()(j), phi(j), 1e-12 * std::max(std::abs(phi(j)), 1e-3)) << j;
  EXPECT_EQ(config.contact.threshold.load_relative, 0.0);
  for (int j = 0; j < 10; ++j)
    EXPECT_DOUBLE_EQ(config.contact.threshold.load_absolute(j),
                     o.sigma_factor * r.result.phi_std(j))
        << j;
  // Only the load section: everything else keeps its default.
  const io::Config defaults;
  EXPECT_EQ(config.rate, defaults.rate);
  EXPECT_EQ(config.contact.compensation.reading, defaults.contact.compensation.reading);
  std::filesystem::remove(path);
}

TEST(Identify, ALogWithoutRotationIsReportedBadlyConditioned) {
  identification::ExcitationParams p;
  p.max_angle = 0.0;
  p.candidates = 2;
  const identification::ExcitationTrajectory traj(p);
  sim::FtSensorParams sp;
  sp.offset = GenerateOptions{}.ft_offset;
  sim::FtSensor sensor(sp, io::default_load());
  sim::PoseNoise noise(1e-5, 1e-5, 9);
  const std::string path = temp_path("translation_only.csv");
  {
    CsvWriter out(path);
    for (const auto c : kPoseColumns) out.text(c);
    for (const auto c : kWrenchColumns) out.text(c);
    out.end_row();
    for (int k = 0; k <= 500 * traj.duration(); ++k) {
      const trajectory::TrajectoryPoint x = traj.at(k / 500.0);
      const Eigen::Vector3d pos = noise.position(x.p_base);
      const Eigen::Quaterniond q = noise.orientation(x.q_base);
      const Vector6d w = sensor.read(x);
      out.exact(x.t);
      for (const double v : {pos.x(), pos.y(), pos.z(), q.w(), q.x(), q.y(), q.z()}) out.number(v);
      for (int i = 0; i < 6; ++i) out.number(w(i));
      out.end_row();
    }
    out.close();
  }
  const IdentifyReport r = identify(path, IdentifyOptions{});
  std::ostringstream summary;
  print_identification_summary(r, IdentifyOptions{}, summary);
  std::printf("%s", summary.str().c_str());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.result.status == identification::IdentificationStatus::kNotExcited ||
              r.result.status == identification::IdentificationStatus::kIllConditioned);
  EXPECT_NE(summary.str().find("BADLY CONDITIONED"), std::string::npos);
  EXPECT_THROW(load_yaml(r, IdentifyOptions{}), std::logic_error);
  std::filesystem::remove(path);
}

TEST(Identify, MissingWrenchColumnsAreMalformedInput) {
  const std::string path = temp_path("no_wrench.csv");
  {
    CsvWriter out(path);
    for (const auto c : kPoseColumns) out.text(c);
    out.end_row();
    out.close();
  }
  EXPECT_THROW(identify(path, IdentifyOptions{}), CsvError);
  IdentifyOptions bad;
  bad.sigma_factor = 0.0;
  EXPECT_THROW(identify(path, bad), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace loadcomp::cli
