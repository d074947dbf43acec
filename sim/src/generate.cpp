#include "loadcomp/sim/generate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/identification/excitation.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

TrajectoryKind parse_trajectory_kind(std::string_view name) {
  if (name == "sinusoid") return TrajectoryKind::kSinusoid;
  if (name == "minjerk") return TrajectoryKind::kMinimumJerk;
  if (name == "excitation") return TrajectoryKind::kExcitation;
  throw std::invalid_argument("trajectory: expected sinusoid, minjerk or excitation, got '" +
                              std::string(name) + "'");
}

std::string_view to_string(TrajectoryKind kind) noexcept {
  if (kind == TrajectoryKind::kExcitation) return "excitation";
  return kind == TrajectoryKind::kSinusoid ? "sinusoid" : "minjerk";
}

void GenerateOptions::validate() const {
  require_positive(seconds, "seconds");
  require_positive(rate, "rate");
  require(seconds * rate >= 1.0, "seconds", "must hold at least one sample at this rate");
  require(seconds * rate <= 1e9, "seconds", "more than 1e9 samples");
  require_finite(noise_position, "noise_position");
  require(noise_position >= 0.0, "noise_position", "must be non-negative");
  require_finite(noise_rotation, "noise_rotation");
  require(noise_rotation >= 0.0, "noise_rotation", "must be non-negative");
  require_pose(flange_to_sensor, "flange_to_sensor");
  require_non_negative(ft_noise_std, "ft_noise_std");
  require_finite(rest, "rest");
  require(rest >= 0.0, "rest", "must be non-negative");
  require(trajectory != TrajectoryKind::kExcitation || seconds - rest > 4.0, "seconds",
                "must exceed rest + 4 s with the excitation trajectory (two 2 s fades)");
  load.validate("load");
  require_finite(g_base, "g_base");
  require_positive(ft_range, "ft_range");
  require_finite(ft_offset, "ft_offset");
  require_finite(push_every, "push_every");
  require(push_every == 0.0 || push_every >= 3.0, "push_every",
                "must be 0 (no pushes) or at least 3 s (2 s pushes and 1 s of free motion)");
  require_finite(push_force, "push_force");
  ImuParams imu_at_rate = imu_params;
  imu_at_rate.rate = rate;
  try {
    imu_at_rate.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("imu_params." + std::string(e.what()));
  }
}

namespace {

/// The minimum-jerk moves repeated without end: repetition k is the first one moved by the
/// net displacement of k repetitions, q_k(t) = Q^k ⊗ q(t'), p_k(t) = p(t') + k·Δp. A constant
/// rotation on the left leaves body rates, and base-axis linear rates, unchanged.
class RepeatedMinimumJerk {
 public:
  RepeatedMinimumJerk() : moves_(trajectory::MinimumJerkTrajectory::standard()) {
    const trajectory::TrajectoryPoint first = moves_.at(0.0), last = moves_.at(moves_.duration());
    dq_ = last.q_base * first.q_base.conjugate();
    dp_ = last.p_base - first.p_base;
  }
  /// Fastest for increasing t: Q^k is updated, not recomputed.
  trajectory::TrajectoryPoint at(double t) {
    const double period = moves_.duration();
    const double k = std::floor(t / period);
    if (k < k_) {
      k_ = 0.0;
      dq_k_ = Eigen::Quaterniond::Identity();
    }
    for (; k_ < k; k_ += 1.0) dq_k_ = (dq_ * dq_k_).normalized();
    trajectory::TrajectoryPoint point = moves_.at(t - k * period);
    point.t = t;
    point.q_base = dq_k_ * point.q_base;
    point.p_base += k * dp_;
    return point;
  }

 private:
  trajectory::MinimumJerkTrajectory moves_;
  Eigen::Quaterniond dq_;  ///< net rotation of one repetition
  Eigen::Vector3d dp_;     ///< m, net displacement of one repetition
  double k_ = 0.0;         ///< repetitions in dq_k_
  Eigen::Quaterniond dq_k_ = Eigen::Quaterniond::Identity();
};

/// The rest and the smooth start: τ(t), τ̇, τ̈ (see generate.hpp).
struct TimeWarp {
  double tau, rate, rate_dot;
};
TimeWarp warp(double t, double rest) {
  if (rest <= 0.0) return {t, 1.0, 0.0};
  if (t <= rest) return {0.0, 0.0, 0.0};
  const double T = kStartRamp, u = (t - rest) / T;
  if (u >= 1.0) return {0.5 * T + (t - rest - T), 1.0, 0.0};
  const double u2 = u * u, u3 = u2 * u;
  return {T * u3 * u * (2.5 - 3.0 * u + u2), u3 * (10.0 - 15.0 * u + 6.0 * u2),
          30.0 * u2 * (1.0 - 2.0 * u + u2) / T};
}

/// The trajectory's point at τ, seen at time t through the warp.
trajectory::TrajectoryPoint warped(trajectory::TrajectoryPoint p, double t, const TimeWarp& w) {
  p.t = t;
  p.a_base = p.a_base * (w.rate * w.rate) + p.v_base * w.rate_dot;
  p.v_base *= w.rate;
  p.domega_body = p.domega_body * (w.rate * w.rate) + p.omega_body * w.rate_dot;
  p.omega_body *= w.rate;
  return p;
}

/// The environment's wrench on the load at t (zero without pushes).
Vector6d push(const GenerateOptions& o, double t) {
  if (o.push_every <= 0.0) return Vector6d::Zero();
  const double start = o.rest + (o.rest > 0.0 ? kStartRamp : 0.0);
  if (t <= start) return Vector6d::Zero();
  const double k = std::floor((t - start) / o.push_every);
  const double s = t - start - k * o.push_every;  // s into this period
  constexpr double kLength = 2.0, kEdge = 0.3;
  if (s >= kLength) return Vector6d::Zero();
  const double u = std::min({1.0, s / kEdge, (kLength - s) / kEdge});
  const double sign = std::fmod(k, 2.0) == 0.0 ? 1.0 : -1.0;
  const double f = sign * o.push_force * (0.5 - 0.5 * std::cos(std::numbers::pi * u));
  return FtSensor::contact_at(Eigen::Vector3d(f, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0575, 0.038));
}

}  // namespace

