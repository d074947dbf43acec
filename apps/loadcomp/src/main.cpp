/// @file The loadcomp command-line tool: parses the options, calls the libraries, prints.
///
///   loadcomp help     [SUBCOMMAND]            (also: --help after any subcommand, --version)
///   loadcomp replay   [--config FILE] --in LOG.csv --out OUT.csv [--json]
///   loadcomp generate [--trajectory sinusoid|minjerk|excitation] [--seconds S] [--rate HZ]
///                     [--rest S] [--ft-exact] [--push-every S] [--imu] ... --out LOG.csv
///   loadcomp demo     [--config FILE] [--in LOG.csv] [--out-dir DIR] [--quick] [--json]
///   loadcomp excite   [--config FILE] [--seconds 24] [--rate HZ] [limits...] --out TRAJ.csv
///   loadcomp identify [--config FILE] --in LOG.csv --out LOAD.yaml [--json]
///   loadcomp identify-servo [--config FILE] --in LOG.csv --out SERVO.yaml [--json]
///   loadcomp rt-check [--config FILE] [--rate 500] [--seconds 10] [--priority 80] [--json]
///   loadcomp run      --config CELL.yaml [--duration S] [--record FILE.csv] [--dry-run]
///   loadcomp emulate  --config CELL.yaml [--scenario NAME] [--duration S]
///
/// Results (summaries, `--json` documents) go to stdout; diagnostics (errors, warnings,
/// progress) to stderr. Every input file is checked readable and every output file writable
/// before any work. Exit codes: contract.hpp (the table in apps/loadcomp/README.md).

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "loadcomp/identification/excitation_file.hpp"
#include "loadcomp/identification/log_identification.hpp"
#include "loadcomp/identification/servo_identification.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/replay.hpp"
#include "loadcomp/demo/report.hpp"
#include "loadcomp/sim/generate.hpp"
#include "loadcomp/sim/rt_check.hpp"
#include "contract.hpp"
#include "json_summaries.hpp"
#ifdef LOADCOMP_WITH_DRIVERS
#include "cell_commands.hpp"
#endif

#ifndef LOADCOMP_SOURCE_DIR
#define LOADCOMP_SOURCE_DIR "."
#endif
#ifndef LOADCOMP_DATA_FROM_BIN
#define LOADCOMP_DATA_FROM_BIN "../share/loadcomp"
#endif
#ifndef LOADCOMP_VERSION
#define LOADCOMP_VERSION "unknown"
#endif

namespace {

using namespace loadcomp;
using namespace loadcomp::cli;

/// A file bundled with loadcomp: <bin>/LOADCOMP_DATA_FROM_BIN/<name> beside an installed
/// binary, else <source tree>/<source_path>.
std::string bundled(const char* name, const char* source_path) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        (exe.parent_path() / LOADCOMP_DATA_FROM_BIN / name).lexically_normal();
    if (std::filesystem::exists(installed, error)) return installed.string();
  }
  return std::string(LOADCOMP_SOURCE_DIR) + "/" + source_path;
}

/// --log-format, --time-unit and --position-unit of a subcommand that reads a log.
struct LogFlags {
  std::string format, time_unit, position_unit;

  void add_to(CLI::App* command) {
    command->add_option("--log-format", format,
                        "the log's columns and units: loadcomp (t px py pz qw qx qy qz; s, m), "
                        "kuka (X Y Z mm, A B C deg), abb (x y z mm, q1..q4); replaces the "
                        "configuration's log section")
        ->check(CLI::IsMember(std::vector<std::string>(io::kLogFormats.begin(), io::kLogFormats.end())));
    command->add_option("--time-unit", time_unit,
                        "unit of the t column: s, ms, us or ns (default: the log format's)")
        ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
    command->add_option("--position-unit", position_unit,
                        "unit of the positions: m or mm (default: the log format's)")
        ->check(CLI::IsMember({"m", "mm"}));
  }

  /// The configuration's log format, or the preset --log-format names, with the units given.
  io::LogFormat applied(const io::LogFormat& configured) const {
    io::LogFormat log = format.empty() ? configured : io::LogFormat::preset(format);
    for (const auto& [name, seconds] : io::kTimeUnits)
      if (name == time_unit) log.time_scale = seconds;
    for (const auto& [name, metres] : io::kPositionUnits)
      if (name == position_unit) log.position_scale = metres;
    return log;
  }
};

