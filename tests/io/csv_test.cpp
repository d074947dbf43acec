#include "loadcomp/io/csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

namespace loadcomp::io {
namespace {

std::string temp_file(const std::string& name, const std::string& contents) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("loadcomp_csv_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << contents;
  return path.string();
}

std::string g9(double x) {
  char buf[kMaxNumberChars];
  return std::string(buf, format_g9(x, buf));
}

std::string printf_g9(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

TEST(FormatG9, MatchesPrintfOnEdgeValues) {
  for (const double x : {0.0, 1.0, -1.0, 0.5, 1e-4, 9.99999999e-5, 1e-5, 123456789.0, 999999999.0,
                         1e9, 9999999995.0, 0.0009999999995, 3.14159265358979, -2.5e-7, 1e100,
                         1e-100, 6.02214076e23, 0.002, 3600.002, 1.7976931348623157e308,
                         4.9e-324, 2.2250738585072014e-308})
    EXPECT_EQ(g9(x), printf_g9(x)) << x;
  EXPECT_EQ(g9(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(g9(std::numeric_limits<double>::infinity()), "inf");
}

TEST(FormatG9, MatchesPrintfOnRandomValuesAndRoundTripsNineDigits) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 200000; ++i) {
    const double x = normal(rng) * std::pow(10.0, exponent(rng));
    const std::string text = g9(x);
    ASSERT_EQ(text, printf_g9(x)) << x;
    double back = 0.0;
    ASSERT_TRUE(parse_double(text, back));
    ASSERT_LE(std::abs(back - x), 5.0000001e-9 * std::abs(x)) << x;
  }
}

TEST(FormatExact, RoundTripsExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int i = 0; i < 10000; ++i) {
    const double x = u(rng);
    char buf[kMaxNumberChars];
    double back = 0.0;
    ASSERT_TRUE(parse_double(std::string_view(buf, format_exact(x, buf) - buf), back));
    ASSERT_EQ(back, x);
  }
}

TEST(ParseDouble, AcceptsNumbersOnly) {
  double v = 0.0;
  EXPECT_TRUE(parse_double(" 1.5 ", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(parse_double("+2", v));
  EXPECT_EQ(v, 2.0);
  EXPECT_TRUE(parse_double("-1e-3", v));
  EXPECT_EQ(v, -1e-3);
  EXPECT_TRUE(parse_double("nan", v));
  EXPECT_TRUE(std::isnan(v));
  v = 7.0;
  for (const char* bad : {"", " ", "abc", "1.5x", "1,5", "--1", "0x10", "1e999"}) {
    EXPECT_FALSE(parse_double(bad, v)) << bad;
    EXPECT_EQ(v, 7.0) << bad;
  }
}

TEST(CsvReader, FindsColumnsByNameAmongExtraAndReorderedOnes) {
  const auto path = temp_file("reorder.csv",
                              "\xEF\xBB\xBF" "extra, \"b\" ,a,note\r\n"
                              "9,2,1,hello\r\n"
                              "\r\n"
                              "9,4, 3 ,x\n"
                              "9,6,5,");  // last line without a newline
  CsvReader reader(path, {"a", "b"});
  EXPECT_EQ(reader.header(), (std::vector<std::string>{"extra", "b", "a", "note"}));
  std::array<double, 2> v{};
  ASSERT_TRUE(reader.next(v));
  EXPECT_EQ(v, (std::array<double, 2>{1, 2}));
  EXPECT_EQ(reader.line_number(), 2u);
  ASSERT_TRUE(reader.next(v));  // the empty line is skipped
  EXPECT_EQ(v, (std::array<double, 2>{3, 4}));
  EXPECT_EQ(reader.line_number(), 4u);
  ASSERT_TRUE(reader.next(v));
  EXPECT_EQ(v, (std::array<double, 2>{5, 6}));
  EXPECT_FALSE(reader.next(v));
  std::filesystem::remove(path);
}

TEST(CsvReader, MissingColumnIsNamed) {
  const auto path = temp_file("missing.csv", "t,px,py\n0,1,2\n");
  try {
    CsvReader reader(path, {"t", "pz"});
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_EQ(e.column(), "pz");
    EXPECT_NE(std::string(e.what()).find("'pz'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(CsvReader, AnotherDelimiterIsNamedInTheMessage) {
  for (const auto& [contents, hint] :
       {std::pair{"t;px;py\n0;1;2\n", "not ';'"}, std::pair{"t\tpx\tpy\n0\t1\t2\n", "not a tab"}}) {
    const auto path = temp_file("semicolon.csv", contents);
    try {
      CsvReader reader(path, {"t", "px"});
      ADD_FAILURE() << "no error for " << contents;
    } catch (const CsvError& e) {
      EXPECT_EQ(e.column(), "t");
      EXPECT_NE(std::string(e.what()).find("fields must be separated by ','"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(hint), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
  // A comma-separated header that lacks the column gets no delimiter hint.
  const auto path = temp_file("nohint.csv", "t,px py\n0,1\n");
  try {
    CsvReader reader(path, {"t", "px"});
    ADD_FAILURE() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(std::string(e.what()).find("separated"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(CsvReader, MalformedRowNamesItsLineAndColumn) {
  const auto path = temp_file("malformed.csv", "t,x,y\n0,1,2\n\n1,abc,2\n");
  CsvReader reader(path, {"t", "x"});
  std::array<double, 2> v{};
  ASSERT_TRUE(reader.next(v));
  try {
    reader.next(v);
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 4u);  // file line: header, row, blank, bad row
    EXPECT_EQ(e.column(), "x");
    const std::string what = e.what();
    EXPECT_NE(what.find(":4:"), std::string::npos) << what;
    EXPECT_NE(what.find("abc"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

TEST(CsvReader, WrongFieldCountNamesItsLine) {
  for (const char* row : {"1,2\n", "1,2,3,4\n"}) {
    const auto path = temp_file("count.csv", std::string("t,x,y\n0,1,2\n") + row);
    CsvReader reader(path, {"t"});
    std::array<double, 1> v{};
    ASSERT_TRUE(reader.next(v));
    try {
      reader.next(v);
      FAIL() << "no error for " << row;
    } catch (const CsvError& e) {
      EXPECT_EQ(e.line(), 3u);
      EXPECT_NE(std::string(e.what()).find("expected 3 fields"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
}

TEST(CsvReader, EmptyRequestedFieldIsMalformed) {
  const auto path = temp_file("empty_field.csv", "t,x\n0,\n");
  CsvReader reader(path, {"t", "x"});
  std::array<double, 2> v{};
  EXPECT_THROW(reader.next(v), CsvError);
  std::filesystem::remove(path);
}

TEST(CsvReader, LinesLongerThanTheBufferAreRead) {
  const std::string long_note(3 << 20, 'n');
  const auto path = temp_file("long.csv", "t,note\n1," + long_note + "\n2,x\n");
  CsvReader reader(path, {"t"});
  std::array<double, 1> v{};
  ASSERT_TRUE(reader.next(v));
  EXPECT_EQ(v[0], 1.0);
  ASSERT_TRUE(reader.next(v));
  EXPECT_EQ(v[0], 2.0);
  EXPECT_EQ(reader.line_number(), 3u);
  std::filesystem::remove(path);
}

TEST(CsvWriter, WritesWhatTheReaderReadsBack) {
  const auto path = temp_file("written.csv", "");
  {
    CsvWriter w(path);
    w.text("t");
    w.text("x");
    w.end_row();
    for (int i = 0; i < 100000; ++i) {  // more than one buffer
      w.exact(i * 0.002);
      w.number(std::sin(i));
      w.end_row();
    }
    w.close();
  }
  CsvReader reader(path, {"x", "t"});
  std::array<double, 2> v{};
  for (int i = 0; i < 100000; ++i) {
    ASSERT_TRUE(reader.next(v));
    ASSERT_EQ(v[1], i * 0.002);
    ASSERT_NEAR(v[0], std::sin(i), 5e-9);
  }
  EXPECT_FALSE(reader.next(v));
  std::filesystem::remove(path);
}

TEST(CsvWriter, UnwritablePathThrows) {
  EXPECT_THROW(CsvWriter("/nonexistent-dir/x.csv"), std::runtime_error);
  EXPECT_THROW(LineReader("/nonexistent-dir/x.csv"), std::runtime_error);
}

}  // namespace
}  // namespace loadcomp::io
