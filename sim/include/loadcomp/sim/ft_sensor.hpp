#pragma once
/// @file A simulated 6-axis F/T sensor carrying a load: the twin of a real sensor for tests.

#include <cstdint>

#include <Eigen/Core>

#include "loadcomp/load/compensation.hpp"
#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/sim/rigid_body.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

struct FtSensorParams {
  load::ReadingConvention reading = load::ReadingConvention::kSensorOnLoad;
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s²
  /// σ of white Gaussian noise per component (N ×3, N·m ×3).
  Vector6d noise_std = (Vector6d() << 0.03, 0.03, 0.03, 8e-4, 8e-4, 8e-4).finished();
  /// Quantisation step (N, N·m); 0 disables. Default: ATI Mini45 (1/16 N, 1/752 N·m).
  Vector6d resolution =
      (Vector6d() << 1.0 / 16, 1.0 / 16, 1.0 / 16, 1.0 / 752, 1.0 / 752, 1.0 / 752).finished();
  Vector6d offset = Vector6d::Zero();  ///< F_o added to every reading (reading sign)
  /// N/s ×3, N·m/s ×3: slow linear drift of the offset, F_o(t) = offset + offset_drift·t.
  Vector6d offset_drift = Vector6d::Zero();
  /// Readings are clamped to ±range. Default: ATI Mini45 (±145 N x, y, ±290 N z, ±5 N·m).
  Vector6d range = (Vector6d() << 145.0, 145.0, 290.0, 5.0, 5.0, 5.0).finished();
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// reading = clamp(quantise(s·W_sl + F_o(t) + n), ±range), with W_sl = F_nc(true motion) − W_env
/// the wrench the sensor applies to the load (Newton–Euler: W_sl + W_env = F_nc, Eq. 28, computed
/// by the simulator's own newton_euler_wrench, not by the controller's load::non_contact_wrench),
/// s = reading_sign(reading), n the noise (a RandomStream seeded with `seed`, fx … tz in order).
/// The true motion is the TrajectoryPoint's (a_s = Rᵀa_base, g_s = Rᵀg_base, ω, ω̇ in sensor
/// axes).
class FtSensor {
 public:
  using Params = FtSensorParams;

  /// Validates params and load; throws std::invalid_argument naming the field.
  FtSensor(const Params& params, const load::InertialParameters& load);

  /// contact_sensor: the wrench the environment applies to the load, at the sensor origin, in
  /// sensor axes (N, N·m), see contact_at().
  Vector6d read(const trajectory::TrajectoryPoint& motion, const Vector6d& contact_sensor = Vector6d::Zero());
  /// The same from W_sl directly (the wrench the sensor applies to the load, sensor origin and
  /// axes), e.g. the spring force of a CompliantMount, at time t (s, for the drift).
  Vector6d read_wrench(double t, const Vector6d& sensor_on_load);
  /// The exact non-contact wrench F_nc (Eq. 28) for this motion (newton_euler_wrench).
  Vector6d non_contact(const trajectory::TrajectoryPoint& motion) const;
  /// True when the last read() clamped a component.
  bool saturated() const noexcept { return saturated_; }

  /// A force f (sensor axes, N) applied at point p (sensor frame, m), moved to the sensor
  /// origin: [f; p × f].
  static Vector6d contact_at(const Eigen::Vector3d& force_sensor,
                             const Eigen::Vector3d& point_sensor);

 private:
  Params params_;
  RigidBody body_;
  RandomStream rng_;
  bool saturated_ = false;
};

}  // namespace loadcomp::sim
