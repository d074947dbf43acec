#include "loadcomp/io/csv.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace loadcomp::io {

namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string message(const std::string& source, std::uint64_t line, const std::string& column,
                    const std::string& problem) {
  std::string m = source + ":" + std::to_string(line) + ": ";
  if (!column.empty()) m += "column '" + column + "': ";
  return m + problem;
}

/// 10^k for k in [−kPow10Range, kPow10Range].
constexpr int kPow10Range = 300;
const std::array<double, 2 * kPow10Range + 1>& pow10_table() {
  static const auto table = [] {
    std::array<double, 2 * kPow10Range + 1> t{};
    for (int k = -kPow10Range; k <= kPow10Range; ++k) t[k + kPow10Range] = std::pow(10.0, k);
    return t;
  }();
  return table;
}

/// x·10^k, exactly rounded when 10^|k| is exact (|k| ≤ 22).
double scale_pow10(double x, int k) noexcept {
  const auto& p = pow10_table();
  return k >= 0 ? x * p[k + kPow10Range] : x / p[-k + kPow10Range];
}

}  // namespace

CsvError::CsvError(const std::string& source, std::uint64_t line, const std::string& column,
                   const std::string& problem)
    : std::runtime_error(message(source, line, column, problem)),
      line_(line),
      column_(column),
      problem_(problem) {}

bool parse_double(std::string_view field, double& value) noexcept {
  field = trim(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  double parsed = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), parsed);
  if (ec != std::errc{} || ptr != field.data() + field.size()) return false;
  value = parsed;
  return true;
}

char* format_exact(double x, char* out) noexcept {
  return std::to_chars(out, out + kMaxNumberChars, x).ptr;
}

char* format_g9(double x, char* out) noexcept {
  if (!std::isfinite(x)) return std::to_chars(out, out + kMaxNumberChars, x).ptr;
  if (x == 0.0) {
    *out++ = '0';
    return out;
  }
  if (x < 0.0) {
    *out++ = '-';
    x = -x;
  }
  // Decimal exponent e of x: floor(log10 x) is floor(b·log10 2) or one more, b the binary one.
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const int b = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  int e = (b * 78913) >> 18;  // floor(b·log10 2) for |b| < 2^11
  if (b < -1022 || e < -kPow10Range + 9 || e > kPow10Range - 9)  // subnormal or huge
    return std::to_chars(out, out + kMaxNumberChars - 1, x, std::chars_format::general, 9).ptr;
  // m = x·10^(8−e) rounded to an integer, 10⁸ ≤ m < 10⁹.
  auto mantissa = [x](int exponent) {
    return static_cast<std::uint64_t>(scale_pow10(x, 8 - exponent) + 0.5);
  };
  std::uint64_t m = mantissa(e);
  if (m >= 1000000000u) m = mantissa(++e);
  if (m < 100000000u) m = mantissa(--e);  // only through rounding error; kept as a guard
  if (m >= 1000000000u) {  // x rounds up to the next power of ten
    ++e;
    m = 100000000u;
  }
  char d[9];
  for (int i = 8; i >= 0; --i) {
    d[i] = static_cast<char>('0' + m % 10);
    m /= 10;
  }
  int nd = 9;
  while (nd > 1 && d[nd - 1] == '0') --nd;

  if (e >= -4 && e < 9) {  // fixed notation, as %g
    if (e >= 0) {
      for (int i = 0; i <= e; ++i) *out++ = i < nd ? d[i] : '0';
      if (nd > e + 1) {
        *out++ = '.';
        for (int i = e + 1; i < nd; ++i) *out++ = d[i];
      }
    } else {
      *out++ = '0';
      *out++ = '.';
      for (int i = 0; i < -e - 1; ++i) *out++ = '0';
      for (int i = 0; i < nd; ++i) *out++ = d[i];
    }
    return out;
  }
  *out++ = d[0];
  if (nd > 1) {
    *out++ = '.';
    for (int i = 1; i < nd; ++i) *out++ = d[i];
  }
  *out++ = 'e';
  *out++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  if (ae >= 100) *out++ = static_cast<char>('0' + ae / 100);
  *out++ = static_cast<char>('0' + ae / 10 % 10);
  *out++ = static_cast<char>('0' + ae % 10);
  return out;
}

std::vector<std::string> split_header(std::string_view line) {
  if (line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 byte-order mark
  std::vector<std::string> names;
  for (;;) {
    const std::size_t comma = line.find(',');
    std::string_view name = trim(line.substr(0, comma));
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = trim(name.substr(1, name.size() - 2));
    names.emplace_back(name);
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return names;
}

// ---------------------------------------------------------------------------------------------

LineReader::LineReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr)
    throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  buffer_.resize(kBufferBytes);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  file_size_ = ec ? 0 : static_cast<std::uint64_t>(size);
}

LineReader::~LineReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool LineReader::refill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());  // a line longer than the buffer
  const std::size_t n = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_);
  if (n == 0) {
    if (std::ferror(file_)) throw std::runtime_error(path_ + ": read error: " + std::strerror(errno));
    eof_ = true;
  }
  end_ += n;
  return n > 0;
}

