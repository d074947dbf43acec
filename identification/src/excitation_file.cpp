#include "loadcomp/identification/excitation_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/identification/batch_identification.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "printf.hpp"

namespace loadcomp::identification {

using detail::fmt;

void ExciteOptions::validate() const {
  excitation.validate();
  require_pose(flange_to_sensor, "flange_to_sensor");
  require_positive(rate, "rate");
  require(excitation.duration * rate <= 1e8, "rate", "more than 1e8 rows");
}

ExciteReport write_excitation(const ExciteOptions& options, const std::string& out_path) {
  options.validate();
  const ExcitationTrajectory traj(options.excitation);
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

  io::CsvWriter out(out_path);
  for (const auto name : io::kPoseColumns) out.text(name);
  for (const auto name : io::kEstimateColumns) out.text(name);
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
  const ExcitationParams& p = o.excitation;
  const ExcitationReport& e = r.excitation;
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
      e.condition_number, IdentificationParams{}.max_condition_number);
  out << "  Check the workspace for collisions before running it; then log t, the flange pose "
         "and fx..tz at the control rate and run `loadcomp identify`.\n";
}

}  // namespace loadcomp::identification
