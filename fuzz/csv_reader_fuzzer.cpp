// libFuzzer target: io::CsvReader on arbitrary file contents, asking for the replay's pose
// columns. A file either throws CsvError / std::runtime_error or reads; each row read has its
// line number after the previous one's, and every value it gives reads back exactly from
// format_exact's text (NaN as NaN).

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "loadcomp/io/csv.hpp"

using namespace loadcomp::io;

namespace {

const std::string& scratch_path() {
  static const std::string path = "/tmp/loadcomp_csv_reader_fuzzer_" + std::to_string(::getpid()) + ".csv";
  return path;
}

void check_round_trip(double x) {
  char text[kMaxNumberChars];
  const char* end = format_exact(x, text);
  double back = 0.0;
  if (!parse_double(std::string_view(text, static_cast<std::size_t>(end - text)), back)) std::abort();
  if (std::isnan(x) ? !std::isnan(back) : back != x) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* file = std::fopen(scratch_path().c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);

  try {
    CsvReader reader(scratch_path(), {"t", "px", "py", "pz", "qw", "qx", "qy", "qz"});
    if (reader.header().empty()) std::abort();
    std::array<double, 8> values{};
    std::uint64_t previous_line = 1;
    while (reader.next(values)) {
      if (reader.line_number() <= previous_line) std::abort();
      previous_line = reader.line_number();
      for (const double x : values) check_round_trip(x);
    }
    if (reader.bytes_consumed() != reader.file_size()) std::abort();
  } catch (const CsvError& e) {
    if (e.line() == 0) std::abort();  // lines are 1-based
  } catch (const std::runtime_error&) {
  }
  return 0;
}
