#pragma once
/// @file Linear Kalman filter that differentiates a position twice (paper Sec. III-C).

#include <array>

#include <Eigen/Core>

namespace loadcomp::estimation {

/// Tuning of LinearKalmanFilter. Defaults are the paper's Sec. V values.
struct LinearKalmanFilterParams {
  /// diag(Q_l) per nominal step, order [p_x p_y p_z v_x v_y v_z a_x a_y a_z] (m², m²/s², m²/s⁴).
  Eigen::Matrix<double, 9, 1> process_noise =
      (Eigen::Matrix<double, 9, 1>() << 0, 0, 0, 1e-6, 1e-6, 1e-6, 1e-2, 1e-2, 1e-2).finished();
  /// diag(R_l), position measurement variance per axis (m²).
  Eigen::Vector3d measurement_noise = Eigen::Vector3d::Constant(1e-10);
  double initial_velocity_std = 1.0;       ///< m/s, prior σ of v at initialisation
  double initial_acceleration_std = 10.0;  ///< m/s², prior σ of a at initialisation

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Constant-acceleration Kalman filter on the position of a point (Eq. 14–22).
///
/// State x = [p, v, a] (Eq. 20), all in the same fixed frame. Per step of length Δt:
///   A = [1 Δt ½Δt²; 0 1 Δt; 0 0 1] ⊗ I₃ (Eq. 21),  C = [I₃ 0 0] (Eq. 22),
///   x⁻ = A·x (Eq. 15),  P⁻ = A·P·Aᵀ + Q·(Δt/Δt_nom) (Eq. 16),
///   K = P⁻Cᵀ(C P⁻ Cᵀ + R)⁻¹ (Eq. 17),  x = x⁻ + K(y − C x⁻) (Eq. 18),  P = (1 − KC)P⁻ (Eq. 19).
/// Q is given per nominal step Δt_nom (the paper's values at 500 Hz) and scaled with the actual
/// Δt, so that irregular sampling keeps the same noise per second.
///
/// With diagonal Q and R the three axes are independent: the filter runs three 3-state filters,
/// which equals the 9-state form exactly (tests/estimation/linear_kalman_filter_test.cpp).
/// Every method is real-time safe: no allocation, no exceptions.
class LinearKalmanFilter {
 public:
  using Params = LinearKalmanFilterParams;
  /// Index of each quantity inside one axis' 3-state.
  static constexpr int kPosition = 0, kVelocity = 1, kAcceleration = 2;

  /// Validates params (throws std::invalid_argument); nominal_dt > 0 in s.
  LinearKalmanFilter(const Params& params, double nominal_dt);

  /// Starts from a measured position, with zero velocity and acceleration.
  void initialize(const Eigen::Vector3d& position) noexcept;
  /// Prediction over dt > 0 s, then correction with the measured position (Eq. 15–19).
  /// Precondition (checked by PoseDifferentiator, not here): finite input, dt > 0.
  void update(const Eigen::Vector3d& position, double dt) noexcept;

  Eigen::Vector3d position() const noexcept { return column(kPosition); }
  Eigen::Vector3d velocity() const noexcept { return column(kVelocity); }
  Eigen::Vector3d acceleration() const noexcept { return column(kAcceleration); }
  /// Variances of each quantity per axis (diag(P) of the 9-state form).
  Eigen::Vector3d position_variance() const noexcept { return variance(kPosition); }
  Eigen::Vector3d velocity_variance() const noexcept { return variance(kVelocity); }
  Eigen::Vector3d acceleration_variance() const noexcept { return variance(kAcceleration); }

  /// The 9-state covariance, order [p v a] (the cross-axis blocks are zero).
  Eigen::Matrix<double, 9, 9> covariance() const noexcept;
  /// One axis (0, 1, 2): its state [p, v, a], covariance and diag(Q) per nominal step.
  const Eigen::Vector3d& axis_state(int axis) const noexcept { return axes_[axis].x; }
  const Eigen::Matrix3d& axis_covariance(int axis) const noexcept { return axes_[axis].P; }
  Eigen::Vector3d axis_process_noise(int axis) const noexcept;
  /// A of Eq. 21 for one axis: [1 Δt ½Δt²; 0 1 Δt; 0 0 1].
  static Eigen::Matrix3d transition(double dt) noexcept;
  const Params& params() const noexcept { return params_; }

 private:
  struct Axis {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  };
  Eigen::Vector3d column(int i) const noexcept;
  Eigen::Vector3d variance(int i) const noexcept;

  Params params_;
  double nominal_dt_;
  std::array<Axis, 3> axes_{};
};

}  // namespace loadcomp::estimation
