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
#include <thread>

#include "loadcomp/cli/csv.hpp"

namespace loadcomp::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kRowsPerBlock = 4096;
constexpr std::size_t kBlocksPerStage = 4;
constexpr std::size_t kOutputValues = 2 * kEstimateColumns.size();

struct InputRow {
  std::uint64_t line = 0;
  std::array<double, kPoseColumns.size()> values{};  ///< t, p, q as in kPoseColumns
};
struct InputBlock {
  std::array<InputRow, kRowsPerBlock> rows;
  std::size_t size = 0;
  std::uint64_t bytes_done = 0;  ///< input bytes consumed after this block
};
struct OutputRow {
  double t = 0.0;
  std::array<double, kOutputValues> values{};  ///< estimates then their σ, as in the header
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
  CsvReader reader(in_path, std::vector<std::string>(kPoseColumns.begin(), kPoseColumns.end()));
  std::error_code same_error;
  if (std::filesystem::equivalent(in_path, out_path, same_error))
    throw std::runtime_error(out_path + ": output would overwrite the input");
  auto writer = std::make_unique<CsvWriter>(out_path);
  writer->text("t");
  for (const auto name : kEstimateColumns) writer->text(name);
  for (const auto name : kEstimateColumns) writer->text(std::string(name) + "_std");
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
          if (!reader.next(row.values)) break;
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
        for (const double v : row.values) writer->number(v);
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
  double step_time_sum = 0.0;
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
        if (!std::all_of(out_row.values.begin(), out_row.values.end(),
                         [](double x) { return std::isfinite(x); })) {
          count_rejection(report.rejected, "non-finite estimate", row.line);
          continue;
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
  out.flags(flags);
}

}  // namespace loadcomp::cli
