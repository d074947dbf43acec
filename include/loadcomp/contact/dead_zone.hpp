#pragma once
/// @file The dead-zone that turns the filtered contact estimate into the human input (Eq. 33).

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

/// Eq. 33 for one component: x − th if x > th, x + th if x < −th, 0 otherwise (th ≥ 0).
/// Continuous in x. Real-time safe.
constexpr double dead_zone(double x, double threshold) noexcept {
  if (x > threshold) return x - threshold;
  if (x < -threshold) return x + threshold;
  return 0.0;
}

/// Eq. 33 per component of a wrench: F_c_h^i = dead_zone(F_c_f^i, F_th^i). Real-time safe.
inline Vector6d dead_zone(const Vector6d& filtered, const Vector6d& threshold) noexcept {
  Vector6d out;
  for (int i = 0; i < 6; ++i) out(i) = dead_zone(filtered(i), threshold(i));
  return out;
}

}  // namespace loadcomp::contact
