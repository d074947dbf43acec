#pragma once
/// @file Rotation-vector operations on unit quaternions used by the error-state filters:
/// Exp, Log, the skew matrix and the right Jacobian of SO(3).
///
/// A rotation vector φ (rad, axis·angle) and its quaternion are related by
/// Exp(φ) = exp_pure(φ/2) (Eq. 4–6) and Log(q) = rotation_vector(q) (sign-safe, |φ| ≤ π).
/// All functions are real-time safe: no allocation, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp::estimation::so3 {

/// [v]×, the matrix of v × (·).
Eigen::Matrix3d skew(const Eigen::Vector3d& v) noexcept;

/// The unit quaternion of the rotation vector φ: exp_pure(φ/2).
Eigen::Quaterniond exp(const Eigen::Vector3d& phi) noexcept;

/// The rotation vector of q (q and −q give the same result, bit for bit).
Eigen::Vector3d log(const Eigen::Quaterniond& q) noexcept;

/// Right Jacobian of SO(3): Exp(φ + δ) ≈ Exp(φ)·Exp(J_r(φ)·δ),
///   J_r(φ) = 1 − (1 − cos θ)/θ²·[φ]× + (θ − sin θ)/θ³·[φ]×²,  θ = ‖φ‖,
/// with the Taylor series below θ = 1e-4.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi) noexcept;

}  // namespace loadcomp::estimation::so3
