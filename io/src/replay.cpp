#include "loadcomp/io/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>
#include <semaphore>
#include <span>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/io/csv.hpp"

namespace loadcomp::io {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kRowsPerBlock = 4096;
constexpr std::size_t kBlocks = 4;
/// s after the first row during which a refused offset window just restarts: the
/// differentiator's start-up transient (up to ~5 m/s² of â in the first 0.1 s with the paper's
/// tuning and pose noise) exceeds the at-rest thresholds. Later refusals abort the replay.
constexpr double kStartupGrace = 0.1;

constexpr std::size_t kPoseValues = 2 * kEstimateColumns.size();
/// nc … human (6 each), then saturated and offset_ready.
constexpr std::size_t kContactValues = 6 * kContactOutputs.size() + 2;
constexpr std::size_t kOutputValues = kPoseValues + kContactValues;
/// The pose, the wrench, the reference (a pose without its time) and the IMU.
constexpr std::size_t kInputValues =
    kPoseColumns.size() + kWrenchColumns.size() + kPoseColumns.size() - 1 + kImuColumns.size();

struct InputRow {
  std::uint64_t line = 0;
  /// t and the pose as LogFormat::pose_columns, then the wrench, the reference and the IMU if
  /// read (InputColumns)
  std::array<double, kInputValues> values{};
};
struct OutputRow {
  double t = 0.0;
  /// estimates then their σ, then (with the wrench columns) the contact outputs, as in the header
  std::array<double, kOutputValues> values{};
};

void count_rejection(std::vector<RejectedRows>& rejected, std::string_view reason,
                     std::uint64_t line) {
  auto it = std::find_if(rejected.begin(), rejected.end(),
                         [&](const RejectedRows& r) { return r.reason == reason; });
  if (it == rejected.end()) {
    rejected.push_back({std::string(reason), 0, {}});
    it = rejected.end() - 1;
  }
  ++it->count;
  if (it->first_lines.size() < RejectedRows::kLinesKept) it->first_lines.push_back(line);
}

void fill(OutputRow& row, const estimation::PoseDerivatives& e) {
  row.t = e.t;
  const Eigen::Vector3d* blocks[] = {&e.v_base_sensor,     &e.a_base_sensor,
                                     &e.omega_sensor,      &e.domega_sensor,
                                     &e.v_base_sensor_std, &e.a_base_sensor_std,
                                     &e.omega_sensor_std,  &e.domega_sensor_std};
  std::size_t k = 0;
  for (const Eigen::Vector3d* b : blocks)
    for (int i = 0; i < 3; ++i) row.values[k++] = (*b)(i);
}

void fill(OutputRow& row, const contact::ContactEstimate& e) {
  std::size_t k = kPoseValues;
  for (const Vector6d* w : {&e.nc, &e.contact, &e.filtered, &e.threshold, &e.human})
    for (int i = 0; i < 6; ++i) row.values[k++] = (*w)(i);
  row.values[k++] = e.saturated ? 1.0 : 0.0;
  row.values[k++] = e.offset_ready ? 1.0 : 0.0;
}

/// Counts a row beyond one plausibility limit.
void count_implausible(std::vector<ImplausibleRows>& implausible, const char* what,
                       std::uint64_t line, double value, double limit) {
  auto it = std::find_if(implausible.begin(), implausible.end(),
                         [&](const ImplausibleRows& r) { return r.what == what; });
  if (it == implausible.end()) {
    implausible.push_back({what, 0, line, value, limit});
    it = implausible.end() - 1;
  }
  ++it->count;
  it->worst = std::max(it->worst, value);
}

/// 1 / median Δt (s) of the first kRateRows rows' t; 0 with fewer than two increasing times.
/// Throws CsvError for a log without data rows (or a malformed row).
double measured_rate(const std::string& in_path, const LogFormat& log) {
  CsvReader reader(in_path, {log.column(kPoseColumns[0])});
  std::vector<double> times;
  double t = 0.0;
  while (times.size() <= kRateRows && reader.next(std::span<double>(&t, 1))) times.push_back(t);
  if (times.empty()) throw CsvError(in_path, 1, "", "a header but no data rows");
  std::vector<double> steps;
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double dt = log.time(times[k] - times[k - 1]);
    if (std::isfinite(dt) && dt > 0.0) steps.push_back(dt);
  }
  if (steps.empty()) return 0.0;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return 1.0 / *middle;
}

