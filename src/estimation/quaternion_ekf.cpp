#include "loadcomp/estimation/quaternion_ekf.hpp"

#include <Eigen/Cholesky>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/math/validate.hpp"

namespace loadcomp::estimation {

void QuaternionEkfParams::validate() const {
  math::require_non_negative(process_noise, "angular.process_noise");
  math::require_positive(measurement_noise, "angular.measurement_noise");
  math::require_positive(initial_omega_std, "angular.initial_omega_std");
  math::require_positive(initial_domega_std, "angular.initial_domega_std");
}

QuaternionEkf::QuaternionEkf(const Params& params, double nominal_dt)
    : params_(params), nominal_dt_(nominal_dt) {
  params_.validate();
  math::require_positive(nominal_dt, "nominal_dt");
}

void QuaternionEkf::initialize(const Eigen::Quaterniond& q_measured) noexcept {
  x_.setZero();
  x_.segment<4>(kQ) = math::wxyz(q_measured.normalized());
  P_.setZero();
  P_.diagonal().segment<4>(kQ) = params_.measurement_noise;
  P_.diagonal().segment<3>(kOmega).setConstant(params_.initial_omega_std * params_.initial_omega_std);
  P_.diagonal().segment<3>(kDomega).setConstant(params_.initial_domega_std *
                                                params_.initial_domega_std);
}

namespace {
/// Half the rotation increment of Eq. 13/26: δ = ½(ω·Δt + ½·ω̇·Δt²).
Eigen::Vector3d half_increment(const Vector10d& x, double dt) noexcept {
  return 0.5 * (x.segment<3>(QuaternionEkf::kOmega) * dt +
                0.5 * x.segment<3>(QuaternionEkf::kDomega) * dt * dt);
}
}  // namespace

Vector10d QuaternionEkf::predict_state(const Vector10d& x, double dt) noexcept {
  Vector10d next;
  const Eigen::Quaterniond q = math::from_wxyz(x.segment<4>(kQ));
  next.segment<4>(kQ) = math::wxyz(q * math::exp_pure(half_increment(x, dt)));
  next.segment<3>(kOmega) = x.segment<3>(kOmega) + x.segment<3>(kDomega) * dt;
  next.segment<3>(kDomega) = x.segment<3>(kDomega);
  return next;
}

Matrix10d QuaternionEkf::transition_jacobian(const Vector10d& x, double dt) noexcept {
  // q⁻ = q ⊗ e(δ):  ∂q⁻/∂q = right(e),  ∂q⁻/∂δ = left(q)·∂e/∂δ,  ∂δ/∂ω = ½Δt,  ∂δ/∂ω̇ = ¼Δt².
  const Eigen::Vector3d delta = half_increment(x, dt);
  const Eigen::Quaterniond q = math::from_wxyz(x.segment<4>(kQ));
  const Eigen::Matrix<double, 4, 3> J_q_delta =
      math::left_product_matrix(q) * math::exp_pure_jacobian(delta);
  Matrix10d F = Matrix10d::Identity();
  F.block<4, 4>(kQ, kQ) = math::right_product_matrix(math::exp_pure(delta));
  F.block<4, 3>(kQ, kOmega) = 0.5 * dt * J_q_delta;
  F.block<4, 3>(kQ, kDomega) = 0.25 * dt * dt * J_q_delta;
  F.block<3, 3>(kOmega, kDomega).diagonal().setConstant(dt);
  return F;
}

void QuaternionEkf::update(const Eigen::Quaterniond& q_measured, double dt) noexcept {
  // Prediction (Eq. 26, Eq. 16 with F of Eq. 24).
  const Matrix10d F = transition_jacobian(x_, dt);
  const Vector10d x_pred = predict_state(x_, dt);
  Matrix10d P_pred = F * P_ * F.transpose();
  P_pred.diagonal() += (dt / nominal_dt_) * params_.process_noise;

  // Correction (Eq. 17–19, C of Eq. 27) with y in the prediction's hemisphere.
  Eigen::Vector4d y = math::wxyz(q_measured.normalized());
  if (y.dot(x_pred.segment<4>(kQ)) < 0.0) y = -y;
  const Eigen::Matrix<double, 4, 10> CP = P_pred.topRows<4>();  // C·P⁻
  Eigen::Matrix4d S = CP.leftCols<4>();
  S.diagonal() += params_.measurement_noise;
  const Eigen::LLT<Eigen::Matrix4d> S_llt(S);
  const Eigen::Matrix<double, 10, 4> K = S_llt.solve(CP).transpose();
  x_ = x_pred + K * (y - x_pred.segment<4>(kQ));
  // Joseph form expanded: (1−KC)P⁻(1−KC)ᵀ + KRKᵀ = P⁻ − K·CP − (K·CP)ᵀ + K·S·Kᵀ.
  const Matrix10d KCP = K * CP;
  P_ = P_pred - KCP - KCP.transpose() + K * S * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();

  x_.segment<4>(kQ).normalize();
}

Eigen::Quaterniond QuaternionEkf::orientation() const noexcept {
  return math::from_wxyz(x_.segment<4>(kQ));
}

}  // namespace loadcomp::estimation
