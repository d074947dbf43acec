#pragma once
/// @file The adaptive contact threshold from the uncertainty of the non-contact model
/// (paper Sec. IV, Eq. 31–32).

#include <Eigen/Core>

#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/load/regressor.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

struct UncertaintyThresholdParams {
  /// Eq. 32's constant safety margin F_min (N ×3, N·m ×3). Default: the paper's Sec. V values.
  Vector6d f_min = (Vector6d() << 0.4, 0.4, 0.4, 0.1, 0.1, 0.1).finished();
  /// ΔΘ = confidence·σ for the Kalman estimates (2 → 95 %, the paper's choice).
  double confidence = 2.0;
  /// ΔΦ_j = load_relative·|Φ_j| + load_absolute_j. Default: 2 % of nominal (the paper's).
  double load_relative = 0.02;
  /// Absolute uncertainty per entry of Φ (kg, kg·m, kg·m²), added to the relative one; use it
  /// for entries whose nominal value is zero (a centred com has m·c_x = 0 and no 2 % of it).
  Vector10d load_absolute = Vector10d::Zero();

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Eq. 31–32: F_th = ΔF_nc + F_min with
///   ΔF_nc^i = sqrt( Σ_j (∂F_nc^i/∂Θ_j)² ΔΘ_j² ),   Θ = [a_s, ω_s, ω̇_s, Φ] (19),
/// and ∂F_nc/∂Θ from load::non_contact_jacobian() (analytic).
///
/// ΔΘ: ω_s, ω̇_s are sensor-axis estimates with σ from the EKF: ΔΘ = confidence·σ. The linear
/// acceleration is estimated in base axes with per-axis σ_a (the linear filter's axes are
/// independent); in sensor axes its covariance is Σ_s = Rᵀ·diag(σ_a²)·R, which is not diagonal.
/// Rather than keeping only √diag(Σ_s), the a_s block is propagated with the full rotated
/// covariance: its contribution to (ΔF_nc^i)² is confidence²·J_a,i Σ_s J_a,iᵀ (J_a,i the i-th row
/// of ∂F_nc/∂a_s). This equals Eq. 31 when σ_a is isotropic and, unlike √diag(Σ_s), does not
/// depend on how the sensor axes happen to be oriented with respect to the base axes.
/// The other blocks are treated as Eq. 31 does (independent). Gravity's direction (from the
/// estimated orientation) is taken as exact.
///
/// Stateless. compute() is real-time safe.
class UncertaintyThreshold {
 public:
  using Params = UncertaintyThresholdParams;

  /// Validates params and load; throws std::invalid_argument naming the field.
  UncertaintyThreshold(const Params& params, const load::InertialParameters& load);

  /// Eq. 31: ΔF_nc (N, N·m), from the estimated motion (sensor axes), the orientation used to
  /// rotate a and g, and the estimates' σ (a in base axes, ω and ω̇ in sensor axes).
  Vector6d uncertainty(const load::SensorMotion& motion, const Eigen::Matrix3d& R_base_sensor,
                       const Eigen::Vector3d& a_base_sensor_std,
                       const Eigen::Vector3d& omega_sensor_std,
                       const Eigen::Vector3d& domega_sensor_std) const noexcept;
  /// Eq. 32: ΔF_nc + F_min.
  Vector6d threshold(const load::SensorMotion& motion, const Eigen::Matrix3d& R_base_sensor,
                     const Eigen::Vector3d& a_base_sensor_std,
                     const Eigen::Vector3d& omega_sensor_std,
                     const Eigen::Vector3d& domega_sensor_std) const noexcept {
    return uncertainty(motion, R_base_sensor, a_base_sensor_std, omega_sensor_std,
                       domega_sensor_std) +
           params_.f_min;
  }

  /// ΔΦ per entry of Φ.
  const Vector10d& load_uncertainty() const noexcept { return delta_phi_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  Vector10d phi_;
  Vector10d delta_phi_;
};

}  // namespace loadcomp::contact
