#include "loadcomp/contact/uncertainty_threshold.hpp"

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {
namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}
}  // namespace

UncertaintyThresholdParams UncertaintyThresholdParams::paper() {
  UncertaintyThresholdParams p;
  p.sensor_noise_std.setZero();
  p.orientation_std = 0.0;
  p.relative_to_offset = false;
  p.load_propagation = Propagation::kQuadrature;
  return p;
}

void UncertaintyThresholdParams::validate() const {
  require_non_negative(f_min, "threshold.f_min");
  require_positive(confidence, "threshold.confidence");
  require_finite(load_relative, "threshold.load_relative");
  require(load_relative >= 0.0, "threshold.load_relative", "must be non-negative");
  require_non_negative(load_absolute, "threshold.load_absolute");
  require_non_negative(sensor_noise_std, "threshold.sensor_noise_std");
  require_finite(orientation_std, "threshold.orientation_std");
  require(orientation_std >= 0.0, "threshold.orientation_std", "must be non-negative");
  require_positive(scale, "threshold.scale");
}

UncertaintyThreshold::UncertaintyThreshold(const Params& params,
                                           const load::InertialParameters& load)
    : params_(validated(params)), phi_(validated(load, "load").vector()) {
  delta_phi_ = params_.load_relative * phi_.cwiseAbs() + params_.load_absolute;
}

void UncertaintyThreshold::set_reference(const Eigen::Vector3d& g_sensor_reference,
                                         const Vector6d& offset_std) noexcept {
  has_reference_ = true;
  g_reference_ = g_sensor_reference;
  offset_std_ = offset_std;
}

void UncertaintyThreshold::clear_reference() noexcept {
  has_reference_ = false;
  g_reference_.setZero();
  offset_std_.setZero();
}

ThresholdTerms UncertaintyThreshold::terms(const load::SensorMotion& motion,
                                           const Eigen::Matrix3d& R_base_sensor,
                                           const Eigen::Vector3d& a_base_sensor_std,
                                           const Eigen::Vector3d& omega_sensor_std,
                                           const Eigen::Vector3d& domega_sensor_std) const noexcept {
  const load::NonContactJacobian J = load::non_contact_jacobian(motion, phi_);
  const double k = params_.confidence;
  ThresholdTerms t;

  const Eigen::Matrix<double, 6, 3> J_a = J.block<6, 3>(0, load::kThetaA);
  const Eigen::Matrix<double, 6, 3> J_w = J.block<6, 3>(0, load::kThetaOmega);
  const Eigen::Matrix<double, 6, 3> J_dw = J.block<6, 3>(0, load::kThetaDomega);
  const Eigen::Matrix<double, 6, 3> J_theta = J_a * skew(motion.a_sensor - motion.g_sensor);
  load::SensorMotion relative = motion;
  if (params_.relative_to_offset) relative.g_sensor -= g_reference_;
  const load::Regressor V = load::regressor(relative);
  // The base-axis errors of a, each moving a_s along a column of Rᵀ.
  const Eigen::Matrix<double, 6, 3> J_a_base = J_a * R_base_sensor.transpose();
  if (params_.propagation == UncertaintyThresholdParams::Propagation::kLinear) {
    t.motion = k * (J_a_base.cwiseAbs() * a_base_sensor_std.cwiseAbs() +
                    J_w.cwiseAbs() * omega_sensor_std.cwiseAbs() +
                    J_dw.cwiseAbs() * domega_sensor_std.cwiseAbs());
    t.orientation = k * params_.orientation_std * J_theta.cwiseAbs().rowwise().sum();
  } else {
    // Σ_a = Rᵀ diag(σ_a²) R, propagated whole: Σ_l (J_a Rᵀ)_il² σ_a,l².
    const Vector6d var_motion = J_a_base.cwiseAbs2() * a_base_sensor_std.cwiseAbs2() +
                                J_w.cwiseAbs2() * omega_sensor_std.cwiseAbs2() +
                                J_dw.cwiseAbs2() * domega_sensor_std.cwiseAbs2();
    t.motion = k * var_motion.cwiseSqrt();
    t.orientation = k * params_.orientation_std * J_theta.rowwise().norm();
  }
  t.load_is_bias = params_.load_propagation == UncertaintyThresholdParams::Propagation::kLinear;
  t.load = t.load_is_bias ? Vector6d(V.cwiseAbs() * delta_phi_)
                          : Vector6d((V.cwiseAbs2() * delta_phi_.cwiseAbs2()).cwiseSqrt());

  if (params_.relative_to_offset) t.offset = k * offset_std_.cwiseAbs();
  t.sensor = k * params_.sensor_noise_std;
  return t;
}

}  // namespace loadcomp::contact
