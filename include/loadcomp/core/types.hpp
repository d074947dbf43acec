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

/// P_a_c = P_a_b ⊗ P_b_c:  p_a_c = p_a_b + R_a_b·p_b_c,  q_a_c = q_a_b ⊗ q_b_c (normalised, so
/// that rounding does not build up). The sensor pose of a flange pose is
/// compose(base_flange, flange_to_sensor). Real-time safe.
inline Pose compose(const Pose& a_b, const Pose& b_c) noexcept {
  return {a_b.p + a_b.q * b_c.p, (a_b.q * b_c.q).normalized()};
}

/// P_b_a = P_a_b⁻¹:  p_b_a = −R_a_b⁻¹·p_a_b,  q_b_a = q_a_b⁻¹ (the conjugate). The flange pose
/// of a sensor pose is compose(base_sensor, inverse(flange_to_sensor)). Real-time safe.
inline Pose inverse(const Pose& a_b) noexcept {
  const Eigen::Quaterniond q_b_a = a_b.q.conjugate();
  return {-(q_b_a * a_b.p), q_b_a};
}

}  // namespace loadcomp