/// "\r  37 %" on a terminal, nothing otherwise.
std::function<void(std::uint64_t, std::uint64_t)> terminal_progress() {
  if (!::isatty(STDERR_FILENO)) return {};
  return [last = -1](std::uint64_t done, std::uint64_t total) mutable {
    const int percent = total > 0 ? static_cast<int>(100 * done / total) : 100;
    if (percent == last) return;
    last = percent;
    std::fprintf(stderr, "\r  %3d %%%s", percent, percent == 100 ? "\n" : "");
    std::fflush(stderr);
  };
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"loadcomp: payload dynamics compensation for hand guiding (tools)", "loadcomp"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("loadcomp ") + LOADCOMP_VERSION);

  std::string help_topic;
  auto* help_cmd = app.add_subcommand("help", "Show the help of loadcomp or of one subcommand");
  help_cmd->add_option("subcommand", help_topic, "the subcommand to describe");

  std::string config_path, in_path, out_path;
  auto* replay_cmd = app.add_subcommand(
      "replay", "Estimate velocities and accelerations from a logged flange-pose trajectory");
  replay_cmd->add_option("--config", config_path, "YAML configuration (default: built-in)")
      ;
  replay_cmd->add_option("--in", in_path,
                         "input CSV: t, px, py, pz, qw, qx, qy, qz, optionally fx..tz (by name; other "
                         "names, units and angles: --log-format, the configuration's log)")
      ->required();
  replay_cmd->add_option("--out", out_path,
                         "output CSV: t, estimates, their standard deviations, contact outputs")
      ->required();
  bool replay_json = false;
  replay_cmd->add_flag("--json", replay_json, "the summary as one JSON object on stdout");
  LogFlags replay_log;
  replay_log.add_to(replay_cmd);
  io::ReplayOptions replay_options;
  replay_cmd->add_option("--rate-tolerance", replay_options.rate_tolerance,
                         "refuse a log whose measured rate differs from the configured rate by "
                         "more than this share")
      ->check(positive())
      ->capture_default_str();
  replay_cmd->add_flag("--adapt-rate", replay_options.adapt_rate,
                       "on a rate mismatch, run the filters at the log's measured rate instead");
  double max_rejected_share = 0.01;
  replay_cmd->add_option("--max-rejected-share", max_rejected_share,
                         "fail (exit 1) when the pose of more than this share of the rows is "
                         "rejected (rows without an F/T reading do not count)")
      ->check(within(0.0, 1.0))
      ->capture_default_str();
  bool replay_strict = false;
  replay_cmd->add_flag("--strict", replay_strict,
                       "fail (exit 1) on implausible motion (speeds, accelerations, orientation "
                       "steps beyond any robot) instead of warning");

  sim::GenerateOptions gen;
  std::string trajectory = "minjerk", gen_config_path, gen_out;
  auto* generate_cmd =
      app.add_subcommand("generate", "Write a noisy example log with its truth columns");
  generate_cmd->add_option("--trajectory", trajectory, "sinusoid, minjerk or excitation")
      ->check(CLI::IsMember({"sinusoid", "minjerk", "excitation"}))
      ->capture_default_str();
  generate_cmd->add_option("--seconds", gen.seconds, "length, s")->check(positive())
      ->capture_default_str();
  generate_cmd->add_option("--rate", gen.rate, "sample rate, Hz (default: the configuration's)")
      ->check(positive())
      ->capture_default_str();
  generate_cmd->add_option("--noise-position", gen.noise_position, "position noise sigma, m")
      ->capture_default_str();
  generate_cmd->add_option("--noise-rotation", gen.noise_rotation, "rotation noise sigma, rad")
      ->capture_default_str();
  generate_cmd->add_option("--flip-sign-every", gen.flip_sign_every,
                           "toggle the quaternion's sign every N rows (0: never)")
      ->capture_default_str();
  generate_cmd->add_option("--seed", gen.seed, "noise seed")->capture_default_str();
  generate_cmd->add_option("--rest", gen.rest, "rest at the start pose before the motion, s")
      ->check(non_negative())
      ->capture_default_str();
  bool ft_exact = false;
  generate_cmd->add_flag("--ft-exact", ft_exact,
                         "F/T readings without noise and quantisation (the offset stays)");
  generate_cmd->add_option("--push-every", gen.push_every,
                           "a 2 s human push along sensor x every S seconds (0: none)")
      ->capture_default_str();
  generate_cmd->add_option("--push-force", gen.push_force, "peak force of each push, N")
      ->capture_default_str();
  generate_cmd->add_flag("--imu", gen.imu,
                         "IMU columns imu_gx..imu_gz (rad/s) and imu_ax..imu_az (specific force, "
                         "m/s^2) of a BMI088-class IMU on the sensor, at the log's rate");
  generate_cmd->add_option("--config", gen_config_path,
                           "YAML configuration whose flange_to_sensor, gravity, load and "
                           "sensor are simulated")
      ;
  generate_cmd->add_option("--out", gen_out, "output CSV")->required();

  std::string demo_config_path;
  demo::ReportOptions demo_report;
  demo_report.replay.in_path = bundled("example_log.csv", "data/example_log.csv");
  demo_report.plot_script = bundled("plot_report.py", "tools/plot_report.py");
  auto* demo_cmd = app.add_subcommand(
      "demo", "Run the paper's experiments in simulation and write a report (report.md, CSVs, "
              "figures); includes the replay of the bundled example log");
  demo_cmd->add_option("--in", demo_report.replay.in_path, "log with truth columns")->capture_default_str();
  demo_cmd->add_option("--out-dir", demo_report.out_dir, "the report folder (report.md, CSVs, PNGs)")
      ->capture_default_str();
  demo_cmd->add_flag("--quick", demo_report.quick, "shorter scenarios (for tests)");
  bool demo_json = false;
  demo_cmd->add_flag("--json", demo_json,
                     "the figures of merit as one JSON object on stdout (progress on stderr)");
  demo_cmd->add_option("--config", demo_config_path, "YAML configuration (default: built-in)")
      ;

  identification::ExciteOptions excite;
  std::string excite_config_path, excite_out;
  double excite_rate = 0.0;
  std::vector<double> excite_workspace, excite_center, excite_rotation;
  auto* excite_cmd = app.add_subcommand(
      "excite", "Write an exciting trajectory (flange poses) for payload identification");
  excite_cmd->add_option("--config", excite_config_path,
                         "YAML configuration: flange_to_sensor, gravity, rate (default: built-in)")
      ;
  excite_cmd->add_option("--out", excite_out, "output CSV: t, flange pose, v, a, w, dw")
      ->required();
  excite_cmd->add_option("--seconds", excite.excitation.duration, "length, s")
      ->check(positive())
      ->capture_default_str();
  excite_cmd->add_option("--rate", excite_rate,
                         "rows per second, Hz (default: the configuration's rate)")
      ->check(positive());
  excite_cmd->add_option("--max-speed", excite.excitation.max_speed, "m/s, sensor origin")
      ->capture_default_str();
  excite_cmd->add_option("--max-acceleration", excite.excitation.max_acceleration, "m/s^2")
      ->capture_default_str();
  excite_cmd->add_option("--max-angular-speed", excite.excitation.max_angular_speed, "rad/s")
      ->capture_default_str();
  excite_cmd->add_option("--max-angular-acceleration", excite.excitation.max_angular_acceleration,
                         "rad/s^2")
      ->capture_default_str();
  excite_cmd->add_option("--max-angle", excite.excitation.max_angle,
                         "rad, rotation about each base axis from the centre orientation")
      ->capture_default_str();
  excite_cmd->add_option("--workspace", excite_workspace,
                         "m, half extent per base axis of the sensor origin's box "
                         "(default 0.2 0.2 0.15)")
      ->expected(3);
  excite_cmd->add_option("--center", excite_center,
                         "m, sensor origin at start and end, base frame (default 0.5 0 0.4)")
      ->expected(3);
  excite_cmd->add_option("--center-rotation", excite_rotation,
                         "sensor orientation at start and end, qw qx qy qz "
                         "(default 0 1 0 0: z down)")
      ->expected(4);
  excite_cmd->add_option("--seed", excite.excitation.seed, "of the random candidates")
      ->capture_default_str();
  excite_cmd->add_option("--candidates", excite.excitation.candidates,
                         "candidates tried; the best conditioned is kept")
      ->capture_default_str();

  identification::IdentifyOptions ident;
  std::string ident_config_path, ident_in, ident_out;
  auto* identify_cmd = app.add_subcommand(
      "identify", "Fit the load's mass, centre of mass and inertia to a log of an excitation");
  identify_cmd->add_option("--config", ident_config_path,
                           "YAML configuration: differentiator, flange_to_sensor, gravity, sensor "
                           "(default: built-in)")
      ;
  identify_cmd->add_option("--in", ident_in,
                           "log CSV: t, px, py, pz, qw, qx, qy, qz, fx, fy, fz, tx, ty, tz "
                           "(by name; other names, units and angles: --log-format)")
      ->required();
  identify_cmd->add_option("--out", ident_out, "the `load` section to paste into the configuration")
      ->required();
  identify_cmd->add_option("--sigma-factor", ident.sigma_factor,
                           "uncertainty.absolute written as this many sigma")
      ->capture_default_str();
  identify_cmd->add_option("--max-condition", ident.identification.max_condition_number,
                           "refuse a log whose column-scaled condition number is above this")
      ->capture_default_str();
  identify_cmd->add_option("--min-angular-acceleration",
                           ident.identification.min_angular_acceleration_rms,
                           "rad/s^2, refuse a log whose RMS |domega| is below this")
      ->capture_default_str();
  std::vector<double> reading_std;
  LogFlags ident_log;
  ident_log.add_to(identify_cmd);
  identify_cmd->add_option("--reading-std", reading_std,
                           "the sensor's noise sigma per component, fx fy fz (N) tx ty tz (N m): "
                           "the fit's weights (default: measured on the log's first rest of at "
                           "least 0.4 s, else an ATI Mini45's, 0.0350 N, 8.9e-4 N m)")
      ->expected(6)
      ->check(positive());
  bool identify_json = false;
  identify_cmd->add_flag("--json", identify_json, "the summary as one JSON object on stdout");

  identification::ServoFitOptions servo_fit;
  std::string servo_config_path, servo_in, servo_out;
  auto* servo_cmd = app.add_subcommand(
      "identify-servo", "Fit the robot's position loop (differentiator.servo) to a log of the "
                        "references sent and the poses reported");
  servo_cmd->add_option("--config", servo_config_path,
                        "YAML configuration: flange_to_sensor (default: built-in)");
  servo_cmd->add_option("--in", servo_in,
                        "log CSV: t, px, py, pz, qw, qx, qy, qz, ref_px, ref_py, ref_pz, ref_qw, "
                        "ref_qx, ref_qy, ref_qz (by name; a `loadcomp run --record` file has them; "
                        "other names, units and angles: --log-format)")
      ->required();
  servo_cmd->add_option("--out", servo_out, "the `differentiator` section to use with --config")
      ->required();
  LogFlags servo_log;
  servo_log.add_to(servo_cmd);
  bool servo_json = false;
  servo_cmd->add_flag("--json", servo_json, "the summary as one JSON object on stdout");

  sim::RtCheckOptions rt;
  std::string rt_config_path;
  auto* rt_cmd = app.add_subcommand(
      "rt-check", "Run the pipeline in a periodic real-time loop on a simulated robot and sensor; "
                  "report cycle time, wake-up jitter and overruns");
  rt_cmd->add_option("--rate", rt.rate, "loop rate, Hz")->check(positive())
      ->capture_default_str();
  rt_cmd->add_option("--seconds", rt.seconds, "length of the loop, s")
      ->check(positive())->capture_default_str();
  rt_cmd->add_option("--priority", rt.priority, "SCHED_FIFO priority asked for")
      ->check(within(1, 99))->capture_default_str();
  bool rt_json = false;
  rt_cmd->add_flag("--json", rt_json, "the report as one JSON object on stdout");
  rt_cmd->add_option("--config", rt_config_path, "YAML configuration (default: built-in)")
      ;