/// The refusal of a log whose rate is not the configured one, with the time unit that would
/// make it match, if one does.
std::string rate_mismatch(const std::string& in_path, double measured, double configured,
                          const ReplayOptions& options) {
  std::ostringstream what;
  what << in_path << ": the log's rate is " << measured << " Hz (median time step "
       << 1e3 / measured << " ms over its first " << kRateRows << " rows), the configured rate "
       << configured << " Hz: they differ by more than " << 100.0 * options.rate_tolerance
       << " %";
  struct Unit {
    const char* name;
    double seconds;
  };
  for (const auto& [name, seconds] : kTimeUnits) {
    const double rate = measured * options.log.time_scale / seconds;
    if (seconds != options.log.time_scale &&
        std::abs(rate / configured - 1.0) <= options.rate_tolerance)
      what << "; read as " << name << ", the " << options.log.column(kPoseColumns[0])
           << " column gives " << rate << " Hz";
  }
  what << ". Set the configuration's rate to the log's, or adapt the filters to it";
  return what.str();
}

/// The columns read: the pose, the wrench if all six are there, the reference if the servo
/// model is enabled, the IMU's if all six are there; offsets into InputRow::values (0: not read).
struct InputColumns {
  std::vector<std::string> names;
  std::size_t wrench = 0, reference = 0, imu = 0;
};

InputColumns input_columns(const std::string& in_path, const LogFormat& log, bool servo,
                           bool imu) {
  InputColumns c;
  c.names = log.pose_columns();
  const CsvReader probe = open_log(in_path, log, c.names);
  const std::vector<std::string>& header = probe.header();
  auto has = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) != header.end();
  };
  const auto listed = [](const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
    return list;
  };
  const auto group = [&](const std::vector<std::string>& names, const std::string& what) {
    const auto present = std::count_if(names.begin(), names.end(), has);
    if (present == 0) return std::size_t{0};
    for (const std::string& name : names)
      if (!has(name))
        throw CsvError(in_path, 1, name, "missing: " + what + " needs all of " + listed(names));
    const std::size_t offset = c.names.size();
    c.names.insert(c.names.end(), names.begin(), names.end());
    return offset;
  };
  const std::vector<std::string> wrench = log.columns_of(kWrenchColumns);
  c.wrench = group(wrench, "the F/T reading (or none)");
  if (servo) {
    const std::vector<std::string> reference = log.reference_columns();
    c.reference = group(reference, "the reference");
    if (c.reference == 0)
      throw CsvError(in_path, 1, reference.front(),
                     "missing: differentiator.servo.enabled needs the flange reference sent to "
                     "the robot, columns " + listed(reference));
  }
  const std::vector<std::string> imu_columns = log.columns_of(kImuColumns);
  c.imu = group(imu_columns, "the IMU (or none)");
  if (imu && c.imu == 0)
    throw CsvError(in_path, 1, imu_columns.front(),
                   "missing: differentiator.imu.enabled needs the IMU's samples, columns " +
                       listed(imu_columns) + " (rad/s, m/s^2)");
  return c;
}

