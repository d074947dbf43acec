#include "loadcomp/sim/rt_check.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/robot.hpp"
#include "loadcomp/sim/scenario.hpp"

namespace loadcomp::sim {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;
/// Steps of a throwaway pipeline before the loop, to warm the caches and the branch predictor.
constexpr std::size_t kWarmUpSteps = 200;

std::int64_t now_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

/// The robot's reported poses and the sensor's readings over one forward-and-back cycle of the
/// simulated hand-guiding run, at t_j = j/rate.
struct Stream {
  std::vector<estimation::FlangePoseSample> poses;
  std::vector<control::WrenchSample> readings;
};

Stream record_stream(const RtCheckOptions& options) {
  Scenario scenario = builtin_scenario("hand_guiding");
  ClosedLoopParams& loop = scenario.loop;
  loop.rate = options.rate;
  loop.pipeline = options.pipeline;
  loop.robot.flange_to_sensor = options.pipeline.differentiator.flange_to_sensor;
  loop.load = options.pipeline.contact.compensation.load;
  loop.sensor.g_base = options.pipeline.contact.compensation.g_base;
  loop.sensor.reading = options.pipeline.contact.compensation.reading;
  loop.sensor.range = options.pipeline.contact.sensor_range;
  ClosedLoop closed_loop = make_closed_loop(scenario);
  const std::vector<StepRecord>& log = closed_loop.run();

  // Forward then backward: the run starts and ends at rest, so the cycle has no jump.
  Robot robot(loop.robot);
  const std::size_t n = log.size();
  Stream stream;
  stream.poses.reserve(2 * (n - 1));
  stream.readings.reserve(2 * (n - 1));
  for (std::size_t j = 0; j < 2 * (n - 1); ++j) {
    const StepRecord& r = log[j < n ? j : 2 * (n - 1) - j];
    const double t = static_cast<double>(j) / options.rate;
    robot.set_motion(r.truth);
    stream.poses.push_back(robot.measure(t));
    stream.readings.push_back({t, r.reading});
  }
  return stream;
}

/// Nearest-rank percentiles; sorts values.
Percentiles percentiles(std::vector<std::int64_t>& values) {
  Percentiles p;
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  const auto at = [&values](double q) {
    const double rank = std::ceil(q * static_cast<double>(values.size()));
    const auto i = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
    return static_cast<double>(values[std::min(i, values.size() - 1)]);
  };
  p.p50 = at(0.50);
  p.p90 = at(0.90);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  p.max = static_cast<double>(values.back());
  return p;
}

void print_row(std::ostream& os, const char* name, const Percentiles& p) {
  char line[160];
  std::snprintf(line, sizeof line, "%-20s %9.2f %9.2f %9.2f %9.2f %9.2f\n", name, p.p50 * 1e-3,
                p.p90 * 1e-3, p.p99 * 1e-3, p.p999 * 1e-3, p.max * 1e-3);
  os << line;
}

}  // namespace

void RtCheckOptions::validate() const {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("rate: must be positive and finite");
  if (!(seconds > 0.0) || !std::isfinite(seconds) || seconds * rate > 1e9)
    throw std::invalid_argument("seconds: must be positive (and at most 1e9 cycles)");
  if (priority < 1 || priority > 99) throw std::invalid_argument("priority: must be in 1 … 99");
}

