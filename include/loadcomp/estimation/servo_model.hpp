#pragma once
/// @file A model of the robot's position loop: the motion of the sensor frame that the references
/// sent to the robot produce. The pose differentiator takes it as a known input.

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/types.hpp"

namespace loadcomp::estimation {

/// `differentiator.servo`.
struct ServoModelParams {
  /// Use the references: the Pipeline's own, replay's `ref_*` columns.
  bool enabled = false;
  double natural_frequency = 15.0;  ///< Hz, f_n of the position loop (every axis); > 0
  double damping_ratio = 1.0;       ///< ζ; > 0
  /// s, τ: from sending a reference to the start of the robot's move toward it; ≥ 0,
  /// ≤ kMaxDelay. 0 for a robot that moves to each reference over the next cycle.
  double delay = 0.0;

  static constexpr double kMaxDelay = 0.1;  ///< s

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The motion of the model's sensor frame. Frames as in MotionEstimate.
struct ServoMotion {
  Eigen::Vector3d p_base_sensor = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v_base_sensor = Eigen::Vector3d::Zero();  ///< m/s, base axes
  Eigen::Vector3d a_base_sensor = Eigen::Vector3d::Zero();  ///< m/s², base axes
  Eigen::Quaterniond q_base_sensor = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_sensor = Eigen::Vector3d::Zero();   ///< rad/s, sensor axes
  Eigen::Vector3d domega_sensor = Eigen::Vector3d::Zero();  ///< rad/s², sensor axes
};

/// A second-order position loop with a transport delay, the same on every axis: with
/// ω_n = 2π·f_n, u(t) is the setpoint of the robot's interpolator. It moves linearly (slerp) from
/// each sensor-frame reference to the next, starting τ after the next was sent and taking as
/// long as the interval between the two were sent (a robot's one-cycle interpolation), and holds
/// the last one:
///   p̈ = ω_n²·(u_p − p) − 2ζω_n·ṗ                                 (base axes)
///   ω̇ = ω_n²·Log(q⁻¹ ⊗ u_q) − 2ζω_n·ω,   q̇ = ½·q ⊗ (0, ω)          (sensor axes)
/// (G(s) = ω_n² e^(−sτ)/(s² + 2ζω_n s + ω_n²) per axis for small rotations).
/// advance(t) integrates with classical Runge–Kutta (RK4) on equal substeps of at most
/// kMaxSubstep; the orientation in the tangent space at each substep's start (q ⊗ Exp(φ),
/// φ̇ = ω). The published a and ω̇ are the model's right-hand side at t.
///
/// The references live in a ring of kCapacity entries: enough for τ + one cycle at rates up to
/// kCapacity/(kMaxDelay + one cycle); older ones are forgotten (the oldest one kept then stands
/// in). Real-time safe: no allocation, no exceptions, no I/O.
class ServoModel {
 public:
  using Params = ServoModelParams;
  static constexpr std::size_t kCapacity = 256;
  static constexpr double kMaxSubstep = 1e-3;  ///< s (ω_n·h ≤ 0.1 at 15 Hz: RK4 error ~1e-7)

  /// Validates params; throws std::invalid_argument naming the field. At rest at identity, t 0.
  explicit ServoModel(const Params& params);

  /// At rest at this sensor pose at time t; the references are forgotten and this pose is the
  /// reference held until the next one.
  void reset(double t, const Pose& base_sensor) noexcept;
  /// The sensor-frame reference sent at time t. A reference older than the newest one is
  /// ignored (false); one at the same time replaces it (the reset's pose excepted: it stays the
  /// reference before t).
  bool command(double t, const Pose& base_sensor_ref) noexcept;
  /// Integrates the model to time t (nothing when t is not after its time).
  void advance(double t) noexcept;

  double time() const noexcept { return t_; }
  const ServoMotion& motion() const noexcept { return motion_; }
  const Params& params() const noexcept { return params_; }
  /// The interpolator's setpoint u at time t.
  Pose input(double t) const noexcept;

 private:
  struct Command {
    double t = 0.0;
    Pose pose;
  };
  const Command& at(std::size_t age) const noexcept {
    return ring_[(head_ + kCapacity - age) % kCapacity];
  }
  void update_accelerations() noexcept;

  Params params_;
  double omega_n_;
  double t_ = 0.0;
  ServoMotion motion_;
  std::array<Command, kCapacity> ring_{};
  std::size_t head_ = 0;   ///< index of the newest reference
  std::size_t count_ = 0;  ///< references held (≥ 1)
  bool newest_is_reset_ = true;  ///< the newest reference is the reset's pose
};

}  // namespace loadcomp::estimation
