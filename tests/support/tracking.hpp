#pragma once
/// @file Runs the pose differentiator along an analytic trajectory and measures its errors.

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::test {

/// RMS and maximum of the error norm of one quantity.
struct ErrorStats {
  double rms = 0.0, max = 0.0;
  int n = 0;
  void add(const Eigen::Vector3d& e) {
    const double e2 = e.squaredNorm();
    rms = std::sqrt((rms * rms * n + e2) / (n + 1));
    max = std::max(max, std::sqrt(e2));
    ++n;
  }
};

struct TrackingErrors {
  ErrorStats v, a, omega, domega;
  int samples = 0;
  /// The delay τ (s, on a 1 ms grid up to 60 ms) that minimises the RMS of a(t) − a_true(t − τ),
  /// and that RMS; the same for ω̇. A causal filter's error is mostly such a delay.
  double a_lag = 0.0, a_rms_after_lag = 0.0;
  double domega_lag = 0.0, domega_rms_after_lag = 0.0;
};

struct TrackingRun {
  const trajectory::Trajectory* trajectory = nullptr;
  double dt = 0.002;                    ///< s, nominal step
  double settle = 1.0;                  ///< s, errors counted after this time
  double position_noise = 0.0;          ///< m
  double rotation_noise = 0.0;          ///< rad
  std::uint64_t seed = 7;
  /// Optional time of sample k (jitter, drops); default k·dt.
  std::function<double(int)> time_of = {};
};

/// Feeds the trajectory as the sensor pose (identity flange→sensor) and compares with the truth.
inline TrackingErrors track(estimation::PoseDifferentiator& diff, const TrackingRun& run) {
  sim::PoseNoise noise(run.position_noise, run.rotation_noise, run.seed);
  TrackingErrors err;
  std::vector<std::pair<double, estimation::PoseDerivatives>> settled;
  for (int k = 0;; ++k) {
    const double t = run.time_of ? run.time_of(k) : k * run.dt;
    if (t > run.trajectory->duration()) break;
    const trajectory::TrajectoryPoint truth = run.trajectory->at(t);
    estimation::FlangePoseSample s;
    s.t = t;
    s.p_base_flange = noise.position(truth.p_base);
    s.q_base_flange = noise.orientation(truth.q_base);
    if (!accepted(diff.update(s))) continue;
    ++err.samples;
    if (t < run.settle) continue;
    const auto& e = diff.estimate();
    settled.emplace_back(t, e);
    err.v.add(e.v_base_sensor - truth.v_base);
    err.a.add(e.a_base_sensor - truth.a_base);
    err.omega.add(e.omega_sensor - truth.omega_body);
    err.domega.add(e.domega_sensor - truth.domega_body);
  }
  err.a_rms_after_lag = err.a.rms;
  err.domega_rms_after_lag = err.domega.rms;
  for (int lag_ms = 1; lag_ms <= 60; ++lag_ms) {
    const double lag = 1e-3 * lag_ms;
    ErrorStats a, domega;
    for (const auto& [t, e] : settled) {
      const trajectory::TrajectoryPoint truth = run.trajectory->at(std::max(0.0, t - lag));
      a.add(e.a_base_sensor - truth.a_base);
      domega.add(e.domega_sensor - truth.domega_body);
    }
    if (a.rms < err.a_rms_after_lag) err.a_rms_after_lag = a.rms, err.a_lag = lag;
    if (domega.rms < err.domega_rms_after_lag)
      err.domega_rms_after_lag = domega.rms, err.domega_lag = lag;
  }
  return err;
}

}  // namespace loadcomp::test
