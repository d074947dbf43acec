#include "loadcomp/load/regressor.hpp"

namespace loadcomp::load {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return S;
}

/// I·w = L(w)·[I_xx I_xy I_xz I_yy I_yz I_zz]ᵀ.
Eigen::Matrix<double, 3, 6> inertia_map(const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 3, 6> L;
  L << w.x(), w.y(), w.z(), 0.0, 0.0, 0.0,  //
      0.0, w.x(), 0.0, w.y(), w.z(), 0.0,   //
      0.0, 0.0, w.x(), 0.0, w.y(), w.z();
  return L;
}

}  // namespace

SensorMotion to_sensor_motion(const Eigen::Matrix3d& R_base_sensor,
                              const Eigen::Vector3d& a_base_sensor,
                              const Eigen::Vector3d& omega_sensor,
                              const Eigen::Vector3d& domega_sensor,
                              const Eigen::Vector3d& g_base) noexcept {
  SensorMotion m;
  m.a_sensor = R_base_sensor.transpose() * a_base_sensor;
  m.omega_sensor = omega_sensor;
  m.domega_sensor = domega_sensor;
  m.g_sensor = R_base_sensor.transpose() * g_base;
  return m;
}

SensorMotion to_sensor_motion(const MotionEstimate& e, const Eigen::Vector3d& g_base) noexcept {
  return to_sensor_motion(e.q_base_sensor.toRotationMatrix(), e.a_base_sensor, e.omega_sensor,
                          e.domega_sensor, g_base);
}

IdentRegressor identification_regressor(const SensorMotion& motion,
                                        ReadingConvention reading) noexcept {
  IdentRegressor A;
  A.leftCols<10>() = reading_sign(reading) * regressor(motion);
  A.rightCols<6>().setIdentity();
  return A;
}

Vector6d non_contact_wrench(const SensorMotion& motion, const Vector10d& phi) noexcept {
  const double m = phi(InertialParameters::kMass);
  const Eigen::Vector3d h = phi.segment<3>(InertialParameters::kFirstMoment);
  const Eigen::Matrix3d I_s = InertialParameters::inertia_matrix(phi);
  const Eigen::Vector3d& w = motion.omega_sensor;
  const Eigen::Vector3d& dw = motion.domega_sensor;
  const Eigen::Vector3d a_minus_g = motion.a_sensor - motion.g_sensor;
  Vector6d F;
  F.head<3>() = m * a_minus_g + dw.cross(h) + w.cross(w.cross(h));
  F.tail<3>() = I_s * dw + w.cross(I_s * w) + h.cross(a_minus_g);
  return F;
}

Regressor regressor(const SensorMotion& motion) noexcept {
  const Eigen::Vector3d& w = motion.omega_sensor;
  const Eigen::Vector3d& dw = motion.domega_sensor;
  const Eigen::Vector3d a_minus_g = motion.a_sensor - motion.g_sensor;
  const Eigen::Matrix3d W = skew(w);
  Regressor V = Regressor::Zero();
  V.block<3, 1>(0, InertialParameters::kMass) = a_minus_g;
  V.block<3, 3>(0, InertialParameters::kFirstMoment) = skew(dw) + W * W;
  V.block<3, 3>(3, InertialParameters::kFirstMoment) = -skew(a_minus_g);
  V.block<3, 6>(3, InertialParameters::kInertia) = inertia_map(dw) + W * inertia_map(w);
  return V;
}

NonContactJacobian non_contact_jacobian(const SensorMotion& motion, const Vector10d& phi) noexcept {
  const double m = phi(InertialParameters::kMass);
  const Eigen::Vector3d h = phi.segment<3>(InertialParameters::kFirstMoment);
  const Eigen::Matrix3d I_s = InertialParameters::inertia_matrix(phi);
  const Eigen::Vector3d& w = motion.omega_sensor;
  NonContactJacobian J;
  J.block<3, 3>(0, kThetaA) = m * Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, kThetaA) = skew(h);
  J.block<3, 3>(0, kThetaOmega) =
      w * h.transpose() + w.dot(h) * Eigen::Matrix3d::Identity() - 2.0 * h * w.transpose();
  J.block<3, 3>(3, kThetaOmega) = skew(w) * I_s - skew(I_s * w);
  J.block<3, 3>(0, kThetaDomega) = -skew(h);
  J.block<3, 3>(3, kThetaDomega) = I_s;
  J.block<6, 10>(0, kThetaPhi) = regressor(motion);
  return J;
}

}  // namespace loadcomp::load
