// The report folder `loadcomp demo --quick` wrote (the loadcomp_demo ctest, this test's fixture):
// report.md, every CSV with every number parsing and finite, the figures of merit within their
// bounds, and the figures embedded when they were drawn.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/io/csv.hpp"

#ifndef LOADCOMP_DEMO_REPORT_DIR
#error "LOADCOMP_DEMO_REPORT_DIR must name the folder the loadcomp_demo test writes"
#endif

namespace loadcomp::demo {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = LOADCOMP_DEMO_REPORT_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> header_of(const fs::path& p) {
  std::ifstream f(p);
  std::string line, name;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream s(line);
  while (std::getline(s, name, ',')) names.push_back(name);
  return names;
}

/// Rows of the numeric columns (all but `skip`), every value finite.
std::uint64_t parse_all(const fs::path& p, const std::vector<std::string>& skip = {}) {
  std::vector<std::string> columns;
  for (const auto& n : header_of(p))
    if (std::find(skip.begin(), skip.end(), n) == skip.end()) columns.push_back(n);
  EXPECT_FALSE(columns.empty()) << p;
  io::CsvReader reader(p.string(), columns);
  std::vector<double> row(columns.size());
  std::uint64_t rows = 0;
  while (reader.next(row)) {
    for (std::size_t i = 0; i < row.size(); ++i)
      EXPECT_TRUE(std::isfinite(row[i])) << p << ":" << reader.line_number() << " " << columns[i];
    ++rows;
  }
  return rows;
}

TEST(DemoReport, EveryCsvParses) {
  for (const char* name : {"estimator_comparison.csv", "identification.csv", "free_motion.csv",
                           "thresholds.csv", "hand_guiding.csv", "replay.csv"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(fs::exists(kDir / name));
    EXPECT_GT(parse_all(kDir / name), 100u);
  }
}

TEST(DemoReport, FiguresOfMeritAreWithinTheirBounds) {
  const fs::path p = kDir / "figures_of_merit.csv";
  ASSERT_TRUE(fs::exists(p));
  EXPECT_GT(parse_all(p, {"id", "bound"}), 30u);
  io::CsvReader reader(p.string(), {"value", "ok"});
  std::vector<double> row(2);
  while (reader.next(row)) EXPECT_EQ(row[1], 1.0) << "line " << reader.line_number();
  // The verdict again, from value, limit and bound, independently of the report's own `ok`.
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "id,value,limit,bound,ok");
  int checked = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string id, value, limit, bound;
    std::getline(fields, id, ',');
    std::getline(fields, value, ',');
    std::getline(fields, limit, ',');
    std::getline(fields, bound, ',');
    ASSERT_TRUE(bound == "at_most" || bound == "at_least" || bound == "none") << id << ": " << bound;
    if (bound == "none") continue;  // reported only
    const double v = std::stod(value), l = std::stod(limit);
    EXPECT_TRUE(bound == "at_most" ? v <= l : v >= l) << id << " = " << v << ", " << bound << " " << l;
    // Every bound can fail: the figures are speeds, ratios, counts and errors, so "at least 0"
    // (or less) and "at most infinity" would hold whatever the run did.
    EXPECT_TRUE(bound == "at_most" ? std::isfinite(l) : l > 0.0) << id << ": " << bound << " " << l;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(DemoReport, ReportHasEverySectionAndItsFigures) {
  const std::string md = slurp(kDir / "report.md");
  ASSERT_FALSE(md.empty());
  EXPECT_NE(md.find("**PASSED**"), std::string::npos);
  for (const char* section : {"Fig. 3", "Fig. 4", "Fig. 5", "Fig. 6", "Fig. 7", "Fig. 8", "identification",
                              "example_log.csv", "Summary of the figures of merit"})
    EXPECT_NE(md.find(section), std::string::npos) << section;
  const bool drawn = md.find("Figures were skipped") == std::string::npos;
  for (const char* png : {"fig3_angular_velocity.png", "fig4_angular_acceleration.png",
                          "fig5_gyro.png", "fig6_free_motion.png", "fig7_thresholds.png", "fig8_hand_guiding.png",
                          "admittance_trajectory.png", "identification_free_motion.png"}) {
    EXPECT_NE(md.find(png), std::string::npos) << png;
    if (drawn) {
      EXPECT_TRUE(fs::exists(kDir / png)) << png;
    }
  }
}

}  // namespace
}  // namespace loadcomp::demo
