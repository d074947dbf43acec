#include "loadcomp/estimation/so3.hpp"

#include <cmath>

#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::estimation::so3 {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) noexcept {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Quaterniond exp(const Eigen::Vector3d& phi) noexcept { return math::exp_pure(0.5 * phi); }

Eigen::Vector3d log(const Eigen::Quaterniond& q) noexcept { return math::rotation_vector(q); }

Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi) noexcept {
  const double theta2 = phi.squaredNorm();
  double a = 0.0, b = 0.0;  // (1 − cos θ)/θ², (θ − sin θ)/θ³
  if (theta2 < 1e-8) {
    a = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    b = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Eigen::Matrix3d S = skew(phi);
  return Eigen::Matrix3d::Identity() - a * S + b * S * S;
}

}  // namespace loadcomp::estimation::so3
