#pragma once
/// @file The admittance controller: the human's wrench in, the reference pose of the stiff
/// position controller out (paper Sec. II, Eq. 1; the "admittance control" block of Fig. 2).

#include <array>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::control {

/// Axes of the angular part of the compliance frame (torque, ω, the angular rows of Λ_d, D_d,
/// the angular axis locks). Rotation is always about the sensor origin; translation is always
/// that of the sensor origin in base axes.
enum class AngularAxes {
  kBase,    ///< base axes: τ_base = R_base_sensor·τ_sensor, q ← exp(½θ) ⊗ q (default)
  kSensor,  ///< sensor (body) axes: τ stays as measured, q ← q ⊗ exp(½θ)
};

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

struct AdmittanceControllerParams {
  /// Λ_d, SPD 6×6, rows/cols [linear (kg) ×3, angular (kg·m²) ×3] in the compliance frame.
  /// Default diag(10 kg ×3, 0.5 kg·m² ×3): feels like a light object whatever the payload
  /// (the load is compensated upstream), heavy enough to filter the hand's tremor.
  Matrix6d inertia = (Vector6d() << 10.0, 10.0, 10.0, 0.5, 0.5, 0.5).finished().asDiagonal();
  /// D_d, SPD 6×6, [N·s/m ×3, N·m·s/rad ×3]. Default diag(40 ×3, 2 ×3): time constant
  /// Λ/D = 0.25 s on every axis (0.64 Hz corner: smooth, yet responsive, and slower than the
  /// 2.5 Hz input low-pass so that adds little lag); a steady 10 N push or 1 N·m twist reaches
  /// the default speed limits, a comfortable effort for guiding by hand.
  Matrix6d damping = (Vector6d() << 40.0, 40.0, 40.0, 2.0, 2.0, 2.0).finished().asDiagonal();
  AngularAxes angular_axes = AngularAxes::kBase;
  /// Norm limits on the commanded motion (direction kept); > 0, kNoLimit (+inf) disables.
  double max_linear_speed = 0.25;        ///< m/s, ISO 10218-1 collaborative reduced speed
  double max_angular_speed = 0.5;        ///< rad/s
  double max_linear_acceleration = 1.0;  ///< m/s², also the rate of stop() and wall braking
  double max_angular_acceleration = 2.0; ///< rad/s², also the rate of stop()
  /// Per-axis enable, [v_x v_y v_z ω_x ω_y ω_z] in the compliance frame; a locked axis never
  /// moves (the free axes follow the constrained model Λ_ff·V̇_f + D_ff·V_f = F_f).
  std::array<bool, 6> axis_enabled = {true, true, true, true, true, true};
  /// m, box in base axes that the reference position (sensor origin) never leaves; ±inf
  /// (the default) leaves an axis unbounded. Set it for the cell.
  Eigen::Vector3d workspace_min = Eigen::Vector3d::Constant(-kNoLimit);
  Eigen::Vector3d workspace_max = Eigen::Vector3d::Constant(kNoLimit);

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// What the controller commands after a step. V = [v; ω]: v of the sensor origin in base axes
/// (m/s), ω of the sensor frame wrt the base in `angular_axes` (rad/s).
struct AdmittanceReference {
  Eigen::Vector3d p_base_ref = Eigen::Vector3d::Zero();                ///< m, P_ref position
  Eigen::Quaterniond q_base_ref = Eigen::Quaterniond::Identity();      ///< P_ref orientation, unit
  Vector6d twist = Vector6d::Zero();         ///< V[k]
  Vector6d acceleration = Vector6d::Zero();  ///< (V[k] − V[k−1])/Δt of the last step
  bool speed_limited = false;         ///< a speed limit cut the last step
  bool acceleration_limited = false;  ///< an acceleration limit cut the last step
  bool at_workspace_limit = false;    ///< the box stopped or braked the last step
  bool stopping = false;              ///< stop() is in force
};

/// Eq. 1, Λ_d·V̇ + D_d·V = F_c, in the compliance frame: translation of the sensor origin in
/// base axes, rotation about the sensor origin in `angular_axes`. The input is the human's
/// wrench [f; τ] at the sensor origin in sensor axes (ContactEstimate::human); the force is
/// rotated to base axes with R_base_sensor, the torque too when angular_axes is kBase:
///   F_c = [R·f; R·τ] (kBase) or [R·f; τ] (kSensor),
/// R from the measured orientation when given, else from the reference (P_ref ≈ P_s, Sec. II).
///
/// Exact discretisation (F held over the step). At configuration, the generalized symmetric
/// eigenproblem D·m = λ·Λ·m gives Λ⁻¹D = M·diag(λ)·M⁻¹ with λ > 0, MᵀΛM = 1, M⁻¹ = MᵀΛ (M = 1,
/// λ = D_ii/Λ_ii when both are diagonal). In modal coordinates z = M⁻¹V, g = MᵀF = M⁻¹Λ⁻¹F,
///   z[k+1] = e^{−λΔt}·z[k] + φ(λ,Δt)·g,                 φ = (1 − e^{−λΔt})/λ
///   ∫V dt  = M·(φ·z[k] + ψ(λ,Δt)·g),                    ψ = (Δt − φ)/λ
/// i.e. V[k+1] = e^{−Λ⁻¹DΔt}V[k] + (1 − e^{−Λ⁻¹DΔt})D⁻¹F: exact and stable for any Δt, each
/// step costs 12 scalar exponentials and four 6×6 products.
///
/// Commanded motion, in this order: model step; locked axes zeroed; braking envelope (the
/// velocity toward a workspace wall is capped so that, after this step, braking at
/// max_linear_acceleration/√3 per axis — a_max in norm toward three walls at once — still stops
/// before the wall); norm speed limits (linear and angular separately); norm acceleration limits
/// on V[k+1] − V[k]; the braking envelope again (the walls win: the braked axes keep their
/// change and the other axes share what is left of a_max·Δt). With stop() in force the model is skipped and V decelerates straight to zero at
/// the acceleration limits (then the envelope).
/// Pose: when no limit acted, p += ∫v and θ = ∫ω are the exact integrals above; otherwise the
/// trapezoid ½(V[k] + V[k+1])·Δt. Then q ← exp_pure(½θ) ⊗ q (kBase) or q ⊗ exp_pure(½θ)
/// (kSensor), exact when ω keeps its direction over the step, normalised. The position is then
/// clamped to the box (a position already outside on an axis may only move back in) and the
/// velocity component into a wall it touches is zeroed. Every step obeys the limits (tested
/// with random pushes into a box: worst linear acceleration equal to a_max to 1e-9).
///
/// From rest with zero input the pose is bitwise constant. update() before the first reset()
/// returns kNotReady. A non-finite wrench or orientation (kNonFinite), a non-unit orientation
/// (kBadQuaternion), a non-finite Δt (kNonFinite) or Δt ≤ 0 (kTimeNotIncreasing) leave the state
/// untouched; while stopping the wrench and orientation are not used, so not checked.
/// update(), stop(), resume() and reset() are real-time safe: no allocation, no exceptions.
class AdmittanceController {
 public:
  using Params = AdmittanceControllerParams;
  static constexpr int kLinear = 0;   ///< offset of v (and f) in V (and F)
  static constexpr int kAngular = 3;  ///< offset of ω (and τ)

