#include "loadcomp/demo/replay_score.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/demo/scoring.hpp"

namespace loadcomp::demo {

namespace {

using io::kEstimateColumns;
using io::kWrenchColumns;

struct Quantity {
  const char* name;
  const char* unit;
};
constexpr std::array<Quantity, 4> kQuantities = {
    {{"v", "m/s"}, {"a", "m/s^2"}, {"w", "rad/s"}, {"dw", "rad/s^2"}}};

std::vector<std::string> with_time(const std::string& prefix) {
  std::vector<std::string> names{"t"};
  for (const auto name : kEstimateColumns) names.push_back(prefix + std::string(name));
  return names;
}

std::vector<std::string> wrench_names(const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto axis : kWrenchColumns) names.push_back(prefix + std::string(axis));
  return names;
}

/// Scores contact_* and human_* against true_contact_* during free motion.
void compare_contact(const ReplayScoreOptions& options, ReplayScore& result) {
  ContactStats& c = result.contact;
  c.present = true;
  std::vector<std::string> truth_columns{"t"}, out_columns{"t", "offset_ready"};
  for (const auto& n : wrench_names("true_contact_")) truth_columns.push_back(n);
  for (const auto& n : wrench_names("contact_")) out_columns.push_back(n);
  for (const auto& n : wrench_names("human_")) out_columns.push_back(n);
  io::CsvReader truth(options.in_path, truth_columns);
  io::CsvReader estimate(result.out_csv, out_columns);
  std::array<double, 7> x{};
  std::array<double, 14> y{};
  RmsPeak<6> contact_error, human_error;
  bool have_truth = truth.next(x);
  const double t_start = have_truth ? x[0] : 0.0;
  double last_push = -1e300;
  while (estimate.next(y)) {
    while (have_truth && x[0] < y[0]) {
      have_truth = truth.next(x);
      if (have_truth && std::any_of(x.begin() + 1, x.end(), [](double v) { return v != 0.0; }))
        last_push = x[0];
    }
    if (!have_truth || x[0] != y[0]) break;  // reported by the pose comparison
    const bool pushed = std::any_of(x.begin() + 1, x.end(), [](double v) { return v != 0.0; });
    if (pushed) last_push = x[0];
    const bool human = std::any_of(y.begin() + 8, y.end(), [](double v) { return v != 0.0; });
    if (pushed) {
      ++c.push_rows;
      c.push_rows_detected += human;
    }
    if (y[1] == 0.0 || y[0] < t_start + options.convergence_time ||
        y[0] < last_push + ReplayScoreOptions::kSettle)
      continue;
    const Eigen::Map<const Vector6d> truth_contact(x.data() + 1);
    contact_error.add(Eigen::Map<const Vector6d>(y.data() + 2) - truth_contact);
    human_error.add(Eigen::Map<const Vector6d>(y.data() + 8) - truth_contact);
    c.false_detections += human;
    ++c.rows;
  }
  c.contact_rms = contact_error.rms();
  c.contact_peak = contact_error.peak();
  c.human_rms = human_error.rms();
  c.human_peak = human_error.peak();
  for (std::size_t i = 0; i < 6; ++i) {
    const double bound = i < 3 ? options.max_rms_contact_force : options.max_rms_contact_torque;
    if (!(c.contact_rms[i] <= bound)) {
      std::ostringstream m;
      m << "free-motion RMS of contact_" << kWrenchColumns[i] << " is " << c.contact_rms[i]
        << (i < 3 ? " N" : " N*m") << ", above the bound " << bound;
      result.failures.push_back(m.str());
    }
  }
  if (c.rows == 0) result.failures.push_back("no free-motion rows with a known offset compared");
  if (c.false_detections > options.max_false_detections)
    result.failures.push_back(std::to_string(c.false_detections) +
                              " free-motion rows with a nonzero human output (false detections)");
}

}  // namespace

