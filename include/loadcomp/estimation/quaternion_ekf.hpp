#pragma once
/// @file Quaternion extended Kalman filter that differentiates an orientation twice
/// (paper Sec. III-C, Eq. 23–27).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/types.hpp"

namespace loadcomp::estimation {

/// Tuning of QuaternionEkf. Defaults are the paper's Sec. V values.
struct QuaternionEkfParams {
  /// diag(Q_a) per nominal step, order [q_w q_x q_y q_z ω_x ω_y ω_z ω̇_x ω̇_y ω̇_z].
  Vector10d process_noise =
      (Vector10d() << 0, 0, 0, 0, 1e-6, 1e-6, 1e-6, 1e-2, 1e-2, 1e-2).finished();
  /// diag(R_a), variance of each measured quaternion coefficient (w, x, y, z).
  Eigen::Vector4d measurement_noise = Eigen::Vector4d::Constant(1e-10);
  double initial_omega_std = 1.0;    ///< rad/s, prior σ of ω at initialisation
  double initial_domega_std = 10.0;  ///< rad/s², prior σ of ω̇ at initialisation

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// EKF on x = [q, ω, ω̇] (Eq. 25): orientation q of a body in a fixed frame, (w, x, y, z);
/// angular velocity ω (rad/s) and acceleration ω̇ (rad/s²) in the body frame (q ⊗ ω, Eq. 7).
///
/// Prediction over Δt (Eq. 26, with the dots NOTES.md restores):
///   q⁻ = q ⊗ exp(½(ω·Δt + ½·ω̇·Δt²)),  ω⁻ = ω + ω̇·Δt,  ω̇⁻ = ω̇,
///   P⁻ = F·P·Fᵀ + Q·(Δt/Δt_nom),  F = ∂f/∂x (Eq. 24, analytic: transition_jacobian).
/// Correction with a measured unit quaternion y, C = [I₄ 0] (Eq. 27), after bringing y to the
/// hemisphere of q⁻ (y and −y are the same orientation; without it the innovation jumps by 2q).
/// Then q is renormalised and P symmetrised; P is updated in Joseph form, which keeps it
/// symmetric positive definite.
/// Every method is real-time safe: no allocation, no exceptions.
class QuaternionEkf {
 public:
  using Params = QuaternionEkfParams;
  /// Offsets of the blocks of the state (Eq. 25).
  static constexpr int kQ = 0, kOmega = 4, kDomega = 7, kSize = 10;

  /// Validates params (throws std::invalid_argument); nominal_dt > 0 in s.
  QuaternionEkf(const Params& params, double nominal_dt);

  /// Starts from a measured orientation, with zero ω and ω̇.
  void initialize(const Eigen::Quaterniond& q_measured) noexcept;
  /// Prediction over dt > 0 s, then correction with a unit quaternion (either sign).
  /// Precondition (checked by PoseDifferentiator, not here): finite input, dt > 0, ‖q‖ ≈ 1.
  void update(const Eigen::Quaterniond& q_measured, double dt) noexcept;

  /// f of Eq. 23/26.
  static Vector10d predict_state(const Vector10d& x, double dt) noexcept;
  /// F = ∂f/∂x at x (Eq. 24).
  static Matrix10d transition_jacobian(const Vector10d& x, double dt) noexcept;

  Eigen::Quaterniond orientation() const noexcept;
  Eigen::Vector3d omega() const noexcept { return x_.segment<3>(kOmega); }
  Eigen::Vector3d domega() const noexcept { return x_.segment<3>(kDomega); }
  const Vector10d& state() const noexcept { return x_; }
  const Matrix10d& covariance() const noexcept { return P_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double nominal_dt_;
  Vector10d x_ = Vector10d::Zero();
  Matrix10d P_ = Matrix10d::Zero();
};

}  // namespace loadcomp::estimation
