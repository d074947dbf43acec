#pragma once
/// @file The simulated operator: smooth pushes on the load and accidental impacts.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/types.hpp"

namespace loadcomp::sim {

/// A deliberate push: a force of constant direction with raised-cosine ramps,
///   f(t) = force·w(t),  w = ½ − ½cos(π·min(1, (t − start)/ramp, (end − t)/ramp)) inside
///   [start, end = start + duration], 0 outside.
/// Its spectrum is that of the ramps: with ramp ≥ 0.2 s it lies below ≈ 5 Hz.
struct Push {
  double start = 1.0;     ///< s
  double duration = 2.0;  ///< s, ramps included (≥ 2·ramp)
  double ramp = 0.3;      ///< s, rise and fall time
  Eigen::Vector3d force_base = Eigen::Vector3d(10.0, 0.0, 0.0);  ///< N, base axes, at the plateau
  Eigen::Vector3d point_load = Eigen::Vector3d::Zero();          ///< m, where, in load axes
};

/// An accidental knock: a half-sine force pulse f(t) = force·sin(π(t − time)/duration).
struct Impact {
  double time = 5.0;       ///< s, start
  double duration = 0.015; ///< s
  Eigen::Vector3d force_base = Eigen::Vector3d(0.0, 40.0, 0.0);  ///< N, base axes, peak
  Eigen::Vector3d point_load = Eigen::Vector3d::Zero();          ///< m, load axes
};

struct HumanParams {
  std::vector<Push> pushes;
  std::vector<Impact> impacts;

  /// Throws std::invalid_argument naming the offending field ("pushes[1].ramp").
  void validate() const;
};

/// The wrench the human applies to the load, W_env = Σ [f_L; p_L × f_L] with f_L = R_base_loadᵀ·f
/// (at the load origin, in load axes): the quantity load::Compensation estimates, positive
/// along the push. The forces are fixed in base axes; their points move with the load.
class Human {
 public:
  /// Validates params; throws std::invalid_argument naming the field.
  explicit Human(HumanParams params);

  /// The sum of the forces (N, base axes) at time t.
  Eigen::Vector3d force_base(double t) const noexcept;
  /// W_env (N, N·m) at the load origin in load axes at time t. Real-time safe.
  Vector6d wrench_load(double t, const Eigen::Quaterniond& q_base_load) const noexcept;

  /// The raised-cosine window of a push at t, in [0, 1].
  static double window(const Push& push, double t) noexcept;

  const HumanParams& params() const noexcept { return params_; }

 private:
  HumanParams params_;
};

}  // namespace loadcomp::sim
