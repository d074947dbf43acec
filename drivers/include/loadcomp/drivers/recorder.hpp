#pragma once
/// @file Consumes the cell runner's cycle records off the control thread: writes the session
/// as CSV, prints events and a status line, and measures the cycle latency.
///
/// CSV columns (a header row, then one row per robot cycle; every number written with the
/// shortest text that reads back to the same double):
///   t, px py pz, qw qx qy qz          the step time (robot clock) and the flange pose given to
///                                     the pipeline (m; base frame) — `loadcomp replay` input
///   fx fy fz tx ty tz                 the reading fed to the contact estimator this cycle (N,
///                                     N·m, sensor axes); nan when none was fed (no new reading,
///                                     or withheld), so that replay skips it as the pipeline did
///   vx … dwz                          the differentiator's estimate (replay's columns)
///   nc_*, contact_*, filtered_*, threshold_*, human_* (fx … tz), saturated, offset_ready
///                                     the contact estimator (replay's columns)
///   ref_px … ref_qz                   the pipeline's flange reference
///   twist_vx … twist_wz               the admittance controller's V
///   cmd_px … cmd_qz, clamped          what the robot was commanded (after clamping)
///   wrench_given                      1 when a reading (new, or the previous one) was given
///   faults, latched, ready, phase, samples, health, sensor_status, link, late_replies,
///   skipped, wrench_age, t_received, latency, processing
///   prog0_px … prog0_qz, prog_px … prog_qz
///                                     the robot's own programmed motion given to the pipeline
///                                     (control::ProgramMotion: start, now); nan when none
/// latency = reply handed to the kernel − kernel receipt of the robot's datagram (s);
/// processing = reply − the datagram read by the runner (s).

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "loadcomp/drivers/cell_runner.hpp"
#include "loadcomp/drivers/spsc_queue.hpp"

namespace loadcomp::drivers {

struct RecorderOptions {
  std::string csv_path;           ///< "" writes no file
  std::FILE* console = nullptr;   ///< events and status lines; nullptr prints nothing
  double status_period = 1.0;     ///< s of robot time between status lines
};

/// Median, 99th percentile and maximum of a latency, from a histogram of 1 µs bins up to 50 ms.
struct LatencySummary {
  std::uint64_t cycles = 0;
  double median = 0.0, p99 = 0.0, max = 0.0;  ///< s
};

/// Runs a thread that pops records until stop(). Everything it does is off the control thread.
class Recorder {
 public:
  /// Opens the CSV file (throws std::runtime_error naming it) and starts the thread.
  Recorder(SpscQueue<CycleRecord>& queue, RecorderOptions options);
  ~Recorder();  ///< stop(), ignoring errors
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Drains the queue, joins the thread and closes the file; throws std::runtime_error on a
  /// write error. Idempotent.
  void stop();

  std::uint64_t rows() const noexcept { return rows_; }
  LatencySummary latency() const noexcept { return summarize(latency_); }
  LatencySummary processing() const noexcept { return summarize(processing_); }

 private:
  static constexpr std::size_t kBins = 50'000;  ///< 1 µs each
  static LatencySummary summarize(const std::vector<std::uint32_t>& histogram) noexcept;
  void loop();
  void handle(const CycleRecord& r);
  void write_row(const CycleRecord& r);
  void events(const CycleRecord& r);
  void flush();

  SpscQueue<CycleRecord>& queue_;
  RecorderOptions options_;
  std::FILE* file_ = nullptr;
  bool write_error_ = false;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::vector<std::uint32_t> latency_, processing_;
  std::uint64_t rows_ = 0;
  bool have_previous_ = false;
  CycleRecord previous_;
  double t_status_ = 0.0;
  bool have_first_ref_ = false;
  Eigen::Vector3d first_ref_ = Eigen::Vector3d::Zero();  ///< the first flange reference (m)
  std::atomic<bool> stop_{false};
  bool stopped_ = false;
  std::thread thread_;
};

}  // namespace loadcomp::drivers
