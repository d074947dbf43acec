#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/cli/identify.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "loadcomp/cli/csv.hpp"
#include "loadcomp/cli/replay.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::cli {

namespace {

/// printf into a std::string (the summaries are tables of numbers).
[[gnu::format(printf, 1, 2)]] std::string fmt(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return std::string(buffer, static_cast<std::size_t>(std::clamp(n, 0, 511)));
}

/// The shortest text that reads back to x.
std::string exact(double x) {
  char buffer[kMaxNumberChars];
  return std::string(buffer, format_exact(x, buffer));
}

constexpr std::array<const char*, 10> kPhiNames = {"m",   "m*cx", "m*cy", "m*cz", "Ixx",
                                                   "Ixy", "Ixz",  "Iyy",  "Iyz",  "Izz"};
constexpr std::array<const char*, 10> kPhiUnits = {
    "kg", "kg m", "kg m", "kg m", "kg m^2", "kg m^2", "kg m^2", "kg m^2", "kg m^2", "kg m^2"};
constexpr std::array<const char*, 6> kOffsetNames = {"Fo_x", "Fo_y", "Fo_z",
                                                     "To_x", "To_y", "To_z"};
constexpr std::array<const char*, 6> kInertiaKeys = {"xx", "xy", "xz", "yy", "yz", "zz"};
constexpr std::array<const char*, 6> kAxisNames = {"fx", "fy", "fz", "tx", "ty", "tz"};

/// xx, xy, xz, yy, yz, zz of a symmetric tensor.
Vector6d upper(const Eigen::Matrix3d& I) {
  return (Vector6d() << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)).finished();
}

