/// @file The loadcomp command-line tool.
///
///   loadcomp replay   [--config FILE] --in LOG.csv --out OUT.csv
///   loadcomp generate [--trajectory sinusoid|minjerk] [--seconds S] [--rate HZ] [--rest S]
///                     [--ft-exact] [--push-every S] ... --out LOG.csv
///   loadcomp demo     [--config FILE] [--in LOG.csv] [--out-dir DIR]
///
/// Exit codes: 0 success; 1 failure (file not readable or writable, invalid configuration or
/// option, demo outside its bounds); 2 malformed input (missing column, bad row: the message
/// names the file, line and column). CLI11 usage errors keep CLI11's codes.

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "loadcomp/cli/csv.hpp"
#include "loadcomp/cli/demo.hpp"
#include "loadcomp/cli/generate.hpp"
#include "loadcomp/cli/replay.hpp"
#include "loadcomp/io/config.hpp"

#ifndef LOADCOMP_SOURCE_DIR
#define LOADCOMP_SOURCE_DIR "."
#endif

namespace {

using namespace loadcomp;

constexpr int kExitFailure = 1;
constexpr int kExitMalformed = 2;

io::Config config_from(const std::string& path) {
  return path.empty() ? io::Config{} : io::load_config(path);
}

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
  CLI::App app{"loadcomp: payload dynamics compensation for hand guiding (tools)"};
  app.require_subcommand(1);

  std::string config_path, in_path, out_path;
  auto* replay_cmd = app.add_subcommand(
      "replay", "Estimate velocities and accelerations from a logged flange-pose trajectory");
  replay_cmd->add_option("--config", config_path, "YAML configuration (default: built-in)")
      ->check(CLI::ExistingFile);
  replay_cmd->add_option("--in", in_path,
                         "input CSV: t, px, py, pz, qw, qx, qy, qz, optionally fx..tz (by name)")
      ->required();
  replay_cmd->add_option("--out", out_path,
                         "output CSV: t, estimates, their standard deviations, contact outputs")
      ->required();

  cli::GenerateOptions gen;
  std::string trajectory = "minjerk", gen_config_path, gen_out;
  auto* generate_cmd =
      app.add_subcommand("generate", "Write a noisy example log with its truth columns");
  generate_cmd->add_option("--trajectory", trajectory, "sinusoid or minjerk")
      ->check(CLI::IsMember({"sinusoid", "minjerk"}))
      ->capture_default_str();
  generate_cmd->add_option("--seconds", gen.seconds, "length, s")->capture_default_str();
  generate_cmd->add_option("--rate", gen.rate, "sample rate, Hz")->capture_default_str();
  generate_cmd->add_option("--noise-position", gen.noise_position, "position noise sigma, m")
      ->capture_default_str();
  generate_cmd->add_option("--noise-rotation", gen.noise_rotation, "rotation noise sigma, rad")
      ->capture_default_str();
  generate_cmd->add_option("--flip-sign-every", gen.flip_sign_every,
                           "toggle the quaternion's sign every N rows (0: never)")
      ->capture_default_str();
  generate_cmd->add_option("--seed", gen.seed, "noise seed")->capture_default_str();
  generate_cmd->add_option("--rest", gen.rest, "rest at the start pose before the motion, s")
      ->capture_default_str();
  bool ft_exact = false;
  generate_cmd->add_flag("--ft-exact", ft_exact,
                         "F/T readings without noise and quantisation (the offset stays)");
  generate_cmd->add_option("--push-every", gen.push_every,
                           "a 2 s human push along sensor x every S seconds (0: none)")
      ->capture_default_str();
  generate_cmd->add_option("--push-force", gen.push_force, "peak force of each push, N")
      ->capture_default_str();
  generate_cmd->add_option("--config", gen_config_path,
                           "YAML configuration whose flange_to_sensor, gravity, load and "
                           "sensor are simulated")
      ->check(CLI::ExistingFile);
  generate_cmd->add_option("--out", gen_out, "output CSV")->required();

  cli::DemoOptions demo;
  demo.in_path = std::string(LOADCOMP_SOURCE_DIR) + "/data/example_log.csv";
  std::string demo_config_path;
  auto* demo_cmd = app.add_subcommand(
      "demo", "Replay the bundled example log and compare the estimates with its truth");
  demo_cmd->add_option("--in", demo.in_path, "log with truth columns")->capture_default_str();
  demo_cmd->add_option("--out-dir", demo.out_dir, "where replay.csv and summary.txt go")
      ->capture_default_str();
  demo_cmd->add_option("--config", demo_config_path, "YAML configuration (default: built-in)")
      ->check(CLI::ExistingFile);

  CLI11_PARSE(app, argc, argv);

  try {
    if (*replay_cmd) {
      cli::ReplayOptions options;
      const io::Config config = config_from(config_path);
      options.differentiator = config.differentiator;
      options.contact = config.contact;
      options.tare_offset = config.offset_mode == io::OffsetMode::kTare;
      options.progress = terminal_progress();
      const cli::ReplayReport report = cli::replay(in_path, out_path, options);
      cli::print_summary(report, std::cerr);
      return 0;
    }
    if (*generate_cmd) {
      gen.trajectory = cli::parse_trajectory_kind(trajectory);
      gen.ft_noise = !ft_exact;
      if (!gen_config_path.empty()) {
        const io::Config config = io::load_config(gen_config_path);
        gen.flange_to_sensor = config.differentiator.flange_to_sensor;
        gen.load = config.contact.compensation.load;
        gen.g_base = config.gravity_base;
        gen.reading = config.contact.compensation.reading;
        gen.ft_range = config.contact.sensor_range;
      }
      const std::uint64_t rows = cli::generate_log(gen, gen_out);
      std::cerr << "generate: " << rows << " rows of " << trajectory << " -> " << gen_out << "\n";
      return 0;
    }
    if (*demo_cmd) {
      const io::Config config = config_from(demo_config_path);
      demo.differentiator = config.differentiator;
      demo.contact = config.contact;
      demo.tare_offset = config.offset_mode == io::OffsetMode::kTare;
      const cli::DemoResult result = cli::run_demo(demo, std::cout);
      std::cout << "\n";
      cli::print_demo_summary(result, demo, std::cout);
      return result.passed() ? 0 : kExitFailure;
    }
  } catch (const cli::CsvError& e) {
    std::cerr << "loadcomp: malformed input: " << e.what() << "\n";
    return kExitMalformed;
  } catch (const std::exception& e) {
    std::cerr << "loadcomp: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}
