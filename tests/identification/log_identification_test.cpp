// Identification from a log: recovers the load from a simulated log at the paper's noise
// levels, writes a `load` section that io::parse_config reads back to the fit, and refuses a log
// without rotation or without the wrench columns.

#include "loadcomp/identification/log_identification.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "loadcomp/identification/excitation.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/generate.hpp"
#include "mounting.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::identification {
namespace {

using test::mounting;

using io::CsvWriter;
using io::LogFormat;
using io::kPoseColumns;
using io::kWrenchColumns;
using sim::GenerateOptions;
using sim::TrajectoryKind;
using sim::generate_log;

std::string temp_path(const std::string& name) { return loadcomp::test::temp_path("identify_test", name); }

/// generate --trajectory excitation --seconds 25 --rest 1 --seed SEED with the mounting and the
/// paper's noise (pose 10 µm / 1e-5 rad, F/T 0.03 N / 8e-4 N·m and the Mini45's quantisation).
GenerateOptions excitation(std::uint64_t seed) {
  GenerateOptions g;
  g.trajectory = TrajectoryKind::kExcitation;
  g.seconds = 25.0;
  g.rest = 1.0;
  g.flange_to_sensor = mounting();
  g.seed = seed;
  return g;
}

/// The log of excitation(5), once.
const std::string& excitation_log() {
  static const std::string path = [] {
    const std::string p = temp_path("excitation_log.csv");
    generate_log(excitation(5), p);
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
  static const IdentifyReport report = identify_log(excitation_log(), options());
  return report;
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
  const Vector6d offset = GenerateOptions{}.ft_offset;
  std::printf("errors: mass %.2g %%, com %.2g mm, I_c %.2g %%, offset %.2g N / %.2g N·m\n",
              100.0 * std::abs(est.mass() - truth.mass()) / truth.mass(),
              1e3 * (est.com() - truth.com()).norm(),
              100.0 * (est.inertia_com() - truth.inertia_com()).norm() / truth.inertia_com().norm(),
              (r.result.offset - offset).head<3>().cwiseAbs().maxCoeff(),
              (r.result.offset - offset).tail<3>().cwiseAbs().maxCoeff());
  // Measured (seed 5, the default differentiator's smoother, the weights from the rest): mass
  // 0.0061 %, com 0.0021 mm, I_c 0.36 % (Frobenius), offset within 0.47 mN / 9.8e-6 N·m, cond
  // 4.4. Bounds ≈ 2–2.5× measured.
  EXPECT_LT(std::abs(est.mass() - truth.mass()) / truth.mass(), 1.3e-4);
  EXPECT_LT((est.com() - truth.com()).norm(), 5e-6);
  EXPECT_LT((est.inertia_com() - truth.inertia_com()).norm() / truth.inertia_com().norm(), 0.009);
  EXPECT_LT((r.result.offset - offset).head<3>().cwiseAbs().maxCoeff(), 1.0e-3);
  EXPECT_LT((r.result.offset - offset).tail<3>().cwiseAbs().maxCoeff(), 2.5e-5);
  EXPECT_TRUE(r.result.data_consistent);
  EXPECT_LT(r.result.condition_number, 10.0);
  EXPECT_LT(r.result.residual_rms.head<3>().maxCoeff(), 0.06);  // sensor σ 0.035 N
  EXPECT_TRUE((r.derived.com.array() > 0.0).all() && r.derived.com.allFinite());
  EXPECT_TRUE((r.derived.inertia_com.array() > 0.0).all() && r.derived.inertia_com.allFinite());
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
  ExcitationParams p;
  p.max_angle = 0.0;
  p.candidates = 2;
  const ExcitationTrajectory traj(p);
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
  const IdentifyReport r = identify_log(path, IdentifyOptions{});
  std::ostringstream summary;
  print_identification_summary(r, IdentifyOptions{}, summary);
  std::printf("%s", summary.str().c_str());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.result.status == IdentificationStatus::kNotExcited ||
              r.result.status == IdentificationStatus::kIllConditioned);
  EXPECT_NE(summary.str().find("BADLY CONDITIONED"), std::string::npos);
  EXPECT_THROW(load_yaml(r, IdentifyOptions{}), std::logic_error);
  std::filesystem::remove(path);
}

TEST(Identify, AKukaLogInMillimetresAndDegreesGivesTheSameFit) {
  LogFormat kuka = LogFormat::preset("kuka");
  kuka.time_scale = 1e-3;
  const std::string path = temp_path("excitation_kuka.csv");
  {
    std::vector<std::string> names(kPoseColumns.begin(), kPoseColumns.end());
    names.insert(names.end(), kWrenchColumns.begin(), kWrenchColumns.end());
    io::CsvReader in(excitation_log(), names);
    std::vector<std::string> header = kuka.pose_columns();
    for (const auto c : kWrenchColumns) header.emplace_back(c);
    CsvWriter out(path, header);
    for (std::array<double, 14> v{}; in.next(v);) {
      out.exact(v[0] * 1e3);
      for (int i = 1; i < 4; ++i) out.exact(v[i] * 1e3);
      const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
      for (const double angle : math::zyx_angles(q)) out.exact(angle * 180.0 / M_PI);
      for (int i = 8; i < 14; ++i) out.exact(v[i]);
      out.end_row();
    }
    out.close();
  }
  IdentifyOptions o = options();
  EXPECT_THROW(identify_log(path, o), io::CsvError);
  o.log = kuka;
  const IdentifyReport r = identify_log(path, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.rows_used, fit().rows_used);
  // The same fit: measured within 1e-10 (relative) of the fit of the log in loadcomp's columns.
  const Vector10d& want = fit().result.load.vector();
  for (int j = 0; j < 10; ++j)
    EXPECT_NEAR(r.result.load.vector()(j), want(j), 1e-9 * std::max(std::abs(want(j)), 1e-3)) << j;
  std::filesystem::remove(path);
}

TEST(Identify, TheWeightsComeFromTheLogsFirstRest) {
  // The Mini45 log: its rest (the 1 s before the motion and the first 0.07 s of its fade-in,
  // 536 rows) gives the twin's σ, √(σ_n² + Δ²/12) = 0.0350 N, 8.9e-4 N·m. Measured 0.031–0.039
  // N and 8.7–8.8e-4 N·m: ~5 % is the spread of a σ from 536 rows, more for forces quantised
  // to 2 σ_n. Relative weights that close are as good as exact.
  const IdentifyReport& mini45 = fit();
  EXPECT_NE(mini45.reading_std_source.find("the rest window 0 .. 1.0"), std::string::npos)
      << mini45.reading_std_source;
  for (int i = 0; i < 6; ++i) {
    const double expected = i < 3 ? 0.0350 : 8.87e-4;
    EXPECT_NEAR(mini45.reading_std(i), expected, 0.2 * expected) << i;
  }
  // A large sensor's noise, 0.2 N and 0.01 N·m: measured, the variance factor is about 1, and
  // the fit has the σ it claims; the Mini45's weights would claim it 30 times too noisy.
  GenerateOptions g = excitation(6);
  g.ft_noise_std << 0.2, 0.2, 0.2, 0.01, 0.01, 0.01;
  const std::string path = temp_path("large_sensor.csv");
  generate_log(g, path);
  const IdentifyReport measured = identify_log(path, options());
  IdentifyOptions mini45_weights = options();
  mini45_weights.reading_std_from_rest = false;
  const IdentifyReport assumed = identify_log(path, mini45_weights);
  ASSERT_TRUE(measured.ok() && assumed.ok());
  std::printf("large sensor: weights' sigma %s; variance factor %.3g (Mini45 weights: %.3g); "
              "mass error %.3g sigma\n",
              [&] {
                static char b[128];
                std::snprintf(b, sizeof b, "%.3g %.3g %.3g N, %.3g %.3g %.3g N m",
                              measured.reading_std(0), measured.reading_std(1),
                              measured.reading_std(2), measured.reading_std(3),
                              measured.reading_std(4), measured.reading_std(5));
                return b;
              }(),
              measured.result.variance_factor, assumed.result.variance_factor,
              std::abs(measured.result.load.mass() - io::default_load().mass()) /
                  measured.result.phi_std(0));
  // Measured 0.199–0.212 N, 0.0091–0.0104 N·m; variance factor 1.03 against 79.7.
  for (int i = 0; i < 6; ++i) {
    const double expected = i < 3 ? 0.2 : 0.01;
    EXPECT_NEAR(measured.reading_std(i), expected, 0.2 * expected) << i;
  }
  EXPECT_NEAR(measured.result.variance_factor, 1.0, 0.15);
  EXPECT_GT(assumed.result.variance_factor, 30.0);
  EXPECT_EQ(assumed.reading_std_source, "--reading-std");
  EXPECT_LT(std::abs(measured.result.load.mass() - io::default_load().mass()),
            3.0 * measured.result.phi_std(0));
  // No rest at the start: the default weights, and the summary says why.
  g.rest = 0.0;
  generate_log(g, path);
  const IdentifyReport no_rest = identify_log(path, options());
  EXPECT_EQ(no_rest.reading_std, IdentificationParams{}.reading_std);
  EXPECT_NE(no_rest.reading_std_source.find("the default (an ATI Mini45's): the log starts with"),
            std::string::npos) << no_rest.reading_std_source;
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
  EXPECT_THROW(identify_log(path, IdentifyOptions{}), io::CsvError);
  IdentifyOptions bad;
  bad.sigma_factor = 0.0;
  EXPECT_THROW(identify_log(path, bad), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace loadcomp::identification
