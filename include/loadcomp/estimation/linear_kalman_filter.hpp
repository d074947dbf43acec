#pragma once
/// @file Linear Kalman filter that differentiates a position (paper Sec. III-C, Eq. 14–22,
/// generalised to the constant-jerk model).

#include <array>

#include <Eigen/Core>

#include "loadcomp/estimation/kinematic_chain.hpp"

namespace loadcomp::estimation {

/// Tuning of LinearKalmanFilter<N>.
template <int N>
struct LinearKalmanFilterParams {
  /// Continuous process noise of each base axis (kinematic_chain.hpp), per second.
  std::array<ChainNoise<N>, 3> noise{};
  /// R, position measurement variance per axis (m²).
  Eigen::Vector3d measurement_noise = Eigen::Vector3d::Constant(1e-10);
  /// Prior σ of [v, a(, j)] at initialisation (m/s, m/s², m/s³).
  Eigen::Matrix<double, N - 1, 1> initial_rate_std = detail::decades<N - 1>();

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Kalman filter on the position of a point: per axis x = [p, v, a] (N = 3, the paper's
/// constant-acceleration model, Eq. 20) or [p, v, a, j] (N = 4, constant jerk), base frame.
/// Per step of length Δt (kinematic_chain.hpp for F and Q):
///   x⁻ = F·x (Eq. 15, F of Eq. 21 for N = 3),  P⁻ = F·P·Fᵀ + Q(Δt) (Eq. 16),
///   K = P⁻Cᵀ(C P⁻ Cᵀ + R)⁻¹ (Eq. 17), C = [1 0 …] (Eq. 22),
///   x = x⁻ + K(y − C x⁻) (Eq. 18),  P = (1 − KC)P⁻(1 − KC)ᵀ + K R Kᵀ (Eq. 19, Joseph form).
/// Q is per second (white noise of given density), so any Δt gives the same tuning.
/// With per-axis noise the three axes are independent: the filter runs three N-state filters,
/// which equals the 3N-state form exactly (tests/estimation/linear_kalman_filter_test.cpp).
/// predict() and correct() are separate so that further measurements can join the same step.
/// Every method is real-time safe: no allocation, no exceptions.
template <int N>
class LinearKalmanFilter {
 public:
  static_assert(N == 3 || N == 4, "constant acceleration (3) or constant jerk (4)");
  using Params = LinearKalmanFilterParams<N>;
  using AxisState = ChainVector<N>;
  using AxisCovariance = ChainMatrix<N>;
  static constexpr int kOrder = N;
  /// Index of each derivative inside one axis' state.
  static constexpr int kPosition = 0, kVelocity = 1, kAcceleration = 2, kJerk = 3;

  /// Validates params (throws std::invalid_argument).
  explicit LinearKalmanFilter(const Params& params);

  /// Starts from a measured position, with zero derivatives and their prior σ.
  void initialize(const Eigen::Vector3d& position) noexcept;
  /// Prediction over dt > 0 s (Eq. 15–16).
  void predict(double dt) noexcept;
  /// Correction with a measured position (Eq. 17–19).
  void correct(const Eigen::Vector3d& position) noexcept;
  /// Correction with a measurement of derivative d (1 = velocity, 2 = acceleration, …; e.g. an
  /// accelerometer's) of the given variance per axis: C = e_dᵀ in Eq. 17–19.
  void correct_derivative(int d, const Eigen::Vector3d& value, const Eigen::Vector3d& variance) noexcept;
  /// predict(dt), then correct(position).
  /// Precondition (checked by PoseDifferentiator, not here): finite input, dt > 0.
  void update(const Eigen::Vector3d& position, double dt) noexcept {
    predict(dt);
    correct(position);
  }

  /// The d-th derivative (0 = position) on the three axes, and its variance (diag P).
  Eigen::Vector3d derivative(int d) const noexcept;
  Eigen::Vector3d variance(int d) const noexcept;
  Eigen::Vector3d position() const noexcept { return derivative(kPosition); }
  Eigen::Vector3d velocity() const noexcept { return derivative(kVelocity); }
  Eigen::Vector3d acceleration() const noexcept { return derivative(kAcceleration); }

  /// The 3N-state covariance, order [p v a (j)] (each 3 axes; cross-axis blocks are zero).
  Eigen::Matrix<double, 3 * N, 3 * N> covariance() const noexcept;
  /// One axis (0, 1, 2): its state and covariance.
  const AxisState& axis_state(int axis) const noexcept { return axes_[axis].x; }
  const AxisCovariance& axis_covariance(int axis) const noexcept { return axes_[axis].P; }
  /// Q(Δt) of one axis.
  AxisCovariance axis_process_noise(int axis, double dt) const noexcept {
    return chain_process_noise<N>(params_.noise[axis], dt);
  }
  /// F(Δt) of one axis (Eq. 21 for N = 3).
  static AxisCovariance transition(double dt) noexcept { return chain_transition<N>(dt); }
  const Params& params() const noexcept { return params_; }

 private:
  struct Axis {
    AxisState x = AxisState::Zero();
    AxisCovariance P = AxisCovariance::Zero();
  };

  /// F(Δt) and Q(Δt) of the last step, recomputed when Δt changes (kSameStep).
  void prepare(double dt) noexcept;

  Params params_;
  std::array<Axis, 3> axes_{};
  double prepared_dt_ = -1.0;
  AxisCovariance F_ = AxisCovariance::Identity();
  std::array<AxisCovariance, 3> Q_{};
};

extern template struct LinearKalmanFilterParams<3>;
extern template struct LinearKalmanFilterParams<4>;
extern template class LinearKalmanFilter<3>;
extern template class LinearKalmanFilter<4>;

}  // namespace loadcomp::estimation
