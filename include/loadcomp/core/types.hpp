#pragma once
/// @file Fixed-size Eigen types shared by every block.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector10d = Eigen::Matrix<double, 10, 1>;
using Matrix10d = Eigen::Matrix<double, 10, 10>;

/// The one tolerance on the norm of a quaternion that enters loadcomp, from a robot, a log or a
/// configuration: |‖q‖ − 1| above it rejects the quaternion, below it the quaternion is
/// normalised. 1e-3 accepts a rotation written with four decimals ([0.7071, 0, 0, 0.7071] is off
/// by 1e-5) and a single-precision one, and rejects anything that is not meant as a rotation.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// A rigid transform stored as translation and unit quaternion: x_a = R_a_b·x_b + p_a_b.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();                ///< m
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();      ///< unit
};

}  // namespace loadcomp
