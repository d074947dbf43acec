#include "loadcomp/drivers/cell.hpp"

#include <stdexcept>

#ifdef LOADCOMP_WITH_ABB_EGM
#include "loadcomp/drivers/abb_egm_robot.hpp"
#endif
#include "loadcomp/drivers/kuka_rsi_robot.hpp"
#include "loadcomp/drivers/netft_sensor.hpp"

namespace loadcomp::drivers {

std::unique_ptr<Robot> make_robot(const io::DriversConfig& drivers) {
  switch (drivers.robot) {
    case io::RobotDriver::kKukaRsi: return std::make_unique<KukaRsiRobot>(drivers.kuka_rsi);
    case io::RobotDriver::kAbbEgm:
#ifdef LOADCOMP_WITH_ABB_EGM
      return std::make_unique<AbbEgmRobot>(drivers.abb_egm);
#else
      throw std::invalid_argument(
          "drivers.robot.type: abb_egm: this loadcomp was built without ABB EGM "
          "(LOADCOMP_BUILD_EGM=OFF, protobuf missing)");
#endif
    case io::RobotDriver::kNone: break;
  }
  throw std::invalid_argument(
      "drivers.robot: missing (the cell's robot, e.g. type: kuka_rsi or abb_egm)");
}

std::unique_ptr<ForceTorqueSensor> make_sensor(const io::DriversConfig& drivers) {
  switch (drivers.sensor) {
    case io::SensorDriver::kAtiNetFt: return std::make_unique<NetFtSensor>(drivers.ati_netft);
    case io::SensorDriver::kNone: break;
  }
  throw std::invalid_argument("drivers.sensor: missing (the cell's F/T sensor, e.g. type: ati_netft)");
}

CellRunnerParams runner_params(const io::Config& config) {
  const io::DriversConfig& d = config.drivers;
  CellRunnerParams p;
  p.pipeline = config.pipeline_params();
  p.max_tracking_error = d.max_tracking_error;
  p.max_tracking_angle = d.max_tracking_angle;
  p.stop_timeout = d.stop_timeout;
  p.priority = d.priority;
  if (d.robot == io::RobotDriver::kKukaRsi) {
    p.robot_timeout = d.kuka_rsi.timeout;
    p.connect_timeout = d.kuka_rsi.connect_timeout;
  } else if (d.robot == io::RobotDriver::kAbbEgm) {
    p.robot_timeout = d.abb_egm.timeout;
    p.connect_timeout = d.abb_egm.connect_timeout;
  }
  if (d.sensor == io::SensorDriver::kAtiNetFt) p.bias_at_start = d.ati_netft.bias_at_start;
  return p;
}

RunReport run_cell(const io::Config& config, const RunOptions& options,
                   const std::atomic<bool>* interrupt) {
  CellRunnerParams params = runner_params(config);
  params.duration = options.duration;
  params.dry_run = options.dry_run;
  if (!options.realtime) params.priority = 0;
  // The robot's socket first: it must be listening before the robot's RSI_ON.
  std::unique_ptr<Robot> robot = make_robot(config.drivers);
  std::unique_ptr<ForceTorqueSensor> sensor = make_sensor(config.drivers);
  CellRunner runner(params, *robot, *sensor);
  RunReport report;
  report.robot_name = robot->describe();
  report.sensor_name = sensor->describe();
  if (options.console != nullptr) {
    std::fprintf(options.console, "robot:  %s\nsensor: %s\n%s", report.robot_name.c_str(),
                 report.sensor_name.c_str(),
                 options.dry_run ? "dry run: every correction sent is zero\n" : "");
    std::fprintf(options.console, "waiting for the robot (start its program now)\n");
    std::fflush(options.console);
  }
  // The recorder's thread starts before the control thread asks for SCHED_FIFO (threads inherit it).
  Recorder recorder(runner.records(), {options.record_path, options.console, 1.0});
  report.result = runner.run(interrupt);
  recorder.stop();
  report.reason = runner.reason();
  report.cycles = runner.cycles();
  report.dropped_records = runner.dropped_records();
  report.latency = recorder.latency();
  report.processing = recorder.processing();
  report.realtime = runner.realtime();
  report.robot = robot->stats();
  report.sensor = sensor->stats();
  return report;
}

void print_run_report(const RunReport& r, std::FILE* out) {
  const auto n = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
  std::fprintf(out, "run: %s: %s\n", to_string(r.result), r.reason.c_str());
  std::fprintf(out, "  %llu cycles; latency (robot datagram in -> reply out) median %.1f us, "
                    "p99 %.1f us, max %.1f us; processing median %.1f us, p99 %.1f us\n",
               n(r.cycles), r.latency.median * 1e6,
               r.latency.p99 * 1e6, r.latency.max * 1e6, r.processing.median * 1e6,
               r.processing.p99 * 1e6);
  std::fprintf(out, "  control thread: %s\n", r.realtime.describe().c_str());
  std::fprintf(out, "  robot: %llu replies, %llu malformed (%s), %llu stale, %llu foreign, "
                    "%llu cycles missed, %llu clamped, %llu not following\n",
               n(r.robot.replies),
               n(r.robot.malformed),
               r.robot.malformed > 0 ? r.robot.last_error : "-",
               n(r.robot.stale),
               n(r.robot.foreign),
               n(r.robot.skipped),
               n(r.robot.clamped),
               n(r.robot.not_following));
  std::fprintf(out, "  sensor: %llu samples, %llu lost, %llu duplicated, %llu out of order, "
                    "%llu malformed, %llu unhealthy, %llu start requests\n",
               n(r.sensor.samples),
               n(r.sensor.lost),
               n(r.sensor.duplicated),
               n(r.sensor.out_of_order),
               n(r.sensor.malformed),
               n(r.sensor.unhealthy),
               n(r.sensor.start_requests));
  if (r.dropped_records > 0)
    std::fprintf(out, "  %llu cycle records dropped (recorder too slow)\n",
                 n(r.dropped_records));
}

}  // namespace loadcomp::drivers
