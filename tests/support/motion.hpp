#pragma once
/// @file The exact motion of a trajectory point as a MotionEstimate, for tests of the blocks that
/// consume one (the contact estimator) without a differentiator in front.

#include "loadcomp/core/motion.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::test {

/// The point's exact derivatives with small σ (0.01 m/s², 1e-4 rad/s, 1e-2 rad/s² per axis).
inline MotionEstimate exact_motion(const trajectory::TrajectoryPoint& x) {
  MotionEstimate d;
  d.q_base_sensor = x.q_base;
  d.v_base_sensor = x.v_base;
  d.a_base_sensor = x.a_base;
  d.omega_sensor = x.omega_body;
  d.domega_sensor = x.domega_body;
  d.a_base_sensor_std.setConstant(0.01);
  d.omega_sensor_std.setConstant(1e-4);
  d.domega_sensor_std.setConstant(1e-2);
  return d;
}

}  // namespace loadcomp::test