#ifdef LOADCOMP_WITH_DRIVERS
  cli::CellCommands cell_commands(app);  // run, emulate
#endif
  if (const std::string word = unknown_subcommand(app, argc, argv); !word.empty()) {
    std::cerr << "loadcomp: unknown subcommand '" << word << "'; the subcommands are "
              << subcommand_names(app) << " (loadcomp help)\n";
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const ParseFailure failure = describe_parse_error(app, e);
    std::cerr << failure.message << "\n";
    return failure.code;
  }

  try {
    if (*help_cmd) {
      if (help_topic.empty()) {
        std::cout << top_level_help(app);
        return kExitOk;
      }
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        if (sub->check_name(help_topic)) {
          std::cout << sub->help(app.get_name());
          return kExitOk;
        }
      throw UsageError("help: unknown subcommand '" + help_topic + "' (loadcomp help)");
    }
#ifdef LOADCOMP_WITH_DRIVERS
    if (const int code = cell_commands.dispatch(); code >= 0) return code;
#endif
    if (*rt_cmd) {
      const io::Config config = config_from(rt_config_path);
      rt.pipeline = config.pipeline_params();
      const sim::RtCheckReport result = sim::run_rt_check(rt);
      if (rt_json)
        write_json(result, std::cout);
      else
        sim::print_rt_check_report(result, std::cout);
      if (!result.ready)
        std::cerr << "loadcomp rt-check: the pipeline did not start within --seconds " << rt.seconds
                  << ": it needs the differentiator's start-up, then the robot at rest for the "
                     "offset window (contact.offset.window = "
                  << config.contact.offset_estimation.duration
                  << " s); give a longer --seconds\n";
      return result.ready ? kExitOk : kExitFailed;
    }
    if (*replay_cmd) {
      io::ReplayOptions& options = replay_options;
      require_readable("--in", in_path);
      const io::Config config = config_from(config_path);
      require_writable("--out", out_path);
      options.differentiator = config.differentiator;
      options.imu_from_columns = !config.imu_enabled_given;
      options.contact = config.contact;
      options.progress = terminal_progress();
      options.log = replay_log.applied(config.log);
      io::ReplayReport result;
      try {
        result = io::replay(in_path, out_path, options);
      } catch (const io::RateMismatch& e) {
        std::cerr << "loadcomp replay: " << e.what()
                  << " (the configuration's `rate`, --adapt-rate, or --time-unit)\n";
        return kExitFailed;
      }
      if (replay_json)
        write_json(result, std::cout);
      else
        io::print_summary(result, std::cout);
      int code = kExitOk;
      for (const io::ImplausibleRows& r : result.implausible) {
        std::cerr << "loadcomp replay: " << (replay_strict ? "" : "warning: ") << in_path << ":"
                  << r.first_line << ": " << r.count << " rows with " << r.what << " = "
                  << r.limit << " (worst " << r.worst << "; units m, s, rad): beyond any robot; "
                  << "wrong units (--time-unit, --position-unit) or a broken pose stream?\n";
        if (replay_strict) code = kExitFailed;
      }
      if (result.pose_rejected_share() > max_rejected_share) {
        std::cerr << "loadcomp replay: " << in_path << ": " << 100.0 * result.pose_rejected_share()
                  << " % of the " << result.rows_read << " rows have a rejected pose, more than "
                  << "--max-rejected-share " << max_rejected_share
                  << " (the output is kept for inspection)\n";
        code = kExitFailed;
      }
      return code;
    }
    if (*generate_cmd) {
      gen.trajectory = sim::parse_trajectory_kind(trajectory);
      gen.ft_noise = !ft_exact;
      if (!gen_config_path.empty()) {
        const io::Config config = config_from(gen_config_path);
        gen.flange_to_sensor = config.differentiator.flange_to_sensor;
        gen.load = config.contact.compensation.load;
        gen.g_base = config.gravity_base;
        gen.reading = config.contact.compensation.reading;
        gen.ft_range = config.contact.sensor_range;
        if (generate_cmd->count("--rate") == 0) gen.rate = config.rate;
      }
      require_writable("--out", gen_out);
      const std::uint64_t rows = sim::generate_log(gen, gen_out);
      std::cout << "generate: " << rows << " rows of " << trajectory << " at " << gen.rate
                << " Hz -> " << gen_out << "\n";
      return kExitOk;
    }
    if (*demo_cmd) {
      require_readable("--in", demo_report.replay.in_path);
      const io::Config config = config_from(demo_config_path);
      demo_report.replay.differentiator = config.differentiator;
      demo_report.replay.contact = config.contact;
      // With --json, stdout holds the JSON document alone: the progress goes to stderr.
      const demo::ReportResult result =
          demo::run_report(demo_report, demo_json ? std::cerr : std::cout);
      if (demo_json) {
        write_json(result, std::cout);
      } else {
        std::cout << "\n";
        demo::print_report_summary(result, std::cout);
      }
      return result.passed() ? kExitOk : kExitFailed;
    }
    if (*excite_cmd) {
      const io::Config config = config_from(excite_config_path);
      const double fade = excite.excitation.fade;
      if (!(excite.excitation.duration > 2.0 * fade)) {
        std::ostringstream what;
        what << "excite: --seconds must exceed " << 2.0 * fade << " s (the trajectory fades in "
             << "and out over " << fade << " s each), got " << excite.excitation.duration;
        throw UsageError(what.str());
      }
      excite.flange_to_sensor = config.differentiator.flange_to_sensor;
      excite.excitation.g_base = config.gravity_base;
      excite.rate = excite_rate > 0.0 ? excite_rate : config.rate;
      if (!excite_workspace.empty())
        excite.excitation.workspace_half_extent =
            Eigen::Vector3d(excite_workspace[0], excite_workspace[1], excite_workspace[2]);
      if (!excite_center.empty())
        excite.excitation.p_center =
            Eigen::Vector3d(excite_center[0], excite_center[1], excite_center[2]);
      if (!excite_rotation.empty()) {
        const Eigen::Vector4d wxyz(excite_rotation[0], excite_rotation[1], excite_rotation[2],
                                   excite_rotation[3]);
        if (std::abs(wxyz.norm() - 1.0) > kQuaternionNormTolerance) {
          std::ostringstream what;
          what << "excite: --center-rotation must be a unit quaternion (w x y z) within "
                  "|norm - 1| <= "
               << kQuaternionNormTolerance << ", its norm is " << wxyz.norm();
          throw UsageError(what.str());
        }
        excite.excitation.q_center =
            Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized();
      }
      require_writable("--out", excite_out);
      const identification::ExciteReport result = identification::write_excitation(excite, excite_out);
      identification::print_excitation_summary(result, excite, std::cout);
      std::cout << "excite: " << result.rows << " rows -> " << excite_out << "\n";
      return kExitOk;
    }
    if (*servo_cmd) {
      require_readable("--in", servo_in);
      const io::Config config = config_from(servo_config_path);
      require_writable("--out", servo_out);
      servo_fit.flange_to_sensor = config.differentiator.flange_to_sensor;
      servo_fit.log = servo_log.applied(config.log);
      servo_fit.progress = terminal_progress();
      const identification::ServoFitReport result =
          identification::fit_servo_log(servo_in, servo_fit);
      if (servo_json)
        write_json(result, result.ok ? servo_out : std::string{}, std::cout);
      else
        identification::print_servo_summary(result, std::cout);
      if (!result.ok) {
        std::cerr << "loadcomp identify-servo: " << servo_in << ": " << result.why
                  << "; nothing written to " << servo_out << "\n";
        return kExitUndetermined;
      }
      identification::write_servo_yaml(result, servo_out);
      if (!servo_json) std::cout << "identify-servo: the differentiator section -> " << servo_out << "\n";
      return kExitOk;
    }
    if (*identify_cmd) {
      require_readable("--in", ident_in);
      const io::Config config = config_from(ident_config_path);
      // Checked before the fit, which can take a while.
      require_writable("--out", ident_out);
      ident.differentiator = config.differentiator;
      ident.identification.reading = config.contact.compensation.reading;
      ident.g_base = config.gravity_base;
      ident.sensor_range = config.contact.sensor_range;
      if (!reading_std.empty()) {
        ident.identification.reading_std = Eigen::Map<const Vector6d>(reading_std.data());
        ident.reading_std_from_rest = false;
      }
      ident.progress = terminal_progress();
      ident.log = ident_log.applied(config.log);
      const identification::IdentifyReport result = identification::identify_log(ident_in, ident);
      if (identify_json)
        write_json(result, result.ok() ? ident_out : std::string{}, std::cout);
      else
        identification::print_identification_summary(result, ident, std::cout);
      if (!result.ok()) {
        std::cerr << "loadcomp identify: " << ident_in << ": "
                  << identification::to_string(result.result.status) << " (condition number "
                  << result.result.condition_number << "); nothing written to " << ident_out
                  << "\n";
        return kExitUndetermined;
      }
      identification::write_load_yaml(result, ident, ident_out);
      if (!identify_json) std::cout << "identify: the load section -> " << ident_out << "\n";
      return kExitOk;
    }
  } catch (const UsageError& e) {
    std::cerr << "loadcomp " << e.what() << "\n";
    return kExitUsage;
  } catch (const FileError& e) {
    std::cerr << "loadcomp: " << e.what() << "\n";
    return kExitFile;
  } catch (const ConfigError& e) {
    std::cerr << "loadcomp: invalid configuration: " << e.what() << "\n";
    return kExitConfig;
  } catch (const io::CsvError& e) {
    std::cerr << "loadcomp: malformed input: " << e.what() << "\n";
    return kExitMalformed;
  } catch (const std::invalid_argument& e) {
    std::cerr << "loadcomp: invalid configuration: " << e.what() << "\n";
    return kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << "loadcomp: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitFailed;
}
