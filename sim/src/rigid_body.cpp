#include "loadcomp/sim/rigid_body.hpp"

namespace loadcomp::sim {

RigidBody RigidBody::of(const load::InertialParameters& load) {
  return {load.mass(), load.com(), load.inertia_com()};
}

Vector6d newton_euler_wrench(const RigidBody& body, const Eigen::Vector3d& a_sensor,
                             const Eigen::Vector3d& omega_sensor,
                             const Eigen::Vector3d& domega_sensor,
                             const Eigen::Vector3d& g_sensor) noexcept {
  const Eigen::Vector3d& c = body.com_sensor;
  const Eigen::Vector3d& w = omega_sensor;
  const Eigen::Vector3d a_com = a_sensor + domega_sensor.cross(c) + w.cross(w.cross(c));
  const Eigen::Vector3d f = body.mass * (a_com - g_sensor);
  const Eigen::Vector3d tau_com = body.inertia_com * domega_sensor + w.cross(body.inertia_com * w);
  Vector6d wrench;
  wrench << f, tau_com + c.cross(f);
  return wrench;
}

}  // namespace loadcomp::sim
