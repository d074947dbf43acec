#include "loadcomp/estimation/quaternion_ekf.hpp"

#include <Eigen/LU>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::estimation {

void QuaternionEkfParams::validate() const {
  require_non_negative(process_noise, "angular.process_noise");
  require_positive(measurement_noise, "angular.measurement_noise");
  require_positive(initial_omega_std, "angular.initial_omega_std");
  require_positive(initial_domega_std, "angular.initial_domega_std");
}

QuaternionEkf::QuaternionEkf(const Params& params, double nominal_dt)
    : params_(params), nominal_dt_(nominal_dt) {
  params_.validate();
  require_positive(nominal_dt, "nominal_dt");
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
  Eigen::Matrix<double, 4, 3> J_e_delta;
  const Eigen::Quaterniond e = math::exp_pure(delta, &J_e_delta);
  const Eigen::Matrix<double, 4, 3> J_q_delta = math::left_product_matrix(q) * J_e_delta;
  Matrix10d F = Matrix10d::Identity();
  F.block<4, 4>(kQ, kQ) = math::right_product_matrix(e);
  F.block<4, 3>(kQ, kOmega) = 0.5 * dt * J_q_delta;
  F.block<4, 3>(kQ, kDomega) = 0.25 * dt * dt * J_q_delta;
  F.block<3, 3>(kOmega, kDomega).diagonal().setConstant(dt);
  return F;
}

void QuaternionEkf::update(const Eigen::Quaterniond& q_measured, double dt) noexcept {
  // Prediction (Eq. 26; Eq. 16 with F of Eq. 24). F = [A B; 0 G] with A = ∂q⁻/∂q (4×4),
  // B = ∂q⁻/∂(ω, ω̇) (4×6) and G = [1 Δt·1; 0 1] (6×6): the product is taken block by block.
  const Eigen::Vector3d delta = half_increment(x_, dt);
  const Eigen::Quaterniond q = orientation();
  Eigen::Matrix<double, 4, 3> J_e_delta;
  const Eigen::Quaterniond e = math::exp_pure(delta, &J_e_delta);
  const Eigen::Matrix4d A = math::right_product_matrix(e);
  const Eigen::Matrix<double, 4, 3> J_q_delta = math::left_product_matrix(q) * J_e_delta;
  Eigen::Matrix<double, 4, 6> B;
  B << 0.5 * dt * J_q_delta, 0.25 * dt * dt * J_q_delta;
  const auto apply_G = [dt](const auto& X) {  // G·X for X with 6 rows
    Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 10> Y(6, X.cols());
    Y.template topRows<3>() = X.template topRows<3>() + dt * X.template bottomRows<3>();
    Y.template bottomRows<3>() = X.template bottomRows<3>();
    return Y;
  };
  Eigen::Matrix<double, 10, 10> FP;  // F·P
  FP.topRows<4>() = A.lazyProduct(P_.topRows<4>()) + B.lazyProduct(P_.bottomRows<6>());
  FP.bottomRows<6>() = apply_G(P_.bottomRows<6>());
  Matrix10d P_pred;  // (F·P)·Fᵀ = ((F·(F·P)ᵀ))ᵀ, and F·P·Fᵀ is symmetric
  const Matrix10d FPt = FP.transpose();
  P_pred.topRows<4>() = A.lazyProduct(FPt.topRows<4>()) + B.lazyProduct(FPt.bottomRows<6>());
  P_pred.bottomRows<6>() = apply_G(FPt.bottomRows<6>());
  P_pred.diagonal() += (dt / nominal_dt_) * params_.process_noise;
  Vector10d x_pred;
  x_pred.segment<4>(kQ) = math::wxyz(q * e);
  x_pred.segment<3>(kOmega) = omega() + domega() * dt;
  x_pred.segment<3>(kDomega) = domega();

  // Correction (Eq. 17–19, C of Eq. 27) with y in the prediction's hemisphere.
  Eigen::Vector4d y = math::wxyz(q_measured.normalized());
  if (y.dot(x_pred.segment<4>(kQ)) < 0.0) y = -y;
  Eigen::Matrix4d S = P_pred.topLeftCorner<4, 4>();
  S.diagonal() += params_.measurement_noise;
  const Eigen::Matrix<double, 10, 4> K = P_pred.leftCols<4>().lazyProduct(S.inverse());
  x_ = x_pred + K * (y - x_pred.segment<4>(kQ));
  // Eq. 19 in Joseph form, T·P⁻·Tᵀ + K·R·Kᵀ with T = 1 − K·C:
  //   W = T·P⁻ = P⁻ − K·(C·P⁻),   T·P⁻·Tᵀ + K·R·Kᵀ = W − (W·Cᵀ − K·R)·Kᵀ.
  const Matrix10d W = P_pred - K.lazyProduct(P_pred.topRows<4>());
  const Eigen::Matrix<double, 10, 4> WCt_KR =
      W.leftCols<4>() - K * params_.measurement_noise.asDiagonal();
  P_ = W - WCt_KR.lazyProduct(K.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();

  x_.segment<4>(kQ).normalize();
}

Eigen::Quaterniond QuaternionEkf::orientation() const noexcept {
  return math::from_wxyz(x_.segment<4>(kQ));
}

}  // namespace loadcomp::estimation
