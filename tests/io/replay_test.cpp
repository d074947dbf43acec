#include "loadcomp/io/replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/generate.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::io {
namespace {

using sim::GenerateOptions;
using sim::TrajectoryKind;
using sim::generate_log;

std::string temp_path(const std::string& name) { return loadcomp::test::temp_path("replay_test", name); }

std::string temp_file(const std::string& name, const std::string& contents) {
  const auto path = temp_path(name);
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A pose row of a slow rotation about z and a translation along x: "t,px,py,pz,qw,qx,qy,qz".
std::string pose_row(double t) {
  std::ostringstream s;
  s.precision(17);
  const double angle = 0.3 * t;
  s << t << "," << 0.5 + 0.1 * t << ",0,0.4," << std::cos(angle / 2) << ",0,0,"
    << std::sin(angle / 2);
  return s.str();
}

TEST(Replay, OutputHasOneRowPerInputRowWithTheNamedColumns) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz\n";
  for (int i = 0; i < 1000; ++i) log += pose_row(i * 0.002) + "\n";
  const auto in = temp_file("shape.csv", log), out = temp_path("shape_out.csv");
  const ReplayReport report = replay(in, out);
  EXPECT_EQ(report.rows_read, 1000u);
  EXPECT_EQ(report.rows_written, 1000u);
  EXPECT_EQ(report.rows_rejected(), 0u);
  EXPECT_EQ(report.initializations, 1u);
  const auto lines = read_lines(out);
  ASSERT_EQ(lines.size(), 1001u);
  EXPECT_EQ(lines[0],
            "t,vx,vy,vz,ax,ay,az,wx,wy,wz,dwx,dwy,dwz,vx_std,vy_std,vz_std,ax_std,ay_std,az_std,"
            "wx_std,wy_std,wz_std,dwx_std,dwy_std,dwz_std");
  EXPECT_EQ(lines[2].substr(0, 6), "0.002,");
  // After convergence: v = (0.1, 0, 0) m/s, ω = (0, 0, 0.3) rad/s.
  CsvReader reader(out, {"t", "vx", "vy", "wz", "wx"});
  std::array<double, 5> v{};
  while (reader.next(v)) {}
  EXPECT_NEAR(v[1], 0.1, 1e-3);
  EXPECT_NEAR(v[2], 0.0, 1e-3);
  EXPECT_NEAR(v[3], 0.3, 1e-3);
  EXPECT_NEAR(v[4], 0.0, 1e-3);
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

TEST(Replay, ColumnsAreFoundByNameAmongExtraAndReorderedOnes) {
  std::string plain = "t,px,py,pz,qw,qx,qy,qz\n";
  std::string shuffled = "qz,note,t,qy,py,extra,px,qx,pz,qw\n";
  for (int i = 0; i < 200; ++i) {
    const std::string row = pose_row(i * 0.002);
    plain += row + "\n";
    std::vector<std::string> f;
    std::stringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    // f: t px py pz qw qx qy qz
    shuffled += f[7] + ",hi," + f[0] + "," + f[6] + "," + f[2] + ",42," + f[1] + "," + f[5] +
                "," + f[3] + "," + f[4] + "\n";
  }
  const auto a = temp_file("plain.csv", plain), b = temp_file("shuffled.csv", shuffled);
  const auto a_out = temp_path("plain_out.csv"), b_out = temp_path("shuffled_out.csv");
  replay(a, a_out);
  replay(b, b_out);
  EXPECT_EQ(read_lines(a_out), read_lines(b_out));
  for (const auto& p : {a, b, a_out, b_out}) std::filesystem::remove(p);
}

TEST(Replay, RejectedRowsAreCountedWithTheirLinesAndNotWritten) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz\n";  // line 1
  for (int i = 0; i < 100; ++i) {                // lines 2…101, with bad rows among them
    const double t = i * 0.002;
    if (i == 10) log += "0.02,nan,0,0.4,1,0,0,0\n";            // line 12: non-finite
    else if (i == 20) log += "0.04,0.5,0,0.4,0.9,0,0,0\n";      // line 22: |q| = 0.9
    else if (i == 30) log += "0.0,0.5,0,0.4,1,0,0,0\n";         // line 32: time goes back
    else if (i == 31) log += "0.06,0.5,0,0.4,1,0,0,0\n";        // line 33: time repeats (i=30's)
    else log += pose_row(t) + "\n";
  }
  const auto in = temp_file("rejected.csv", log), out = temp_path("rejected_out.csv");
  const ReplayReport report = replay(in, out);
  EXPECT_EQ(report.rows_read, 100u);
  EXPECT_EQ(report.rows_rejected(), 3u);
  EXPECT_EQ(report.rows_written, 97u);
  auto find = [&](std::string_view reason) -> const RejectedRows* {
    for (const auto& r : report.rejected)
      if (r.reason == reason) return &r;
    return nullptr;
  };
  const RejectedRows* non_finite = find(to_string(Status::kNonFinite));
  const RejectedRows* bad_q = find(to_string(Status::kBadQuaternion));
  const RejectedRows* time = find(to_string(Status::kTimeNotIncreasing));
  ASSERT_TRUE(non_finite && bad_q && time);
  EXPECT_EQ(non_finite->first_lines, std::vector<std::uint64_t>{12});
  EXPECT_EQ(bad_q->first_lines, std::vector<std::uint64_t>{22});
  EXPECT_EQ(time->first_lines, std::vector<std::uint64_t>{32});
  // Line 33 (t = 0.06 after t = 0.058) is accepted: only line 32 went back in time.

  const auto lines = read_lines(out);
  ASSERT_EQ(lines.size(), 98u);
  for (const auto& line : lines) {
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    EXPECT_EQ(line.find("inf"), std::string::npos) << line;
  }
  std::ostringstream summary;
  print_summary(report, summary);
  EXPECT_NE(summary.str().find("quaternion not unit"), std::string::npos) << summary.str();
  EXPECT_NE(summary.str().find("(line 22)"), std::string::npos) << summary.str();
  std::filesystem::remove(in);
  std::filesystem::remove(out);
}

TEST(Replay, MalformedRowThrowsNamingTheLineAndLeavesNoOutput) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz\n";
  for (int i = 0; i < 10000; ++i) log += (i == 9000 ? std::string("0.5,0.5,0,oops,1,0,0,0")
                                                    : pose_row(i * 0.002)) + "\n";
  const auto in = temp_file("malformed.csv", log), out = temp_path("malformed_out.csv");
  try {
    replay(in, out);
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 9002u);
    EXPECT_EQ(e.column(), "pz");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}

