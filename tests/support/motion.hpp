#pragma once
/// @file The exact motion of a trajectory point as a MotionEstimate, for tests of the blocks that
/// consume one (the contact estimator) without a differentiator in front.

#include "loadcomp/core/motion.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::test {

/// The point's exact derivatives with σ = a_std, omega_std, domega_std on every axis (by default
/// small: 0.01 m/s², 1e-4 rad/s, 1e-2 rad/s²).
inline MotionEstimate exact_motion(const trajectory::TrajectoryPoint& x, double a_std = 0.01,
                                   double omega_std = 1e-4, double domega_std = 1e-2) {
  MotionEstimate d;
  d.q_base_sensor = x.q_base;
  d.v_base_sensor = x.v_base;
  d.a_base_sensor = x.a_base;
  d.omega_sensor = x.omega_body;
  d.domega_sensor = x.domega_body;
  d.a_base_sensor_std.setConstant(a_std);
  d.omega_sensor_std.setConstant(omega_std);
  d.domega_sensor_std.setConstant(domega_std);
  return d;
}

}  // namespace loadcomp::test
