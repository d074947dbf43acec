#include "loadcomp/estimation/error_state_quaternion_filter.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/estimation/so3.hpp"

namespace loadcomp::estimation {

template <int N>
void ErrorStateQuaternionFilterParams<N>::validate() const {
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = "angular.noise[" + std::to_string(axis) + "]";
    require_non_negative(noise[axis].psd, name + ".psd");
    require_non_negative(noise[axis].density, name + ".density");
  }
  require_positive(rotation_noise, "angular.rotation_noise");
  require_positive(initial_rate_std, "angular.initial_rate_std");
}

namespace {

/// c_k = Δt^k/k!, k = 0 … N−1.
template <int N>
ChainVector<N> step_powers(double dt) noexcept {
  ChainVector<N> c;
  c(0) = 1.0;
  for (int k = 1; k < N; ++k) c(k) = c(k - 1) * dt / k;
  return c;
}

/// The rotation over the step, φ = Σ_{k≥1} c_k·(k-th derivative).
template <int N>
Eigen::Vector3d increment(const typename ErrorStateQuaternionFilter<N>::Rates& rates,
                          const ChainVector<N>& c) noexcept {
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  for (int k = 1; k < N; ++k) phi += c(k) * rates.template segment<3>(3 * (k - 1));
  return phi;
}

/// Φ·X over the rate blocks (Φ = F_chain ⊗ 1₃ on [ω, ω̇(, ω̈)], X with 3(N−1) rows).
template <int N, typename Matrix>
Matrix chain_rows(const ChainVector<N>& c, const Matrix& X) noexcept {
  Matrix Y = X;
  for (int i = 0; i < N - 1; ++i)
    for (int m = i + 1; m < N - 1; ++m)
      Y.template middleRows<3>(3 * i) += c(m - i) * X.template middleRows<3>(3 * m);
  return Y;
}

/// Σ_{k≥1} c_k·X_k over the rate blocks X_k of X (3 rows each): B·X = J·rate_sum(X).
template <int N, typename Matrix>
Eigen::Matrix<double, 3, Matrix::ColsAtCompileTime> rate_sum(const ChainVector<N>& c,
                                                             const Matrix& X) noexcept {
  Eigen::Matrix<double, 3, Matrix::ColsAtCompileTime> sum = c(1) * X.template topRows<3>();
  for (int k = 2; k < N; ++k) sum += c(k) * X.template middleRows<3>(3 * (k - 1));
  return sum;
}

}  // namespace

template <int N>
ErrorStateQuaternionFilter<N>::ErrorStateQuaternionFilter(const Params& params)
    : params_(validated(params)) {}

template <int N>
void ErrorStateQuaternionFilter<N>::initialize(const Eigen::Quaterniond& q_measured) noexcept {
  x_.q = q_measured.normalized();
  x_.rates.setZero();
  P_.setZero();
  P_.diagonal().template head<3>() = params_.rotation_noise;
  for (int k = 1; k < N; ++k)
    P_.diagonal().template segment<3>(3 * k).setConstant(params_.initial_rate_std(k - 1) *
                                                         params_.initial_rate_std(k - 1));
}

template <int N>
typename ErrorStateQuaternionFilter<N>::State ErrorStateQuaternionFilter<N>::predict_state(
    const State& x, double dt) noexcept {
  const ChainVector<N> c = step_powers<N>(dt);
  State next;
  next.q = x.q * so3::exp(increment<N>(x.rates, c));
  for (int i = 1; i < N; ++i) {
    Eigen::Vector3d r = x.rates.template segment<3>(3 * (i - 1));
    for (int m = i + 1; m < N; ++m) r += c(m - i) * x.rates.template segment<3>(3 * (m - 1));
    next.rates.template segment<3>(3 * (i - 1)) = r;
  }
  return next;
}

template <int N>
typename ErrorStateQuaternionFilter<N>::Covariance
ErrorStateQuaternionFilter<N>::transition_jacobian(const State& x, double dt) noexcept {
  const ChainVector<N> c = step_powers<N>(dt);
  const Eigen::Vector3d phi = increment<N>(x.rates, c);
  const Eigen::Matrix3d J = so3::right_jacobian(phi);
  Covariance F = Covariance::Zero();
  F.template topLeftCorner<3, 3>() = so3::exp(phi).toRotationMatrix().transpose();
  for (int k = 1; k < N; ++k) F.template block<3, 3>(0, 3 * k) = c(k) * J;
  for (int i = 1; i < N; ++i)
    for (int m = i; m < N; ++m)
      F.template block<3, 3>(3 * i, 3 * m) = c(m - i) * Eigen::Matrix3d::Identity();
  return F;
}