  /// Validates params and decomposes (D_d, Λ_d); throws std::invalid_argument naming the field.
  explicit AdmittanceController(const Params& params);

  /// One step of Δt (s) with the human's wrench at the sensor origin, in sensor axes;
  /// R_base_sensor from the reference orientation.
  Status update(const Vector6d& wrench_sensor, double dt) noexcept;
  /// The same with R_base_sensor from the measured orientation q_base_sensor.
  Status update(const Vector6d& wrench_sensor, const Eigen::Quaterniond& q_base_sensor,
                double dt) noexcept;

  /// Starts at rest at this pose of the sensor frame in the base frame (the robot's current
  /// one); clears stop(). kNonFinite / kBadQuaternion leave the state untouched.
  Status reset(const Pose& base_sensor) noexcept;
  /// Decelerate to rest at the acceleration limits and hold, ignoring the input, until
  /// resume() or reset().
  void stop() noexcept { reference_.stopping = true; }
  void resume() noexcept { reference_.stopping = false; }

  bool ready() const noexcept { return ready_; }
  bool stopping() const noexcept { return reference_.stopping; }
  /// V is exactly zero.
  bool at_rest() const noexcept { return (reference_.twist.array() == 0.0).all(); }
  const AdmittanceReference& reference() const noexcept { return reference_; }
  const Params& params() const noexcept { return params_; }
  /// λ of Λ_d⁻¹D_d on the free axes (1/s; locked axes report 1), ascending unless diagonal.
  const Vector6d& modal_rates() const noexcept { return rates_; }

 private:
  Status step(const Vector6d& wrench_sensor, const Eigen::Quaterniond& q_base_sensor,
              double dt) noexcept;

  Params params_;
  Vector6d mask_;       ///< 1 on enabled axes, 0 on locked ones
  Vector6d rates_;      ///< λ
  Matrix6d modes_;      ///< M
  Matrix6d to_modal_;   ///< M⁻¹ = MᵀΛ
  Matrix6d input_;      ///< MᵀF: wrench to modal forcing
  bool ready_ = false;
  AdmittanceReference reference_;
};

}  // namespace loadcomp::control
