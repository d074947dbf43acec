#include "loadcomp/identification/servo_identification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/estimation/so3.hpp"
#include "loadcomp/io/config_writer.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "printf.hpp"

namespace loadcomp::identification {

namespace {

using detail::fmt;
using estimation::ServoModel;
using estimation::ServoModelParams;

/// Runs the model along the samples; per counted sample the position error (m) and the
/// rotation vector of q_model⁻¹ ⊗ q (rad) go to sink(index, position_error, rotation_error).
template <typename Sink>
std::uint64_t run_model(const std::vector<ServoSample>& samples, const ServoModelParams& params,
                        double settle, Sink&& sink) {
  ServoModel model(params);
  const ServoSample& first = samples.front();
  model.reset(first.t, first.measured);
  model.command(first.t, first.reference);
  std::uint64_t counted = 0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const ServoSample& s = samples[k];
    model.advance(s.t);
    if (s.t - first.t >= settle) {
      const estimation::ServoMotion& m = model.motion();
      sink(counted++, Eigen::Vector3d(m.p_base_sensor - s.measured.p),
           estimation::so3::log(m.q_base_sensor.conjugate() * s.measured.q));
    }
    model.command(s.t, s.reference);
  }
  return counted;
}

ServoModelParams params_of(const Eigen::VectorXd& x) {
  ServoModelParams p;
  p.enabled = true;
  p.natural_frequency = std::exp(x(0));
  p.damping_ratio = std::exp(x(1));
  p.delay = std::clamp(0.01 * x(2), 0.0, ServoModelParams::kMaxDelay);
  return p;
}

/// The model's errors as a function of x = [ln f_n, ln ζ, 100·τ] for Eigen's solver.
struct ServoResiduals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const std::vector<ServoSample>* samples;
  double settle;
  int count;
  int* evaluations;

  int inputs() const { return 3; }
  int values() const { return 6 * count; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    ++*evaluations;
    run_model(*samples, params_of(x), settle,
              [&](std::uint64_t i, const Eigen::Vector3d& dp, const Eigen::Vector3d& dq) {
                f.segment<3>(6 * static_cast<Eigen::Index>(i)) = dp;
                f.segment<3>(6 * static_cast<Eigen::Index>(i) + 3) = dq;
              });
    return 0;
  }
};

}  // namespace

void ServoFitOptions::validate() const {
  require_pose(flange_to_sensor, "flange_to_sensor");
  require(std::isfinite(settle) && settle >= 0.0, "settle", "must be finite and >= 0");
  require_positive(min_reference_travel, "min_reference_travel");
  require_positive(min_reference_rotation, "min_reference_rotation");
  require(std::isfinite(max_duration) && max_duration > settle, "max_duration",
          "must be finite and longer than settle");
  require_valid(log, "log");
}

ServoModelErrors servo_model_errors(const std::vector<ServoSample>& samples,
                                    const ServoModelParams& model, double settle) {
  ServoModelErrors e;
  if (samples.size() < 2) return e;
  double p2 = 0.0, r2 = 0.0;
  e.counted = run_model(samples, model, settle,
                        [&](std::uint64_t, const Eigen::Vector3d& dp, const Eigen::Vector3d& dq) {
                          p2 += dp.squaredNorm();
                          r2 += dq.squaredNorm();
                        });
  if (e.counted > 0) {
    e.position_rms = std::sqrt(p2 / static_cast<double>(e.counted));
    e.rotation_rms = std::sqrt(r2 / static_cast<double>(e.counted));
  }
  return e;
}

namespace {

/// The samples of the window of options.max_duration in which the reference travels most
/// (metres plus radians), or all of them when the log is not longer.
std::vector<ServoSample> fitted_window(const std::vector<ServoSample>& all, double max_duration) {
  if (all.size() < 2 || all.back().t - all.front().t <= max_duration) return all;
  std::vector<double> travel(all.size(), 0.0);  // cumulative
  for (std::size_t k = 1; k < all.size(); ++k)
    travel[k] = travel[k - 1] + (all[k].reference.p - all[k - 1].reference.p).norm() +
                all[k].reference.q.angularDistance(all[k - 1].reference.q);
  std::size_t best_first = 0, best_last = 0, last = 0;
  double best = -1.0;
  for (std::size_t first = 0; first < all.size(); ++first) {
    while (last + 1 < all.size() && all[last + 1].t - all[first].t <= max_duration) ++last;
    if (travel[last] - travel[first] > best) best = travel[last] - travel[first], best_first = first, best_last = last;
  }
  return {all.begin() + static_cast<std::ptrdiff_t>(best_first),
          all.begin() + static_cast<std::ptrdiff_t>(best_last) + 1};
}

}  // namespace

