/// @file Per-sample cost of the contact filter chains and of ContactEstimator::update with the
/// paper's chain and threshold against the default ones, side by side.
///
/// Filters: six channels of a 10 N push with noise and a 40 N knock (2 s at 500 Hz, cycled).
/// Estimator: the paper's free-motion test (MinimumJerkTrajectory::standard(), 1 kg cylinder,
/// pose noise 10 µm / 1e-5 rad through the default PoseDifferentiator, simulated Mini45),
/// precomputed; each estimator is warmed up over one pass (offset known) first.
/// Run: loadcomp_bench --benchmark_filter='ContactChain|ContactUpdate'
///        --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/contact/contact_filter.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace {

using loadcomp::Vector6d;
namespace contact = loadcomp::contact;

const std::vector<Vector6d>& contact_stream() {
  static const std::vector<Vector6d> s = [] {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 0.1);
    std::vector<Vector6d> out;
    for (int k = 0; k < 1000; ++k) {
      const double t = k / 500.0;
      const double push = t > 0.5 && t < 1.5 ? 10.0 * std::sin(std::numbers::pi * (t - 0.5)) : 0.0;
      const double knock = t > 1.7 && t < 1.715 ? 40.0 * std::sin(std::numbers::pi * (t - 1.7) / 0.015) : 0.0;
      Vector6d x;
      for (int i = 0; i < 6; ++i) x(i) = push + knock + noise(rng);
      out.push_back(x);
    }
    return out;
  }();
  return s;
}

void run_filter(benchmark::State& state, const contact::ContactFilterParams& p,
                const contact::LowPassParams& low_pass) {
  contact::ContactFilter f(p, low_pass);
  const std::vector<Vector6d>& s = contact_stream();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.filter(s[k]));
    k = (k + 1) % s.size();
  }
}

void BM_ContactChainPaper(benchmark::State& state) {
  run_filter(state, contact::ContactFilterParams::paper(), contact::LowPassParams::paper());
}
BENCHMARK(BM_ContactChainPaper);

void BM_ContactChainDefault(benchmark::State& state) {
  run_filter(state, contact::ContactFilterParams{}, contact::LowPassParams{});
}
BENCHMARK(BM_ContactChainDefault);

void BM_ContactChainWithMedian(benchmark::State& state) {
  contact::ContactFilterParams p;
  p.median_window = 0.05;
  run_filter(state, p, contact::LowPassParams{});
}
BENCHMARK(BM_ContactChainWithMedian);

struct Run {
  std::vector<double> t;
  std::vector<Vector6d> readings;
  std::vector<loadcomp::MotionEstimate> motion;
};

const Run& free_motion() {
  static const Run r = [] {
    const auto traj = loadcomp::trajectory::MinimumJerkTrajectory::standard();
    loadcomp::sim::PoseNoise noise(1e-5, 1e-5, 42);
    loadcomp::estimation::PoseDifferentiator diff(loadcomp::estimation::PoseDifferentiatorParams{});
    loadcomp::sim::FtSensorParams sp;
    sp.offset << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
    loadcomp::sim::FtSensor sensor(sp, loadcomp::sim::aluminium_cylinder());
    Run out;
    for (int k = 0; k <= static_cast<int>(traj.duration() * 500.0); ++k) {
      const double t = k / 500.0;
      const auto x = traj.at(t);
      diff.update({t, noise.position(x.p_base), noise.orientation(x.q_base)});
      out.t.push_back(t);
      out.readings.push_back(sensor.read(x));
      out.motion.push_back(diff.estimate());
    }
    return out;
  }();
  return r;
}

void run_estimator(benchmark::State& state, const contact::ContactEstimatorParams& p) {
  const Run& r = free_motion();
  contact::ContactEstimator est(p);
  const double period = r.t.back() + 1.0 / 500.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) est.update(r.t[k], r.readings[k], r.motion[k]);
  if (!est.estimate().offset_ready) state.SkipWithError("offset not estimated");
  std::size_t k = 0;
  double t_offset = period;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est.update(r.t[k] + t_offset, r.readings[k], r.motion[k]));
    benchmark::DoNotOptimize(est.estimate());
    if (++k == r.t.size()) k = 0, t_offset += period;
  }
}

contact::ContactEstimatorParams cylinder_params() {
  contact::ContactEstimatorParams p;
  p.compensation.load = loadcomp::sim::aluminium_cylinder();
  return p;
}

void BM_ContactUpdatePaper(benchmark::State& state) {
  run_estimator(state, cylinder_params().with_paper_chain());
}
BENCHMARK(BM_ContactUpdatePaper);

void BM_ContactUpdateDefault(benchmark::State& state) { run_estimator(state, cylinder_params()); }
BENCHMARK(BM_ContactUpdateDefault);

}  // namespace