/// Why the offset window was refused at this row: the threshold the estimator says was
/// exceeded, with its configuration key.
std::string not_at_rest(const std::string& in_path, std::uint64_t line, double t,
                        const contact::OffsetEstimatorParams& p,
                        const contact::OffsetRefusal& refusal, bool saturated) {
  std::ostringstream what;
  what << in_path << ":" << line << ": contact offset estimation needs the robot at rest, with "
       << "nothing touching the load, for the first " << p.duration + kStartupGrace
       << " s of the log (contact.offset.window = " << p.duration << " s after a "
       << kStartupGrace << " s start-up), but at t = " << t << " s ";
  struct Quantity {
    const char* name;
    const char* unit;
  };
  using Reason = contact::OffsetRefusal::Reason;
  const auto quantity = [](Reason reason) -> Quantity {
    switch (reason) {
      case contact::OffsetRefusal::kSpeed: return {"|v|", "m/s"};
      case contact::OffsetRefusal::kAcceleration: return {"|a|", "m/s^2"};
      case contact::OffsetRefusal::kAngularSpeed: return {"|w|", "rad/s"};
      case contact::OffsetRefusal::kAngularAcceleration: return {"|dw|", "rad/s^2"};
      default: return {nullptr, nullptr};
    }
  };
  if (saturated) {
    what << "the sensor saturated (sensor.range)";
  } else if (refusal.reason == contact::OffsetRefusal::kResidualSpread ||
             refusal.reason == contact::OffsetRefusal::kResidualDrift ||
             refusal.reason == contact::OffsetRefusal::kOffset) {
    const int i = refusal.component;
    const char* measure = refusal.reason == contact::OffsetRefusal::kResidualSpread
                              ? "the standard deviation of"
                          : refusal.reason == contact::OffsetRefusal::kResidualDrift
                              ? "the largest change of a fifth's mean of"
                              : "the magnitude of";
    what << measure << " the " << kWrenchColumns[static_cast<std::size_t>(i)]
         << " residual (reading - the load's gravity) over the window = " << refusal.value
         << (i < 3 ? " N" : " N*m") << " exceeded contact.offset."
         << contact::to_string(refusal.reason) << "[" << i << "] = " << refusal.limit
         << (refusal.reason == contact::OffsetRefusal::kOffset ? " (a push held through the window?)"
                                                             : " (the load moved or was touched)");
  } else if (const Quantity q = quantity(refusal.reason); q.name != nullptr) {
    what << "the estimated " << q.name << " = " << refusal.value << " " << q.unit
         << " exceeded contact.offset." << contact::to_string(refusal.reason) << " = "
         << refusal.limit << " " << q.unit;
  } else {
    what << "the window was refused";
  }
  what << ". Record a longer rest at the start, or set contact.offset.mode to tare or fixed.";
  return what.str();
}

/// The filtering of one row after another: differentiator, contact estimator, the report's
/// counters. Nothing is allocated per row (but for the first row of a rejection reason).
class RowFilter {
 public:
  RowFilter(const ReplayOptions& options, const InputColumns& columns, ReplayReport& report)
      : options_(options), columns_(columns), differentiator_(options.differentiator),
        report_(report) {
    if (columns.wrench != 0)
      estimator_ = std::make_unique<contact::ContactEstimator>(options.contact);
  }

  /// Fills out from in; false when the row is rejected (counted in the report). Throws
  /// std::runtime_error when the offset window is refused after the start-up. Then the row's
  /// reference goes to the servo model (as the Pipeline hands over the one it sends).
  bool filter(const InputRow& in, OutputRow& out) {
    if (columns_.imu != 0) feed_imu(in);
    const bool written = filter_row(in, out);
    if (columns_.reference != 0) {
      const Pose r = options_.log.pose(in.values.data() + columns_.reference);
      const estimation::FlangePoseSample ref{options_.log.time(in.values[0]), r.p, r.q};
      if (differentiator_.command(ref) != Status::kOk) ++report_.references_ignored;
    }
    return written;
  }

