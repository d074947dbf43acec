#include "loadcomp/cli/replay.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <ostream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "loadcomp/cli/csv.hpp"

namespace loadcomp::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kRowsPerBlock = 4096;
constexpr std::size_t kBlocksPerStage = 4;
/// s after the first row during which a refused offset window just restarts: the
/// differentiator's start-up transient (up to ~5 m/s² of â in the first 0.1 s with the paper's
/// tuning and pose noise) exceeds the at-rest thresholds. Later refusals abort the replay.
constexpr double kStartupGrace = 0.1;

constexpr std::size_t kPoseValues = 2 * kEstimateColumns.size();
/// nc … human (6 each), then saturated and offset_ready.
constexpr std::size_t kContactValues = 6 * kContactOutputs.size() + 2;
constexpr std::size_t kOutputValues = kPoseValues + kContactValues;
constexpr std::size_t kInputValues = kPoseColumns.size() + kWrenchColumns.size();

struct InputRow {
  std::uint64_t line = 0;
  std::array<double, kInputValues> values{};  ///< t, p, q as in kPoseColumns, then the wrench
};
struct InputBlock {
  std::array<InputRow, kRowsPerBlock> rows;
  std::size_t size = 0;
  std::uint64_t bytes_done = 0;  ///< input bytes consumed after this block
};
struct OutputRow {
  double t = 0.0;
  /// estimates then their σ, then (with the wrench columns) the contact outputs, as in the header
  std::array<double, kOutputValues> values{};
};
struct OutputBlock {
  std::array<OutputRow, kRowsPerBlock> rows;
  std::size_t size = 0;
};

