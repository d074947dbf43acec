#include "loadcomp/sim/pose_noise.hpp"

#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::sim {

Eigen::Vector3d PoseNoise::draw(double std) {
  return std * rng_.normal_vector<3>();
}

Eigen::Vector3d PoseNoise::position(const Eigen::Vector3d& p) { return p + draw(position_std_); }

Eigen::Quaterniond PoseNoise::orientation(const Eigen::Quaterniond& q) {
  return q * math::exp_pure(0.5 * draw(rotation_std_));
}

}  // namespace loadcomp::sim
