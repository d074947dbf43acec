#pragma once
/// @file `loadcomp run` (the cell: a real robot and F/T sensor, drivers/) and `loadcomp emulate`
/// (the same cell played by the simulator behind real sockets).
///
///   loadcomp run     --config CELL.yaml [--duration S] [--record FILE.csv] [--dry-run]
///                    [--no-realtime]
///   loadcomp emulate --config CELL.yaml [--scenario NAME|FILE.yaml] [--duration S]
///                    [--sensor-rate HZ] [--timeout N] [--no-realtime]
///
/// run exits 0 when it stopped normally (duration, Ctrl-C / SIGTERM) with the robot brought to
/// rest, 1 otherwise (robot silent or never connected, sensor fault or silent, tracking error).
/// emulate exits 0 at the end of its duration, on the reply's stop request or on Ctrl-C, 1 when
/// the emulated controller stopped the robot (RSI timeout, commanded jump). Both: 5 for an
/// invalid configuration, 6 for one that cannot be read (contract.hpp). Their final report goes
/// to stdout, the progress to stderr.

#include <string>

#include <CLI/CLI.hpp>

namespace loadcomp::cli {

/// Adds the two subcommands to `app` at construction; after parsing, dispatch() runs the one
/// chosen.
class CellCommands {
 public:
  explicit CellCommands(CLI::App& app);
  /// The exit code of the subcommand chosen, or −1 when neither was.
  int dispatch();

 private:
  int run();
  int emulate();

  CLI::App* run_ = nullptr;
  CLI::App* emulate_ = nullptr;
  std::string run_config_, record_path_, emulate_config_, scenario_ = "hand_guiding";
  double run_duration_ = 0.0, emulate_duration_ = 0.0, sensor_rate_ = 1000.0;
  int timeout_ = 100;
  bool dry_run_ = false, no_realtime_ = false, emulate_no_realtime_ = false;
};

}  // namespace loadcomp::cli
