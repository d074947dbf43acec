#pragma once
// Number formatting shared by the report's writers.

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
