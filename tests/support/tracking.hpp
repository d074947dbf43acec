#pragma once
/// @file Runs the pose differentiator along an analytic trajectory and measures its errors.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "loadcomp/demo/scoring.hpp"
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
  /// s: how late a and ω̇ are (demo::score_lag over the samples after settle, shifts of up to
  /// 0.12 s and 60 samples). A causal filter's error is mostly such a delay.
  double a_lag = 0.0, domega_lag = 0.0;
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
  std::vector<Eigen::Vector3d> a, a_true, domega, domega_true;  // every accepted sample
  std::size_t first = 0;                                        // the first after settle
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
    const auto& e = diff.estimate();
    a.push_back(e.a_base_sensor), a_true.push_back(truth.a_base);
    domega.push_back(e.domega_sensor), domega_true.push_back(truth.domega_body);
    if (t < run.settle) {
      first = a.size();
      continue;
    }
    err.v.add(e.v_base_sensor - truth.v_base);
    err.a.add(e.a_base_sensor - truth.a_base);
    err.omega.add(e.omega_sensor - truth.omega_body);
    err.domega.add(e.domega_sensor - truth.domega_body);
  }
  const int max_lag = std::max(2, std::min(60, static_cast<int>(std::ceil(0.12 / run.dt))));
  err.a_lag = demo::score_lag(a, a_true, first, run.dt, 5, max_lag).lag;
  err.domega_lag = demo::score_lag(domega, domega_true, first, run.dt, 5, max_lag).lag;
  return err;
}

}  // namespace loadcomp::test
