#pragma once
/// @file Measurement noise on a reported pose, seeded and reproducible.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/sim/random.hpp"

namespace loadcomp::sim {

/// Adds white Gaussian noise to a pose: p + n_p, q ⊗ exp(½·n_θ), n_p ~ N(0, σ_p²·1) in m,
/// n_θ ~ N(0, σ_θ²·1) in rad (body axes), drawn from a RandomStream: x, y, z of n_p for each
/// position() call, of n_θ for each orientation() call.
class PoseNoise {
 public:
  PoseNoise(double position_std, double rotation_std, std::uint64_t seed)
      : position_std_(position_std), rotation_std_(rotation_std), rng_(seed) {}
  Eigen::Vector3d position(const Eigen::Vector3d& p);
  Eigen::Quaterniond orientation(const Eigen::Quaterniond& q);

 private:
  Eigen::Vector3d draw(double std);
  double position_std_, rotation_std_;
  RandomStream rng_;
};

}  // namespace loadcomp::sim