TEST(Replay, MissingColumnThrowsNamingIt) {
  const auto in = temp_file("missing.csv", "t,px,py,pz,qw,qx,qy\n0,0,0,0,1,0,0\n");
  const auto out = temp_path("missing_out.csv");
  try {
    replay(in, out);
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.column(), "qz");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}

/// A minimum-jerk log with the wrench columns (default: 1 s rest, untared sensor).
std::string contact_log(const std::string& name, GenerateOptions gen = {}) {
  gen.seconds = 6.0;
  const auto log = temp_path(name);
  generate_log(gen, log);
  return log;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  return fields;
}

TEST(Replay, TheReferenceColumnsFeedTheServoModelWhenItIsEnabled) {
  // ref_* = the pose 10 ms later (a reference ahead of the robot); row 51's reference is unusable.
  std::string text = "t,px,py,pz,qw,qx,qy,qz,ref_px,ref_py,ref_pz,ref_qw,ref_qx,ref_qy,ref_qz\n";
  for (int k = 0; k < 200; ++k) {
    const std::string ahead = pose_row(k * 0.002 + 0.01);
    text += pose_row(k * 0.002) + "," +
            (k == 50 ? std::string("0,0,0,0,0,0,0") : ahead.substr(ahead.find(',') + 1)) + "\n";
  }
  const auto log = temp_file("servo.csv", text), out = temp_path("servo_out.csv");
  ReplayOptions options;
  options.differentiator.servo.enabled = true;
  const ReplayReport with = replay(log, out, options);
  EXPECT_TRUE(with.references);
  EXPECT_EQ(with.references_ignored, 1u);
  EXPECT_EQ(with.rows_written, 200u);
  options.differentiator.servo.enabled = false;
  const ReplayReport without = replay(log, out, options);
  EXPECT_FALSE(without.references);
  EXPECT_EQ(without.references_ignored, 0u);

  // Enabled, a log without the columns is refused naming them.
  const auto bare = temp_file("servo_bare.csv", "t,px,py,pz,qw,qx,qy,qz\n" + pose_row(0.0) + "\n");
  options.differentiator.servo.enabled = true;
  try {
    replay(bare, out, options);
    ADD_FAILURE() << "accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("differentiator.servo.enabled"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ref_px"), std::string::npos) << e.what();
  }
  for (const auto& path : {log, out, bare}) std::filesystem::remove(path);
}

