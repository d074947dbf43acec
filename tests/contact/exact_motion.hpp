#pragma once
// The motion estimate a perfect pose differentiator would give for a trajectory point.

#include "loadcomp/core/motion.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::contact {

/// The true motion of x as a MotionEstimate, with σ = a_std, omega_std, domega_std on every axis.
inline MotionEstimate exact_motion(const trajectory::TrajectoryPoint& x, double a_std = 0.0,
                                   double omega_std = 0.0, double domega_std = 0.0) {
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

}  // namespace loadcomp::contact