bool LineReader::next(std::string_view& line) {
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const std::size_t available = end_ - begin_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', available));
    if (newline != nullptr || (eof_ && available > 0)) {
      std::size_t length = newline != nullptr ? static_cast<std::size_t>(newline - start) : available;
      const std::size_t consumed = newline != nullptr ? length + 1 : length;
      begin_ += consumed;
      bytes_consumed_ += consumed;
      if (length > 0 && start[length - 1] == '\r') --length;
      line = std::string_view(start, length);
      ++line_number_;
      return true;
    }
    if (eof_) return false;
    refill();
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

/// " (…: fields are separated by ',', not ';')" when a one-field header holds another common
/// delimiter; empty otherwise.
std::string delimiter_hint(const std::vector<std::string>& header) {
  if (header.size() != 1) return {};
  for (const char delimiter : {';', '\t', '|', ' '}) {
    if (header[0].find(delimiter) == std::string::npos) continue;
    const std::string name = delimiter == '\t' ? "a tab" : std::string("'") + delimiter + "'";
    return " (the header is one field, '" + header[0].substr(0, 40) +
           "': fields must be separated by ',', not " + name + ")";
  }
  return {};
}

}  // namespace

CsvReader::CsvReader(const std::string& path, std::vector<std::string> columns)
    : lines_(path), columns_(std::move(columns)) {
  std::string_view line;
  if (!lines_.next(line)) throw CsvError(path, 1, "", "empty file, expected a header row");
  header_ = split_header(line);
  slot_of_field_.assign(header_.size(), -1);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const auto first = std::find(header_.begin(), header_.end(), columns_[c]);
    if (first == header_.end())
      throw CsvError(path, 1, columns_[c],
                     "required column missing from the header" + delimiter_hint(header_));
    if (std::find(first + 1, header_.end(), columns_[c]) != header_.end())
      throw CsvError(path, 1, columns_[c], "column appears more than once in the header");
    slot_of_field_[static_cast<std::size_t>(first - header_.begin())] = static_cast<int>(c);
  }
}

bool CsvReader::next(std::span<double> values) {
  std::string_view line;
  do {
    if (!lines_.next(line)) return false;
  } while (line.empty());

  const char* p = line.data();
  const char* const end = p + line.size();
  const std::size_t n_header = header_.size();
  std::size_t field = 0;
  for (;;) {
    const auto* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    const char* stop = comma != nullptr ? comma : end;
    if (field < n_header) {
      const int slot = slot_of_field_[field];
      if (slot >= 0) {
        const std::string_view text(p, static_cast<std::size_t>(stop - p));
        if (!parse_double(text, values[static_cast<std::size_t>(slot)]))
          throw CsvError(lines_.path(), lines_.line_number(), header_[field],
                         text.empty() ? std::string("empty field")
                                      : "not a number: '" + std::string(text.substr(0, 40)) + "'");
      }
    }
    ++field;
    if (comma == nullptr) break;
    p = comma + 1;
  }
  if (field != n_header)
    throw CsvError(lines_.path(), lines_.line_number(), "",
                   "expected " + std::to_string(n_header) + " fields as in the header, got " +
                       std::to_string(field));
  return true;
}

// ---------------------------------------------------------------------------------------------

CsvWriter::CsvWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr)
    throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  buffer_.resize(kBufferBytes);
  next_ = buffer_.data();
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : CsvWriter(path) {
  for (const std::string& name : header) text(name);
  end_row();
}

CsvWriter::~CsvWriter() {
  if (file_ == nullptr) return;
  flush();
  std::fclose(file_);
}

void CsvWriter::flush() {
  const auto n = static_cast<std::size_t>(next_ - buffer_.data());
  if (n > 0 && std::fwrite(buffer_.data(), 1, n, file_) != n) failed_ = true;
  next_ = buffer_.data();
}

void CsvWriter::text(std::string_view s) {
  reserve(s.size() + 1);
  separator();
  if (s.size() + 1 > buffer_.size()) {
    flush();
    if (std::fwrite(s.data(), 1, s.size(), file_) != s.size()) failed_ = true;
    return;
  }
  next_ = std::copy(s.begin(), s.end(), next_);
}

void CsvWriter::number(double x) {
  reserve(kMaxNumberChars + 1);
  separator();
  next_ = format_g9(x, next_);
}

void CsvWriter::exact(double x) {
  reserve(kMaxNumberChars + 1);
  separator();
  next_ = format_exact(x, next_);
}

void CsvWriter::end_row() {
  if (header_fields_ == 0)
    header_fields_ = fields_;
  else if (fields_ != header_fields_)
    throw std::logic_error(path_ + ": a row of " + std::to_string(fields_) +
                           " fields after a header of " + std::to_string(header_fields_));
  reserve(1);
  *next_++ = '\n';
  fields_ = 0;
}

void CsvWriter::close() {
  if (file_ == nullptr) return;
  flush();
  const int error = failed_ ? errno : 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed_ || close_failed)
    throw std::runtime_error(path_ + ": write failed: " +
                             std::strerror(error != 0 ? error : errno));
}

}  // namespace loadcomp::io
