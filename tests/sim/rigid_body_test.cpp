// The simulator's Newton–Euler model of the load against the controller's regressor form
// (load::non_contact_wrench, Eq. 28) and against the rate of change of the body's momentum.

#include "loadcomp/sim/rigid_body.hpp"

#include <algorithm>
#include <cstdio>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "loadcomp/load/regressor.hpp"
#include "loadcomp/sim/random.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {
namespace {

/// A body of 0.5–50 kg with its centre of mass up to 0.2 m from the origin and a random inertia:
/// the second moments σ of its mass about the centre (m², 1e-4…1e-2 along random principal
/// axes) give I_c = R·diag(m(σ_y + σ_z), m(σ_x + σ_z), m(σ_x + σ_y))·Rᵀ, always physical.
RigidBody random_body(RandomStream& rng) {
  RigidBody b;
  b.mass = rng.uniform(0.5, 50.0);
  b.com_sensor = rng.uniform_vector<3>(-0.2, 0.2);
  const Eigen::Vector3d s = rng.uniform_vector<3>(1e-4, 1e-2);
  const Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d(rng.normal_vector<4>()).normalized())
                                .toRotationMatrix();
  const Eigen::Vector3d principal(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
  b.inertia_com = R * (b.mass * principal).asDiagonal() * R.transpose();
  return b;
}

TEST(RigidBody, AgreesWithTheRegressorFormOnRandomMotions) {
  RandomStream rng(2024);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const RigidBody body = random_body(rng);
    load::SensorMotion m;
    m.a_sensor = rng.uniform_vector<3>(-20.0, 20.0);         // m/s²
    m.omega_sensor = rng.uniform_vector<3>(-3.0, 3.0);       // rad/s
    m.domega_sensor = rng.uniform_vector<3>(-30.0, 30.0);    // rad/s²
    m.g_sensor = 9.81 * Eigen::Vector3d(rng.normal_vector<3>()).normalized();
    const Vector6d twin = newton_euler_wrench(body, m.a_sensor, m.omega_sensor, m.domega_sensor,
                                              m.g_sensor);
    const Vector6d regressor = load::non_contact_wrench(
        m, load::InertialParameters::from_com_inertia(body.mass, body.com_sensor,
                                                      body.inertia_com).vector());
    worst = std::max(worst, (twin - regressor).norm() / twin.norm());
  }
  std::printf("largest ‖Newton–Euler − Eq. 28‖ / ‖wrench‖, 20000 random bodies and motions: %.3g\n",
              worst);
  EXPECT_LT(worst, 1e-14);  // measured 1.3e-15
}

TEST(RigidBody, AtRestTheSupportHoldsTheWeightAtTheCentreOfMass) {
  RandomStream rng(5);
  const RigidBody body = random_body(rng);
  const Eigen::Vector3d g(0.0, -9.81, 0.0), zero = Eigen::Vector3d::Zero();
  const Vector6d w = newton_euler_wrench(body, zero, zero, zero, g);
  EXPECT_EQ(w.head<3>(), -body.mass * g);
  EXPECT_LT((w.tail<3>() - body.com_sensor.cross(-body.mass * g)).norm(), 1e-14);
}

// The support wrench is what changes the momentum of the body besides gravity: with P = m·v_c
// and H_O = r_c × m·v_c + R·I_c·Rᵀ·ω_base about the base origin O,
//   f = dP/dt − m·g,   τ_O = dH_O/dt − r_c × m·g,   and at the sensor origin τ = τ_O − p × f,
// with dP/dt and dH_O/dt by central differences along an analytic trajectory.
TEST(RigidBody, IsTheRateOfChangeOfMomentum) {
  RandomStream rng(9);
  const RigidBody body = random_body(rng);
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  const Eigen::Vector3d g_base(0.0, 0.0, -9.81);
  struct Momentum {
    Eigen::Vector3d linear, angular;
  };
  auto momentum = [&](double t) {
    const trajectory::TrajectoryPoint x = traj.at(t);
    const Eigen::Matrix3d R = x.q_base.toRotationMatrix();
    const Eigen::Vector3d r_c = x.p_base + R * body.com_sensor;
    const Eigen::Vector3d v_c = x.v_base + R * x.omega_body.cross(body.com_sensor);
    const Eigen::Vector3d linear = body.mass * v_c;
    return Momentum{linear, r_c.cross(linear) + R * body.inertia_com * x.omega_body};
  };
  const double h = 1e-4;
  double worst = 0.0;
  for (double t = 0.5; t < traj.duration() - 0.5; t += 0.37) {
    const trajectory::TrajectoryPoint x = traj.at(t);
    const Eigen::Matrix3d R = x.q_base.toRotationMatrix();
    const Momentum plus = momentum(t + h), minus = momentum(t - h);
    const Eigen::Vector3d r_c = x.p_base + R * body.com_sensor;
    const Eigen::Vector3d f_base = (plus.linear - minus.linear) / (2 * h) - body.mass * g_base;
    const Eigen::Vector3d tau_o = (plus.angular - minus.angular) / (2 * h) -
                                  r_c.cross(body.mass * g_base);
    Vector6d expected;
    expected << R.transpose() * f_base, R.transpose() * (tau_o - x.p_base.cross(f_base));
    const Vector6d w = newton_euler_wrench(body, R.transpose() * x.a_base, x.omega_body,
                                           x.domega_body, R.transpose() * g_base);
    worst = std::max(worst, (w - expected).norm() / w.norm());
  }
  std::printf("largest ‖Newton–Euler − d(momentum)/dt‖ / ‖wrench‖: %.3g\n", worst);
  EXPECT_LT(worst, 1e-7);  // measured 3.1e-8 (the differences' truncation, h = 0.1 ms)
}

}  // namespace
}  // namespace loadcomp::sim
