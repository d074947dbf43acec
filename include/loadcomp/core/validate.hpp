#pragma once
/// @file Checks for configuration code: each throws std::invalid_argument naming the field.
/// Never used in a real-time path.

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"

namespace loadcomp {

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

/// A unit quaternion within kQuaternionNormTolerance.
inline void require_unit(const Eigen::Quaterniond& q, const std::string& field) {
  require_finite(q.coeffs(), field);
  require(std::abs(q.norm() - 1.0) <= kQuaternionNormTolerance, field,
          "must be a unit quaternion [w, x, y, z] (|norm - 1| <= 1e-3; its norm is " +
              std::to_string(q.norm()) + ")");
}

/// A rigid transform: finite `<field>.translation`, unit `<field>.rotation`.
inline void require_pose(const Pose& pose, const std::string& field) {
  require_finite(pose.p, field + ".translation");
  require_unit(pose.q, field + ".rotation");
}

/// part.validate() with `field.` in front of the field its std::invalid_argument names: for a
/// Params that holds another block's ("robot.cycle: must be positive").
template <typename Part>
void require_valid(const Part& part, const std::string& field) {
  try {
    part.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(field + "." + e.what());
  }
}

/// `params` after params.validate(), which throws std::invalid_argument naming the field: for
/// constructors that validate their Params before anything else is built from them,
///   Block::Block(const Params& params) : params_(validated(params)), inner_(params_.inner) {}
/// Extra arguments go to validate() (e.g. the field name of an InertialParameters).
template <typename Params, typename... Args>
const Params& validated(const Params& params, const Args&... args) {
  params.validate(args...);
  return params;
}

}  // namespace loadcomp
