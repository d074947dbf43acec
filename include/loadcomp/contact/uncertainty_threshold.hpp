#pragma once
/// @file The adaptive contact threshold from the uncertainty of the non-contact model
/// (paper Sec. IV, Eq. 31–32), extended with the errors the paper leaves out.

#include <Eigen/Core>

#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/load/regressor.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

struct UncertaintyThresholdParams {
  /// Eq. 32's constant margin F_min (N ×3, N·m ×3), added after the scale. Default: the
  /// paper's Sec. V values. With the sensor noise as a term of its own it covers what no σ
  /// describes (the pose differentiator's lag when its σ leaves it out).
  Vector6d f_min = (Vector6d() << 0.4, 0.4, 0.4, 0.1, 0.1, 0.1).finished();
  /// ΔΘ = confidence·σ for every estimated quantity (2 → 95 %, the paper's choice).
  double confidence = 2.0;
  /// ΔΦ_j = load_relative·|Φ_j| + load_absolute_j. Default: 2 % of nominal (the paper's).
  double load_relative = 0.02;
  /// Absolute uncertainty per entry of Φ (kg, kg·m, kg·m²), added to the relative one; use it
  /// for entries whose nominal value is zero (a centred com has m·c_x = 0 and no 2 % of it).
  Vector10d load_absolute = Vector10d::Zero();
  /// N ×3, N·m ×3, σ of the sensor's noise (with its quantisation). Default: an ATI Mini45's.
  Vector6d sensor_noise_std = (Vector6d() << 0.03, 0.03, 0.03, 8e-4, 8e-4, 8e-4).finished();
  /// rad, σ of the estimated orientation's error about each sensor axis: it tilts g_s and the
  /// rotated a_s. The MotionEstimate carries no σ of the orientation, so it is set here.
  double orientation_std = 1e-4;
  /// true: the parameter error counts from the pose at which the offset was estimated or tared
  /// (set_reference()), and an estimated offset's own error is a term; false: Eq. 31's load
  /// term whole and no offset term, as the paper has it.
  bool relative_to_offset = true;
  /// How the variables of one term add up: kQuadrature is Eq. 31 (independent errors);
  /// kLinear adds their magnitudes, the bound for errors that move together, as the lag of a
  /// pose differentiator does across â, ω̂ and ω̂̇.
  enum class Propagation { kQuadrature, kLinear };
  Propagation propagation = Propagation::kQuadrature;  ///< the motion and orientation terms
  /// How the load term adds up. ΔΦ bounds a fixed error of each entry (an identified or
  /// weighed load is off by the same amount every sample), so kLinear, the default, takes it as
  /// the bias it is: the term is its bound whatever the signs, Σ_j |V_ij|·ΔΦ_j, and adds to the
  /// random terms' quadrature (a bias and a noise add). kQuadrature is Eq. 31's, for independent
  /// random errors: it covers a load off by ΔΦ_j in every entry only when the entries'
  /// contributions cancel, and lets the load's bias and the noise share one root.
  Propagation load_propagation = Propagation::kLinear;
  /// Per component, the factor on ΔF_nc (ThresholdCalibration fits it to a log without contact).
  Vector6d scale = Vector6d::Ones();

  /// The paper's Eq. 31–32 (Sec. V): these defaults without the terms the paper leaves out.
  static UncertaintyThresholdParams paper();

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The contributions to ΔF_nc (N, N·m per component), each already multiplied by its ΔΘ.
struct ThresholdTerms {
  Vector6d motion = Vector6d::Zero();       ///< â_s, ω̂, ω̂̇ (Eq. 31's first 9 variables)
  Vector6d orientation = Vector6d::Zero();  ///< the tilt of g_s and a_s
  Vector6d load = Vector6d::Zero();         ///< Φ (Eq. 31's last 10), relative to the reference
  Vector6d offset = Vector6d::Zero();       ///< the estimated F_o's own error
  Vector6d sensor = Vector6d::Zero();       ///< the sensor's noise
  /// The load term is a bias bound (load_propagation kLinear): it adds to the others' root.
  bool load_is_bias = false;

