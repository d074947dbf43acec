#include "loadcomp/load/inertial_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::load {
namespace {

Vector10d make_phi(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I_s) {
  Vector10d phi;
  phi << mass, mass * com, I_s(0, 0), I_s(0, 1), I_s(0, 2), I_s(1, 1), I_s(1, 2), I_s(2, 2);
  return phi;
}

}  // namespace

Eigen::Matrix3d InertialParameters::inertia_matrix(const Vector10d& phi) noexcept {
  Eigen::Matrix3d I;
  I << phi(kIxx), phi(kIxy), phi(kIxz),  //
      phi(kIxy), phi(kIyy), phi(kIyz),   //
      phi(kIxz), phi(kIyz), phi(kIzz);
  return I;
}

Eigen::Matrix3d InertialParameters::inertia_com() const noexcept {
  return inertia_sensor() - parallel_axis(mass(), com());
}

void InertialParameters::validate(const std::string& field) const {
  require_finite(phi_, field);
  require(phi_(kMass) > 0.0, field + ".mass", "must be positive");
  const Eigen::Matrix3d I_c = inertia_com();
  const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(
                                        I_c, Eigen::EigenvaluesOnly)
                                        .eigenvalues();  // ascending
  std::ostringstream moments;
  moments << "principal moments about the centre of mass [" << principal.transpose() << "] kg*m^2";
  require(principal(0) > 0.0, field + ".inertia",
                "must be positive definite about the centre of mass (" + moments.str() + ")");
  const double tolerance = 1e-9 * principal.sum();
  require(principal(0) + principal(1) >= principal(2) - tolerance, field + ".inertia",
                "violates the triangle inequality I1 + I2 >= I3 (" + moments.str() + ")");
}

InertialParameters InertialParameters::from_com_inertia(double mass,
                                                        const Eigen::Vector3d& com_sensor,
                                                        const Eigen::Matrix3d& inertia_com) {
  require_positive(mass, "load.mass");
  require_finite(com_sensor, "load.com");
  require_finite(inertia_com, "load.inertia_com");
  require((inertia_com - inertia_com.transpose()).cwiseAbs().maxCoeff() <=
                    1e-12 * std::max(1.0, inertia_com.cwiseAbs().maxCoeff()),
                "load.inertia_com", "must be symmetric");
  const InertialParameters p(
      make_phi(mass, com_sensor, inertia_com + parallel_axis(mass, com_sensor)));
  p.validate("load");
  return p;
}

InertialParameters InertialParameters::from_sensor_inertia(double mass,
                                                           const Eigen::Vector3d& com_sensor,
                                                           const Eigen::Matrix3d& inertia_sensor) {
  require_positive(mass, "load.mass");
  require_finite(com_sensor, "load.com");
  require_finite(inertia_sensor, "load.inertia_sensor");
  require((inertia_sensor - inertia_sensor.transpose()).cwiseAbs().maxCoeff() <=
                    1e-12 * std::max(1.0, inertia_sensor.cwiseAbs().maxCoeff()),
                "load.inertia_sensor", "must be symmetric");
  const InertialParameters p(make_phi(mass, com_sensor, inertia_sensor));
  p.validate("load");
  return p;
}

InertialParameters InertialParameters::from_vector(const Vector10d& phi) {
  const InertialParameters p(phi);
  p.validate("load");
  return p;
}

Eigen::Matrix3d InertialParameters::solid_cylinder_inertia(double mass, double radius,
                                                           double height) {
  require_positive(mass, "mass");
  require_positive(radius, "radius");
  require_positive(height, "height");
  const double transverse = mass * (3.0 * radius * radius + height * height) / 12.0;
  return Eigen::Vector3d(transverse, transverse, 0.5 * mass * radius * radius).asDiagonal();
}

Eigen::Matrix3d InertialParameters::parallel_axis(double mass, const Eigen::Vector3d& c) noexcept {
  return mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

}  // namespace loadcomp::load