/// RMS of ‖â − a‖ after 1.5 s: the replay's output against the log's truth columns.
double acceleration_rms(const std::string& log, const std::string& out) {
  const std::vector<std::string> in = read_lines(log), res = read_lines(out);
  const std::vector<std::string> in_head = split(in[0]), out_head = split(res[0]);
  const auto column = [](const std::vector<std::string>& head, const std::string& name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  double sum = 0.0;
  int n = 0;
  for (std::size_t row = 1; row < in.size(); ++row) {
    const std::vector<std::string> a = split(in[row]), b = split(res[row]);
    if (std::stod(a[0]) < 1.5) continue;
    for (const char* axis : {"x", "y", "z"}) {
      const double e = std::stod(b[column(out_head, std::string("a") + axis)]) -
                       std::stod(a[column(in_head, std::string("true_a") + axis)]);
      sum += e * e;
    }
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(Replay, TheImuColumnsAreFusedUnlessTheConfigurationSaysOtherwise) {
  GenerateOptions gen;
  gen.seconds = 8.0;
  gen.imu = true;
  const auto log = temp_path("imu.csv"), out = temp_path("imu_out.csv");
  generate_log(gen, log);
  ReplayOptions options;
  options.differentiator = estimation::PoseDifferentiatorParams::paper();  // the IMU takes the eskf
  const ReplayReport fused = replay(log, out, options);
  EXPECT_TRUE(fused.imu);
  EXPECT_TRUE(fused.imu_from_columns);
  EXPECT_EQ(fused.imu_ignored, 0u);
  const double a_fused = acceleration_rms(log, out);
  options.imu_from_columns = false;  // `differentiator.imu.enabled: false`
  const ReplayReport plain = replay(log, out, options);
  EXPECT_FALSE(plain.imu);
  const double a_plain = acceleration_rms(log, out);
  EXPECT_LT(a_fused, 0.3 * a_plain) << a_fused << " against " << a_plain;

  // Enabled, a log without the columns is refused naming them.
  const auto bare = temp_file("imu_bare.csv", "t,px,py,pz,qw,qx,qy,qz\n" + pose_row(0.0) + "\n");
  options.differentiator.imu.enabled = true;
  options.differentiator.angular.filter = estimation::AngularFilter::kEskf;
  try {
    replay(bare, out, options);
    ADD_FAILURE() << "accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("differentiator.imu.enabled"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("imu_gx"), std::string::npos) << e.what();
  }
  for (const auto& path : {log, out, bare}) std::filesystem::remove(path);
}

TEST(ReplayContact, WritesEveryContactColumnAndNearZeroContactInFreeMotion) {
  const auto log = contact_log("contact.csv"), out = temp_path("contact_out.csv");
  const ReplayReport report = replay(log, out);  // default options: the paper's cylinder
  EXPECT_TRUE(report.contact);
  EXPECT_EQ(report.rows_written, 3000u);
  EXPECT_TRUE(report.offset_known);
  EXPECT_NEAR(report.offset_time, 0.5, 0.05);
  EXPECT_LT((report.offset - GenerateOptions{}.ft_offset).head<3>().cwiseAbs().maxCoeff(), 0.02);

  const auto lines = read_lines(out);
  ASSERT_EQ(lines.size(), 3001u);
  const auto header = split(lines[0]);
  ASSERT_EQ(header.size(), 25u + 30u + 2u);
  EXPECT_EQ(header[25], "nc_fx");
  for (const char* name : {"contact_fx", "filtered_ty", "threshold_tz", "human_fx", "human_tz",
                           "saturated", "offset_ready"})
    EXPECT_NE(std::find(header.begin(), header.end(), name), header.end()) << name;
  for (const auto& line : lines) {
    ASSERT_EQ(line.find("nan"), std::string::npos) << line;
    ASSERT_EQ(line.find("inf"), std::string::npos) << line;
  }

  CsvReader reader(out, {"t", "offset_ready", "contact_fx", "contact_fy", "contact_fz",
                         "contact_tx", "contact_ty", "contact_tz", "human_fx", "human_tz",
                         "nc_fz", "saturated"});
  std::array<double, 12> v{};
  Vector6d sum_sq = Vector6d::Zero();
  int n = 0, before = 0;
  while (reader.next(v)) {
    EXPECT_EQ(v[11], 0.0);
    if (v[1] == 0.0) {  // before the offset: zero outputs, nc computed (≈ +m·g at rest)
      ++before;
      for (int i = 2; i < 10; ++i) ASSERT_EQ(v[i], 0.0);
      if (v[0] > 0.1) {
        EXPECT_NEAR(v[10], 1.042 * 9.81, 0.5);
      }
      continue;
    }
    for (int i = 0; i < 6; ++i) sum_sq(i) += v[2 + i] * v[2 + i];
    ++n;
    ASSERT_EQ(v[8], 0.0) << "t = " << v[0];  // no false detection with exact parameters
    ASSERT_EQ(v[9], 0.0) << "t = " << v[0];
  }
  EXPECT_EQ(static_cast<std::uint64_t>(before), report.rows_before_offset);
  const Vector6d rms = (sum_sq / n).cwiseSqrt();
  EXPECT_LT(rms.head<3>().maxCoeff(), 0.2) << rms.transpose();  // free-motion test: ≈ 0.14 N
  EXPECT_LT(rms.tail<3>().maxCoeff(), 0.008) << rms.transpose();
  std::filesystem::remove(log);
  std::filesystem::remove(out);
}

TEST(ReplayContact, PartialWrenchColumnsAreAnErrorNamingTheMissingOne) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz,fx,fy,fz,tx,tz\n";
  for (int i = 0; i < 10; ++i) log += pose_row(i * 0.002) + ",0,0,10,0,0\n";
  const auto in = temp_file("partial.csv", log), out = temp_path("partial_out.csv");
  try {
    replay(in, out);
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.column(), "ty");
    EXPECT_EQ(e.line(), 1u);
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}

TEST(ReplayContact, MovingOffsetWindowIsRefusedWithAClearMessage) {
  GenerateOptions gen;
  gen.trajectory = TrajectoryKind::kSinusoid;
  gen.rest = 0.0;
  const auto log = contact_log("moving.csv", gen), out = temp_path("moving_out.csv");
  try {
    replay(log, out);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("needs the robot at rest"), std::string::npos) << what;
    EXPECT_NE(what.find("for the first 0.6 s"), std::string::npos) << what;
    EXPECT_NE(what.find("exceeded contact.offset.max_speed = 0.01 m/s"), std::string::npos)
        << what;
    EXPECT_NE(what.find("contact.offset.mode to tare or fixed"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(out));

  // A push: the motion limits relaxed, the residual's drift over the window gives it away.
  gen = GenerateOptions{};
  gen.push_every = 4.0;  // the first push starts at rest + ramp = 2 s
  const auto pushed = contact_log("pushed.csv", gen);
  ReplayOptions late;
  late.contact.offset_estimation.duration = 2.6;
  late.contact.offset_estimation.max_speed = 10.0;
  late.contact.offset_estimation.max_acceleration = 100.0;
  late.contact.offset_estimation.max_angular_speed = 10.0;
  late.contact.offset_estimation.max_angular_acceleration = 100.0;
  try {
    replay(pushed, out, late);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the largest change of a fifth's mean of the fx residual"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("exceeded contact.offset.max_residual_drift[0] = 0.1"),
              std::string::npos)
        << e.what();
  }

  // The same moving log is fine when the offset is given (fixed) or the sensor was tared.
  ReplayOptions fixed;
  fixed.contact.offset_mode = contact::OffsetMode::kFixed;
  fixed.contact.compensation.offset = GenerateOptions{}.ft_offset;
  EXPECT_EQ(replay(log, out, fixed).rows_before_offset, 0u);
  ReplayOptions tare;
  tare.contact.offset_mode = contact::OffsetMode::kTare;
  EXPECT_EQ(replay(log, out, tare).rows_written, 3000u);
  for (const auto& p : {log, pushed, out}) std::filesystem::remove(p);
}

// ---------------------------------------------------------------------------------------------
// Logs from real robots: units, rate, plausibility, restarts.

/// A pose log of n rows dt apart (pose_row: vx = 0.1 m/s, ω = 0.3 rad/s about z); t and the
/// position multiplied by t_unit and p_unit (1000: ms, mm).
std::string pose_log(int n, double dt, double t_unit = 1.0, double p_unit = 1.0) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz\n";
  for (int i = 0; i < n; ++i) {
    const double t = i * dt, angle = 0.3 * t;
    std::ostringstream s;
    s.precision(17);
    s << t * t_unit << "," << (0.5 + 0.1 * t) * p_unit << ",0," << 0.4 * p_unit << ","
      << std::cos(angle / 2) << ",0,0," << std::sin(angle / 2) << "\n";
    log += s.str();
  }
  return log;
}

/// Column `name` of every data row of a replay output.
std::vector<double> column(const std::string& path, const std::string& name) {
  const auto lines = read_lines(path);
  const auto header = split(lines.at(0));
  const auto k = static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                          header.begin());
  std::vector<double> values;
  for (std::size_t i = 1; i < lines.size(); ++i) values.push_back(std::stod(split(lines[i]).at(k)));
  return values;
}

