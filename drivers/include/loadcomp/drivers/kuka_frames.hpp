#pragma once
/// @file KUKA's Cartesian convention at the edge: X Y Z in mm, A B C in degrees with
///   R = Rz(A)·Ry(B)·Rx(C)   (A about z, then B about the new y, then C about the newest x),
/// to and from loadcomp's Pose (m, unit quaternion). Real-time safe: no allocation.

#include <array>

#include "loadcomp/core/types.hpp"
#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::drivers {

/// X, Y, Z (mm), A, B, C (deg).
using KukaFrame = std::array<double, 6>;

/// The pose of a KUKA frame: p = [X, Y, Z]/1000, q of Rz(A)·Ry(B)·Rx(C).
Pose pose_from_kuka(const KukaFrame& frame) noexcept;

/// The inverse of pose_from_kuka (math::zyx_angles' branch: B in [−90°, 90°], A, C in
/// (−180°, 180°]; at B = ±90° C is 0).
KukaFrame kuka_from_pose(const Pose& pose) noexcept;

}  // namespace loadcomp::drivers