  /// The report's means, once every row is filtered.
  void finish() {
    if (report_.rows_read > 0)
      report_.step_time_mean = step_time_sum_ / static_cast<double>(report_.rows_read);
    if (report_.rows_written > 0)
      report_.contact_time_mean = contact_time_sum_ / static_cast<double>(report_.rows_written);
  }

 private:
  /// The row's IMU sample, before its pose (as the Pipeline takes them); a row whose six IMU
  /// values are all nan has none (an IMU slower than the log).
  void feed_imu(const InputRow& in) {
    const Eigen::Map<const Vector6d> v(in.values.data() + columns_.imu);
    if (v.array().isNaN().all()) return;
    const ImuSample sample{options_.log.time(in.values[0]), v.head<3>(), v.tail<3>()};
    const Status s = differentiator_.imu(sample);
    if (!accepted(s) && s != Status::kNotReady) ++report_.imu_ignored;
  }

  bool filter_row(const InputRow& in, OutputRow& out) {
    const Pose pose = options_.log.pose(in.values.data() + 1);
    const estimation::FlangePoseSample sample{options_.log.time(in.values[0]), pose.p, pose.q};
    ++report_.rows_read;

    const auto t0 = Clock::now();
    const Status status = differentiator_.update(sample);
    const double step = std::chrono::duration<double>(Clock::now() - t0).count();
    step_time_sum_ += step;
    report_.step_time_max = std::max(report_.step_time_max, step);

    if (!accepted(status)) {
      count_rejection(report_.rejected, to_string(status), in.line);
      return false;
    }
    if (status == Status::kInitialized) {
      if (++report_.initializations > 1 &&
          report_.restart_times.size() < ReplayReport::kRestartsKept)
        report_.restart_times.push_back(sample.t);
      t_start_ = sample.t;
    }
    const Eigen::Quaterniond q = sample.q_base_flange.normalized();
    if (have_previous_) {
      if (q.dot(q_previous_) < 0.0) ++report_.sign_flips;
      const double step = 2.0 * std::acos(std::min(1.0, std::abs(q.dot(q_previous_))));
      if (status != Status::kInitialized && step > options_.plausibility.max_orientation_step)
        count_implausible(report_.implausible, "orientation step > max_orientation_step",
                          in.line, step, options_.plausibility.max_orientation_step);
    }
    q_previous_ = q;
    have_previous_ = true;

    fill(out, differentiator_.estimate());
    if (!std::all_of(out.values.begin(), out.values.begin() + kPoseValues,
                     [](double x) { return std::isfinite(x); })) {
      count_rejection(report_.rejected, "non-finite estimate", in.line);
      return false;
    }
    if (sample.t >= t_start_ + kStartupGrace) check_motion(out, in.line);
    if (estimator_ && !filter_contact(in, sample.t, out)) return false;
    ++report_.rows_written;
    return true;
  }

  /// Counts |v|, |a|, |ω| beyond options_.plausibility.
  void check_motion(const OutputRow& out, std::uint64_t line) {
    const PlausibilityLimits& limits = options_.plausibility;
    const auto norm = [&](std::size_t k) {
      return Eigen::Map<const Eigen::Vector3d>(out.values.data() + k).norm();
    };
    if (const double v = norm(0); v > limits.max_speed)
      count_implausible(report_.implausible, "|v| > max_speed", line, v, limits.max_speed);
    if (const double a = norm(3); a > limits.max_acceleration)
      count_implausible(report_.implausible, "|a| > max_acceleration", line, a,
                        limits.max_acceleration);
    if (const double w = norm(6); w > limits.max_angular_speed)
      count_implausible(report_.implausible, "|w| > max_angular_speed", line, w,
                        limits.max_angular_speed);
  }

