#pragma once
/// @file Fast CSV logs of numbers: a header row of column names, then one row per sample.
///
/// Format read: fields separated by ',', no quoting inside data rows (header names may be
/// wrapped in double quotes), '\n' or "\r\n" line ends, an optional UTF-8 byte-order mark.
/// Empty lines are skipped. Columns are found by name; any others are ignored and not parsed.
/// Numbers are parsed with std::from_chars (decimal or scientific, "nan", "inf", an optional
/// leading '+', blanks around the field allowed).
///
/// Format written: 9 significant digits (`%.9g` layout, format_g9) for estimates, or the
/// shortest text that reads back to the same double (format_exact) for timestamps.

#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace loadcomp::io {

/// A malformed file. what() reads "<file>:<line>: column '<name>': <problem>" (the column part
/// only when one column is at fault). Lines are the file's own 1-based line numbers.
class CsvError : public std::runtime_error {
 public:
  CsvError(const std::string& source, std::uint64_t line, const std::string& column,
           const std::string& problem);
  std::uint64_t line() const noexcept { return line_; }
  const std::string& column() const noexcept { return column_; }  ///< empty if not one column
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::uint64_t line_;
  std::string column_, problem_;
};

/// Parses the whole field as a double. False (value untouched) for anything but one number.
bool parse_double(std::string_view field, double& value) noexcept;

/// Longest text format_g9 / format_exact write.
inline constexpr std::size_t kMaxNumberChars = 32;

/// Writes x with 9 significant digits, trailing zeros dropped, fixed notation for exponents
/// −5…8 and d.ddde±XX otherwise ("0.123456789", "1.5e-07", "-3"); "nan"/"inf" if not finite.
/// Needs kMaxNumberChars of room; returns the end. No allocation.
char* format_g9(double x, char* out) noexcept;

/// Writes the shortest text that parses back to exactly x (std::to_chars). Returns the end.
char* format_exact(double x, char* out) noexcept;

/// Splits a header line into trimmed, unquoted column names.
std::vector<std::string> split_header(std::string_view line);

/// Reads a file one line at a time through a 1 MiB buffer. No allocation per line.
class LineReader {
 public:
  /// Throws std::runtime_error when the file cannot be opened.
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// The next line without its '\n' / "\r\n"; the view is valid until the next call.
  /// False at the end of the file. Throws std::runtime_error on a read error.
  bool next(std::string_view& line);
  std::uint64_t line_number() const noexcept { return line_number_; }  ///< of the last line
  std::uint64_t bytes_consumed() const noexcept { return bytes_consumed_; }
  std::uint64_t file_size() const noexcept { return file_size_; }
  const std::string& path() const noexcept { return path_; }

 private:
  bool refill();

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  ///< unread bytes are buffer_[begin_, end_)
  bool eof_ = false;
  std::uint64_t line_number_ = 0, bytes_consumed_ = 0, file_size_ = 0;
};

/// Reads chosen numeric columns of a CSV file, found by name in its header row.
class CsvReader {
 public:
  /// Opens the file and reads the header. Throws CsvError (line 1) naming a missing or
  /// duplicated column, std::runtime_error if the file cannot be opened.
  CsvReader(const std::string& path, std::vector<std::string> columns);

  /// Reads the next data row into values, one per requested column in the order given
  /// (values.size() must be columns.size()). False at the end of the file. Throws CsvError for
  /// a row whose field count differs from the header's, or whose requested field is not a
  /// number. No allocation.
  bool next(std::span<double> values);

  std::uint64_t line_number() const noexcept { return lines_.line_number(); }
  std::uint64_t bytes_consumed() const noexcept { return lines_.bytes_consumed(); }
  std::uint64_t file_size() const noexcept { return lines_.file_size(); }
  const std::vector<std::string>& header() const noexcept { return header_; }
  const std::vector<std::string>& columns() const noexcept { return columns_; }

 private:
  LineReader lines_;
  std::vector<std::string> columns_;
  std::vector<std::string> header_;
  std::vector<int> slot_of_field_;  ///< header index → index in columns_, −1 if not requested
};

/// Writes CSV rows through a 1 MiB buffer. No allocation per row. The first row is the header:
/// every later row must have as many fields.
class CsvWriter {
 public:
  /// Creates or truncates the file; throws std::runtime_error if it cannot.
  explicit CsvWriter(const std::string& path);
  /// The same, then writes the header row.
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  ~CsvWriter();  ///< closes the file, ignoring errors (call close() to see them)
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void text(std::string_view s);  ///< a field written as is
  void number(double x);          ///< a field, format_g9
  void exact(double x);           ///< a field, format_exact
  /// One field per coefficient (format_g9), in storage order.
  template <class Derived>
  void numbers(const Eigen::DenseBase<Derived>& values) {
    const auto& v = values.derived().eval();
    for (Eigen::Index i = 0; i < v.size(); ++i) number(v.coeff(i));
  }
  /// Ends the row. Throws std::logic_error when a row after the header has another field count.
  void end_row();
  /// Flushes and closes; throws std::runtime_error naming the file on a write error.
  void close();

 private:
  void separator() {
    if (fields_ > 0) *next_++ = ',';
    ++fields_;
  }
  void reserve(std::size_t n) {
    if (static_cast<std::size_t>(buffer_.data() + buffer_.size() - next_) < n) flush();
  }
  void flush();

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  char* next_ = nullptr;
  std::size_t fields_ = 0;         ///< in the current row
  std::size_t header_fields_ = 0;  ///< of the first row; 0 until it ends
  bool failed_ = false;
};

}  // namespace loadcomp::io
