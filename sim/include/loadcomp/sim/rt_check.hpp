#pragma once
/// @file `loadcomp rt-check`: the pipeline in a periodic real-time loop, fed by a simulated
/// robot and F/T sensor, with its cycle-time and wake-up-jitter statistics.

#include <cstdint>
#include <ostream>
#include <string>

#include "loadcomp/control/pipeline.hpp"

namespace loadcomp::sim {

struct RtCheckOptions {
  double rate = 500.0;    ///< Hz, loop rate; > 0
  double seconds = 10.0;  ///< s, length of the loop; > 0
  int priority = 80;      ///< SCHED_FIFO priority asked for, 1 … 99
  /// The controller. Its differentiator.flange_to_sensor, contact.compensation (load, gravity,
  /// reading sign) and contact.sensor_range are simulated too; the loop rate is `rate`.
  control::PipelineParams pipeline;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Percentiles of a set of durations, ns.
struct Percentiles {
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0;
};

struct RtCheckReport {
  double rate = 0.0;
  std::int64_t cycles = 0;
  bool sched_fifo = false;      ///< SCHED_FIFO was granted
  int priority = 0;             ///< its priority (0 without SCHED_FIFO)
  std::string sched_error;      ///< why SCHED_FIFO was not granted
  bool memory_locked = false;   ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  std::string mlock_error;      ///< why not
  Percentiles cycle_time;       ///< ns, compute time of Pipeline::step
  Percentiles wakeup_jitter;    ///< ns, actual − scheduled wake-up time
  std::int64_t overruns = 0;    ///< cycles whose step ended after the next scheduled wake-up
  std::int64_t fault_cycles = 0;  ///< cycles whose step reported a fault
  bool ready = false;           ///< the pipeline started and its offset became known
};

/// Simulates the built-in hand-guiding scenario (at options.rate, with the configured mounting,
/// load and sensor) and records the poses the robot reports and the sensor's readings, played
/// forward then backward so the stream can be cycled. Then runs Pipeline::step once per period:
/// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to the k-th deadline t₀ + k/rate, the k-th
/// sample (time k/rate), timed with CLOCK_MONOTONIC. SCHED_FIFO (sched_setscheduler) and
/// mlockall are requested and reported; without them the loop runs at normal priority. Nothing
/// is allocated inside the loop. The scheduling policy is restored before returning.
RtCheckReport run_rt_check(const RtCheckOptions& options);

/// The report as text: scheduling, memory locking, the two percentile rows in µs, overruns.
void print_rt_check_report(const RtCheckReport& report, std::ostream& os);

}  // namespace loadcomp::sim
