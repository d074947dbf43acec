#include "loadcomp/estimation/linear_kalman_filter.hpp"

#include "loadcomp/core/validate.hpp"

namespace loadcomp::estimation {

void LinearKalmanFilterParams::validate() const {
  require_non_negative(process_noise, "linear.process_noise");
  require_positive(measurement_noise, "linear.measurement_noise");
  require_positive(initial_velocity_std, "linear.initial_velocity_std");
  require_positive(initial_acceleration_std, "linear.initial_acceleration_std");
}

LinearKalmanFilter::LinearKalmanFilter(const Params& params, double nominal_dt)
    : params_(params), nominal_dt_(nominal_dt) {
  params_.validate();
  require_positive(nominal_dt, "nominal_dt");
}

void LinearKalmanFilter::initialize(const Eigen::Vector3d& position) noexcept {
  for (int i = 0; i < 3; ++i) {
    Axis& axis = axes_[i];
    axis.x << position(i), 0.0, 0.0;
    axis.P = Eigen::Vector3d(params_.measurement_noise(i),
                             params_.initial_velocity_std * params_.initial_velocity_std,
                             params_.initial_acceleration_std * params_.initial_acceleration_std)
                 .asDiagonal();
  }
}

void LinearKalmanFilter::update(const Eigen::Vector3d& position, double dt) noexcept {
  const Eigen::Matrix3d A = transition(dt);                                 // Eq. 21
  const double q_scale = dt / nominal_dt_;
  for (int i = 0; i < 3; ++i) {
    Axis& axis = axes_[i];
    const Eigen::Vector3d x_pred = A * axis.x;                               // Eq. 15
    Eigen::Matrix3d P_pred = A * axis.P * A.transpose();                     // Eq. 16
    P_pred.diagonal() += q_scale * axis_process_noise(i);
    const double R = params_.measurement_noise(i);
    const double S = P_pred(0, 0) + R;
    const Eigen::Vector3d K = P_pred.col(0) / S;                             // Eq. 17
    axis.x = x_pred + K * (position(i) - x_pred(kPosition));                 // Eq. 18
    // Eq. 19 in Joseph form, (1−KC)P⁻(1−KC)ᵀ + K R Kᵀ: symmetric positive definite by construction.
    Eigen::Matrix3d I_KC = Eigen::Matrix3d::Identity();
    I_KC.col(0) -= K;
    axis.P = I_KC * P_pred * I_KC.transpose() + R * K * K.transpose();
    axis.P = 0.5 * (axis.P + axis.P.transpose()).eval();
  }
}

Eigen::Matrix3d LinearKalmanFilter::transition(double dt) noexcept {
  Eigen::Matrix3d A;
  A << 1.0, dt, 0.5 * dt * dt,
       0.0, 1.0, dt,
       0.0, 0.0, 1.0;
  return A;
}

Eigen::Vector3d LinearKalmanFilter::axis_process_noise(int axis) const noexcept {
  return Eigen::Vector3d(params_.process_noise(axis), params_.process_noise(3 + axis),
                         params_.process_noise(6 + axis));
}

Eigen::Vector3d LinearKalmanFilter::column(int i) const noexcept {
  return Eigen::Vector3d(axes_[0].x(i), axes_[1].x(i), axes_[2].x(i));
}

Eigen::Vector3d LinearKalmanFilter::variance(int i) const noexcept {
  return Eigen::Vector3d(axes_[0].P(i, i), axes_[1].P(i, i), axes_[2].P(i, i));
}

Eigen::Matrix<double, 9, 9> LinearKalmanFilter::covariance() const noexcept {
  Eigen::Matrix<double, 9, 9> P = Eigen::Matrix<double, 9, 9>::Zero();
  for (int axis = 0; axis < 3; ++axis)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) P(3 * r + axis, 3 * c + axis) = axes_[axis].P(r, c);
  return P;
}

}  // namespace loadcomp::estimation
