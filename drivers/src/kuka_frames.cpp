#include "loadcomp/drivers/kuka_frames.hpp"

#include <cmath>

namespace loadcomp::drivers {
namespace {
constexpr double kDegree = M_PI / 180.0;
}  // namespace

Pose pose_from_kuka(const KukaFrame& f) noexcept {
  Pose pose;
  pose.p = Eigen::Vector3d(f[0], f[1], f[2]) * 1e-3;
  pose.q = math::from_zyx_angles(Eigen::Vector3d(f[3], f[4], f[5]) * kDegree);
  return pose;
}

KukaFrame kuka_from_pose(const Pose& pose) noexcept {
  const Eigen::Vector3d abc = math::zyx_angles(pose.q) / kDegree;
  return {pose.p.x() * 1e3, pose.p.y() * 1e3, pose.p.z() * 1e3, abc(0), abc(1), abc(2)};
}

}  // namespace loadcomp::drivers