  bool filter_contact(const InputRow& in, double t, OutputRow& out) {
    const Vector6d reading = Eigen::Map<const Vector6d>(in.values.data() + columns_.wrench);
    const estimation::PoseDerivatives& motion = differentiator_.estimate();
    const bool estimate_offset = options_.contact.offset_mode == contact::OffsetMode::kEstimate;
    if (!have_first_) t_first_ = t, have_first_ = true;
    const auto c0 = Clock::now();
    const Status status = estimator_->update(t, reading, motion);
    contact_time_sum_ += std::chrono::duration<double>(Clock::now() - c0).count();
    if (status == Status::kNonFinite) {
      count_rejection(report_.rejected, kNoReading, in.line);
      return false;
    }
    const contact::ContactEstimate& e = estimator_->estimate();
    // A refusal during the differentiator's start-up just restarts the window.
    if (estimate_offset && !report_.offset_known &&
        (status == Status::kSaturated ||
         (status == Status::kNotAtRest && t >= t_first_ + kStartupGrace)))
      throw std::runtime_error(not_at_rest(report_.in_path, in.line, t,
                                           options_.contact.offset_estimation,
                                           estimator_->offset_estimator().refusal(),
                                           e.saturated));
    if (e.offset_ready && !report_.offset_known) {
      report_.offset_known = true;
      report_.offset_time = t;
      report_.offset = estimator_->compensation().offset();
    }
    if (!e.offset_ready) ++report_.rows_before_offset;
    if (e.saturated) ++report_.rows_saturated;
    fill(out, e);
    return true;
  }

  const ReplayOptions& options_;
  const InputColumns& columns_;
  estimation::PoseDifferentiator differentiator_;
  std::unique_ptr<contact::ContactEstimator> estimator_;
  ReplayReport& report_;
  double step_time_sum_ = 0.0, contact_time_sum_ = 0.0;
  bool have_first_ = false, have_previous_ = false;
  double t_first_ = 0.0;
  double t_start_ = 0.0;  ///< t of the latest filter (re)start
  Eigen::Quaterniond q_previous_ = Eigen::Quaterniond::Identity();
};

void write_row(CsvWriter& writer, const OutputRow& row, std::size_t value_count) {
  writer.exact(row.t);
  for (std::size_t k = 0; k < value_count; ++k) writer.number(row.values[k]);
  writer.end_row();
}

/// A ring of N blocks handed from one producer thread to one consumer thread; two semaphores
/// count the free and the filled ones.
template <class Block, std::size_t N>
class BlockRing {
 public:
  Block& next_free() {  // producer
    free_.acquire();
    return blocks_[produced_++ % N];
  }
  void publish() { filled_.release(); }  // producer
  Block& next_filled() {  // consumer
    filled_.acquire();
    return blocks_[consumed_++ % N];
  }
  void recycle() { free_.release(); }  // consumer

 private:
  std::array<Block, N> blocks_{};
  std::counting_semaphore<N> free_{N}, filled_{0};
  std::size_t produced_ = 0, consumed_ = 0;
};

struct RowBlock {
  std::array<OutputRow, kRowsPerBlock> rows;
  std::size_t size = 0;
  bool last = false;  ///< the end of the stream
};

/// Reads and filters on the calling thread; formats and writes on another, which gets the rows
/// in blocks through a ring of kBlocks.
void run(CsvReader& reader, RowFilter& filter, CsvWriter& writer, std::size_t value_count,
         const ReplayOptions& options) {
  const std::size_t input_count = reader.columns().size();
  auto ring = std::make_unique<BlockRing<RowBlock, kBlocks>>();
  std::exception_ptr writer_error;
  std::thread writing([&] {
    for (;;) {  // after an error, blocks are still taken (and dropped) up to the last one
      RowBlock& block = ring->next_filled();
      if (!writer_error) {
        try {
          for (std::size_t r = 0; r < block.size; ++r) write_row(writer, block.rows[r], value_count);
          if (block.last) writer.close();
        } catch (...) {
          writer_error = std::current_exception();
        }
      }
      const bool last = block.last;
      ring->recycle();
      if (last) return;
    }
  });

  std::exception_ptr filter_error;
  InputRow in;
  RowBlock* block = &ring->next_free();
  block->size = 0;
  block->last = false;
  try {
    for (std::uint64_t rows = 1;; ++rows) {
      if (!reader.next(std::span<double>(in.values.data(), input_count))) break;
      in.line = reader.line_number();
      if (filter.filter(in, block->rows[block->size]) && ++block->size == kRowsPerBlock) {
        ring->publish();
        block = &ring->next_free();
        block->size = 0;
        block->last = false;
      }
      if (options.progress && rows % kRowsPerBlock == 0)
        options.progress(reader.bytes_consumed(), reader.file_size());
    }
  } catch (...) {
    filter_error = std::current_exception();
  }
  block->last = true;
  ring->publish();
  writing.join();
  for (const auto& error : {filter_error, writer_error})
    if (error) std::rethrow_exception(error);
}

}  // namespace

