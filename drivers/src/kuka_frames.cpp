#include "loadcomp/drivers/kuka_frames.hpp"

#include <cmath>

namespace loadcomp::drivers {
namespace {
constexpr double kDegree = M_PI / 180.0;
}  // namespace

Eigen::Quaterniond from_zyx_angles(const Eigen::Vector3d& abc) noexcept {
  return Eigen::Quaterniond(Eigen::AngleAxisd(abc(0), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(abc(1), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(abc(2), Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d zyx_angles(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  // r = Rz(a)Ry(b)Rx(c): r20 = −sin b, r21 = cos b sin c, r22 = cos b cos c, r10 = sin a cos b,
  // r00 = cos a cos b.
  const double cos_b = std::hypot(r(0, 0), r(1, 0));
  const double b = std::atan2(-r(2, 0), cos_b);
  if (cos_b < 1e-9) {  // b = ±90°: only a − c (b > 0) or a + c (b < 0) is defined; c = 0
    return {std::atan2(-r(0, 1), r(1, 1)), b, 0.0};
  }
  return {std::atan2(r(1, 0), r(0, 0)), b, std::atan2(r(2, 1), r(2, 2))};
}

Pose pose_from_kuka(const KukaFrame& f) noexcept {
  Pose pose;
  pose.p = Eigen::Vector3d(f[0], f[1], f[2]) * 1e-3;
  pose.q = from_zyx_angles(Eigen::Vector3d(f[3], f[4], f[5]) * kDegree);
  return pose;
}

KukaFrame kuka_from_pose(const Pose& pose) noexcept {
  const Eigen::Vector3d abc = zyx_angles(pose.q) / kDegree;
  return {pose.p.x() * 1e3, pose.p.y() * 1e3, pose.p.z() * 1e3, abc(0), abc(1), abc(2)};
}

}  // namespace loadcomp::drivers
