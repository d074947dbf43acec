#include "loadcomp/identification/log_identification.hpp"

#include <array>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/io/config_writer.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "printf.hpp"

namespace loadcomp::identification {

namespace {

using detail::fmt;

constexpr std::array<const char*, 10> kPhiNames = {"m",   "m*cx", "m*cy", "m*cz", "Ixx",
                                                   "Ixy", "Ixz",  "Iyy",  "Iyz",  "Izz"};
constexpr std::array<const char*, 10> kPhiUnits = {
    "kg", "kg m", "kg m", "kg m", "kg m^2", "kg m^2", "kg m^2", "kg m^2", "kg m^2", "kg m^2"};
constexpr std::array<const char*, 6> kOffsetNames = {"Fo_x", "Fo_y", "Fo_z",
                                                     "To_x", "To_y", "To_z"};
constexpr std::array<const char*, 6> kInertiaKeys = {"xx", "xy", "xz", "yy", "yz", "zz"};

/// What a variance factor σ̂² says about the weights' σ (the sensor noise assumed); the σ of the
/// parameters are scaled by √σ̂² whatever it is.
const char* variance_factor_meaning(double variance_factor) {
  if (variance_factor > 2.0)
    return "the residuals exceed the sensor noise assumed (motion estimates, model or a noisier "
           "sensor); the parameters' sigma include it";
  if (variance_factor < 0.5)
    return "the residuals are below the sensor noise assumed (a quieter sensor than the weights "
           "say)";
  return "the residuals are the sensor noise assumed";
}

/// xx, xy, xz, yy, yz, zz of a symmetric tensor.
Vector6d upper(const Eigen::Matrix3d& I) {
  return (Vector6d() << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)).finished();
}

}  // namespace

void IdentifyOptions::validate() const {
  differentiator.validate();
  identification.validate();
  require_finite(g_base, "g_base");
  require_positive(sensor_range, "sensor_range");
  require_positive(sigma_factor, "sigma_factor");
  require(std::isfinite(min_rest) && min_rest >= 0.0, "min_rest", "must be finite and >= 0");
  require_valid(log, "log");
  require_finite(sigma_factor, "sigma_factor");
}

RestStd rest_std(const estimation::PoseDerivativeTrack& track, const std::vector<Vector6d>& readings) {
  RestStd rest;
  Vector6d sum = Vector6d::Zero();
  double t_first = 0.0;
  for (std::size_t k = 0; k < track.estimates.size(); ++k) {
    const estimation::PoseDerivatives& e = track.estimates[k];
    if (!accepted(track.status[k]) || e.v_base_sensor.norm() > 5e-3 ||
        e.omega_sensor.norm() > 0.01 || !readings[k].allFinite())
      break;
    if (rest.rows == 0) t_first = e.t;
    if (rest.rows > 0) sum += (readings[k] - readings[k - 1]).cwiseAbs2();
    ++rest.rows;
    rest.seconds = e.t - t_first;
  }
  if (rest.rows < 2) return {};
  rest.std = (sum / (2.0 * static_cast<double>(rest.rows - 1))).cwiseSqrt();
  return rest;
}

IdentifyReport identify_log(const std::string& in_path, const IdentifyOptions& options) {
  options.validate();
  IdentifyReport report;
  report.in_path = in_path;

  std::vector<std::string> columns = options.log.pose_columns();
  const std::size_t wrench = columns.size();
  const std::vector<std::string> wrench_columns = options.log.columns_of(io::kWrenchColumns);
  columns.insert(columns.end(), wrench_columns.begin(), wrench_columns.end());
  io::CsvReader reader = io::open_log(in_path, options.log, columns);
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<Vector6d> readings;
  std::vector<double> v(columns.size());
  while (reader.next(v)) {
    const Pose pose = options.log.pose(v.data() + 1);
    poses.push_back({options.log.time(v[0]), pose.p, pose.q});
    readings.push_back(Eigen::Map<const Vector6d>(v.data() + wrench));
    if (options.progress && poses.size() % 4096 == 0)
      options.progress(reader.bytes_consumed(), reader.file_size());
  }
  if (options.progress) options.progress(reader.file_size(), reader.file_size());
  report.rows_read = poses.size();
  if (!poses.empty()) {
    report.t_first = poses.front().t;
    report.t_last = poses.back().t;
  }

  const estimation::PoseDerivativeTrack track =
      estimation::smooth_pose_derivatives(poses, options.differentiator);
  IdentificationParams weights = options.identification;
  report.reading_std_source = "--reading-std";
  if (options.reading_std_from_rest) {
    const RestStd rest = rest_std(track, readings);
    if (rest.rows >= 2 && rest.seconds >= options.min_rest && (rest.std.array() > 0.0).all()) {
      weights.reading_std = rest.std;
      report.reading_std_source = fmt("the rest window %.6g .. %.6g s (%llu rows)", report.t_first,
                                      report.t_first + rest.seconds,
                                      static_cast<unsigned long long>(rest.rows));
    } else if (rest.seconds < options.min_rest) {
      report.reading_std_source =
          fmt("the default (an ATI Mini45's): the log starts with %.3g s at rest, %.3g s needed",
              rest.seconds, options.min_rest);
    } else {
      report.reading_std_source = "the default (an ATI Mini45's): a component did not change at rest";
    }
  }
  report.reading_std = weights.reading_std;
  BatchIdentification fit(weights);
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

  if (report.ok())
    report.derived = derived_std(report.result.load.vector(),
                                 report.result.covariance.topLeftCorner<10, 10>());
  return report;
}