TEST(ReplayRealLogs, HeaderOnlyLogIsMalformedAndLeavesNoOutput) {
  const auto in = temp_file("header_only.csv", "t,px,py,pz,qw,qx,qy,qz\n");
  const auto out = temp_path("header_only_out.csv");
  try {
    replay(in, out);
    FAIL() << "a header-only log was accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("no data rows"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove(in);
}

TEST(ReplayRealLogs, RateMismatchIsRefusedUnlessAdaptedAndAdaptingEqualsConfiguringIt) {
  const auto in = temp_file("250hz.csv", pose_log(1000, 0.004));
  const auto out = temp_path("250hz_out.csv"), configured = temp_path("250hz_configured.csv");
  try {
    replay(in, out);  // configured for 500 Hz
    FAIL() << "a 250 Hz log replayed at 500 Hz";
  } catch (const RateMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("the log's rate is 250 Hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the configured rate 500 Hz"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));

  ReplayOptions adapt;
  adapt.adapt_rate = true;
  const ReplayReport adapted = replay(in, out, adapt);
  EXPECT_TRUE(adapted.rate_adapted);
  EXPECT_NEAR(adapted.measured_rate, 250.0, 1e-6);
  EXPECT_DOUBLE_EQ(adapted.configured_rate, 500.0);
  ReplayOptions at_250;
  at_250.differentiator.nominal_dt = 1.0 / 250.0;
  at_250.contact.low_pass.sample_rate = 250.0;
  const ReplayReport direct = replay(in, configured, at_250);
  EXPECT_FALSE(direct.rate_adapted);
  for (const char* name : {"t", "vx", "ax", "wz", "ax_std"}) {
    const auto expected = column(configured, name), got = column(out, name);
    ASSERT_EQ(expected.size(), got.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_NEAR(got[i], expected[i], 1e-9 + 1e-7 * std::abs(expected[i])) << name << " row " << i;
  }
  EXPECT_NEAR(column(out, "vx").back(), 0.1, 1e-3);

  // Within the tolerance: no refusal, nothing adapted.
  ReplayOptions loose;
  loose.rate_tolerance = 1.5;
  EXPECT_FALSE(replay(in, out, loose).rate_adapted);
  for (const auto& p : {in, out, configured}) std::filesystem::remove(p);
}

TEST(ReplayRealLogs, MillisecondsAndMillimetresAreConvertedAtTheEdge) {
  const auto si = temp_file("si.csv", pose_log(1500, 0.002));
  const auto ms_mm = temp_file("ms_mm.csv", pose_log(1500, 0.002, 1e3, 1e3));
  const auto si_out = temp_path("si_out.csv"), ms_mm_out = temp_path("ms_mm_out.csv");
  // Read as seconds, millisecond timestamps are a 0.5 Hz log, and the message says so.
  try {
    replay(ms_mm, ms_mm_out);
    FAIL() << "millisecond timestamps read as seconds";
  } catch (const RateMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("read as ms, the t column gives 500 Hz"),
              std::string::npos) << e.what();
  }
  replay(si, si_out);
  ReplayOptions units;
  units.log.time_scale = 1e-3;
  units.log.position_scale = 1e-3;
  const ReplayReport report = replay(ms_mm, ms_mm_out, units);
  EXPECT_NEAR(report.measured_rate, 500.0, 1e-6);
  EXPECT_TRUE(report.implausible.empty());
  for (const char* name : {"t", "vx", "ax", "wz", "vx_std"}) {
    const auto expected = column(si_out, name), got = column(ms_mm_out, name);
    ASSERT_EQ(expected.size(), got.size());
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_NEAR(got[i], expected[i], 1e-9 + 1e-6 * std::abs(expected[i])) << name << " row " << i;
  }
  for (const auto& p : {si, ms_mm, si_out, ms_mm_out}) std::filesystem::remove(p);
}

TEST(ReplayRealLogs, MillimetresReadAsMetresAreImplausible) {
  const auto in = temp_file("mm.csv", pose_log(1500, 0.002, 1.0, 1e3));
  const auto out = temp_path("mm_out.csv");
  const ReplayReport report = replay(in, out);  // 0.1 m/s becomes 100 m/s
  const auto speed = std::find_if(report.implausible.begin(), report.implausible.end(),
                                  [](const ImplausibleRows& r) { return r.what == "|v| > max_speed"; });
  ASSERT_NE(speed, report.implausible.end());
  const ImplausibleRows& r = *speed;
  EXPECT_DOUBLE_EQ(r.limit, 10.0);
  EXPECT_NEAR(r.worst, 100.0, 5.0);
  EXPECT_GT(r.count, 1000u);
  EXPECT_GE(r.first_line, 52u);  // after the 0.1 s start-up
  std::ostringstream summary;
  print_summary(report, summary);
  EXPECT_NE(summary.str().find("IMPLAUSIBLE"), std::string::npos) << summary.str();
  for (const auto& p : {in, out}) std::filesystem::remove(p);
}

/// A generated log (pose, F/T reading, IMU) with, as the reference sent, the pose three rows
/// later, written in `format`: its names, t and positions in its units, its orientation columns.
std::string log_in_format(const std::string& name, const LogFormat& format) {
  const std::string generated = temp_path(name + ".generated.csv");
  GenerateOptions gen;
  gen.seconds = 3.0;
  gen.imu = true;
  generate_log(gen, generated);
  std::vector<std::string> names(kPoseColumns.begin(), kPoseColumns.end());
  names.insert(names.end(), kWrenchColumns.begin(), kWrenchColumns.end());
  names.insert(names.end(), kImuColumns.begin(), kImuColumns.end());
  std::vector<std::array<double, 20>> rows;
  {
    CsvReader reader(generated, names);
    for (std::array<double, 20> row{}; reader.next(row);) rows.push_back(row);
  }
  std::filesystem::remove(generated);

  std::vector<std::string> header = format.pose_columns();
  for (const auto& group : {format.columns_of(kWrenchColumns), format.reference_columns(),
                            format.columns_of(kImuColumns)})
    header.insert(header.end(), group.begin(), group.end());
  const std::string path = temp_path(name);
  CsvWriter out(path, header);
  const auto pose = [&](const std::array<double, 20>& row) {
    for (int i = 1; i < 4; ++i) out.exact(row[i] / format.position_scale);
    const Eigen::Quaterniond q(row[4], row[5], row[6], row[7]);
    if (format.orientation == LogOrientation::kQuaternion) {
      for (int i = 4; i < 8; ++i) out.exact(row[i]);
      return;
    }
    const double unit = format.orientation == LogOrientation::kZyxDegrees ? M_PI / 180.0 : 1.0;
    for (const double angle : math::zyx_angles(q)) out.exact(angle / unit);
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out.exact(rows[k][0] / format.time_scale);
    pose(rows[k]);
    for (int i = 8; i < 14; ++i) out.exact(rows[k][i]);
    pose(rows[std::min(k + 3, rows.size() - 1)]);
    for (int i = 14; i < 20; ++i) out.exact(rows[k][i]);
    out.end_row();
  }
  out.close();
  return path;
}

TEST(ReplayRealLogs, KukaAndAbbLogsReplayAsTheSameLogInLoadcompsColumns) {
  // Every input group at once: pose, wrench, reference (servo model) and IMU.
  ReplayOptions options;
  options.differentiator.servo.enabled = true;
  const auto plain = log_in_format("format_loadcomp.csv", LogFormat{});
  const auto plain_out = temp_path("format_loadcomp_out.csv");
  const ReplayReport expected = replay(plain, plain_out, options);
  ASSERT_TRUE(expected.contact && expected.references && expected.imu);
  EXPECT_EQ(expected.references_ignored, 0u);
  const std::vector<std::string> header = split(read_lines(plain_out).at(0));

  LogFormat kuka_ms = LogFormat::preset("kuka");
  kuka_ms.time_scale = 1e-3;
  LogFormat kuka_rad = LogFormat::preset("kuka");
  kuka_rad.orientation = LogOrientation::kZyxRadians;
  for (const auto& [name, format] : {std::pair{"kuka_ms", kuka_ms}, std::pair{"kuka_rad", kuka_rad},
                                     std::pair{"abb", LogFormat::preset("abb")}}) {
    const auto in = log_in_format(std::string("format_") + name + ".csv", format);
    const auto out = temp_path(std::string("format_") + name + "_out.csv");
    // Read with loadcomp's names, the log has no `px`: the error names the preset it matches.
    try {
      replay(in, out, options);
      ADD_FAILURE() << name << " read with loadcomp's names";
    } catch (const CsvError& e) {
      const std::string preset = name == std::string("abb") ? "abb" : "kuka";
      EXPECT_NE(std::string(e.what()).find("column 'px': required column missing from the header; "
                                           "the header has the " + preset + " format's pose "
                                           "columns (log.format: " + preset + ", --log-format " +
                                           preset + ")"),
                std::string::npos) << e.what();
    }
    options.log = format;
    const ReplayReport report = replay(in, out, options);
    EXPECT_EQ(report.rows_written, expected.rows_written) << name;
    EXPECT_TRUE(report.contact && report.references && report.imu) << name;
    EXPECT_EQ(report.references_ignored, 0u);
    EXPECT_EQ(report.columns.at(1), format.column("px")) << name;
    EXPECT_EQ(report.columns.size(), expected.columns.size() - (name == std::string("abb") ? 0 : 2));
    ASSERT_EQ(split(read_lines(out).at(0)), header);
    for (const std::string& c : header) {
      const auto want = column(plain_out, c), got = column(out, c);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < got.size(); ++i)
        ASSERT_NEAR(got[i], want[i], 1e-9 + 1e-7 * std::abs(want[i])) << name << " " << c << " row " << i;
    }
    options.log = LogFormat{};
    for (const auto& p : {in, out}) std::filesystem::remove(p);
  }
  for (const auto& p : {plain, plain_out}) std::filesystem::remove(p);
}