ServoFitReport fit_servo(const std::vector<ServoSample>& all, const ServoFitOptions& options) {
  options.validate();
  ServoFitReport report;
  report.rows_read = all.size();
  const std::vector<ServoSample> samples = fitted_window(all, options.max_duration);
  if (!samples.empty()) report.t_first = samples.front().t, report.t_last = samples.back().t;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (!(samples[k].t > samples[k - 1].t)) {
      report.why = fmt("the time does not increase at row %zu", k + 1);
      return report;
    }
    report.reference_travel += (samples[k].reference.p - samples[k - 1].reference.p).norm();
    report.reference_rotation +=
        samples[k].reference.q.angularDistance(samples[k - 1].reference.q);
  }
  const ServoModelParams defaults{true};
  const ServoModelErrors before = servo_model_errors(samples, defaults, options.settle);
  report.default_position_rms = before.position_rms;
  report.default_rotation_rms = before.rotation_rms;
  report.rows_used = before.counted;
  if (before.counted < 50) {
    report.why = fmt("%llu samples after the first %.3g s: the fit needs at least 50",
                     static_cast<unsigned long long>(before.counted), options.settle);
    return report;
  }
  if (report.reference_travel < options.min_reference_travel &&
      report.reference_rotation < options.min_reference_rotation) {
    report.why = fmt("the reference travels %.3g m and turns %.3g rad: at least %.3g m or %.3g rad "
                     "are needed to see the robot follow it",
                     report.reference_travel, report.reference_rotation,
                     options.min_reference_travel, options.min_reference_rotation);
    return report;
  }

  // A coarse grid (ζ = 1), then Levenberg–Marquardt from its best point.
  const auto cost = [&](const ServoModelParams& p) {
    ++report.evaluations;
    const ServoModelErrors e = servo_model_errors(samples, p, options.settle);
    return e.position_rms * e.position_rms + e.rotation_rms * e.rotation_rms;
  };
  Eigen::VectorXd x(3);
  double best = std::numeric_limits<double>::infinity();
  for (const double f : {3.0, 6.0, 10.0, 15.0, 25.0, 40.0})
    for (const double tau : {0.0, 0.004, 0.008, 0.016, 0.032, 0.064}) {
      const double c = cost(ServoModelParams{true, f, 1.0, tau});
      if (c < best) best = c, x << std::log(f), 0.0, 100.0 * tau;
    }
  ServoResiduals residuals{&samples, options.settle, static_cast<int>(before.counted),
                           &report.evaluations};
  Eigen::NumericalDiff<ServoResiduals> numerical(residuals);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<ServoResiduals>> lm(numerical);
  lm.parameters.maxfev = 400;
  const Eigen::VectorXd start = x;
  lm.minimize(x);
  if (!x.allFinite() || !(cost(params_of(x)) <= best)) x = start;  // the grid's point stays

  report.fitted = params_of(x);
  const ServoModelErrors after = servo_model_errors(samples, report.fitted, options.settle);
  report.position_rms = after.position_rms;
  report.rotation_rms = after.rotation_rms;
  report.ok = std::isfinite(after.position_rms) && std::isfinite(after.rotation_rms);
  if (!report.ok) report.why = "the fit did not converge to finite errors";
  return report;
}