std::string load_yaml(const IdentifyReport& report, const IdentifyOptions& options) {
  if (!report.ok())
    throw std::logic_error("load_yaml: the identification did not succeed (" +
                           to_string(report.result.status) + ")");
  const IdentificationResult& r = report.result;
  io::LoadSection section;
  section.load = r.load;
  section.uncertainty_relative = 0.0;
  section.uncertainty_absolute = options.sigma_factor * r.phi_std;
  std::string& c = section.comment;
  c += "Identified by `loadcomp identify` from " + report.in_path + ": " +
       std::to_string(report.rows_used) + " samples, " +
       fmt("%.3g", report.t_last - report.t_first) + " s, condition number " +
       fmt("%.3g", r.condition_number) + ",\n";
  c += fmt("residual RMS %.3g %.3g %.3g N, %.3g %.3g %.3g N m; ", r.residual_rms(0),
           r.residual_rms(1), r.residual_rms(2), r.residual_rms(3), r.residual_rms(4),
           r.residual_rms(5));
  c += r.data_consistent ? "physically consistent as fitted.\n"
                         : "NOT consistent as fitted (" + r.consistency +
                               "): projected onto the consistent set.\n";
  c += "Sensor offset during the log (reading sign; contact.offset.value for mode: fixed, if "
       "it does not drift):\n  [" +
       fmt("%.6g, %.6g, %.6g, %.6g, %.6g, %.6g", r.offset(0), r.offset(1), r.offset(2),
           r.offset(3), r.offset(4), r.offset(5)) +
       "]\n";
  section.uncertainty_comment =
      fmt("%g", options.sigma_factor) +
      " sigma of Phi = [m, m*c, I about the sensor origin] from the fit (its sigma is optimistic:\n"
      "it assumes white residuals).";
  return io::format_load_section(section);
}

void write_load_yaml(const IdentifyReport& report, const IdentifyOptions& options,
                     const std::string& path) {
  io::write_text(path, load_yaml(report, options));
}

void print_identification_summary(const IdentifyReport& rep, const IdentifyOptions& options,
                                  std::ostream& out) {
  const IdentificationResult& r = rep.result;
  const IdentificationParams& p = options.identification;
  out << fmt(
      "identify: %s: %llu rows read (t %.6g .. %.6g s), %llu used, %llu rejected by the "
      "differentiator, %llu saturated\n",
      rep.in_path.c_str(), static_cast<unsigned long long>(rep.rows_read), rep.t_first, rep.t_last,
      static_cast<unsigned long long>(rep.rows_used),
      static_cast<unsigned long long>(rep.rows_rejected),
      static_cast<unsigned long long>(rep.rows_saturated));
  out << "  status           " << to_string(r.status) << "\n";
  out << fmt("  condition number %.4g (column-scaled, %d unknowns; limit %.4g)\n",
             r.condition_number, p.estimate_offset ? 16 : 10, p.max_condition_number);
  out << fmt("  rotation         RMS |domega| %.3g rad/s^2 (minimum %.3g)\n",
             r.angular_acceleration_rms, p.min_angular_acceleration_rms);

  if (!rep.ok()) {
    switch (r.status) {
      case IdentificationStatus::kTooFewSamples:
        out << "  Too few usable samples for the unknowns: log a longer excitation.\n";
        break;
      case IdentificationStatus::kNotExcited:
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
    out << fmt(" %s %.4g", io::kWrenchColumns[static_cast<std::size_t>(k)].data(), r.residual_rms(k));
  out << fmt("  (N, N m)\n  weights' sigma  ");
  for (int k = 0; k < 6; ++k)
    out << fmt(" %s %.4g", io::kWrenchColumns[static_cast<std::size_t>(k)].data(), rep.reading_std(k));
  out << fmt("  (N, N m), from %s\n  variance factor %.3g = residual variance / weights' sigma^2: %s\n",
             rep.reading_std_source.c_str(), r.variance_factor,
             variance_factor_meaning(r.variance_factor));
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
    out << fmt("    com.%c  %16.6f %12.3g  mm\n", "xyz"[k], 1e3 * c(k), 1e3 * rep.derived.com(k));
  const Vector6d I = upper(r.load.inertia_com());
  for (std::size_t k = 0; k < 6; ++k)
    out << fmt("    Ic.%s  %16.8g %12.3g  kg m^2\n", kInertiaKeys[k], I(static_cast<int>(k)),
               rep.derived.inertia_com(static_cast<int>(k)));
  out << "  sensor offset (reading sign):\n";
  for (std::size_t k = 0; k < 6; ++k)
    out << fmt("    %-6s %16.6g %12.3g  %s\n", kOffsetNames[k], r.offset(static_cast<int>(k)),
               r.offset_std(static_cast<int>(k)), k < 3 ? "N" : "N m");
}

}  // namespace loadcomp::identification
