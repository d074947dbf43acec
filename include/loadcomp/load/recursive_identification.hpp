#pragma once
/// @file Online identification of the load's inertial parameters and the sensor offset:
/// recursive least squares with exponential forgetting.

#include <Eigen/Core>

#include "loadcomp/load/compensation.hpp"
#include "loadcomp/load/regressor.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::load {

struct RecursiveIdentificationParams {
  ReadingConvention reading = ReadingConvention::kSensorOnLoad;
  /// λ per sample, in (0, 1]: the data are weighted by λ^age, a memory of ≈ 1/(1 − λ) samples
  /// (0.999: 1000 samples, 2 s at 500 Hz). 1 is plain recursive least squares.
  double forgetting = 0.999;
  /// σ per reading component (N ×3, N·m ×3), the weights of the fit. Default: an ATI Mini45's
  /// noise and quantisation, √(σ_n² + Δ²/12) (σ_n 0.03 N, 8e-4 N·m; Δ 1/16 N, 1/752 N·m).
  Vector6d reading_std = (Vector6d() << 0.0350, 0.0350, 0.0350, 8.9e-4, 8.9e-4, 8.9e-4).finished();
  IdentVector initial_estimate = IdentVector::Zero();  ///< x₀ = [Φ₀; F_o,0]
  /// √diag(P₀): kg, kg·m ×3, kg·m² ×6, N ×3, N·m ×3.
  IdentVector initial_std = (IdentVector() << 10.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1,
                             20.0, 20.0, 20.0, 1.0, 1.0, 1.0).finished();
  /// Anti-windup bound on √P_ii (same units); at least initial_std.
  IdentVector max_std = initial_std;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Recursive weighted least squares on x = [Φ; F_o] (16 unknowns) with the regressor of
/// identification_regressor(), r = A x + n, n ~ N(0, R), R = diag(σ²). Per sample:
///   S = λR + A P Aᵀ,  K = P Aᵀ S⁻¹,  x ← x + K (r − A x),
///   P ← [(1 − KA) P (1 − KA)ᵀ + K (λR) Kᵀ] / λ          (Joseph form: stays positive definite),
/// which minimises Σ_k λ^(n−k) ‖r_k − A_k x‖²_{R⁻¹} plus the prior (x₀, P₀) weighted by λⁿ.
///
/// Windup: in a direction the motion does not excite (at rest, or without rotation), the
/// forgetting divides P by λ every sample, so P would grow without bound and the next exciting
/// sample would throw x far off. After each update P is clamped by the congruence
///   P ← D P D,  D_ii = min(1, max_std_i / √P_ii),
/// which keeps P symmetric positive definite, bounds every entry (|P_ij| ≤ max_std_i·max_std_j)
/// and leaves excited directions untouched. P is symmetrised exactly after the clamp.
/// The estimate is not forced to be physically consistent (pass phi() to make_consistent()).
///
/// update() is real-time safe: fixed-size Eigen, no allocation, no exceptions.
class RecursiveIdentification {
 public:
  using Params = RecursiveIdentificationParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit RecursiveIdentification(const Params& params);

  /// One sample: the motion (sensor axes, gravity included) and the raw reading of the same
  /// instant. kNonFinite, and the state untouched, for non-finite input or a non-finite result.
  Status update(const SensorMotion& motion, const Vector6d& reading) noexcept;
  /// Back to the prior (x₀, P₀).
  void reset() noexcept;

  const IdentVector& estimate() const noexcept { return x_; }
  Vector10d phi() const noexcept { return x_.head<10>(); }
  Vector6d offset() const noexcept { return x_.tail<6>(); }
  const IdentMatrix& covariance() const noexcept { return P_; }
  /// √diag(P): the estimate's σ (meaningful when the noise model R is right).
  IdentVector std_dev() const noexcept { return P_.diagonal().cwiseSqrt(); }
  long updates() const noexcept { return updates_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  Vector6d R_;           ///< σ²
  IdentVector max_var_;  ///< max_std²
  IdentVector x_;
  IdentMatrix P_;
  long updates_ = 0;
};

}  // namespace loadcomp::load
