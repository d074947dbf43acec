#pragma once
/// @file A cell from its configuration: the drivers of `drivers:`, the runner's parameters, and
/// the whole `loadcomp run` session (runner on this thread, recorder on another).

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "loadcomp/drivers/cell_runner.hpp"
#include "loadcomp/drivers/ft_sensor.hpp"
#include "loadcomp/drivers/realtime.hpp"
#include "loadcomp/drivers/recorder.hpp"
#include "loadcomp/drivers/robot.hpp"
#include "loadcomp/io/config.hpp"

namespace loadcomp::drivers {

/// The robot of drivers.robot (binds its socket). Throws std::invalid_argument when the
/// section is absent, std::runtime_error when the socket cannot be bound.
std::unique_ptr<Robot> make_robot(const io::DriversConfig& drivers);
/// The F/T sensor of drivers.sensor. Throws like make_robot.
std::unique_ptr<ForceTorqueSensor> make_sensor(const io::DriversConfig& drivers);

/// The runner's parameters from a configuration: its pipeline, drivers.max_tracking_*,
/// stop_timeout, priority, the robot's timeouts and the sensor's bias_at_start.
CellRunnerParams runner_params(const io::Config& config);

struct RunOptions {
  double duration = 0.0;    ///< s, 0: until interrupted
  std::string record_path;  ///< "" records nothing
  bool dry_run = false;
  bool realtime = true;     ///< ask for drivers.priority (SCHED_FIFO) and locked memory
  std::FILE* console = stderr;  ///< events and status; nullptr for none
};

struct RunReport {
  RunResult result = RunResult::kRunning;
  std::string reason;
  std::uint64_t cycles = 0;
  std::uint64_t dropped_records = 0;
  LatencySummary latency;     ///< reply sent − robot datagram received by the kernel
  LatencySummary processing;  ///< reply sent − robot datagram read
  RealtimeStatus realtime;
  RobotStats robot;
  SensorStats sensor;
  std::string robot_name, sensor_name;
};

/// `loadcomp run`: builds the drivers and the runner, starts the recorder, runs on the calling
/// thread until the run ends, stops the sensor stream and returns the report. `interrupt` set
/// to true stops normally (signal handlers). Throws std::invalid_argument / std::runtime_error
/// for a configuration without drivers, a socket that cannot be bound or a file that cannot be
/// written.
RunReport run_cell(const io::Config& config, const RunOptions& options,
                   const std::atomic<bool>* interrupt = nullptr);

/// The end-of-run summary, a few lines.
void print_run_report(const RunReport& report, std::FILE* out);

}  // namespace loadcomp::drivers