TEST(ReplayRealLogs, OrientationJumpIsCountedAtItsLine) {
  std::string log = "t,px,py,pz,qw,qx,qy,qz\n";
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.002;
    // From row 600 (line 602) on, a 90° rotation about x more: one jump, then smooth again.
    log += i < 600 ? pose_row(t) + "\n"
                   : std::to_string(t) + ",0.5,0,0.4,0.70710678118654757,0.70710678118654757,0,0\n";
  }
  const auto in = temp_file("jump.csv", log), out = temp_path("jump_out.csv");
  const ReplayReport report = replay(in, out);
  const auto jump = std::find_if(report.implausible.begin(), report.implausible.end(),
                                 [](const ImplausibleRows& r) {
                                   return r.what == "orientation step > max_orientation_step";
                                 });
  ASSERT_NE(jump, report.implausible.end());
  EXPECT_EQ(jump->count, 1u);
  EXPECT_EQ(jump->first_line, 602u);
  EXPECT_NEAR(jump->worst, M_PI / 2, 0.05);
  // A log without the jump has none.
  const auto smooth = temp_file("smooth.csv", pose_log(1000, 0.002));
  EXPECT_TRUE(replay(smooth, out).implausible.empty());
  for (const auto& p : {in, out, smooth}) std::filesystem::remove(p);
}

