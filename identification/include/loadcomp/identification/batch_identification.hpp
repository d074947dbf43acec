#pragma once
/// @file Batch identification of the load's inertial parameters and the sensor offset from a
/// logged motion (the paper assumes Φ known and cites identification, Sec. IV, [24]).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/load/regressor.hpp"

namespace loadcomp::identification {

using load::IdentMatrix;
using load::IdentRegressor;
using load::IdentVector;
using load::InertialParameters;
using load::ReadingConvention;
using load::SensorMotion;
using load::kIdentOffset;
using load::kIdentPhi;
using load::kIdentSize;

struct IdentificationParams {
  ReadingConvention reading = ReadingConvention::kSensorOnLoad;
  /// true: fit F_o with Φ (16 unknowns); false: F_o is `offset`, only Φ is fitted (10).
  bool estimate_offset = true;
  Vector6d offset = Vector6d::Zero();  ///< N, N·m, reading sign; used when !estimate_offset
  /// σ per reading component (N ×3, N·m ×3); the weights are W = diag(1/σ²). Default: the
  /// FtSensor twin's noise and quantisation, √(σ_n² + Δ²/12) (ATI Mini45, 1/16 N, 1/752 N·m).
  Vector6d reading_std = (Vector6d() << 0.0350, 0.0350, 0.0350, 8.9e-4, 8.9e-4, 8.9e-4).finished();
  /// Above this cond(column-scaled W^½A) the data set is reported kIllConditioned, not fitted.
  double max_condition_number = 1e3;
  /// rad/s²: below this RMS of ‖ω̇‖ over the samples the data set is reported kNotExcited: the
  /// inertia is then fitted to the noise of the estimated ω̇, which column scaling hides.
  double min_angular_acceleration_rms = 0.5;
  double min_mass = 1e-3;  ///< kg, the consistent set's lower bound on m
  /// Each second moment of the load about its principal axes (s_i = ½tr(I_c) − λ_i, see
  /// make_consistent) must be at least this fraction of their sum.
  double consistency_margin = 1e-3;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

enum class IdentificationStatus {
  kOk,             ///< fitted (and made consistent if needed, see data_consistent)
  kTooFewSamples,  ///< fewer rows than 2 × unknowns
  kIllConditioned, ///< cond above max_condition_number: some combination is not excited
  kNotExcited,     ///< rotation too weak for the inertia (min_angular_acceleration_rms)
};
std::string to_string(IdentificationStatus s);

struct IdentificationResult {
  IdentificationStatus status = IdentificationStatus::kTooFewSamples;
  /// The fitted Φ about the sensor origin, sensor axes; projected onto the consistent set when
  /// the data alone were not (data_consistent). Default (invalid) unless status is kOk.
  InertialParameters load;
  Vector10d phi_unconstrained = Vector10d::Zero();  ///< the least-squares Φ before projection
  /// σ per entry of Φ from σ̂²(AᵀWA)⁻¹ (kg, kg·m, kg·m²), for UncertaintyThresholdParams'
  /// load_absolute. Assumes white residuals: estimation errors of the motion are correlated in
  /// time, so these are optimistic (see tests/identification/batch_identification_test.cpp).
  Vector10d phi_std = Vector10d::Zero();
  Vector6d offset = Vector6d::Zero();      ///< F_o, N, N·m, reading sign (refitted after projection)
  Vector6d offset_std = Vector6d::Zero();  ///< 0 when !estimate_offset
  Vector6d residual_rms = Vector6d::Zero();  ///< r − s·V·Φ − F_o per component, N, N·m
  double condition_number = 0.0;             ///< cond(column-scaled W^½A)
  double angular_acceleration_rms = 0.0;     ///< rad/s², RMS ‖ω̇‖ of the samples
  double variance_factor = 0.0;              ///< σ̂² = rᵀWr / (rows − unknowns)
  bool data_consistent = false;              ///< the unconstrained Φ was physically consistent
  std::string consistency;                   ///< why not, when !data_consistent
  /// When kIllConditioned: the unit direction of (column-scaled) x the data excite least.
  IdentVector weakest_direction = IdentVector::Zero();
  IdentMatrix covariance = IdentMatrix::Zero();  ///< of x; the offset block is 0 if not estimated
  int samples = 0;
};

/// Weighted least squares on the stacked regressor (Eq. 29 and the offset of Eq. 30):
///   min_x Σ_k (r_k − A_k x)ᵀ W (r_k − A_k x),  A_k = [s·V_s(m̂_k), I₆],  W = diag(1/σ²),
///   x̂ = (AᵀWA)⁻¹AᵀWr,   cov(x̂) = σ̂²(AᵀWA)⁻¹,   σ̂² = rᵀWr/(6n − p).
/// add() accumulates per component the 16×16 normal matrix, the right-hand side and Σr², so
/// that the residuals of any x are exact without storing the data; it is real-time safe.
/// solve() checks the conditioning on the columns scaled to unit norm (D = diag(AᵀWA)^-½:
/// cond = √(λ_max/λ_min) of D·AᵀWA·D), solves, and projects Φ onto the physically consistent
/// set (make_consistent), refitting the offset for the projected Φ.
///
/// The motion m̂_k must be an estimate of the same instant as r_k: offline, use the zero-lag
/// smooth_pose_derivatives(); a causal filter's lag (15 ms on a, 18 ms on ω̇ at the paper's
/// tuning) biases the fit.
class BatchIdentification {
 public:
  using Params = IdentificationParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit BatchIdentification(const Params& params);