std::uint64_t ReplayReport::rows_rejected() const noexcept {
  std::uint64_t n = 0;
  for (const auto& r : rejected) n += r.count;
  return n;
}

double ReplayReport::pose_rejected_share() const noexcept {
  std::uint64_t n = 0;
  for (const auto& r : rejected)
    if (r.reason != kNoReading) n += r.count;
  return rows_read > 0 ? static_cast<double>(n) / static_cast<double>(rows_read) : 0.0;
}

std::uint64_t ReplayReport::rows_implausible() const noexcept {
  std::uint64_t n = 0;
  for (const auto& r : implausible) n += r.count;
  return n;
}

ReplayReport replay(const std::string& in_path, const std::string& out_path,
                    const ReplayOptions& requested) {
  const auto start = Clock::now();
  require_valid(requested.log, "log");
  require_positive(requested.rate_tolerance, "rate_tolerance");
  ReplayReport report;
  report.in_path = in_path;
  report.out_path = out_path;
  const InputColumns columns = input_columns(in_path, requested.log,
                                             requested.differentiator.servo.enabled,
                                             requested.differentiator.imu.enabled);
  ReplayOptions options = requested;
  report.configured_rate = 1.0 / requested.differentiator.nominal_dt;
  report.measured_rate = measured_rate(in_path, options.log);
  if (report.measured_rate > 0.0 &&
      std::abs(report.measured_rate / report.configured_rate - 1.0) > options.rate_tolerance) {
    if (!options.adapt_rate)
      throw RateMismatch(rate_mismatch(in_path, report.measured_rate, report.configured_rate,
                                       options));
    options.differentiator.nominal_dt = 1.0 / report.measured_rate;
    options.contact.low_pass.sample_rate = report.measured_rate;
    report.rate_adapted = true;
  }
  report.imu = columns.imu != 0 && (options.differentiator.imu.enabled || options.imu_from_columns);
  if (report.imu && !options.differentiator.imu.enabled) {
    estimation::PoseDifferentiatorParams& d = options.differentiator;
    d.imu.enabled = report.imu_from_columns = true;
    if (report.measured_rate > 0.0) d.imu.rate = report.measured_rate;
    if (d.angular.filter == estimation::AngularFilter::kEkf) d.angular.filter = estimation::AngularFilter::kEskf;
    d.validate();
  }
  CsvReader reader(in_path, columns.names);
  report.columns = columns.names;
  report.contact = columns.wrench != 0;
  report.references = columns.reference != 0;
  RowFilter filter(options, columns, report);
  const std::size_t value_count = report.contact ? kOutputValues : kPoseValues;
  std::error_code same_error;
  if (std::filesystem::equivalent(in_path, out_path, same_error))
    throw std::runtime_error(out_path + ": output would overwrite the input");

  auto writer = std::make_unique<CsvWriter>(out_path);
  try {
    writer->text("t");
    for (const auto name : kEstimateColumns) writer->text(name);
    for (const auto name : kEstimateColumns) writer->text(std::string(name) + "_std");
    if (report.contact) {
      for (const auto output : kContactOutputs)
        for (const auto axis : kWrenchColumns)
          writer->text(std::string(output) + "_" + std::string(axis));
      writer->text("saturated");
      writer->text("offset_ready");
    }
    writer->end_row();
    run(reader, filter, *writer, value_count, options);
  } catch (...) {
    writer.reset();
    std::remove(out_path.c_str());
    throw;
  }
  filter.finish();
  report.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.progress) options.progress(reader.file_size(), reader.file_size());
  return report;
}

