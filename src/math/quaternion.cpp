#include "loadcomp/math/quaternion.hpp"

#include <cmath>

namespace loadcomp::math {

Eigen::Quaterniond exp_pure(const Eigen::Vector3d& v, Eigen::Matrix<double, 4, 3>* J_e_v) noexcept {
  // w = cos θ, xyz = sinc(θ)·v with sinc(θ) = sin θ/θ;
  // ∂w/∂v = −sinc(θ)·vᵀ,  ∂xyz/∂v = sinc(θ)·1 + (sinc′(θ)/θ)·v·vᵀ.
  const double theta2 = v.squaredNorm();
  double c = 0.0, sinc = 0.0, dsinc_over_theta = 0.0;  // the last: (θ cos θ − sin θ)/θ³
  if (theta2 < kSmallAngle * kSmallAngle) {
    c = 1.0 - theta2 / 2.0 + theta2 * theta2 / 24.0;
    sinc = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    dsinc_over_theta = -1.0 / 3.0 + theta2 / 30.0 - theta2 * theta2 / 840.0;
  } else {
    const double theta = std::sqrt(theta2);
    c = std::cos(theta);
    sinc = std::sin(theta) / theta;
    dsinc_over_theta = (c - sinc) / theta2;
  }
  if (J_e_v) {
    J_e_v->row(0) = -sinc * v.transpose();
    J_e_v->bottomRows<3>() =
        sinc * Eigen::Matrix3d::Identity() + dsinc_over_theta * v * v.transpose();
  }
  return Eigen::Quaterniond(c, sinc * v.x(), sinc * v.y(), sinc * v.z());
}

Eigen::Vector3d log_unit(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Vector3d qv = q.vec();
  const double s = qv.norm();
  if (s < kSmallAngle) {
    if (q.w() > 0.0) {
      // atan2(s, w)/s = (1/w)·(1 − s²/(3w²) + …) for small s.
      return qv * ((1.0 - s * s / (3.0 * q.w() * q.w())) / q.w());
    }
    if (s == 0.0) return Eigen::Vector3d(M_PI, 0.0, 0.0);  // −1: any axis, angle π
  }
  return qv * (std::atan2(s, q.w()) / s);
}

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Quaterniond qp = q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
  return 2.0 * log_unit(qp);
}

Eigen::Quaterniond integrate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body,
                             const Eigen::Vector3d& domega_body, double dt) noexcept {
  return q * exp_pure(0.5 * (omega_body * dt + 0.5 * domega_body * dt * dt));
}

Eigen::Quaterniond same_hemisphere(const Eigen::Quaterniond& q,
                                   const Eigen::Quaterniond& reference) noexcept {
  return q.coeffs().dot(reference.coeffs()) < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

Eigen::Vector4d wxyz(const Eigen::Quaterniond& q) noexcept {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

Eigen::Quaterniond from_wxyz(const Eigen::Vector4d& c) noexcept {
  return Eigen::Quaterniond(c(0), c(1), c(2), c(3));
}

Eigen::Matrix4d left_product_matrix(const Eigen::Quaterniond& q) noexcept {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  Eigen::Matrix4d L;
  L << w, -x, -y, -z,
       x,  w, -z,  y,
       y,  z,  w, -x,
       z, -y,  x,  w;
  return L;
}

Eigen::Matrix4d right_product_matrix(const Eigen::Quaterniond& r) noexcept {
  const double w = r.w(), x = r.x(), y = r.y(), z = r.z();
  Eigen::Matrix4d R;
  R << w, -x, -y, -z,
       x,  w,  z, -y,
       y, -z,  w,  x,
       z,  y, -x,  w;
  return R;
}

Eigen::Quaterniond from_zyx_angles(const Eigen::Vector3d& abc) noexcept {
  return Eigen::Quaterniond(Eigen::AngleAxisd(abc(0), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(abc(1), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(abc(2), Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d zyx_angles(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  // r = Rz(a)Ry(b)Rx(c): r20 = −sin b, r21 = cos b sin c, r22 = cos b cos c, r10 = sin a cos b,
  // r00 = cos a cos b.
  const double cos_b = std::hypot(r(0, 0), r(1, 0));
  const double b = std::atan2(-r(2, 0), cos_b);
  if (cos_b < 1e-9) {  // b = ±π/2: only a − c (b > 0) or a + c (b < 0) is defined; c = 0
    return {std::atan2(-r(0, 1), r(1, 1)), b, 0.0};
  }
  return {std::atan2(r(1, 0), r(0, 0)), b, std::atan2(r(2, 1), r(2, 2))};
}

}  // namespace loadcomp::math
