#pragma once
/// @file Fixed-size Eigen types shared by every block.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector10d = Eigen::Matrix<double, 10, 1>;
using Matrix10d = Eigen::Matrix<double, 10, 10>;

/// A rigid transform stored as translation and unit quaternion: x_a = R_a_b·x_b + p_a_b.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();                ///< m
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();      ///< unit
};

}  // namespace loadcomp
