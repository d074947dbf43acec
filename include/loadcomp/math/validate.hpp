#pragma once
/// @file Checks for configuration code: each throws std::invalid_argument naming the field.
/// Never used in a real-time path.

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "loadcomp/math/types.hpp"

namespace loadcomp::math {

inline void require(bool condition, const std::string& field, const std::string& what) {
  if (!condition) throw std::invalid_argument(field + ": " + what);
}

template <typename Derived>
void require_finite(const Eigen::MatrixBase<Derived>& value, const std::string& field) {
  require(value.allFinite(), field, "must be finite");
}

inline void require_finite(double value, const std::string& field) {
  require(std::isfinite(value), field, "must be finite");
}

template <typename Derived>
void require_non_negative(const Eigen::MatrixBase<Derived>& value, const std::string& field) {
  require_finite(value, field);
  require((value.array() >= 0.0).all(), field, "must be non-negative");
}

inline void require_positive(double value, const std::string& field) {
  require_finite(value, field);
  require(value > 0.0, field, "must be positive");
}

template <typename Derived>
void require_positive(const Eigen::MatrixBase<Derived>& value, const std::string& field) {
  require_finite(value, field);
  require((value.array() > 0.0).all(), field, "must be positive");
}

/// A rigid transform: finite `<field>.translation`, unit `<field>.rotation` (|‖q‖ − 1| ≤ 1e-6).
inline void require_pose(const Pose& pose, const std::string& field) {
  require_finite(pose.p, field + ".translation");
  require_finite(pose.q.coeffs(), field + ".rotation");
  require(std::abs(pose.q.norm() - 1.0) <= 1e-6, field + ".rotation",
          "must be a unit quaternion (|norm - 1| <= 1e-6)");
}

}  // namespace loadcomp::math
