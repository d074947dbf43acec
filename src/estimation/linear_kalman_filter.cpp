#include "loadcomp/estimation/linear_kalman_filter.hpp"

#include <cmath>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::estimation {

template <int N>
void LinearKalmanFilterParams<N>::validate() const {
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = "linear.noise[" + std::to_string(axis) + "]";
    require_non_negative(noise[axis].psd, name + ".psd");
    require_non_negative(noise[axis].density, name + ".density");
  }
  require_positive(measurement_noise, "linear.measurement_noise");
  require_positive(initial_rate_std, "linear.initial_rate_std");
}

template <int N>
LinearKalmanFilter<N>::LinearKalmanFilter(const Params& params) : params_(validated(params)) {}

template <int N>
void LinearKalmanFilter<N>::initialize(const Eigen::Vector3d& position) noexcept {
  for (int i = 0; i < 3; ++i) {
    Axis& axis = axes_[i];
    axis.x.setZero();
    axis.x(kPosition) = position(i);
    axis.P.setZero();
    axis.P(0, 0) = params_.measurement_noise(i);
    axis.P.diagonal().template tail<N - 1>() = params_.initial_rate_std.cwiseAbs2();
  }
}

template <int N>
void LinearKalmanFilter<N>::prepare(double dt) noexcept {
  if (std::abs(dt - prepared_dt_) <= kSameStep * dt) return;
  F_ = transition(dt);                                                        // Eq. 21
  for (int i = 0; i < 3; ++i) Q_[i] = axis_process_noise(i, dt);
  prepared_dt_ = dt;
}

template <int N>
void LinearKalmanFilter<N>::predict(double dt) noexcept {
  prepare(dt);
  for (int i = 0; i < 3; ++i) {
    Axis& axis = axes_[i];
    axis.x = F_ * axis.x;                                                     // Eq. 15
    axis.P = F_ * axis.P * F_.transpose() + Q_[i];                            // Eq. 16
  }
}

template <int N>
void LinearKalmanFilter<N>::correct(const Eigen::Vector3d& position) noexcept {
  correct_derivative(kPosition, position, params_.measurement_noise);
}

template <int N>
void LinearKalmanFilter<N>::correct_derivative(int d, const Eigen::Vector3d& value,
                                               const Eigen::Vector3d& variance) noexcept {
  for (int i = 0; i < 3; ++i) {
    Axis& axis = axes_[i];
    const double R = variance(i);
    const double S = axis.P(d, d) + R;
    const AxisState K = axis.P.col(d) / S;                                    // Eq. 17
    axis.x += K * (value(i) - axis.x(d));                                     // Eq. 18
    // Eq. 19 in Joseph form, T·P⁻·Tᵀ + K·R·Kᵀ with T = 1 − K·C (symmetric positive definite by
    // construction): W = T·P⁻ = P⁻ − K·(C·P⁻),  T·P⁻·Tᵀ + K·R·Kᵀ = W − (W·Cᵀ − K·R)·Kᵀ.
    const AxisCovariance W = axis.P - K * axis.P.row(d);
    axis.P = W - (W.col(d) - R * K) * K.transpose();
    axis.P = 0.5 * (axis.P + axis.P.transpose()).eval();
  }
}

template <int N>
Eigen::Vector3d LinearKalmanFilter<N>::derivative(int d) const noexcept {
  return Eigen::Vector3d(axes_[0].x(d), axes_[1].x(d), axes_[2].x(d));
}

template <int N>
Eigen::Vector3d LinearKalmanFilter<N>::variance(int d) const noexcept {
  return Eigen::Vector3d(axes_[0].P(d, d), axes_[1].P(d, d), axes_[2].P(d, d));
}

template <int N>
Eigen::Matrix<double, 3 * N, 3 * N> LinearKalmanFilter<N>::covariance() const noexcept {
  Eigen::Matrix<double, 3 * N, 3 * N> P = Eigen::Matrix<double, 3 * N, 3 * N>::Zero();
  for (int axis = 0; axis < 3; ++axis)
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) P(3 * r + axis, 3 * c + axis) = axes_[axis].P(r, c);
  return P;
}

template struct LinearKalmanFilterParams<3>;
template struct LinearKalmanFilterParams<4>;
template class LinearKalmanFilter<3>;
template class LinearKalmanFilter<4>;

}  // namespace loadcomp::estimation