  /// ΔF_nc per component: load + √(Σ other terms²) when load_is_bias, else √(Σ terms²).
  Vector6d total() const noexcept {
    const Vector6d random = motion.cwiseAbs2() + orientation.cwiseAbs2() + offset.cwiseAbs2() +
                            sensor.cwiseAbs2();
    if (load_is_bias) return load + random.cwiseSqrt();
    return (random + load.cwiseAbs2()).cwiseSqrt();
  }
};

/// F_th = scale ⊙ ΔF_nc + F_min (Eq. 32) with, per component i and k = confidence,
///   ΔF_nc^i = load_i + √( motion_i² + orientation_i² + offset_i² + sensor_i² )
///   (load_propagation kLinear: the load's bias plus the noise; kQuadrature, Eq. 31:
///   ΔF_nc^i = √( motion_i² + orientation_i² + load_i² + offset_i² + sensor_i² )),
///   motion_i²      = k²·[J_a Σ_a J_aᵀ]_ii + k²·Σ_j (J_ω,ij σ_ω,j)² + k²·Σ_j (J_ω̇,ij σ_ω̇,j)²
///                    (Eq. 31 over â_s, ω̂, ω̂̇; σ from the MotionEstimate, whatever made it),
///   orientation_i² = k²·σ_θ²·‖(J_a [â_s − ĝ_s]×)_i‖²,
///   load_i         = Σ_j |V_s(â_s, ω̂, ω̂̇, ĝ_s − g_ref)_ij|·ΔΦ_j  (load_propagation kLinear;
///                    kQuadrature, Eq. 31: load_i² = Σ_j (V_s,ij·ΔΦ_j)²),
///   offset_i²      = k²·σ_o,i²,    sensor_i² = k²·σ_s,i²,
/// with J = ∂F_nc/∂Θ from load::non_contact_jacobian() (analytic).
///
/// Acceleration: estimated in base axes with per-axis σ_a; in sensor axes its covariance is
/// Σ_a = Rᵀ·diag(σ_a²)·R (not diagonal), propagated whole; this equals Eq. 31 for an isotropic
/// σ_a and does not depend on how the sensor axes sit in the base axes.
/// Orientation: a small error δθ (sensor axes) of R̂ turns ĝ_s = R̂ᵀg into ĝ_s + [ĝ_s]×δθ and
/// â_s into â_s + [â_s]×δθ; F_nc depends on a_s − g_s through J_a.
/// Load: an offset estimated at rest (or a tare) at gravity g_ref in sensor axes contains the
/// gravity part of the parameter error there, V_s(0, 0, 0, g_ref)·ΔΦ, so the compensated contact
/// carries only (V_s(â, ω̂, ω̂̇, ĝ) − V_s(0, 0, 0, g_ref))·ΔΦ = V_s(â, ω̂, ω̂̇, ĝ − g_ref)·ΔΦ: at the
/// pose of the offset the parameter error of a heavy load costs nothing, and grows with the
/// rotation from it. Without a reference (an offset given as a number), or with
/// relative_to_offset false, g_ref = 0 and σ_o = 0: Eq. 31.
/// With propagation kLinear each term is a sum of magnitudes instead (motion_i = k·(Σ_l
/// |(J_a Rᵀ)_il| σ_a,l + Σ_j |J_ω,ij| σ_ω,j + Σ_j |J_ω̇,ij| σ_ω̇,j), and the orientation term
/// likewise); the random terms still add in quadrature with each other (they are independent).
/// The paper's Eq. 31–32: scale = 1, σ_θ = σ_s = 0, relative_to_offset false, kQuadrature for
/// every term (F_min, k and ΔΦ at their defaults, which are the paper's).
///
/// State: the reference (set_reference / clear_reference). terms() and threshold() are
/// real-time safe, as are the setters.
class UncertaintyThreshold {
 public:
  using Params = UncertaintyThresholdParams;

  /// Validates params and load; throws std::invalid_argument naming the field.
  UncertaintyThreshold(const Params& params, const load::InertialParameters& load);

  /// The terms of ΔF_nc from the estimated motion (sensor axes), the orientation used to
  /// rotate a and g, and the estimates' σ (a in base axes, ω and ω̇ in sensor axes).
  ThresholdTerms terms(const load::SensorMotion& motion, const Eigen::Matrix3d& R_base_sensor,
                       const Eigen::Vector3d& a_base_sensor_std,
                       const Eigen::Vector3d& omega_sensor_std,
                       const Eigen::Vector3d& domega_sensor_std) const noexcept;
  /// ΔF_nc (N, N·m): terms(…).total().
  Vector6d uncertainty(const load::SensorMotion& motion, const Eigen::Matrix3d& R_base_sensor,
                       const Eigen::Vector3d& a_base_sensor_std,
                       const Eigen::Vector3d& omega_sensor_std,
                       const Eigen::Vector3d& domega_sensor_std) const noexcept {
    return terms(motion, R_base_sensor, a_base_sensor_std, omega_sensor_std, domega_sensor_std)
        .total();
  }
  /// Eq. 32: scale ⊙ ΔF_nc + F_min.
  Vector6d threshold(const Vector6d& uncertainty) const noexcept {
    return params_.scale.cwiseProduct(uncertainty) + params_.f_min;
  }

  /// The offset was estimated (or tared) with gravity g_sensor_reference in sensor axes (m/s²)
  /// and has the standard error offset_std (N, N·m; 0 for a tare).
  void set_reference(const Eigen::Vector3d& g_sensor_reference, const Vector6d& offset_std) noexcept;
  /// The offset is a given number: the parameter error counts whole, the offset's error is 0.
  void clear_reference() noexcept;
  bool has_reference() const noexcept { return has_reference_; }

  /// ΔΦ per entry of Φ.
  const Vector10d& load_uncertainty() const noexcept { return delta_phi_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  Vector10d phi_;
  Vector10d delta_phi_;
  bool has_reference_ = false;
  Eigen::Vector3d g_reference_ = Eigen::Vector3d::Zero();
  Vector6d offset_std_ = Vector6d::Zero();
};

}  // namespace loadcomp::contact
