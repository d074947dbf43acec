#include "loadcomp/contact/uncertainty_threshold.hpp"

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

void UncertaintyThresholdParams::validate() const {
  require_non_negative(f_min, "threshold.f_min");
  require_positive(confidence, "threshold.confidence");
  require_finite(load_relative, "threshold.load_relative");
  require(load_relative >= 0.0, "threshold.load_relative", "must be non-negative");
  require_non_negative(load_absolute, "threshold.load_absolute");
}

UncertaintyThreshold::UncertaintyThreshold(const Params& params,
                                           const load::InertialParameters& load)
    : params_(validated(params)), phi_(validated(load, "load").vector()) {
  delta_phi_ = params_.load_relative * phi_.cwiseAbs() + params_.load_absolute;
}

Vector6d UncertaintyThreshold::uncertainty(const load::SensorMotion& motion,
                                           const Eigen::Matrix3d& R_base_sensor,
                                           const Eigen::Vector3d& a_base_sensor_std,
                                           const Eigen::Vector3d& omega_sensor_std,
                                           const Eigen::Vector3d& domega_sensor_std) const noexcept {
  const load::NonContactJacobian J = load::non_contact_jacobian(motion, phi_);
  const double k2 = params_.confidence * params_.confidence;
  // Σ_s = Rᵀ diag(σ_a²) R: the base-axis covariance of a, in sensor axes.
  const Eigen::Matrix3d cov_a_sensor =
      k2 * R_base_sensor.transpose() * a_base_sensor_std.cwiseAbs2().asDiagonal() * R_base_sensor;
  const Eigen::Matrix<double, 6, 3> J_a = J.block<6, 3>(0, load::kThetaA);
  Eigen::Matrix<double, 16, 1> var_rest;  // ΔΘ² of ω, ω̇, Φ
  var_rest << k2 * omega_sensor_std.cwiseAbs2(), k2 * domega_sensor_std.cwiseAbs2(),
      delta_phi_.cwiseAbs2();
  const Vector6d var = (J_a * cov_a_sensor).cwiseProduct(J_a).rowwise().sum() +
                       J.block<6, 16>(0, load::kThetaOmega).cwiseAbs2() * var_rest;
  return var.cwiseMax(0.0).cwiseSqrt();
}

}  // namespace loadcomp::contact
