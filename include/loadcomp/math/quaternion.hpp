#pragma once
/// @file Quaternion operations that Eigen::Quaterniond lacks (paper Sec. III-A, III-B).
///
/// Quaternions are Eigen::Quaterniond; where a quaternion is a plain 4-vector (a filter state),
/// its coefficients are ordered (w, x, y, z) as in the paper's Eq. 2 and Eq. 25. All functions
/// are real-time safe: no allocation, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp::math {

/// Below this ‖v‖ (rad) exp_pure and its Jacobian use their Taylor series (the paper's ε after
/// Eq. 4); below this ‖q_v‖ log_unit does.
inline constexpr double kSmallAngle = 1e-4;

/// Exponential of the pure quaternion [0, v] (Eq. 4–5):
///   e^[0,v] = [cos‖v‖, sin‖v‖·v/‖v‖].
/// A rotation by angle θ about unit axis u is exp_pure(θ·u/2) (Eq. 6).
/// @param[out] J_e_v -optional- Jacobian of the result's coefficients (w, x, y, z) wrt v (4×3).
Eigen::Quaterniond exp_pure(const Eigen::Vector3d& v,
                            Eigen::Matrix<double, 4, 3>* J_e_v = nullptr) noexcept;

/// Logarithm of a unit quaternion: the v with exp_pure(v) = q and ‖v‖ ≤ π.
/// q and −q give different v (‖v‖ and π − ‖v‖); use same_hemisphere first when that matters.
Eigen::Vector3d log_unit(const Eigen::Quaterniond& q) noexcept;

/// Rotation vector (axis·angle, rad, |angle| ≤ π) of q, with the sign ambiguity removed.
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) noexcept;

/// Eq. 13: one step of the body-frame quaternion kinematics with constant angular acceleration,
///   q[k+1] = q[k] ⊗ exp_pure(½(ω·Δt + ½·ω̇·Δt²)),
/// with ω, ω̇ in the body frame of q (rad/s, rad/s²) and Δt in s. Preserves the unit norm.
Eigen::Quaterniond integrate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body,
                             const Eigen::Vector3d& domega_body, double dt) noexcept;

/// q or −q (the same rotation), whichever has a non-negative dot product with `reference`.
Eigen::Quaterniond same_hemisphere(const Eigen::Quaterniond& q,
                                   const Eigen::Quaterniond& reference) noexcept;

/// Coefficients (w, x, y, z) of q, and back.
Eigen::Vector4d wxyz(const Eigen::Quaterniond& q) noexcept;
Eigen::Quaterniond from_wxyz(const Eigen::Vector4d& c) noexcept;

/// Matrices of Eq. 3's product on (w, x, y, z) coefficients: q ⊗ r = left(q)·r = right(r)·q.
Eigen::Matrix4d left_product_matrix(const Eigen::Quaterniond& q) noexcept;
Eigen::Matrix4d right_product_matrix(const Eigen::Quaterniond& r) noexcept;

/// The rotation Rz(a)·Ry(b)·Rx(c) of angles [a, b, c] (rad): a about z, then b about the new y,
/// then c about the newest x (KUKA's A B C, ABB's and ROS's yaw-pitch-roll).
Eigen::Quaterniond from_zyx_angles(const Eigen::Vector3d& abc) noexcept;
/// The inverse of from_zyx_angles with b in [−π/2, π/2] and a, c in (−π, π], for q of either
/// sign. At b = ±π/2 (gimbal lock) c is 0 and a carries the rotation about z.
Eigen::Vector3d zyx_angles(const Eigen::Quaterniond& q) noexcept;

}  // namespace loadcomp::math
