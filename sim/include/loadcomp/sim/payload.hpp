#pragma once
/// @file The load carried by the F/T sensor, rigidly or on a compliant mount, pushed by the
/// environment: what the sensor feels (Newton–Euler of the load, Eq. 28 with contact).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/sim/rigid_body.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

/// A 6-DOF spring–damper between the sensor flange and the load: the structural flexibility
/// behind the residual oscillations of the paper's Fig. 6. Disabled by default (rigid load).
struct CompliantMountParams {
  bool enabled = false;
  double frequency = 20.0;             ///< Hz, translation: k = m·(2πf)², per sensor axis
  double rotational_frequency = 30.0;  ///< Hz, rotation: k_i = I_ii·(2πf)², I about the sensor origin
  double damping_ratio = 0.05;         ///< ζ of every axis: d = 2ζ·√(k·m) (or √(k_i·I_ii))

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The load frame L coincides with the sensor frame S when the mount is relaxed; Φ is given
/// about L's origin in L axes. Wrenches are [f; τ].
///
/// Rigid (mount disabled): L = S and the wrench the sensor applies to the load is
///   W_sl = F_nc(sensor motion) − W_env                       (Eq. 28 with contact).
/// Compliant: the load is a free rigid body (p_L, q_L, v_L in base, ω_L in L axes) on a spring
/// with deflection δp = R_Sᵀ(p_L − p_S), δθ = rotation_vector(q_S⁻¹ ⊗ q_L) (S axes) and
///   f = −K_t·δp − D_t·δṗ,   τ = −K_r·δθ − D_r·(R_SL·ω_L − ω_S)   (on the load, at L, S axes),
///   M·[a_L; ω̇_L] = R_LS·[f; τ] + W_env − b(ω_L, g_L)           (Newton–Euler in L axes),
/// with M the 6×6 spatial inertia and b the velocity and gravity terms, both from the
/// simulator's own Newton–Euler (newton_euler_wrench, the Eq. 28 wrench; never the controller's
/// load::non_contact_wrench). The
/// sensor then reads the spring: W_sl = [f; τ + δp × f] at the sensor origin in S axes.
/// Integration: semi-implicit Euler per advance() (use h ≲ 0.5 ms). reset() starts the load at
/// rest at the static deflection under gravity, so a robot at rest sees no oscillation.
/// W_env is the environment's wrench on the load at L's origin in L axes (≈ sensor origin and
/// axes: the deflection is sub-millimetre).
class Payload {
 public:
  /// Validates; throws std::invalid_argument naming the field.
  Payload(const load::InertialParameters& load, const CompliantMountParams& mount,
          const Eigen::Vector3d& g_base = Eigen::Vector3d(0.0, 0.0, -9.81));

  /// The sensor is at this motion (normally at rest); the load at its static deflection.
  void reset(const trajectory::TrajectoryPoint& sensor);
  /// Advances h seconds; `sensor` is the sensor motion at the END of the step, env the
  /// environment's wrench on the load over it.
  void advance(const trajectory::TrajectoryPoint& sensor, const Vector6d& env_load, double h);

  /// W_sl at the sensor origin in sensor axes, at the last advance()/reset().
  const Vector6d& sensor_on_load() const noexcept { return sensor_on_load_; }
  /// A wrench on the load at L's origin in L axes, moved to the sensor origin in sensor axes.
  Vector6d load_to_sensor(const Vector6d& w_load) const;
  /// The load frame's orientation in the base frame (the sensor's when rigid).
  const Eigen::Quaterniond& q_base_load() const noexcept { return q_L_; }
  /// δp (m, S axes) and δθ (rad, S axes); zero when rigid.
  Eigen::Vector3d deflection() const;
  Eigen::Vector3d angular_deflection() const;

 private:
  Vector6d spring_wrench(const trajectory::TrajectoryPoint& s) const;  ///< [f; τ] on the load, S axes, at L

  RigidBody body_;
  CompliantMountParams mount_;
  Eigen::Vector3d g_base_;
  Matrix6d M_inv_ = Matrix6d::Identity();
  Vector6d k_ = Vector6d::Zero(), d_ = Vector6d::Zero();
  trajectory::TrajectoryPoint sensor_;
  Eigen::Vector3d p_L_ = Eigen::Vector3d::Zero(), v_L_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_L_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_L_ = Eigen::Vector3d::Zero();
  Vector6d env_ = Vector6d::Zero();
  Vector6d sensor_on_load_ = Vector6d::Zero();
};

}  // namespace loadcomp::sim
