#pragma once
// printf into a std::string, for the summaries (tables of numbers).

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace loadcomp::identification::detail {

[[gnu::format(printf, 1, 2)]] inline std::string fmt(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return std::string(buffer, static_cast<std::size_t>(std::clamp(n, 0, 511)));
}

}  // namespace loadcomp::identification::detail
