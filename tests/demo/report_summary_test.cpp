// demo::print_report_summary: the terminal table's columns line up whatever the units' characters.

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/demo/report.hpp"

namespace loadcomp::demo {
namespace {

/// The column (in UTF-8 characters) at which `what` starts in `line`.
std::size_t column_of(const std::string& line, const std::string& what) {
  const std::size_t at = line.find(what);
  EXPECT_NE(at, std::string::npos) << line;
  std::size_t n = 0;
  for (std::size_t i = 0; i < at; ++i) n += (static_cast<unsigned char>(line[i]) & 0xC0u) != 0x80u;
  return n;
}

TEST(ReportSummary, ColumnsLineUpWithNonAsciiUnits) {
  ReportResult result;
  const auto merit = [](std::string id, double value, std::string unit, double limit) {
    return FigureOfMerit{std::move(id), "", value, std::move(unit), FigureOfMerit::Bound::kAtMost,
                         limit, ""};
  };
  result.merits = {merit("a.rms", 0.018, "m/s²", 0.05), merit("delay", 75.0, "ms", 140.0),
                   merit("a.much.longer.identifier", 3.5, "µs", 9.0), merit("force", 0.4, "N", 0.5)};
  std::ostringstream out;
  print_report_summary(result, out);
  std::istringstream lines(out.str());
  std::string line;
  std::getline(lines, line);
  const std::size_t unit = column_of(line, "unit"), bound = column_of(line, "bound");
  for (const FigureOfMerit& m : result.merits) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(column_of(line, m.unit), unit) << line;
    EXPECT_EQ(column_of(line, "≤"), bound) << line;
  }
}

}  // namespace
}  // namespace loadcomp::demo