TEST(ReplayRealLogs, RestartTimesAndTheRejectedShareAreReported) {
  // Two logs one after the other: the second's times go back (rejected until they pass the
  // first's end), then a 1 s gap restarts the filters.
  std::string log = pose_log(500, 0.002);
  const std::string second = pose_log(500, 0.002);
  log += second.substr(second.find('\n') + 1);
  for (int i = 0; i < 100; ++i) log += pose_row(2.0 + i * 0.002) + "\n";
  const auto in = temp_file("concatenated.csv", log), out = temp_path("concatenated_out.csv");
  const ReplayReport report = replay(in, out);
  EXPECT_EQ(report.rows_read, 1100u);
  EXPECT_EQ(report.rows_rejected(), 500u);
  EXPECT_NEAR(report.pose_rejected_share(), 500.0 / 1100.0, 1e-12);
  EXPECT_EQ(report.initializations, 2u);
  ASSERT_EQ(report.restart_times.size(), 1u);
  EXPECT_DOUBLE_EQ(report.restart_times[0], 2.0);
  std::ostringstream summary;
  print_summary(report, summary);
  EXPECT_NE(summary.str().find("restarts at t = 2 s"), std::string::npos) << summary.str();
  for (const auto& p : {in, out}) std::filesystem::remove(p);
}

}  // namespace
}  // namespace loadcomp::io
