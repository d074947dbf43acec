// End-to-end replay throughput: a one-hour 500 Hz log (1.8 M rows, with the wrench and truth
// columns of sim::generate_log) is written once to a temporary file, then replayed file to file
// by io::replay (reading and filtering on one thread, formatting and writing on another).
// Target: under 5 s on a 2-core machine. Wall time is what counts (UseRealTime).
// And the cost of one output number: io::format_g9 against std::to_chars with precision 9,
// which writes the same text (tests/io/csv_test.cpp).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/replay.hpp"
#include "loadcomp/sim/generate.hpp"

namespace {

/// The log, generated at first use and deleted at exit.
struct HourLog {
  HourLog() {
    dir = std::filesystem::temp_directory_path() /
          ("loadcomp_replay_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    in = (dir / "hour.csv").string();
    out = (dir / "hour_out.csv").string();
    loadcomp::sim::GenerateOptions options;
    options.trajectory = loadcomp::sim::TrajectoryKind::kSinusoid;
    options.seconds = 3600.0;
    options.flip_sign_every = 100000;
    rows = loadcomp::sim::generate_log(options, in);
  }
  ~HourLog() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::filesystem::path dir;
  std::string in, out;
  std::uint64_t rows = 0;
};

const HourLog& hour_log() {
  static const HourLog log;
  return log;
}

void BM_ReplayOneHourLog(benchmark::State& state) {
  const HourLog& log = hour_log();
  std::uint64_t written = 0;
  for (auto _ : state) {
    const loadcomp::io::ReplayReport report = loadcomp::io::replay(log.in, log.out);
    written = report.rows_written;
    benchmark::DoNotOptimize(written);
  }
  if (written != log.rows) state.SkipWithError("replay dropped rows");
  state.counters["rows"] = static_cast<double>(log.rows);
  state.counters["rows_per_s"] = benchmark::Counter(
      static_cast<double>(log.rows) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReplayOneHourLog)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

/// Values like the replay's: normal, scaled by 10^−4 … 10^2.
const std::vector<double>& sample_values() {
  static const std::vector<double> values = [] {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    std::uniform_int_distribution<int> exponent(-4, 2);
    std::vector<double> v(4096);
    for (double& x : v) x = normal(rng) * std::pow(10.0, exponent(rng));
    return v;
  }();
  return values;
}

void BM_FormatNumber_format_g9(benchmark::State& state) {
  const std::vector<double>& values = sample_values();
  char buffer[loadcomp::io::kMaxNumberChars];
  std::size_t i = 0;
  for (auto _ : state) {
    char* end = loadcomp::io::format_g9(values[i++ % values.size()], buffer);
    benchmark::DoNotOptimize(end);
  }
}
BENCHMARK(BM_FormatNumber_format_g9);

void BM_FormatNumber_to_chars(benchmark::State& state) {
  const std::vector<double>& values = sample_values();
  char buffer[loadcomp::io::kMaxNumberChars];
  std::size_t i = 0;
  for (auto _ : state) {
    char* end = std::to_chars(buffer, buffer + sizeof buffer, values[i++ % values.size()],
                              std::chars_format::general, 9)
                    .ptr;
    benchmark::DoNotOptimize(end);
  }
}
BENCHMARK(BM_FormatNumber_to_chars);

}  // namespace