RtCheckReport run_rt_check(const RtCheckOptions& options) {
  options.validate();
  RtCheckOptions at_rate = options;
  at_rate.pipeline.differentiator.nominal_dt = 1.0 / options.rate;
  at_rate.pipeline.contact.low_pass.sample_rate = options.rate;
  // The recorded robot does not follow this pipeline's reference (and the stream runs back and
  // forth): the tracking check runs, its limits cannot apply.
  at_rate.pipeline.max_tracking_error_position = control::kNoLimit;
  at_rate.pipeline.max_tracking_error_orientation = control::kNoLimit;
  at_rate.pipeline.validate();

  const Stream stream = record_stream(at_rate);
  const std::size_t m = stream.poses.size();
  const double cycle_duration = static_cast<double>(m) / options.rate;  // s, one stream cycle
  const auto n = static_cast<std::size_t>(std::llround(options.seconds * options.rate));
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / options.rate));

  RtCheckReport report;
  report.rate = options.rate;
  report.cycles = static_cast<std::int64_t>(n);
  std::vector<std::int64_t> compute(n, 0), jitter(n, 0);  // touched now, not in the loop

  {  // Warm-up on a throwaway pipeline.
    control::Pipeline warm_up(at_rate.pipeline);
    for (std::size_t j = 0; j < std::min(kWarmUpSteps, m); ++j)
      warm_up.step(stream.poses[j].t, &stream.poses[j], &stream.readings[j]);
  }
  control::Pipeline pipeline(at_rate.pipeline);

  // Real-time scheduling and locked memory, when permitted.
  const int old_policy = ::sched_getscheduler(0);
  sched_param old_param{};
  ::sched_getparam(0, &old_param);
  sched_param fifo{};
  fifo.sched_priority = options.priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &fifo) == 0) {
    report.sched_fifo = true;
    report.priority = options.priority;
  } else {
    report.sched_error = std::strerror(errno);
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
    report.memory_locked = true;
  else
    report.mlock_error = std::strerror(errno);

  // The loop: no allocation, no I/O.
  const std::int64_t start = now_ns() + period_ns;
  std::int64_t overruns = 0, fault_cycles = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t deadline = start + static_cast<std::int64_t>(k) * period_ns;
    const timespec wake = to_timespec(deadline);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
    const std::int64_t woke = now_ns();
    const std::size_t j = k % m;
    const double t_offset = static_cast<double>(k / m) * cycle_duration;
    estimation::FlangePoseSample pose = stream.poses[j];
    control::WrenchSample reading = stream.readings[j];
    pose.t += t_offset;
    reading.t += t_offset;
    const control::PipelineOutput& out = pipeline.step(pose.t, &pose, &reading);
    const std::int64_t done = now_ns();
    compute[k] = done - woke;
    jitter[k] = woke - deadline;
    if (done > deadline + period_ns) ++overruns;
    if (out.faults != control::kFaultNone) ++fault_cycles;
  }

  if (report.memory_locked) ::munlockall();
  if (report.sched_fifo) ::sched_setscheduler(0, old_policy, &old_param);
  report.overruns = overruns;
  report.fault_cycles = fault_cycles;
  report.ready = pipeline.output().ready && pipeline.contact_estimator().estimate().offset_ready;
  report.cycle_time = percentiles(compute);
  report.wakeup_jitter = percentiles(jitter);
  return report;
}

void print_rt_check_report(const RtCheckReport& report, std::ostream& os) {
  char line[200];
  std::snprintf(line, sizeof line, "rt-check: %g Hz, %lld cycles (%g s), simulated hand guiding\n",
                report.rate, static_cast<long long>(report.cycles),
                static_cast<double>(report.cycles) / report.rate);
  os << line;
  if (report.sched_fifo)
    os << "scheduling: SCHED_FIFO priority " << report.priority << "\n";
  else
    os << "scheduling: normal (SCHED_FIFO refused: " << report.sched_error << ")\n";
  if (report.memory_locked)
    os << "memory: locked (mlockall)\n";
  else
    os << "memory: not locked (mlockall: " << report.mlock_error << ")\n";
  std::snprintf(line, sizeof line, "%-20s %9s %9s %9s %9s %9s\n", "us", "p50", "p90", "p99",
                "p99.9", "max");
  os << line;
  print_row(os, "cycle time", report.cycle_time);
  print_row(os, "wake-up jitter", report.wakeup_jitter);
  os << "overruns: " << report.overruns << " of " << report.cycles
     << " cycles (step ended after the next wake-up time)\n";
  os << "faults: " << report.fault_cycles << " of " << report.cycles << " cycles; pipeline "
     << (report.ready ? "started, offset known" : "NOT started") << "\n";
}

}  // namespace loadcomp::sim
