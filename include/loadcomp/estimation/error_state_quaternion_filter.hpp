#pragma once
/// @file Error-state (multiplicative) Kalman filter on SO(3) that differentiates an orientation:
/// the extended form (ESKF) and the unscented form (UKF on the manifold), the paper's future work
/// (Sec. VI) next to its additive-quaternion EKF (quaternion_ekf.hpp).

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/estimation/kinematic_chain.hpp"

namespace loadcomp::estimation {

/// How the covariance is carried through the prediction.
enum class Propagation {
  kExtended,   ///< F·P·Fᵀ with the analytic Jacobian F (ESKF)
  kUnscented,  ///< sigma points through the nonlinear prediction (UKF on the manifold)
};

/// Tuning of ErrorStateQuaternionFilter<N>.
template <int N>
struct ErrorStateQuaternionFilterParams {
  Propagation propagation = Propagation::kExtended;
  /// Continuous process noise of each sensor axis' chain [θ, ω, ω̇(, ω̈)] (kinematic_chain.hpp).
  std::array<ChainNoise<N>, 3> noise{};
  /// R, variance of the measured orientation's rotation-vector error per sensor axis (rad²).
  Eigen::Vector3d rotation_noise = Eigen::Vector3d::Constant(1e-10);
  /// Prior σ of [ω, ω̇(, ω̈)] at initialisation (rad/s, rad/s², rad/s³).
  Eigen::Matrix<double, N - 1, 1> initial_rate_std = detail::decades<N - 1>();

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Nominal state x = (q, ω, ω̇(, ω̈)): orientation q of a body in a fixed frame, its angular
/// velocity and derivatives in the body frame (q ⊗ ω, Eq. 7). N = 3 is the paper's
/// constant-acceleration model (Eq. 25–26), N = 4 constant angular jerk. The filter estimates
/// the error δx = [δθ, δω, δω̇(, δω̈)] (3N), with the true orientation q ⊗ Exp(δθ) (a local
/// rotation vector, so3.hpp) and additive errors on the rates: no additive quaternion.
///
/// Prediction over Δt (the first Magnus term; the coning term (ω × ω̇)Δt³/12 is below 1e-7 rad
/// at 500 Hz for 3 rad/s and 30 rad/s² and left out):
///   φ = ω·Δt + ω̇·Δt²/2 (+ ω̈·Δt³/6),  q⁻ = q ⊗ Exp(φ)  (Eq. 13/26 for N = 3),
///   rates⁻ = F_chain(Δt)·rates  (ω⁻ = ω + ω̇Δt (+ ω̈Δt²/2), …),
/// error transition (Exp(φ)⁻¹·Exp(δθ)·Exp(φ + δφ) = Exp(Rᵀ(φ)δθ + J_r(φ)δφ) to first order):
///   F = [Rᵀ(φ)  J_r(φ)Δt  J_r(φ)Δt²/2 (J_r(φ)Δt³/6);  0  F_chain ⊗ 1₃],
/// extended:  P⁻ = F·P·Fᵀ + Q(Δt);
/// unscented: the 2n sigma points x ⊞ ±√n·Lᵢ (n = 3N, P = L·Lᵀ, equal weights 1/(2n), the
///   central point only as reference) go through the nonlinear prediction; ξᵢ = x⁻ ⊟ f(xᵢ),
///   P⁻ = Σ wᵢ(ξᵢ − ξ̄)(ξᵢ − ξ̄)ᵀ + Q(Δt), and x⁻ ← x⁻ ⊞ ξ̄.
/// Q(Δt) is the chain's (kinematic_chain.hpp) on each axis; it leaves out the rotation of the
/// error frame by −[ω]× within one step (|ω|Δt = 6 mrad at 3 rad/s and 500 Hz).
///
/// Correction with a measured unit quaternion y (either sign):
///   z = Log(q⁻⁻¹ ⊗ y) (sign-safe: y and −y give the same z),  H = [1₃ 0],
///   K = P⁻Hᵀ(H P⁻ Hᵀ + R)⁻¹,  δx̂ = K·z,  P = (1 − KH)P⁻(1 − KH)ᵀ + K R Kᵀ (Joseph form).
/// For the unscented form this update is exact, not a linearisation: the sigma points'
/// predicted measurements Log(q⁻⁻¹ ⊗ q⁻ ⊗ Exp(δθᵢ)) = δθᵢ are linear in the error.
/// Reset: q ← q ⊗ Exp(δθ̂), rates ← rates + δr̂, and the covariance moves to the new nominal's
/// tangent space, P ← G·P·Gᵀ with G = diag(J_r(δθ̂), 1): the new error δθ' solves
/// Exp(δθ̂ + ε) = Exp(δθ̂)·Exp(δθ'), i.e. δθ' = J_r(δθ̂)·ε to first order.
///
/// predict() and correct() are separate so that further measurements can join the same step.
/// Every method is real-time safe: no allocation, no exceptions.
template <int N>
class ErrorStateQuaternionFilter {
 public:
  static_assert(N == 3 || N == 4, "constant acceleration (3) or constant jerk (4)");
  using Params = ErrorStateQuaternionFilterParams<N>;
  static constexpr int kOrder = N;
  static constexpr int kErrorSize = 3 * N;
  /// Offsets of the blocks of the error state δx and of the covariance.
  static constexpr int kTheta = 0, kOmega = 3, kDomega = 6, kDdomega = 9;
  using Rates = Eigen::Matrix<double, 3 * (N - 1), 1>;
  using ErrorVector = Eigen::Matrix<double, kErrorSize, 1>;
  using Covariance = Eigen::Matrix<double, kErrorSize, kErrorSize>;