template <int N>
typename ErrorStateQuaternionFilter<N>::State ErrorStateQuaternionFilter<N>::retract(
    const State& x, const ErrorVector& delta) noexcept {
  State y;
  y.q = x.q * so3::exp(delta.template head<3>());
  y.rates = x.rates + delta.template tail<3 * (N - 1)>();
  return y;
}

template <int N>
typename ErrorStateQuaternionFilter<N>::ErrorVector ErrorStateQuaternionFilter<N>::local(
    const State& x, const State& y) noexcept {
  ErrorVector delta;
  delta.template head<3>() = so3::log(x.q.conjugate() * y.q);
  delta.template tail<3 * (N - 1)>() = y.rates - x.rates;
  return delta;
}

template <int N>
Eigen::Matrix3d ErrorStateQuaternionFilter<N>::reset_jacobian(const Eigen::Vector3d& dtheta) noexcept {
  return so3::right_jacobian(dtheta);
}

template <int N>
typename ErrorStateQuaternionFilter<N>::Covariance ErrorStateQuaternionFilter<N>::process_noise(
    double dt) const noexcept {
  Covariance Q = Covariance::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    const ChainMatrix<N> Qa = chain_process_noise<N>(params_.noise[axis], dt);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) Q(3 * i + axis, 3 * j + axis) = Qa(i, j);
  }
  return Q;
}

template <int N>
const typename ErrorStateQuaternionFilter<N>::Covariance&
ErrorStateQuaternionFilter<N>::prepared_noise(double dt) noexcept {
  if (std::abs(dt - prepared_dt_) > kSameStep * dt) {
    Q_ = process_noise(dt);
    prepared_dt_ = dt;
  }
  return Q_;
}

template <int N>
void ErrorStateQuaternionFilter<N>::predict(double dt) noexcept {
  if (params_.propagation == Propagation::kUnscented) {
    if (predict_unscented(dt)) return;
    ++unscented_fallbacks_;
  }
  predict_extended(dt);
}

template <int N>
void ErrorStateQuaternionFilter<N>::predict_extended(double dt) noexcept {
  // P⁻ = F·P·Fᵀ block by block, F = [A B; 0 Φ] with A = Rᵀ(φ), B = J·[c₁1 c₂1 (c₃1)], Φ the rate
  // chain; P = [Pθθ Pθr; Prθ Prr]:
  //   Prr⁻ = Φ·Prr·Φᵀ,  M = A·Pθr + B·Prr,  Pθr⁻ = M·Φᵀ,  Pθθ⁻ = (A·Pθθ + B·Prθ)·Aᵀ + M·Bᵀ.
  constexpr int R = 3 * (N - 1);
  using RateBlock = Eigen::Matrix<double, R, R>;
  using CrossBlock = Eigen::Matrix<double, 3, R>;
  const ChainVector<N> c = step_powers<N>(dt);
  const Eigen::Vector3d phi = increment<N>(x_.rates, c);
  const Eigen::Matrix3d A = so3::exp(phi).toRotationMatrix().transpose();
  const Eigen::Matrix3d J = so3::right_jacobian(phi);
  const Eigen::Matrix3d P_tt = P_.template topLeftCorner<3, 3>();
  const CrossBlock P_tr = P_.template topRightCorner<3, R>();
  const RateBlock P_rr = P_.template bottomRightCorner<R, R>();
  using CrossBlockT = Eigen::Matrix<double, R, 3>;
  const CrossBlockT P_rt = P_tr.transpose();
  const CrossBlock M = A.lazyProduct(P_tr) + J.lazyProduct(rate_sum<N>(c, P_rr));
  const CrossBlockT Mt = M.transpose();
  const Eigen::Matrix3d top = A.lazyProduct(P_tt) + J.lazyProduct(rate_sum<N>(c, P_rt));
  P_.template topLeftCorner<3, 3>() =
      top.lazyProduct(A.transpose()) + rate_sum<N>(c, Mt).transpose().lazyProduct(J.transpose());
  const CrossBlockT Phi_Mt = chain_rows<N>(c, Mt);
  P_.template bottomLeftCorner<R, 3>() = Phi_Mt;
  P_.template topRightCorner<3, R>() = Phi_Mt.transpose();
  const RateBlock Phi_Prr = chain_rows<N>(c, P_rr);
  P_.template bottomRightCorner<R, R>() = chain_rows<N>(c, RateBlock(Phi_Prr.transpose()));
  // Symmetric up to rounding; correct() symmetrises.
  P_ += prepared_noise(dt);
  x_ = predict_state(x_, dt);
}

