#pragma once
// Number formatting shared by the report's writers.

#include <cstddef>
#include <cstdio>
#include <string>

#include "loadcomp/demo/report.hpp"

namespace loadcomp::demo::detail {

/// %.<digits>g
inline std::string num(double x, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// %.<decimals>f
inline std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

/// Characters (UTF-8 code points) of s: what a terminal's column count sees in "m/s²", "µs".
inline std::size_t display_width(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u;
  return n;
}

/// s padded with spaces to `width` characters: on the left (right-aligned) or on the right.
inline std::string padded(const std::string& s, std::size_t width, bool right_aligned = false) {
  const std::size_t fill = width > display_width(s) ? width - display_width(s) : 0;
  std::string out(right_aligned ? fill : 0, ' ');
  out.append(s);
  out.append(right_aligned ? 0 : fill, ' ');
  return out;
}

/// "≤ 0.5", "≥ 3", "—".
inline std::string bound_text(const FigureOfMerit& m) {
  switch (m.bound) {
    case FigureOfMerit::Bound::kAtMost: return "≤ " + num(m.limit);
    case FigureOfMerit::Bound::kAtLeast: return "≥ " + num(m.limit);
    case FigureOfMerit::Bound::kNone: break;
  }
  return "—";
}

}  // namespace loadcomp::demo::detail