ReplayScore score_replay(const ReplayScoreOptions& options, std::ostream& progress) {
  ReplayScore result;
  std::filesystem::create_directories(options.out_dir);
  result.out_csv = (std::filesystem::path(options.out_dir) / "replay.csv").string();
  result.summary_txt = (std::filesystem::path(options.out_dir) / "summary.txt").string();

  progress << "[1/3] replaying " << options.in_path << "\n" << std::flush;
  io::ReplayOptions replay_options;
  replay_options.differentiator = options.differentiator;
  replay_options.contact = options.contact;
  int last_percent = -1;
  replay_options.progress = [&](std::uint64_t done, std::uint64_t total) {
    const int percent = total > 0 ? static_cast<int>(100 * done / total) : 100;
    if (percent / 10 == last_percent / 10) return;
    last_percent = percent;
    progress << "      " << percent << " %\n" << std::flush;
  };
  result.replay = io::replay(options.in_path, result.out_csv, replay_options);
  {
    std::ostringstream line;
    line << "      " << result.replay.rows_written << " rows in " << std::fixed
         << std::setprecision(3) << result.replay.elapsed << " s -> " << result.out_csv << "\n";
    progress << line.str();
  }

  progress << "[2/3] comparing with the truth after " << options.convergence_time
           << " s of convergence\n" << std::flush;
  io::CsvReader truth(options.in_path, with_time("true_"));
  io::CsvReader estimate(result.out_csv, with_time(""));
  std::array<double, 13> x{}, y{};  // t then the twelve values: truth, estimate
  std::array<RmsPeak<3>, 4> error, truth_size;  // v, a, ω, ω̇
  bool have_truth = truth.next(x);
  const double t_start = have_truth ? x[0] : 0.0;
  while (estimate.next(y)) {
    while (have_truth && x[0] < y[0]) have_truth = truth.next(x);
    if (!have_truth || x[0] != y[0]) {
      result.failures.push_back(result.out_csv + ":" + std::to_string(estimate.line_number()) +
                                ": t has no match in the input");
      break;
    }
    if (y[0] < t_start + options.convergence_time) continue;
    for (std::size_t q = 0; q < 4; ++q) {
      const Eigen::Map<const Eigen::Vector3d> truth_q(x.data() + 1 + 3 * q);
      error[q].add(Eigen::Map<const Eigen::Vector3d>(y.data() + 1 + 3 * q) - truth_q);
      truth_size[q].add(truth_q);
    }
    ++result.rows_compared;
  }
  const std::array<double, 4> bounds = {options.max_rms_v, options.max_rms_a, options.max_rms_w,
                                        options.max_rms_dw};
  for (std::size_t q = 0; q < 4; ++q) {
    ErrorStats& s = result.errors[q];
    s.rms = error[q].rms();
    s.max = error[q].peak();
    s.truth_rms = truth_size[q].rms();
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t i = 3 * q + k;
      if (!(s.rms[k] <= bounds[q])) {
        std::ostringstream m;
        m << "RMS error of " << kEstimateColumns[i] << " is " << s.rms[k] << " "
          << kQuantities[q].unit << ", above the bound " << bounds[q];
        result.failures.push_back(m.str());
      }
    }
  }
  if (result.rows_compared == 0) result.failures.push_back("no rows compared");
  if (result.replay.contact) compare_contact(options, result);
  if (result.replay.rows_rejected() > 0)
    result.failures.push_back(std::to_string(result.replay.rows_rejected()) +
                              " rows rejected by the differentiator");

  progress << "[3/3] writing " << result.summary_txt << "\n" << std::flush;
  std::ofstream summary(result.summary_txt);
  print_replay_score(result, options, summary);
  if (!summary) result.failures.push_back(result.summary_txt + ": write failed");
  return result;
}

void print_replay_score(const ReplayScore& result, const ReplayScoreOptions& options, std::ostream& out) {
  const auto flags = out.flags();
  const io::ReplayReport& r = result.replay;
  out << "loadcomp demo: " << options.in_path << "\n"
      << "  rows read " << r.rows_read << ", written " << r.rows_written << ", rejected "
      << r.rows_rejected() << "; compared " << result.rows_compared << " (after "
      << options.convergence_time << " s)\n"
      << "  quaternion sign flips absorbed: " << r.sign_flips << "\n"
      << std::fixed << std::setprecision(2) << "  step time: " << r.step_time_mean * 1e6
      << " us mean, " << r.step_time_max * 1e6 << " us max (PoseDifferentiator::update)\n\n";
  out << "  quantity  unit      axis    RMS error    max error   truth RMS\n"
      << "  --------  -------   ----   ----------   ----------  ----------\n";
  constexpr const char* kAxes[] = {"x", "y", "z"};
  for (std::size_t q = 0; q < 4; ++q) {
    for (std::size_t k = 0; k < 3; ++k) {
      const ErrorStats& s = result.errors[q];
      out << "  " << std::left << std::setw(8) << (k == 0 ? kQuantities[q].name : "") << "  "
          << std::setw(7) << (k == 0 ? kQuantities[q].unit : "") << "   " << std::setw(4)
          << kAxes[k] << std::right << std::scientific << std::setprecision(3) << "   "
          << std::setw(10) << s.rms[k] << "   " << std::setw(10) << s.max[k] << "  "
          << std::setw(10) << s.truth_rms[k] << "\n";
    }
  }
  out << "\n";
  const ContactStats& c = result.contact;
  if (c.present) {
    out << "  contact, free motion (" << c.rows << " rows: offset known, no push for "
        << std::defaultfloat << ReplayScoreOptions::kSettle << " s, after " << options.convergence_time
        << " s; offset known at t = " << r.offset_time << " s)\n"
        << "  output    unit    axis    RMS error    max error\n"
        << "  -------   -----   ----   ----------   ----------\n";
    for (int which = 0; which < 2; ++which) {
      const auto& rms = which == 0 ? c.contact_rms : c.human_rms;
      const auto& peak = which == 0 ? c.contact_peak : c.human_peak;
      for (std::size_t i = 0; i < 6; ++i)
        out << "  " << std::left << std::setw(8) << (i == 0 ? (which == 0 ? "contact" : "human") : "")
            << "  " << std::setw(5) << (i < 3 ? "N" : "N*m") << "   " << std::setw(4)
            << kWrenchColumns[i] << std::right << std::scientific << std::setprecision(3) << "   "
            << std::setw(10) << rms[i] << "   " << std::setw(10) << peak[i] << "\n";
    }
    out << "  false human detections (free-motion rows with human != 0): " << c.false_detections
        << "\n";
    if (c.push_rows > 0)
      out << "  rows with a true push: " << c.push_rows << ", human output nonzero in "
          << c.push_rows_detected << "\n";
    out << "  saturated rows: " << r.rows_saturated << "\n\n";
  } else {
    out << "  contact: the log has no fx..tz columns, not scored\n\n";
  }
  if (result.passed()) {
    out << "  PASSED\n";
  } else {
    out << "  FAILED\n";
    for (const auto& f : result.failures) out << "    - " << f << "\n";
  }
  out.flags(flags);
}

}  // namespace loadcomp::demo