/// A FIFO of block pointers between threads. It holds at most `capacity` blocks, so push never
/// waits; pop waits for a block and returns nullptr once the channel is closed and empty.
template <class Block>
class Channel {
 public:
  explicit Channel(std::size_t capacity) : ring_(capacity) {}
  void push(Block* block) {
    {
      const std::lock_guard lock(mutex_);
      ring_[(head_ + count_) % ring_.size()] = block;
      ++count_;
    }
    ready_.notify_one();
  }
  Block* pop() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return count_ > 0 || closed_; });
    if (count_ == 0) return nullptr;
    Block* block = ring_[head_];
    head_ = (head_ + 1) % ring_.size();
    --count_;
    return block;
  }
  void close() {
    {
      const std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<Block*> ring_;
  std::size_t head_ = 0, count_ = 0;
  bool closed_ = false;
};

/// The blocks of one stage boundary: the free ones and the filled ones.
template <class Block>
struct Stage {
  Stage() : free(kBlocksPerStage), full(kBlocksPerStage), blocks(kBlocksPerStage) {
    for (auto& b : blocks) free.push(&b);
  }
  Channel<Block> free, full;
  std::vector<Block> blocks;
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

void fill(OutputRow& row, const contact::ContactEstimate& e) {
  std::size_t k = kPoseValues;
  for (const Vector6d* w : {&e.nc, &e.contact, &e.filtered, &e.threshold, &e.human})
    for (int i = 0; i < 6; ++i) row.values[k++] = (*w)(i);
  row.values[k++] = e.saturated ? 1.0 : 0.0;
  row.values[k++] = e.offset_ready ? 1.0 : 0.0;
}

/// Which input columns the log has: the pose, and the wrench if all six are there.
std::vector<std::string> input_columns(const std::string& in_path) {
  std::vector<std::string> columns(kPoseColumns.begin(), kPoseColumns.end());
  const CsvReader probe(in_path, columns);
  const std::vector<std::string>& header = probe.header();
  auto has = [&](std::string_view name) {
    return std::find(header.begin(), header.end(), name) != header.end();
  };
  const auto present = std::count_if(kWrenchColumns.begin(), kWrenchColumns.end(), has);
  if (present == 0) return columns;
  for (const auto name : kWrenchColumns)
    if (!has(name))
      throw CsvError(in_path, 1, std::string(name),
                     "missing: the F/T reading needs all of fx, fy, fz, tx, ty, tz (or none)");
  columns.insert(columns.end(), kWrenchColumns.begin(), kWrenchColumns.end());
  return columns;
}

/// Mean and spread of the residual (reading − model) over the current offset window, kept
/// beside the OffsetEstimator so that a refusal can say what was exceeded (Welford).
struct WindowSpread {
  int n = 0;
  Vector6d mean = Vector6d::Zero(), m2 = Vector6d::Zero();
  void add(const Vector6d& x) {
    ++n;
    const Vector6d d = x - mean;
    mean += d / n;
    m2 += d.cwiseProduct(x - mean);
  }
  Vector6d std_dev() const { return n < 2 ? Vector6d::Zero() : Vector6d((m2 / (n - 1)).cwiseSqrt()); }
};

/// Why a row broke the offset window: the first threshold exceeded, with its key.
std::string not_at_rest(const std::string& in_path, std::uint64_t line, double t,
                        const contact::OffsetEstimatorParams& p,
                        const estimation::PoseDerivatives& m, const Vector6d& residual_std,
                        bool saturated) {
  std::ostringstream what;
  what << in_path << ":" << line << ": contact offset estimation needs the robot at rest, with "
       << "nothing touching the load, for the first " << p.duration + kStartupGrace
       << " s of the log (contact.offset.window = " << p.duration << " s after a "
       << kStartupGrace << " s start-up), but at t = " << t << " s ";
  struct Limit {
    const char* quantity;
    double value, limit;
    const char* key;
    const char* unit;
  };
  const Limit limits[] = {
      {"|v|", m.v_base_sensor.norm(), p.max_speed, "max_speed", "m/s"},
      {"|a|", m.a_base_sensor.norm(), p.max_acceleration, "max_acceleration", "m/s^2"},
      {"|w|", m.omega_sensor.norm(), p.max_angular_speed, "max_angular_speed", "rad/s"},
      {"|dw|", m.domega_sensor.norm(), p.max_angular_acceleration, "max_angular_acceleration",
       "rad/s^2"}};
  bool found = false;
  if (saturated) {
    what << "the sensor saturated (sensor.range)";
    found = true;
  }
  for (const Limit& l : limits) {
    if (found || l.value <= l.limit) continue;
    what << "the estimated " << l.quantity << " = " << l.value << " " << l.unit
         << " exceeded contact.offset." << l.key << " = " << l.limit << " " << l.unit;
    found = true;
  }
  for (int i = 0; i < 6 && !found; ++i) {
    if (residual_std(i) <= p.max_residual_std(i)) continue;
    what << "the standard deviation of the " << kWrenchColumns[static_cast<std::size_t>(i)]
         << " residual (reading - load model) over the window = " << residual_std(i)
         << (i < 3 ? " N" : " N*m") << " exceeded contact.offset.max_residual_std[" << i
         << "] = " << p.max_residual_std(i) << " (the load moved or was touched)";
    found = true;
  }
  if (!found) what << "the window was refused";
  what << ". Record a longer rest at the start, or set contact.offset.mode to tare or fixed.";
  return what.str();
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

}  // namespace

std::uint64_t ReplayReport::rows_rejected() const noexcept {
  std::uint64_t n = 0;
  for (const auto& r : rejected) n += r.count;
  return n;
}

ReplayReport replay(const std::string& in_path, const std::string& out_path,
                    const ReplayOptions& options) {
  const auto start = Clock::now();
  estimation::PoseDifferentiator differentiator(options.differentiator);
  CsvReader reader(in_path, input_columns(in_path));
  const bool with_contact = reader.columns().size() == kInputValues;
  std::unique_ptr<contact::ContactEstimator> estimator;
  if (with_contact) estimator = std::make_unique<contact::ContactEstimator>(options.contact);
  const std::size_t value_count = with_contact ? kOutputValues : kPoseValues;
  const std::size_t input_count = reader.columns().size();
  std::error_code same_error;
  if (std::filesystem::equivalent(in_path, out_path, same_error))
    throw std::runtime_error(out_path + ": output would overwrite the input");
  auto writer = std::make_unique<CsvWriter>(out_path);
  writer->text("t");
  for (const auto name : kEstimateColumns) writer->text(name);
  for (const auto name : kEstimateColumns) writer->text(std::string(name) + "_std");
  if (with_contact) {
    for (const auto output : kContactOutputs)
      for (const auto axis : kWrenchColumns) writer->text(std::string(output) + "_" + std::string(axis));
    writer->text("saturated");
    writer->text("offset_ready");
  }
  writer->end_row();

  auto input = std::make_unique<Stage<InputBlock>>();
  auto output = std::make_unique<Stage<OutputBlock>>();
  std::atomic<bool> stop{false};
  std::exception_ptr reader_error, writer_error;

  // Stage 1: read and parse.
  std::thread reading([&] {
    try {
      for (;;) {
        InputBlock* block = input->free.pop();
        if (block == nullptr || stop) break;
        block->size = 0;
        while (block->size < kRowsPerBlock) {
          InputRow& row = block->rows[block->size];
          if (!reader.next(std::span<double>(row.values.data(), input_count))) break;
          row.line = reader.line_number();
          ++block->size;
        }
        block->bytes_done = reader.bytes_consumed();
        const bool last = block->size < kRowsPerBlock;
        input->full.push(block);
        if (last) break;
      }
    } catch (...) {
      reader_error = std::current_exception();
    }
    input->full.close();
  });

  // Stage 3: format and write.
  std::thread writing([&] {
    while (OutputBlock* block = output->full.pop()) {  // a write error shows at close()
      for (std::size_t r = 0; r < block->size; ++r) {
        const OutputRow& row = block->rows[r];
        writer->exact(row.t);
        for (std::size_t k = 0; k < value_count; ++k) writer->number(row.values[k]);
        writer->end_row();
      }
      output->free.push(block);
    }
    try {
      writer->close();
    } catch (...) {
      writer_error = std::current_exception();
    }
  });

  // Stage 2, on this thread: filter.
  ReplayReport report;
  report.in_path = in_path;
  report.out_path = out_path;
  report.contact = with_contact;
  double step_time_sum = 0.0, contact_time_sum = 0.0;
  bool offset_ready = false, have_first = false;
  double t_first = 0.0;
  WindowSpread window;
  bool have_previous = false;
  Eigen::Quaterniond q_previous = Eigen::Quaterniond::Identity();
  OutputBlock* out = nullptr;
  std::exception_ptr filter_error;
  try {
    while (InputBlock* block = input->full.pop()) {
      for (std::size_t r = 0; r < block->size; ++r) {
        const InputRow& row = block->rows[r];
        const auto& v = row.values;
        estimation::FlangePoseSample sample;
        sample.t = v[0];
        sample.p_base_flange = Eigen::Vector3d(v[1], v[2], v[3]);
        sample.q_base_flange = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
        ++report.rows_read;

        const auto t0 = Clock::now();
        const Status status = differentiator.update(sample);
        const double step = std::chrono::duration<double>(Clock::now() - t0).count();
        step_time_sum += step;
        report.step_time_max = std::max(report.step_time_max, step);

        if (!accepted(status)) {
          count_rejection(report.rejected, to_string(status), row.line);
          continue;
        }
        if (status == Status::kInitialized) ++report.initializations;
        if (have_previous && sample.q_base_flange.dot(q_previous) < 0.0) ++report.sign_flips;
        q_previous = sample.q_base_flange;
        have_previous = true;

        if (out == nullptr) {
          out = output->free.pop();
          out->size = 0;
        }
        OutputRow& out_row = out->rows[out->size];
        fill(out_row, differentiator.estimate());
        if (!std::all_of(out_row.values.begin(), out_row.values.begin() + kPoseValues,
                         [](double x) { return std::isfinite(x); })) {
          count_rejection(report.rejected, "non-finite estimate", row.line);
          continue;
        }
        if (with_contact) {
          const Vector6d reading = Eigen::Map<const Vector6d>(v.data() + kPoseColumns.size());
          const estimation::PoseDerivatives& motion = differentiator.estimate();
          if (!have_first) t_first = sample.t, have_first = true;
          const auto c0 = Clock::now();
          const Status contact_status = estimator->update(sample.t, reading, motion);
          contact_time_sum += std::chrono::duration<double>(Clock::now() - c0).count();
          if (contact_status == Status::kNonFinite) {
            count_rejection(report.rejected, "non-finite wrench", row.line);
            continue;
          }
          const contact::ContactEstimate& e = estimator->estimate();
          if (!offset_ready && options.contact.offset_mode == contact::OffsetMode::kEstimate) {
            window.add(reading - estimator->compensation().sign() * e.nc);
            if (contact_status == Status::kNotAtRest && sample.t < t_first + kStartupGrace) {
              window = WindowSpread{};  // the differentiator's start-up: the window restarts
            } else if (contact_status == Status::kNotAtRest ||
                       contact_status == Status::kSaturated) {
              throw std::runtime_error(not_at_rest(in_path, row.line, sample.t,
                                                   options.contact.offset_estimation, motion,
                                                   window.std_dev(), e.saturated));
            }
          }
          if (e.offset_ready && !offset_ready) {
            offset_ready = true;
            report.offset_known = true;
            report.offset_time = sample.t;
            report.offset = estimator->compensation().offset();
          }
          if (!e.offset_ready) ++report.rows_before_offset;
          if (e.saturated) ++report.rows_saturated;
          fill(out_row, e);
        }
        ++report.rows_written;
        if (++out->size == kRowsPerBlock) {
          output->full.push(out);
          out = nullptr;
        }
      }
      const std::uint64_t bytes_done = block->bytes_done;
      input->free.push(block);
      if (options.progress) options.progress(bytes_done, reader.file_size());
    }
  } catch (...) {
    filter_error = std::current_exception();
  }
  if (out != nullptr) output->full.push(out);
  stop = true;
  input->free.close();
  output->full.close();
  reading.join();
  writing.join();

  for (const auto& error : {reader_error, filter_error, writer_error}) {
    if (error) {
      writer.reset();
      std::remove(out_path.c_str());
      std::rethrow_exception(error);
    }
  }
  if (report.rows_read > 0) step_time_sum /= static_cast<double>(report.rows_read);
  report.step_time_mean = step_time_sum;
  if (report.rows_written > 0)
    report.contact_time_mean = contact_time_sum / static_cast<double>(report.rows_written);
  report.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.progress) options.progress(reader.file_size(), reader.file_size());
  return report;
}

void print_summary(const ReplayReport& report, std::ostream& out) {
  const auto flags = out.flags();
  out << "replay " << report.in_path << " -> " << report.out_path << "\n"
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
      << " (the first sample, then one per gap > max_dt)\n"
      << "  sign flips       " << report.sign_flips << " (q and -q: absorbed by the EKF)\n"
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

}  // namespace loadcomp::cli
