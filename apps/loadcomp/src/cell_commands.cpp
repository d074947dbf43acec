#include "cell_commands.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "loadcomp/drivers/cell.hpp"
#include "loadcomp/drivers/realtime.hpp"
#include "loadcomp/emulators/cell_emulator.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/sim/scenario.hpp"
#include "contract.hpp"

namespace loadcomp::cli {
namespace {

std::atomic<bool> g_interrupted{false};

void on_signal(int) { g_interrupted.store(true); }

/// SIGINT and SIGTERM set g_interrupted; without SA_RESTART, so a waiting poll() returns.
void catch_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

CellCommands::CellCommands(CLI::App& app) {
  run_ = app.add_subcommand(
      "run", "Hand guiding on a real cell (drivers: in the configuration): the robot paces the "
             "loop; Ctrl-C decelerates, stops and exits");
  run_->add_option("--config", run_config_, "cell configuration with a drivers: section")
      ->required();
  run_->add_option("--duration", run_duration_, "stop normally after this many s (0: never)")
      ->check(non_negative());
  run_->add_option("--record", record_path_,
                   "write every cycle as CSV (loadcomp replay reads it; columns in "
                   "drivers/include/loadcomp/drivers/recorder.hpp)");
  run_->add_flag("--dry-run", dry_run_, "compute everything, send zero corrections");
  run_->add_flag("--no-realtime", no_realtime_,
                 "do not ask for SCHED_FIFO and locked memory (drivers.priority)");

  emulate_ = app.add_subcommand(
      "emulate", "Play the cell's KUKA RSI controller and ATI Net F/T with the simulator, on the "
                 "addresses of the configuration (start `loadcomp run` first)");
  emulate_->add_option("--config", emulate_config_, "the cell configuration `loadcomp run` uses")
      ->required();
  emulate_->add_option("--scenario", scenario_,
                       "built-in scenario (" + [] {
                         std::string names;
                         for (const std::string& n : sim::builtin_scenario_names())
                           names += (names.empty() ? "" : ", ") + n;
                         return names;
                       }() + ") or a scenario file")
      ->capture_default_str();
  emulate_->add_option("--duration", emulate_duration_, "s (default: the scenario's)")
      ->check(non_negative());
  emulate_->add_option("--sensor-rate", sensor_rate_, "RDT records per second (Net F/T: up to 7000)")
      ->check(positive())
      ->capture_default_str();
  emulate_->add_option("--timeout", timeout_, "the RSI Timeout: late replies before the robot stops")
      ->check(positive())
      ->capture_default_str();
  emulate_->add_flag("--no-realtime", emulate_no_realtime_,
                     "do not ask for SCHED_FIFO (drivers.priority) and locked memory");
}

int CellCommands::dispatch() {
  if (*run_) return run();
  if (*emulate_) return emulate();
  return -1;
}

int CellCommands::run() {
  const io::Config config = config_from(run_config_);
  drivers::RunOptions options;
  options.duration = run_duration_;
  options.record_path = record_path_;
  options.dry_run = dry_run_;
  options.realtime = !no_realtime_;
  catch_signals();
  const drivers::RunReport report = drivers::run_cell(config, options, &g_interrupted);
  drivers::print_run_report(report, stdout);
  return drivers::exit_code(report.result);
}

int CellCommands::emulate() {
  const io::Config config = config_from(emulate_config_);
  const bool file = std::filesystem::is_regular_file(scenario_);
  const sim::Scenario scenario =
      file ? sim::load_scenario(scenario_) : sim::builtin_scenario(scenario_);
  emulators::CellEmulatorParams params = emulators::emulator_params(config, scenario);
  if (emulate_duration_ > 0.0) params.duration = emulate_duration_;
  params.sensor.rate = sensor_rate_;
  params.robot.timeout = timeout_;
  emulators::CellEmulator emulator(params);
  std::fprintf(stderr,
               "emulate: scenario %s for %.6g s; robot sends to %s:%d every %.0f ms; Net F/T on "
               "%s:%d at %.0f Hz\n",
               scenario.name.c_str(), params.duration, params.robot.address.c_str(),
               params.robot.port, params.robot.cycle * 1e3, params.sensor.address.c_str(),
               emulator.sensor_port(), params.sensor.rate);
  // The controller keeps time like a real one when the system lets it.
  const drivers::RealtimeStatus realtime =
      drivers::make_realtime(emulate_no_realtime_ ? 0 : config.drivers.priority);
  std::fprintf(stderr, "emulate: %s\n", realtime.describe().c_str());
  catch_signals();
  const emulators::EmulatorReport report = emulator.run(&g_interrupted);
  emulators::print_emulator_report(report, stdout);
  return report.stop == emulators::EmulatorStop::kTimeout ||
                 report.stop == emulators::EmulatorStop::kJump
             ? kExitFailed
             : kExitOk;
}

}  // namespace loadcomp::cli