  /// The nominal state: q and the rates [ω, ω̇(, ω̈)] (body frame).
  struct State {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Rates rates = Rates::Zero();
  };

  /// Validates params (throws std::invalid_argument).
  explicit ErrorStateQuaternionFilter(const Params& params);

  /// Starts from a measured orientation, with zero rates and their prior σ.
  void initialize(const Eigen::Quaterniond& q_measured) noexcept;
  /// Prediction over dt > 0 s.
  void predict(double dt) noexcept;
  /// Correction with a unit quaternion (either sign), then the reset.
  void correct(const Eigen::Quaterniond& q_measured) noexcept;
  /// Correction with a measured angular velocity (body frame, rad/s, e.g. a gyro's) of the
  /// given variance per axis (rad²/s²): z = ω_measured − ω, H = [0 1₃ 0 …], then the reset.
  void correct_rate(const Eigen::Vector3d& omega_measured, const Eigen::Vector3d& variance) noexcept;
  /// predict(dt), then correct(q_measured).
  /// Precondition (checked by PoseDifferentiator, not here): finite input, dt > 0, ‖q‖ ≈ 1.
  void update(const Eigen::Quaterniond& q_measured, double dt) noexcept {
    predict(dt);
    correct(q_measured);
  }

  /// f: the nominal prediction over dt.
  static State predict_state(const State& x, double dt) noexcept;
  /// F = ∂(f(x ⊞ δ) ⊟ f(x))/∂δ at δ = 0.
  static Covariance transition_jacobian(const State& x, double dt) noexcept;
  /// x ⊞ δ = (q ⊗ Exp(δθ), rates + δr).
  static State retract(const State& x, const ErrorVector& delta) noexcept;
  /// y ⊟ x: the δ with x ⊞ δ = y.
  static ErrorVector local(const State& x, const State& y) noexcept;
  /// G's orientation block after a correction δθ̂: J_r(δθ̂).
  static Eigen::Matrix3d reset_jacobian(const Eigen::Vector3d& dtheta) noexcept;
  /// Q(Δt) in the error-state layout.
  Covariance process_noise(double dt) const noexcept;

  Eigen::Quaterniond orientation() const noexcept { return x_.q; }
  /// The d-th derivative of the orientation, d = 1 … N−1 (ω, ω̇, ω̈), body frame.
  Eigen::Vector3d derivative(int d) const noexcept { return x_.rates.template segment<3>(3 * (d - 1)); }
  /// Variance of the error of derivative d = 0 … N−1 (0: δθ), per axis.
  Eigen::Vector3d variance(int d) const noexcept { return P_.diagonal().template segment<3>(3 * d); }
  Eigen::Vector3d omega() const noexcept { return derivative(1); }
  Eigen::Vector3d domega() const noexcept { return derivative(2); }
  const State& state() const noexcept { return x_; }
  const Covariance& covariance() const noexcept { return P_; }
  /// Unscented predictions that fell back to the extended one (P not numerically positive
  /// definite for the Cholesky factor); zero in every test run.
  int unscented_fallbacks() const noexcept { return unscented_fallbacks_; }
  const Params& params() const noexcept { return params_; }

 private:
  void predict_extended(double dt) noexcept;
  /// The correction of the 3-block at `offset` of the error state by z with variance R.
  void correct_block(int offset, const Eigen::Vector3d& z, const Eigen::Vector3d& variance) noexcept;
  bool predict_unscented(double dt) noexcept;
  /// Q(Δt) of the last step, recomputed when Δt changes (kSameStep).
  const Covariance& prepared_noise(double dt) noexcept;

  Params params_;
  State x_;
  Covariance P_ = Covariance::Zero();
  int unscented_fallbacks_ = 0;
  double prepared_dt_ = -1.0;
  Covariance Q_ = Covariance::Zero();
};

extern template struct ErrorStateQuaternionFilterParams<3>;
extern template struct ErrorStateQuaternionFilterParams<4>;
extern template class ErrorStateQuaternionFilter<3>;
extern template class ErrorStateQuaternionFilter<4>;

}  // namespace loadcomp::estimation