template <int N>
bool ErrorStateQuaternionFilter<N>::predict_unscented(double dt) noexcept {
  constexpr int n = kErrorSize;
  const Eigen::LLT<Covariance> llt(P_);
  if (llt.info() != Eigen::Success) return false;
  const Covariance L = std::sqrt(static_cast<double>(n)) * Covariance(llt.matrixL());
  const State center = predict_state(x_, dt);
  std::array<ErrorVector, 2 * n> xi;
  ErrorVector mean = ErrorVector::Zero();
  for (int i = 0; i < n; ++i) {
    const ErrorVector delta = L.col(i);
    xi[2 * i] = local(center, predict_state(retract(x_, delta), dt));
    xi[2 * i + 1] = local(center, predict_state(retract(x_, -delta), dt));
    mean += xi[2 * i] + xi[2 * i + 1];
  }
  mean /= 2 * n;
  Covariance P = Covariance::Zero();
  for (const ErrorVector& e : xi) {
    const ErrorVector d = e - mean;
    P.noalias() += d * d.transpose();
  }
  P_ = P / (2 * n) + prepared_noise(dt);
  x_ = retract(center, mean);
  return true;
}

template <int N>
void ErrorStateQuaternionFilter<N>::correct(const Eigen::Quaterniond& q_measured) noexcept {
  correct_block(kTheta, so3::log(x_.q.conjugate() * q_measured.normalized()),
                params_.rotation_noise);
}

template <int N>
void ErrorStateQuaternionFilter<N>::correct_rate(const Eigen::Vector3d& omega_measured,
                                                 const Eigen::Vector3d& variance) noexcept {
  correct_block(kOmega, omega_measured - omega(), variance);
}

template <int N>
void ErrorStateQuaternionFilter<N>::correct_block(int offset, const Eigen::Vector3d& z,
                                                  const Eigen::Vector3d& variance) noexcept {
  Eigen::Matrix3d S = P_.template block<3, 3>(offset, offset);
  S.diagonal() += variance;
  const Eigen::Matrix<double, kErrorSize, 3> K =
      P_.template middleCols<3>(offset).lazyProduct(S.inverse());
  const ErrorVector delta = K * z;
  // Joseph form, T·P⁻·Tᵀ + K·R·Kᵀ with T = 1 − K·H:
  //   W = T·P⁻ = P⁻ − K·(H·P⁻),   T·P⁻·Tᵀ + K·R·Kᵀ = W − (W·Hᵀ − K·R)·Kᵀ.
  const Covariance W = P_ - K.lazyProduct(P_.template middleRows<3>(offset));
  const Eigen::Matrix<double, kErrorSize, 3> WHt_KR =
      W.template middleCols<3>(offset) - K * variance.asDiagonal();
  P_ = W - WHt_KR.lazyProduct(K.transpose());
  // Reset: the error moves to the tangent space of the corrected nominal.
  const Eigen::Matrix3d G = reset_jacobian(delta.template head<3>());
  x_ = retract(x_, delta);
  x_.q.normalize();
  P_.template topRows<3>() = (G * P_.template topRows<3>()).eval();
  P_.template leftCols<3>() = (P_.template leftCols<3>() * G.transpose()).eval();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

template struct ErrorStateQuaternionFilterParams<3>;
template struct ErrorStateQuaternionFilterParams<4>;
template class ErrorStateQuaternionFilter<3>;
template class ErrorStateQuaternionFilter<4>;

}  // namespace loadcomp::estimation