ServoFitReport fit_servo_log(const std::string& in_path, const ServoFitOptions& options) {
  options.validate();
  std::vector<std::string> columns = options.log.pose_columns();
  const std::size_t reference = columns.size();
  const std::vector<std::string> reference_columns = options.log.reference_columns();
  columns.insert(columns.end(), reference_columns.begin(), reference_columns.end());
  io::CsvReader reader = io::open_log(in_path, options.log, columns);
  std::vector<double> v(columns.size());
  std::vector<ServoSample> samples;
  const Pose f2s{options.flange_to_sensor.p, options.flange_to_sensor.q.normalized()};
  const auto unit = [](const Pose& p) {
    return std::abs(p.q.norm() - 1.0) <= kQuaternionNormTolerance;
  };
  std::uint64_t unusable = 0;
  while (reader.next(v)) {
    const bool finite = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    Pose flange = options.log.pose(v.data() + 1), sent = options.log.pose(v.data() + reference);
    if (!finite || !unit(flange) || !unit(sent)) {
      ++unusable;  // a row before the robot had a reference, or a damaged one
      continue;
    }
    flange.q.normalize();
    sent.q.normalize();
    samples.push_back({options.log.time(v[0]), compose(flange, f2s), compose(sent, f2s)});
    if (options.progress && samples.size() % 4096 == 0)
      options.progress(reader.bytes_consumed(), reader.file_size());
  }
  if (options.progress) options.progress(reader.file_size(), reader.file_size());
  ServoFitReport report = fit_servo(samples, options);
  report.in_path = in_path;
  report.rows_read += unusable;
  return report;
}

std::string servo_yaml(const ServoFitReport& r) {
  if (!r.ok) throw std::logic_error("servo_yaml: the fit did not succeed");
  std::string out;
  out += fmt("# The robot's position loop, fitted by loadcomp identify-servo to %s\n",
             r.in_path.empty() ? "samples" : r.in_path.c_str());
  out += fmt("# (%llu samples): model vs reported pose RMS %.4g mm, %.4g mrad (the default "
             "model: %.4g mm, %.4g mrad).\n",
             static_cast<unsigned long long>(r.rows_used), 1e3 * r.position_rms,
             1e3 * r.rotation_rms, 1e3 * r.default_position_rms, 1e3 * r.default_rotation_rms);
  // The residual filters tuned for what the model leaves.
  const estimation::PoseDifferentiatorParams p =
      estimation::PoseDifferentiatorParams::with_servo(r.fitted);
  const Eigen::Vector3d& lin = p.linear.constant_acceleration.jerk_psd;
  const Eigen::Vector3d& ang = p.angular.constant_acceleration.jerk_psd;
  out += "# The residual filters tuned for what the model leaves (docs/configuration.md).\n";
  out += "differentiator:\n";
  out += "  model: constant_acceleration\n";
  out += fmt("  linear: {constant_acceleration: {jerk_psd: [%.17g, %.17g, %.17g]}}\n", lin.x(),
             lin.y(), lin.z());
  out += fmt("  angular: {filter: eskf, constant_acceleration: {jerk_psd: [%.17g, %.17g, %.17g]}}\n",
             ang.x(), ang.y(), ang.z());
  out += "  servo:\n";
  out += "    enabled: true\n";
  out += fmt("    natural_frequency: %.17g  # Hz\n", r.fitted.natural_frequency);
  out += fmt("    damping_ratio: %.17g\n", r.fitted.damping_ratio);
  out += fmt("    delay: %.17g  # s\n", r.fitted.delay);
  return out;
}

void write_servo_yaml(const ServoFitReport& report, const std::string& path) {
  io::write_text(path, servo_yaml(report));
}

void print_servo_summary(const ServoFitReport& r, std::ostream& out) {
  out << fmt("identify-servo: %s: %llu rows read; fitted on t %.6g .. %.6g s (%llu counted); the "
             "reference travels %.4g m, turns %.4g rad there\n",
             r.in_path.c_str(), static_cast<unsigned long long>(r.rows_read), r.t_first, r.t_last,
             static_cast<unsigned long long>(r.rows_used), r.reference_travel,
             r.reference_rotation);
  if (!r.ok) {
    out << "  not fitted: " << r.why << "\n";
    return;
  }
  out << fmt("  natural frequency %.4g Hz, damping ratio %.4g, delay %.4g ms (%d model runs)\n",
             r.fitted.natural_frequency, r.fitted.damping_ratio, 1e3 * r.fitted.delay,
             r.evaluations);
  out << fmt("  model vs reported pose, RMS: %.4g mm, %.4g mrad (the default 15 Hz, 1, 0 ms: "
             "%.4g mm, %.4g mrad)\n",
             1e3 * r.position_rms, 1e3 * r.rotation_rms, 1e3 * r.default_position_rms,
             1e3 * r.default_rotation_rms);
}

}  // namespace loadcomp::identification