std::uint64_t generate_log(const GenerateOptions& options, const std::string& out_path) {
  options.validate();
  const auto rows = static_cast<std::uint64_t>(std::llround(options.seconds * options.rate));
  std::unique_ptr<trajectory::SinusoidTrajectory> sinusoid;
  std::unique_ptr<RepeatedMinimumJerk> minjerk;
  std::unique_ptr<identification::ExcitationTrajectory> excitation;
  if (options.trajectory == TrajectoryKind::kExcitation) {
    identification::ExcitationParams params;
    params.duration = options.seconds - options.rest;
    params.g_base = options.g_base;
    excitation = std::make_unique<identification::ExcitationTrajectory>(params);
  } else if (options.trajectory == TrajectoryKind::kSinusoid)
    sinusoid = std::make_unique<trajectory::SinusoidTrajectory>(
        trajectory::SinusoidTrajectory::standard(options.seconds));
  else
    minjerk = std::make_unique<RepeatedMinimumJerk>();
  PoseNoise noise(options.noise_position, options.noise_rotation, options.seed);
  const Eigen::Quaterniond q_sensor_flange = options.flange_to_sensor.q.normalized().conjugate();
  FtSensorParams ft;
  ft.reading = options.reading;
  ft.g_base = options.g_base;
  ft.offset = options.ft_offset;
  ft.range = options.ft_range;
  ft.seed = options.seed + 1000;
  ft.noise_std = options.ft_noise_std;
  if (!options.ft_noise) {
    ft.noise_std.setZero();
    ft.resolution.setZero();
  }
  FtSensor sensor(ft, options.load);
  ImuParams imu_params = options.imu_params;
  imu_params.rate = options.rate;
  imu_params.seed = options.seed + 2000;
  Imu imu(imu_params, options.g_base);

  io::CsvWriter out(out_path);
  for (const auto name : io::kPoseColumns) out.text(name);
  if (options.imu)
    for (const auto name : io::kImuColumns) out.text(name);
  for (const auto name : io::kEstimateColumns) out.text("true_" + std::string(name));
  for (const auto name : io::kWrenchColumns) out.text(name);
  for (const auto name : io::kWrenchColumns) out.text("true_contact_" + std::string(name));
  out.end_row();

  for (std::uint64_t i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) / options.rate;
    const TimeWarp w = excitation ? TimeWarp{std::max(0.0, t - options.rest), 1.0, 0.0}
                                  : warp(t, options.rest);
    const trajectory::TrajectoryPoint s =
        warped(excitation ? excitation->at(w.tau)
               : sinusoid ? sinusoid->at(w.tau)
                          : minjerk->at(w.tau),
               t, w);
    const Vector6d contact = push(options, t);
    const Vector6d reading = sensor.read(s, contact);
    const Eigen::Quaterniond q_base_flange = s.q_base * q_sensor_flange;
    const Eigen::Vector3d p_base_flange = s.p_base - q_base_flange * options.flange_to_sensor.p;
    const Eigen::Vector3d p = noise.position(p_base_flange);
    Eigen::Quaterniond q = noise.orientation(q_base_flange);
    if (options.flip_sign_every > 0 && (i / options.flip_sign_every) % 2 == 1)
      q.coeffs() = -q.coeffs();

    out.exact(t);
    for (int k = 0; k < 3; ++k) out.number(p(k));
    for (const double c : {q.w(), q.x(), q.y(), q.z()}) out.number(c);
    if (options.imu) {
      const ImuSample& m = imu.sample_at(t, [&s](double) { return s; });
      for (const Eigen::Vector3d* v : {&m.gyro_imu, &m.specific_force_imu})
        for (int k = 0; k < 3; ++k) out.number((*v)(k));
    }
    for (const Eigen::Vector3d* v : {&s.v_base, &s.a_base, &s.omega_body, &s.domega_body})
      for (int k = 0; k < 3; ++k) out.number((*v)(k));
    for (const Vector6d* v : {&reading, &contact})
      for (int k = 0; k < 6; ++k) out.number((*v)(k));
    out.end_row();
  }
  out.close();
  return rows;
}

}  // namespace loadcomp::sim
