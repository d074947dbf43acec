#pragma once
/// @file The simulator's own rigid-body dynamics of the load: Newton–Euler about the centre of
/// mass, written apart from load::non_contact_wrench (the regressor form that the controller
/// uses), so that the simulated sensor does not check the code with itself.

#include <Eigen/Core>

#include "loadcomp/core/types.hpp"
#include "loadcomp/load/inertial_parameters.hpp"

namespace loadcomp::sim {

/// A rigid body by its physical parameters, in the frame it moves with (the sensor frame S).
struct RigidBody {
  double mass = 0.0;                                           ///< kg
  Eigen::Vector3d com_sensor = Eigen::Vector3d::Zero();        ///< m, centre of mass c in S
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();       ///< kg·m², I_c about c, S axes

  /// m, c and I_c of a load (its mass(), com() and inertia_com()).
  static RigidBody of(const load::InertialParameters& load);
};

/// The wrench [f; τ] that the supports (the sensor, and the environment if any) apply to the body,
/// at the origin of S, in S axes (N, N·m), when S moves with
///   a_sensor   (m/s², the acceleration of S's origin), omega_sensor (rad/s), domega_sensor
///   (rad/s²) and gravity g_sensor (m/s²), all in S axes:
///   a_c = a_s + ω̇ × c + ω × (ω × c)     the acceleration of the centre of mass,
///   f   = m·(a_c − g)                    Newton: f + m·g = m·a_c,
///   τ_c = I_c·ω̇ + ω × (I_c·ω)           Euler, about the centre of mass (I_c fixed in S),
///   τ   = τ_c + c × f                    the same wrench with its moment about S's origin.
/// Real-time safe.
Vector6d newton_euler_wrench(const RigidBody& body, const Eigen::Vector3d& a_sensor,
                             const Eigen::Vector3d& omega_sensor,
                             const Eigen::Vector3d& domega_sensor,
                             const Eigen::Vector3d& g_sensor) noexcept;

}  // namespace loadcomp::sim