/// [c (3), I_c upper (6)] of Φ: c = h/m, I_c = I_s − (‖h‖²·1 − h·hᵀ)/m.
Eigen::Matrix<double, 9, 1> derived(const Vector10d& phi) {
  const double m = phi(0);
  const Eigen::Vector3d h = phi.segment<3>(1);
  const Eigen::Matrix3d I_c =
      load::InertialParameters::inertia_matrix(phi) -
      (h.squaredNorm() * Eigen::Matrix3d::Identity() - h * h.transpose()) / m;
  Eigen::Matrix<double, 9, 1> out;
  out << h / m, upper(I_c);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// excite

void ExciteOptions::validate() const {
  excitation.validate();
  require_pose(flange_to_sensor, "flange_to_sensor");
  require_positive(rate, "rate");
  require(excitation.duration * rate <= 1e8, "rate", "more than 1e8 rows");
}

ExciteReport write_excitation(const ExciteOptions& options, const std::string& out_path) {
  options.validate();
  const identification::ExcitationTrajectory traj(options.excitation);
  const Eigen::Quaterniond q_fs = options.flange_to_sensor.q.normalized();
  const Eigen::Matrix3d R_fs = q_fs.toRotationMatrix();
  const Eigen::Vector3d p_sf = -(R_fs.transpose() * options.flange_to_sensor.p);  // sensor axes

  ExciteReport report;
  report.excitation = traj.report();
  report.duration = traj.duration();
  report.rows = static_cast<std::uint64_t>(std::llround(traj.duration() * options.rate)) + 1;
  const double inf = std::numeric_limits<double>::infinity();
  report.sensor_min = report.flange_min = Eigen::Vector3d::Constant(inf);
  report.sensor_max = report.flange_max = Eigen::Vector3d::Constant(-inf);

  CsvWriter out(out_path);
  for (const auto name : kPoseColumns) out.text(name);
  for (const auto name : kExcitationRateColumns) out.text(name);
  out.end_row();
  for (std::uint64_t i = 0; i < report.rows; ++i) {
    const double t = std::min(static_cast<double>(i) / options.rate, traj.duration());
    const trajectory::TrajectoryPoint s = traj.at(t);
    const Eigen::Matrix3d R_bs = s.q_base.toRotationMatrix();
    const Eigen::Quaterniond q_bf = (s.q_base * q_fs.conjugate()).normalized();
    const Eigen::Vector3d p_bf = s.p_base + R_bs * p_sf;
    const Eigen::Vector3d& w = s.omega_body;
    const Eigen::Vector3d v_bf = s.v_base + R_bs * w.cross(p_sf);
    const Eigen::Vector3d a_bf =
        s.a_base + R_bs * (s.domega_body.cross(p_sf) + w.cross(w.cross(p_sf)));
    const Eigen::Vector3d w_f = R_fs * w, dw_f = R_fs * s.domega_body;

    report.flange_peak_speed = std::max(report.flange_peak_speed, v_bf.norm());
    report.flange_peak_acceleration = std::max(report.flange_peak_acceleration, a_bf.norm());
    report.sensor_min = report.sensor_min.cwiseMin(s.p_base);
    report.sensor_max = report.sensor_max.cwiseMax(s.p_base);
    report.flange_min = report.flange_min.cwiseMin(p_bf);
    report.flange_max = report.flange_max.cwiseMax(p_bf);

    out.exact(t);
    for (int k = 0; k < 3; ++k) out.number(p_bf(k));
    for (const double c : {q_bf.w(), q_bf.x(), q_bf.y(), q_bf.z()}) out.number(c);
    for (const Eigen::Vector3d* v : {&v_bf, &a_bf, &w_f, &dw_f})
      for (int k = 0; k < 3; ++k) out.number((*v)(k));
    out.end_row();
  }
  out.close();
  return report;
}

void print_excitation_summary(const ExciteReport& r, const ExciteOptions& o, std::ostream& out) {
  const identification::ExcitationParams& p = o.excitation;
  const identification::ExcitationReport& e = r.excitation;
  out << fmt(
      "excite: %llu rows at %g Hz, %.3g s (fade-in and fade-out %.3g s, at rest at both "
      "ends); candidate %d of %d (seed %llu)\n",
      static_cast<unsigned long long>(r.rows), o.rate, r.duration, p.fade, e.candidate + 1,
      p.candidates, static_cast<unsigned long long>(p.seed));
  out << "  peaks of the sensor frame (the limits apply to it):\n";
  const auto row = [&out](const char* what, double peak, double limit, const char* unit) {
    out << fmt("    %-22s %8.3f  of %8.3f %-7s (%3.0f %%)\n", what, peak, limit, unit,
               limit > 0.0 ? 100.0 * peak / limit : 0.0);
  };
  row("speed", e.peak_speed, p.max_speed, "m/s");
  row("acceleration", e.peak_acceleration, p.max_acceleration, "m/s^2");
  row("angular speed", e.peak_angular_speed, p.max_angular_speed, "rad/s");
  row("angular acceleration", e.peak_angular_acceleration, p.max_angular_acceleration, "rad/s^2");
  row("angle about an axis", e.peak_angle, p.max_angle, "rad");
  for (int k = 0; k < 3; ++k)
    row(k == 0   ? "excursion x"
        : k == 1 ? "excursion y"
                 : "excursion z",
        e.peak_excursion(k), p.workspace_half_extent(k), "m");
  out << fmt("  flange: peak speed %.3f m/s, peak acceleration %.3f m/s^2\n", r.flange_peak_speed,
             r.flange_peak_acceleration);
  out << fmt(
      "  workspace (base frame), sensor origin: x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, "
      "%.3f] m\n",
      r.sensor_min.x(), r.sensor_max.x(), r.sensor_min.y(), r.sensor_max.y(), r.sensor_min.z(),
      r.sensor_max.z());
  out << fmt(
      "                           flange:        x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, "
      "%.3f] m\n",
      r.flange_min.x(), r.flange_max.x(), r.flange_min.y(), r.flange_max.y(), r.flange_min.z(),
      r.flange_max.z());
  out << fmt(
      "  condition number %.3g (column-scaled regressor of the exact motion, 16 unknowns: "
      "load and offset; identify refuses above %.3g)\n",
      e.condition_number, identification::IdentificationParams{}.max_condition_number);
  out << "  Check the workspace for collisions before running it; then log t, the flange pose "
         "and fx..tz at the control rate and run `loadcomp identify`.\n";
}

// ---------------------------------------------------------------------------------------------
// identify

void IdentifyOptions::validate() const {
  differentiator.validate();
  identification.validate();
  require_finite(g_base, "g_base");
  require_positive(sensor_range, "sensor_range");
  require_positive(sigma_factor, "sigma_factor");
  require_finite(sigma_factor, "sigma_factor");
}

IdentifyReport identify(const std::string& in_path, const IdentifyOptions& options) {
  options.validate();
  IdentifyReport report;
  report.in_path = in_path;

  std::vector<std::string> columns(kPoseColumns.begin(), kPoseColumns.end());
  columns.insert(columns.end(), kWrenchColumns.begin(), kWrenchColumns.end());
  CsvReader reader(in_path, columns);
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<Vector6d> readings;
  std::array<double, kPoseColumns.size() + kWrenchColumns.size()> v{};
  while (reader.next(v)) {
    estimation::FlangePoseSample pose;
    pose.t = v[0];
    pose.p_base_flange = Eigen::Vector3d(v[1], v[2], v[3]);
    pose.q_base_flange = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    poses.push_back(pose);
    readings.push_back(Eigen::Map<const Vector6d>(v.data() + kPoseColumns.size()));
  }
  report.rows_read = poses.size();
  if (!poses.empty()) {
    report.t_first = poses.front().t;
    report.t_last = poses.back().t;
  }

  const estimation::PoseDerivativeTrack track =
      estimation::smooth_pose_derivatives(poses, options.differentiator);
  identification::BatchIdentification fit(options.identification);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (!accepted(track.status[k])) {
      ++report.rows_rejected;
      continue;
    }
    if ((readings[k].cwiseAbs().array() >= options.sensor_range.array()).any()) {
      ++report.rows_saturated;
      continue;
    }
    if (fit.add(load::to_sensor_motion(track.estimates[k], options.g_base), readings[k]) ==
        Status::kOk)
      ++report.rows_used;
    else
      ++report.rows_rejected;  // a non-finite reading or estimate
  }
  report.result = fit.solve();

  if (report.ok()) {  // σ of c and I_c: J·Σ_Φ·Jᵀ, J by central differences
    const Vector10d phi = report.result.load.vector();
    const Eigen::Matrix<double, 10, 10> cov = report.result.covariance.topLeftCorner<10, 10>();
    Eigen::Matrix<double, 9, 10> J;
    for (int j = 0; j < 10; ++j) {
      const double h = 1e-6 * std::max(std::abs(phi(j)), j == 0 ? 1e-3 : 1e-6);
      Vector10d up = phi, down = phi;
      up(j) += h;
      down(j) -= h;
      J.col(j) = (derived(up) - derived(down)) / (2.0 * h);
    }
    const Eigen::Matrix<double, 9, 1> var = (J * cov * J.transpose()).diagonal();
    report.com_std = var.head<3>().cwiseMax(0.0).cwiseSqrt();
    report.inertia_com_std = var.tail<6>().cwiseMax(0.0).cwiseSqrt();
  }
  return report;
}

