#pragma once
/// @file KUKA's Cartesian convention at the edge: X Y Z in mm, A B C in degrees with
///   R = Rz(A)·Ry(B)·Rx(C)   (A about z, then B about the new y, then C about the newest x),
/// to and from loadcomp's Pose (m, unit quaternion). Real-time safe: no allocation.

#include <array>

#include "loadcomp/core/types.hpp"

namespace loadcomp::drivers {

/// X, Y, Z (mm), A, B, C (deg).
using KukaFrame = std::array<double, 6>;

/// The pose of a KUKA frame: p = [X, Y, Z]/1000, q of Rz(A)·Ry(B)·Rx(C).
Pose pose_from_kuka(const KukaFrame& frame) noexcept;

/// The inverse of pose_from_kuka with B in [−90°, 90°] and A, C in (−180°, 180°]. At B = ±90°
/// (gimbal lock) C is set to 0 and A carries the rotation about z.
KukaFrame kuka_from_pose(const Pose& pose) noexcept;

/// Rotation angles (rad) of R = Rz(a)·Ry(b)·Rx(c) as [a, b, c], the same branch as kuka_from_pose.
Eigen::Vector3d zyx_angles(const Eigen::Quaterniond& q) noexcept;
/// The rotation Rz(a)·Ry(b)·Rx(c) of angles [a, b, c] (rad).
Eigen::Quaterniond from_zyx_angles(const Eigen::Vector3d& abc) noexcept;

}  // namespace loadcomp::drivers
