#pragma once
/// @file The non-contact wrench of the load and its regressor (paper Sec. IV, Eq. 28–29, 31).

#include <Eigen/Core>

#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/core/motion.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::load {

/// The motion of the sensor frame and gravity, all in sensor axes.
struct SensorMotion {
  Eigen::Vector3d a_sensor = Eigen::Vector3d::Zero();       ///< m/s², acceleration of the origin
  Eigen::Vector3d omega_sensor = Eigen::Vector3d::Zero();   ///< rad/s, relative to the base
  Eigen::Vector3d domega_sensor = Eigen::Vector3d::Zero();  ///< rad/s²
  Eigen::Vector3d g_sensor = Eigen::Vector3d::Zero();       ///< m/s², gravity (≈ 9.81 downwards)
};

/// Builds a SensorMotion from base-axis linear quantities: a_s = R_base_sensorᵀ·a_base,
/// g_s = R_base_sensorᵀ·g_base; ω, ω̇ are already in sensor axes.
SensorMotion to_sensor_motion(const Eigen::Matrix3d& R_base_sensor,
                              const Eigen::Vector3d& a_base_sensor,
                              const Eigen::Vector3d& omega_sensor,
                              const Eigen::Vector3d& domega_sensor,
                              const Eigen::Vector3d& g_base) noexcept;
/// The same from an estimate: R_base_sensor = estimate.q_base_sensor.
SensorMotion to_sensor_motion(const MotionEstimate& estimate, const Eigen::Vector3d& g_base) noexcept;

using Regressor = Eigen::Matrix<double, 6, 10>;
/// ∂F_nc/∂Θ with Θ = [a_s, ω_s, ω̇_s, Φ] (3 + 3 + 3 + 10 = 19, Eq. 31).
using NonContactJacobian = Eigen::Matrix<double, 6, 19>;
/// Offsets of each block of Θ.
inline constexpr int kThetaA = 0, kThetaOmega = 3, kThetaDomega = 6, kThetaPhi = 9, kThetaSize = 19;

/// Eq. 28: the wrench [f; τ] that the SENSOR applies to the load, at the sensor origin, in
/// sensor axes, for a load moving with the sensor and no contact (at rest f = −m·g_s):
///   f = m(a − g) + ω̇ × m c + ω × (ω × m c),
///   τ = I_s ω̇ + ω × I_s ω + m c × (a − g).
/// N, N·m. Real-time safe.
Vector6d non_contact_wrench(const SensorMotion& motion, const Vector10d& phi) noexcept;

/// Eq. 29: the 6×10 matrix V_s with F_nc = V_s(a, ω, ω̇, g)·Φ. With h = m c, and
/// L(w) the 3×6 matrix with I·w = L(w)·[I_xx I_xy I_xz I_yy I_yz I_zz]ᵀ:
///   V_s = [ a − g   [ω̇]× + [ω]×[ω]×   0
///           0       −[a − g]×          L(ω̇) + [ω]× L(ω) ].
/// Real-time safe.
Regressor regressor(const SensorMotion& motion) noexcept;

/// ∂F_nc/∂Θ (6×19) at the given motion and Φ, analytic; gravity is taken as exact:
///   ∂f/∂a = m·1,        ∂f/∂ω = ω hᵀ + (ω·h)·1 − 2 h ωᵀ,   ∂f/∂ω̇ = −[h]×,
///   ∂τ/∂a = [h]×,       ∂τ/∂ω = [ω]× I_s − [I_s ω]×,       ∂τ/∂ω̇ = I_s,
///   ∂F/∂Φ = V_s.
/// Real-time safe.
NonContactJacobian non_contact_jacobian(const SensorMotion& motion, const Vector10d& phi) noexcept;

/// What the F/T sensor reports.
enum class ReadingConvention {
  kSensorOnLoad,  ///< the wrench the sensor applies to the load (Eq. 28's sign: +m·9.81 up at rest)
  kLoadOnSensor,  ///< the wrench the load applies to the sensor (the opposite sign)
};

/// +1 for kSensorOnLoad, −1 for kLoadOnSensor.
constexpr double reading_sign(ReadingConvention c) noexcept {
  return c == ReadingConvention::kSensorOnLoad ? 1.0 : -1.0;
}

/// The unknowns: x = [Φ (10); F_o (6)].
inline constexpr int kIdentPhi = 0, kIdentOffset = 10, kIdentSize = 16;
using IdentVector = Eigen::Matrix<double, kIdentSize, 1>;
using IdentMatrix = Eigen::Matrix<double, kIdentSize, kIdentSize>;
/// One sample's rows of the stacked regressor: A = [s·V_s, I₆] (6×16).
using IdentRegressor = Eigen::Matrix<double, 6, kIdentSize>;

/// The reading model r = s·V_s(a, ω, ω̇, g)·Φ + F_o (+ noise), s = reading_sign (Eq. 29–30),
/// as rows of a linear regression in x = [Φ; F_o]. Real-time safe.
IdentRegressor identification_regressor(const SensorMotion& motion, ReadingConvention reading) noexcept;

}  // namespace loadcomp::load
