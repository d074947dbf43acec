// End-to-end replay throughput: a one-hour 500 Hz log (1.8 M rows, with the truth columns of
// `loadcomp generate`) is written once to a temporary file, then replayed file to file.
// Target: under 5 s on a 2-core machine. Wall time is what counts (UseRealTime): the replay
// runs its reading, filtering and writing stages on three threads.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "loadcomp/cli/generate.hpp"
#include "loadcomp/cli/replay.hpp"

namespace {

/// The log, generated at first use and deleted at exit.
struct HourLog {
  HourLog() {
    dir = std::filesystem::temp_directory_path() /
          ("loadcomp_replay_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    in = (dir / "hour.csv").string();
    out = (dir / "hour_out.csv").string();
    loadcomp::cli::GenerateOptions options;
    options.trajectory = loadcomp::cli::TrajectoryKind::kSinusoid;
    options.seconds = 3600.0;
    options.flip_sign_every = 100000;
    rows = loadcomp::cli::generate_log(options, in);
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
    const loadcomp::cli::ReplayReport report = loadcomp::cli::replay(log.in, log.out);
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

}  // namespace