void print_summary(const ReplayReport& report, std::ostream& out) {
  const auto flags = out.flags();
  out << "replay " << report.in_path << " -> " << report.out_path << "\n"
      << "  columns         ";
  for (const std::string& name : report.columns) out << " " << name;
  out << "\n"
      << "  rate             " << report.measured_rate << " Hz measured (median time step), "
      << report.configured_rate << " Hz configured"
      << (report.rate_adapted ? ": the filters ran at the measured rate" : "") << "\n"
      << "  rows read        " << report.rows_read << "\n"
      << "  rows written     " << report.rows_written << "\n"
      << "  rows rejected    " << report.rows_rejected() << "\n";
  for (const auto& r : report.rejected) {
    out << "    " << std::left << std::setw(22) << r.reason << std::right << r.count
        << " (line";
    if (r.first_lines.size() > 1) out << "s";
    for (std::size_t i = 0; i < r.first_lines.size(); ++i)
      out << (i == 0 ? " " : ", ") << r.first_lines[i];
    out << (r.count > r.first_lines.size() ? ", ...)" : ")") << "\n";
  }
  out << "  filter starts    " << report.initializations
      << " (the first sample, then one per gap > max_dt or time going back)\n";
  if (!report.restart_times.empty()) {
    out << "    restarts at t =";
    for (std::size_t i = 0; i < report.restart_times.size(); ++i)
      out << (i == 0 ? " " : ", ") << report.restart_times[i];
    out << (report.initializations - 1 > report.restart_times.size() ? ", ... s\n" : " s\n");
  }
  for (const auto& r : report.implausible)
    out << "  IMPLAUSIBLE      " << r.count << " rows with " << r.what << " = " << r.limit
        << " (first at line " << r.first_line << ", worst " << r.worst << ")\n";
  if (report.references)
    out << "  references       ref_* columns into the servo model; " << report.references_ignored
        << " rows with a reference not used (non-finite, not unit, or going back)\n";
  if (report.imu)
    out << "  imu              imu_* columns fused"
        << (report.imu_from_columns ? " (differentiator.imu not enabled: its settings at the log's rate, filter eskf)" : "")
        << "; " << report.imu_ignored << " rows with a sample not used (non-finite or going back)\n";
  out
      << "  sign flips       " << report.sign_flips << " (q and -q: absorbed by the orientation filter)\n"
      << std::fixed << std::setprecision(2) << "  step time        "
      << report.step_time_mean * 1e6 << " us mean, " << report.step_time_max * 1e6
      << " us max\n"
      << std::setprecision(3) << "  elapsed          " << report.elapsed << " s\n";
  if (report.contact) {
    if (report.offset_known)
      out << "  contact          offset known at t = " << report.offset_time << " s (";
    else
      out << "  contact          offset NEVER known: the log is shorter than the offset window (";
    out << report.rows_before_offset << " rows written with zero contact outputs); "
        << report.rows_saturated << " rows saturated; "
        << std::setprecision(2) << report.contact_time_mean * 1e6 << " us per step\n"
        << std::defaultfloat << std::setprecision(4) << "  offset F_o       [" << report.offset.transpose()
        << "] N, N*m\n";
  } else {
    out << "  contact          no fx..tz columns: pose estimates only\n";
  }
  out.flags(flags);
}

}  // namespace loadcomp::io
