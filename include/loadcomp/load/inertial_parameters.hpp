#pragma once
/// @file Inertial parameters of the load carried by the F/T sensor (paper Sec. IV, Eq. 29).

#include <string>

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"

namespace loadcomp::load {

/// The load's inertial parameter vector about the sensor origin, in sensor axes (Eq. 29):
///   Φ = [m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]   (kg, kg·m, kg·m²).
/// I_s is the inertia tensor about the sensor origin; its off-diagonal entries are tensor
/// entries (I_xy = −Σ m·x·y), as in URDF. With I_c the tensor about the centre of mass c,
///   I_s = I_c + m(‖c‖²·1 − c·cᵀ)   (parallel axis theorem).
///
/// The factories and from_vector() throw std::invalid_argument for a non-positive mass or a
/// physically impossible inertia: I_c not positive definite, or principal moments of I_c that
/// violate the triangle inequality (I₁ + I₂ ≥ I₃, up to a relative tolerance of 1e-9 so that a
/// thin lamina is accepted). A default-constructed object is all zero and invalid (validate()).
class InertialParameters {
 public:
  /// Index of each entry in vector().
  static constexpr int kMass = 0, kFirstMoment = 1, kInertia = 4, kSize = 10;
  static constexpr int kIxx = 4, kIxy = 5, kIxz = 6, kIyy = 7, kIyz = 8, kIzz = 9;

  InertialParameters() = default;

  /// mass (kg), com_sensor (m, sensor axes), inertia about the centre of mass (kg·m², sensor axes).
  static InertialParameters from_com_inertia(double mass, const Eigen::Vector3d& com_sensor,
                                             const Eigen::Matrix3d& inertia_com);
  /// Same, with the inertia already about the sensor origin.
  static InertialParameters from_sensor_inertia(double mass, const Eigen::Vector3d& com_sensor,
                                                const Eigen::Matrix3d& inertia_sensor);
  /// From Φ directly.
  static InertialParameters from_vector(const Vector10d& phi);

  /// Inertia of a solid homogeneous cylinder of the given mass (kg), radius (m) and height (m)
  /// about its centre of mass, axis along z: diag(m(3r²+h²)/12, m(3r²+h²)/12, m r²/2).
  static Eigen::Matrix3d solid_cylinder_inertia(double mass, double radius, double height);

  /// Throws std::invalid_argument naming `field` if the parameters are not physical.
  void validate(const std::string& field = "load") const;

  double mass() const noexcept { return phi_(kMass); }
  Eigen::Vector3d first_moment() const noexcept { return phi_.segment<3>(kFirstMoment); }
  Eigen::Vector3d com() const noexcept { return phi_.segment<3>(kFirstMoment) / phi_(kMass); }
  Eigen::Matrix3d inertia_sensor() const noexcept { return inertia_matrix(phi_); }
  Eigen::Matrix3d inertia_com() const noexcept;
  const Vector10d& vector() const noexcept { return phi_; }

  /// The symmetric tensor of Φ's last six entries.
  /// m(‖c‖²·1 − c·cᵀ): I_sensor = I_com + parallel_axis(m, c) (Steiner).
  static Eigen::Matrix3d parallel_axis(double mass, const Eigen::Vector3d& c) noexcept;
  static Eigen::Matrix3d inertia_matrix(const Vector10d& phi) noexcept;

 private:
  explicit InertialParameters(const Vector10d& phi) : phi_(phi) {}
  Vector10d phi_ = Vector10d::Zero();
};

}  // namespace loadcomp::load