std::string load_yaml(const IdentifyReport& report, const IdentifyOptions& options) {
  if (!report.ok())
    throw std::logic_error("load_yaml: the identification did not succeed (" +
                           identification::to_string(report.result.status) + ")");
  const identification::IdentificationResult& r = report.result;
  const load::InertialParameters& L = r.load;
  std::string y;
  y += "# Identified by `loadcomp identify` from " + report.in_path + ": " +
       std::to_string(report.rows_used) + " samples, " +
       fmt("%.3g", report.t_last - report.t_first) + " s, condition number " +
       fmt("%.3g", r.condition_number) + ",\n";
  y += fmt("# residual RMS %.3g %.3g %.3g N, %.3g %.3g %.3g N m; ", r.residual_rms(0),
           r.residual_rms(1), r.residual_rms(2), r.residual_rms(3), r.residual_rms(4),
           r.residual_rms(5));
  y += r.data_consistent ? "physically consistent as fitted.\n"
                         : "NOT consistent as fitted (" + r.consistency +
                               "): projected onto the consistent set.\n";
  y += "# Sensor offset during the log (reading sign; contact.offset.value for mode: fixed, if "
       "it does not drift):\n#   [" +
       fmt("%.6g, %.6g, %.6g, %.6g, %.6g, %.6g", r.offset(0), r.offset(1), r.offset(2), r.offset(3),
           r.offset(4), r.offset(5)) +
       "]\n";
  y += "load:\n";
  y += "  mass: " + exact(L.mass()) + "  # kg\n";
  const Eigen::Vector3d c = L.com();
  y +=
      "  com: [" + exact(c(0)) + ", " + exact(c(1)) + ", " + exact(c(2)) + "]  # m, sensor frame\n";
  const Vector6d I = upper(L.inertia_com());
  y += "  inertia_com: {";
  for (int k = 0; k < 6; ++k)
    y += std::string(k > 0 ? ", " : "") + kInertiaKeys[k] + ": " + exact(I(k));
  y += "}  # kg m^2\n";
  y +=
      "  # " + fmt("%g", options.sigma_factor) +
      " sigma of Phi = [m, m*c, I about the sensor origin] from the fit (its sigma is optimistic:\n"
      "  # it assumes white residuals).\n";
  y += "  uncertainty:\n    relative: 0\n    absolute: [";
  for (int j = 0; j < 10; ++j)
    y += std::string(j > 0 ? ", " : "") + exact(options.sigma_factor * r.phi_std(j));
  y += "]\n";
  return y;
}

