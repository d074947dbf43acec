/// @file Per-step latency of the real-time chain of Fig. 2: ContactEstimator::update alone,
/// PoseDifferentiator::update + ContactEstimator::update (target ≤ 2 µs median), the
/// AdmittanceController alone, and the whole control::Pipeline::step (target ≤ 3 µs median).
///
/// The input is realistic: the built-in `hand_guiding` scenario (16 s closed loop at 500 Hz,
/// four pushes and two impacts) is simulated once; its true sensor motion goes back through a
/// sim::Robot, which reports noisy flange poses with random quaternion signs, and its F/T
/// readings carry the sensor's noise, quantisation, offset and drift. The stream is played
/// forward then backward (a continuous motion that starts and ends at rest), cycled with time
/// still increasing, and every block is warmed up over one whole cycle first (offset known,
/// filters converged), so that each iteration is a steady-state step.
/// Run: loadcomp_bench --benchmark_filter='Contact|Admittance|Pipeline'
///        --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <cstddef>
#include <vector>

#include <benchmark/benchmark.h>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/control/admittance_controller.hpp"
#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/robot.hpp"
#include "loadcomp/sim/scenario.hpp"

namespace {

using loadcomp::Vector6d;
using loadcomp::control::PipelineParams;
using loadcomp::control::WrenchSample;
using loadcomp::estimation::FlangePoseSample;
using loadcomp::estimation::PoseDerivatives;

/// One forward-and-back cycle of the hand-guiding run, at t_j = j/rate.
struct Stream {
  double dt = 0.0;
  PipelineParams params;               ///< the controller the scenario ran
  std::vector<FlangePoseSample> poses;
  std::vector<WrenchSample> readings;
  std::vector<PoseDerivatives> motion;  ///< the differentiator's estimate at each sample
  std::vector<Vector6d> human;          ///< the contact estimator's output at each sample
};

const Stream& stream() {
  static const Stream s = [] {
    const loadcomp::sim::Scenario scenario = loadcomp::sim::builtin_scenario("hand_guiding");
    loadcomp::sim::ClosedLoop loop = loadcomp::sim::make_closed_loop(scenario);
    const auto& log = loop.run();
    Stream out;
    out.dt = 1.0 / scenario.loop.rate;
    out.params = loop.pipeline().params();
    // The replayed robot does not follow a new pipeline's reference (and the stream runs back
    // and forth): the tracking check runs, its limits cannot apply.
    out.params.max_tracking_error_position = loadcomp::control::kNoLimit;
    out.params.max_tracking_error_orientation = loadcomp::control::kNoLimit;
    loadcomp::sim::Robot robot(scenario.loop.robot);
    const std::size_t n = log.size();
    for (std::size_t j = 0; j < 2 * (n - 1); ++j) {
      const auto& r = log[j < n ? j : 2 * (n - 1) - j];
      const double t = static_cast<double>(j) * out.dt;
      robot.set_motion(r.truth);
      out.poses.push_back(robot.measure(t));
      out.readings.push_back({t, r.reading});
    }
    loadcomp::estimation::PoseDifferentiator differentiator(out.params.differentiator);
    loadcomp::contact::ContactEstimator contact(out.params.contact);
    for (std::size_t j = 0; j < out.poses.size(); ++j) {
      differentiator.update(out.poses[j]);
      out.motion.push_back(differentiator.estimate());
      contact.update(out.readings[j].t, out.readings[j].reading_sensor, out.motion.back());
      out.human.push_back(contact.estimate().human);
    }
    return out;
  }();
  return s;
}

/// Index into the stream and the time offset of the current cycle (time keeps increasing).
class Cursor {
 public:
  explicit Cursor(int cycles_done) : t_offset_(static_cast<double>(cycles_done) * period()) {}
  std::size_t index() const { return k_; }
  double t() const { return stream().poses[k_].t + t_offset_; }
  FlangePoseSample pose() const {
    FlangePoseSample p = stream().poses[k_];
    p.t += t_offset_;
    return p;
  }
  WrenchSample reading() const {
    WrenchSample w = stream().readings[k_];
    w.t += t_offset_;
    return w;
  }
  void advance() {
    if (++k_ == stream().poses.size()) {
      k_ = 0;
      t_offset_ += period();
    }
  }

 private:
  static double period() { return static_cast<double>(stream().poses.size()) * stream().dt; }
  std::size_t k_ = 0;
  double t_offset_;
};

void BM_ContactEstimatorUpdate(benchmark::State& state) {
  const Stream& s = stream();
  loadcomp::contact::ContactEstimator contact(s.params.contact);
  Cursor warm_up(0);
  for (std::size_t j = 0; j < s.poses.size(); ++j, warm_up.advance())
    contact.update(warm_up.t(), s.readings[j].reading_sensor, s.motion[j]);
  if (!contact.estimate().offset_ready) state.SkipWithError("offset not estimated");
  Cursor cursor(1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(contact.update(cursor.t(), s.readings[cursor.index()].reading_sensor,
                                            s.motion[cursor.index()]));
    benchmark::DoNotOptimize(contact.estimate());
    cursor.advance();
  }
}
BENCHMARK(BM_ContactEstimatorUpdate);

void BM_DifferentiatorAndContactUpdate(benchmark::State& state) {
  const Stream& s = stream();
  loadcomp::estimation::PoseDifferentiator differentiator(s.params.differentiator);
  loadcomp::contact::ContactEstimator contact(s.params.contact);
  Cursor cursor(0);
  const auto step = [&] {
    differentiator.update(cursor.pose());
    benchmark::DoNotOptimize(contact.update(cursor.t(), s.readings[cursor.index()].reading_sensor,
                                            differentiator.estimate()));
    benchmark::DoNotOptimize(contact.estimate());
    cursor.advance();
  };
  for (std::size_t j = 0; j < s.poses.size(); ++j) step();
  if (!contact.estimate().offset_ready) state.SkipWithError("offset not estimated");
  for (auto _ : state) step();
}
BENCHMARK(BM_DifferentiatorAndContactUpdate);

void BM_AdmittanceControllerUpdate(benchmark::State& state) {
  const Stream& s = stream();
  loadcomp::control::AdmittanceController admittance(s.params.admittance);
  admittance.reset({s.motion[0].p_base_sensor, s.motion[0].q_base_sensor});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(admittance.update(s.human[k], s.motion[k].q_base_sensor, s.dt));
    benchmark::DoNotOptimize(admittance.reference());
    if (++k == s.human.size()) k = 0;
  }
}
BENCHMARK(BM_AdmittanceControllerUpdate);

void BM_PipelineStep(benchmark::State& state) {
  loadcomp::control::Pipeline pipeline(stream().params);
  Cursor cursor(0);
  const auto step = [&] {
    const FlangePoseSample pose = cursor.pose();
    const WrenchSample reading = cursor.reading();
    benchmark::DoNotOptimize(pipeline.step(cursor.t(), &pose, &reading));
    cursor.advance();
  };
  for (std::size_t j = 0; j < stream().poses.size(); ++j) step();
  if (!pipeline.output().ready || !pipeline.contact_estimator().estimate().offset_ready)
    state.SkipWithError("pipeline not started");
  for (auto _ : state) step();
}
BENCHMARK(BM_PipelineStep);

}  // namespace