  /// Adds one sample: motion in sensor axes (gravity included) and the raw reading.
  /// kNonFinite (and nothing added) for non-finite input. Real-time safe.
  Status add(const SensorMotion& motion, const Vector6d& reading) noexcept;
  /// Fits the samples added so far. Allocates (the result's string); not real-time.
  IdentificationResult solve() const;
  void reset() noexcept;

  int samples() const noexcept { return n_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double sign_;
  std::array<IdentMatrix, 6> normal_{};  ///< Σ a_j a_jᵀ per component j (unweighted)
  std::array<IdentVector, 6> rhs_{};     ///< Σ a_j r_j
  Vector6d sum_r2_ = Vector6d::Zero();   ///< Σ r_j²
  double sum_domega2_ = 0.0;
  int n_ = 0;
};

/// Φ projected onto the physically consistent set.
struct ConsistentParameters {
  InertialParameters load;
  bool was_consistent = false;  ///< Φ was already inside (then load.vector() == Φ)
  std::string reason;           ///< what was violated
};

/// Physical consistency with a margin ε: m ≥ min_mass, and the second moments of the mass
/// about the principal axes of I_c, s_i = ½tr(I_c) − λ_i (λ_i = s_j + s_k), are each
/// ≥ ε·Σs. That is I_c positive definite and the triangle inequalities λ_j + λ_k − λ_i = 2s_i ≥ 0
/// with a margin. Outside the set: m is clamped, c = h/m of the fitted m is kept (the sensor
/// origin when the fitted m ≤ 0), the s_i are clamped at
/// ε·Σs⁺ in I_c's eigenbasis and I_c rebuilt (a clamp, not a metric projection).
ConsistentParameters make_consistent(const Vector10d& phi, double min_mass, double margin);

/// cond of the column-scaled stacked [V_s | I₆] (with_offset) or V_s over the motions, unit
/// weights; infinity when a column is zero (e.g. the inertia columns without rotation).
double stacked_condition_number(const std::vector<SensorMotion>& motions, bool with_offset);

/// The centre of mass and the inertia about it, derived from Φ = [m, h, I] (I about the sensor
/// origin, sensor axes):  c = h/m,  I_c = I − (‖h‖²·1 − h·hᵀ)/m  (parallel axis theorem).
/// J = ∂(c, I_c)/∂Φ (9×10; rows c_x c_y c_z, then I_c's xx xy xz yy yz zz), m ≠ 0:
///   ∂c/∂m = −h/m²,  ∂c/∂h = 1/m;  ∂I_c/∂I = 1,  ∂I_c,ab/∂m = (‖h‖²δ_ab − h_a·h_b)/m²,
///   ∂I_c,ab/∂h_j = −(2h_j·δ_ab − δ_aj·h_b − h_a·δ_bj)/m.
Eigen::Matrix<double, 9, 10> derived_jacobian(const Vector10d& phi);

/// σ of c (m) and of I_c's xx xy xz yy yz zz (kg·m²) by first-order propagation of Φ's
/// covariance: √diag(J·Σ_Φ·Jᵀ), J = derived_jacobian(Φ).
struct DerivedStd {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Vector6d inertia_com = Vector6d::Zero();
};
DerivedStd derived_std(const Vector10d& phi, const Eigen::Matrix<double, 10, 10>& covariance);

}  // namespace loadcomp::identification