void write_load_yaml(const IdentifyReport& report, const IdentifyOptions& options,
                     const std::string& path) {
  const std::string text = load_yaml(report, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

void print_identification_summary(const IdentifyReport& rep, const IdentifyOptions& options,
                                  std::ostream& out) {
  const identification::IdentificationResult& r = rep.result;
  const identification::IdentificationParams& p = options.identification;
  out << fmt(
      "identify: %s: %llu rows read (t %.6g .. %.6g s), %llu used, %llu rejected by the "
      "differentiator, %llu saturated\n",
      rep.in_path.c_str(), static_cast<unsigned long long>(rep.rows_read), rep.t_first, rep.t_last,
      static_cast<unsigned long long>(rep.rows_used),
      static_cast<unsigned long long>(rep.rows_rejected),
      static_cast<unsigned long long>(rep.rows_saturated));
  out << "  status           " << identification::to_string(r.status) << "\n";
  out << fmt("  condition number %.4g (column-scaled, %d unknowns; limit %.4g)\n",
             r.condition_number, p.estimate_offset ? 16 : 10, p.max_condition_number);
  out << fmt("  rotation         RMS |domega| %.3g rad/s^2 (minimum %.3g)\n",
             r.angular_acceleration_rms, p.min_angular_acceleration_rms);

  if (!rep.ok()) {
    switch (r.status) {
      case identification::IdentificationStatus::kTooFewSamples:
        out << "  Too few usable samples for the unknowns: log a longer excitation.\n";
        break;
      case identification::IdentificationStatus::kNotExcited:
        out << "  BADLY CONDITIONED: the log does not rotate the load enough to identify its "
               "inertia\n  (the angular acceleration is the filters' noise). Run the trajectory "
               "of `loadcomp excite`.\n";
        break;
      default: {
        out << "  BADLY CONDITIONED: some combination of the parameters is not excited by this "
               "motion.\n  Least excited direction (column-scaled):";
        const load::IdentVector& d = r.weakest_direction;
        for (int j = 0; j < load::kIdentSize; ++j)
          if (std::abs(d(j)) >= 0.1)
            out << fmt(" %s %+.2f",
                       j < 10 ? kPhiNames[static_cast<std::size_t>(j)]
                              : kOffsetNames[static_cast<std::size_t>(j - 10)],
                       d(j));
        out << "\n  Rotate the sensor about all three axes (the trajectory of `loadcomp "
               "excite`).\n";
      }
    }
    out << "  Nothing was fitted.\n";
    return;
  }

  out << "  residual RMS    ";
  for (int k = 0; k < 6; ++k)
    out << fmt(" %s %.4g", kAxisNames[static_cast<std::size_t>(k)], r.residual_rms(k));
  out << fmt("  (N, N m)\n  weights' sigma  ");
  for (int k = 0; k < 6; ++k)
    out << fmt(" %s %.4g", kAxisNames[static_cast<std::size_t>(k)], p.reading_std(k));
  out << fmt("  (variance factor %.3g)\n", r.variance_factor);
  if (r.data_consistent)
    out << "  consistency      the fit is physically consistent as it is\n";
  else
    out << "  consistency      the data alone give an INCONSISTENT load (" << r.consistency
        << "):\n                   projected onto the consistent set (column 'unconstrained')\n";

  out << "  parameters about the sensor origin, sensor axes (sigma from the fit):\n";
  out << fmt("    %-6s %16s %12s %16s  %s\n", "", "estimate", "sigma", "unconstrained", "unit");
  for (std::size_t j = 0; j < 10; ++j)
    out << fmt("    %-6s %16.8g %12.3g %16.8g  %s\n", kPhiNames[j],
               r.load.vector()(static_cast<int>(j)), r.phi_std(static_cast<int>(j)),
               r.phi_unconstrained(static_cast<int>(j)), kPhiUnits[j]);
  const Eigen::Vector3d c = r.load.com();
  out << "  derived:\n";
  for (int k = 0; k < 3; ++k)
    out << fmt("    com.%c  %16.6f %12.3g  mm\n", "xyz"[k], 1e3 * c(k), 1e3 * rep.com_std(k));
  const Vector6d I = upper(r.load.inertia_com());
  for (std::size_t k = 0; k < 6; ++k)
    out << fmt("    Ic.%s  %16.8g %12.3g  kg m^2\n", kInertiaKeys[k], I(static_cast<int>(k)),
               rep.inertia_com_std(static_cast<int>(k)));
  out << "  sensor offset (reading sign):\n";
  for (std::size_t k = 0; k < 6; ++k)
    out << fmt("    %-6s %16.6g %12.3g  %s\n", kOffsetNames[k], r.offset(static_cast<int>(k)),
               r.offset_std(static_cast<int>(k)), k < 3 ? "N" : "N m");
}

}  // namespace loadcomp::cli
