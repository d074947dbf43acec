#pragma once
/// @file A stiff position-controlled robot: the simulated twin of the robot the pipeline drives
/// (paper Sec. II: the admittance controller's reference goes to a stiff position loop).

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

/// Which of q and −q the robot reports for the flange orientation.
enum class QuaternionSign {
  kPositive,     ///< w ≥ 0
  kNegative,     ///< w ≤ 0
  kAlternating,  ///< flips at every sample
  kRandom,       ///< a seeded coin per sample
};

struct RobotParams {
  /// Hz, natural frequency f_n = λ/2π of the critically damped position loop, the same on
  /// every translation and rotation axis. Default 15 Hz: a stiff industrial position loop.
  double bandwidth = 15.0;
  Pose flange_to_sensor;            ///< sensor frame in the flange frame
  double position_noise = 1e-5;     ///< m, σ of white noise on the reported flange position
  double rotation_noise = 1e-5;     ///< rad, σ of white noise on the reported orientation (body)
  double position_resolution = 0.0; ///< m, quantisation of the reported position; 0 disables
  /// Quantisation of each reported quaternion coefficient (then renormalised); 0 disables.
  double quaternion_resolution = 0.0;
  QuaternionSign quaternion_sign = QuaternionSign::kPositive;
  std::uint64_t seed = 11;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The true sensor-frame motion under a critically damped second-order lag G(s) = λ²/(s + λ)²
/// per axis, λ = 2π·bandwidth:
///   p̈ = λ²(p_ref − p) − 2λ·ṗ                         (base axes)
///   ω̇ = λ²·e − 2λ·ω,  e = rotation_vector(q⁻¹ ⊗ q_ref)  (sensor axes)
/// step(ref, Δt) interpolates the reference linearly (slerp for q) from the previous one to
/// `ref` over Δt (first-order hold, as a robot's interpolator does: one step of delay).
/// Position: the closed-form solution of the linear ODE with a ramp input, so p, v, a are exact.
/// Orientation: Eq. 13 (math::integrate) with ω̇ held over Δt, ω += ω̇·Δt; the reported ω̇ is the
/// model's at the end of the step. Use Δt ≲ 1 ms (ClosedLoop substeps) for accuracy.
/// measure() reports the flange pose (P_base_flange = P_base_sensor ⊗ P_flange_sensor⁻¹) with
/// noise, quantisation and the chosen quaternion sign; the noise (x, y, z of the position, then of
/// the rotation) and kRandom's coin (the lowest bit of one output) come from one RandomStream
/// seeded with `seed`. The robot is stiff: external wrenches
/// do not move it.
class Robot {
 public:
  using Params = RobotParams;

  /// Validates params; throws std::invalid_argument naming the field. Starts at rest at identity.
  explicit Robot(const Params& params);

  /// At rest at this sensor pose; the reference is set there too.
  void reset(const Pose& base_sensor);
  /// Tracks the reference (sensor frame in base frame) for dt seconds (FOH from the last one).
  void step(const Pose& base_sensor_ref, double dt);
  /// Scripted (open-loop) motion: the sensor frame is exactly here; the reference too.
  void set_motion(const trajectory::TrajectoryPoint& base_sensor);

  /// The true motion of the sensor frame.
  const trajectory::TrajectoryPoint& motion() const noexcept { return motion_; }
  /// The true flange pose.
  Pose flange() const;
  /// The pose the robot reports at time t (noise, quantisation, sign).
  estimation::FlangePoseSample measure(double t);

  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double lambda_;
  trajectory::TrajectoryPoint motion_;
  Pose ref_;  ///< reference at the end of the last step
  RandomStream rng_;
  bool flip_ = false;
};

}  // namespace loadcomp::sim
