#include "loadcomp/load/regressor.hpp"

#include <gtest/gtest.h>

#include "loadcomp/sim/random.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::load {
namespace {

Eigen::Vector3d random_vector(sim::RandomStream& rng, double scale) {
  return rng.uniform_vector<3>(-scale, scale);
}

SensorMotion random_motion(sim::RandomStream& rng) {
  SensorMotion m;
  m.a_sensor = random_vector(rng, 5.0);
  m.omega_sensor = random_vector(rng, 3.0);
  m.domega_sensor = random_vector(rng, 10.0);
  m.g_sensor = random_vector(rng, 1.0).normalized() * 9.81;
  return m;
}

InertialParameters random_load(sim::RandomStream& rng) {
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(Eigen::Vector4d(random_vector(rng, 1.0).homogeneous()).normalized())
          .toRotationMatrix();
  // Principal moments of a box with random sides: always physical.
  const double m = rng.uniform(0.2, 3.0), a = 0.1 * rng.uniform(0.2, 3.0),
               b = 0.1 * rng.uniform(0.2, 3.0), c = 0.1 * rng.uniform(0.2, 3.0);
  const Eigen::Vector3d principal(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12,
                                  m * (a * a + b * b) / 12);
  const Eigen::Matrix3d I_c = R * principal.asDiagonal() * R.transpose();
  return InertialParameters::from_com_inertia(m, random_vector(rng, 0.1),
                                              0.5 * (I_c + I_c.transpose()));
}

/// Independent Newton–Euler about the centre of mass, then moved to the sensor origin.
/// Returns the wrench the sensor applies to the load (no contact).
Vector6d newton_euler(const SensorMotion& s, const InertialParameters& load) {
  const double m = load.mass();
  const Eigen::Vector3d c = load.com();
  const Eigen::Matrix3d I_c = load.inertia_com();
  const Eigen::Vector3d& w = s.omega_sensor;
  const Eigen::Vector3d& dw = s.domega_sensor;
  const Eigen::Vector3d a_c = s.a_sensor + dw.cross(c) + w.cross(w.cross(c));
  const Eigen::Vector3d f = m * (a_c - s.g_sensor);
  const Eigen::Vector3d tau_c = I_c * dw + w.cross(I_c * w);
  Vector6d F;
  F << f, tau_c + c.cross(f);
  return F;
}

TEST(Regressor, LinearFormEqualsDirectFormAndNewtonEuler) {
  sim::RandomStream rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const SensorMotion s = random_motion(rng);
    const InertialParameters load = random_load(rng);
    const Vector6d direct = non_contact_wrench(s, load.vector());
    const Vector6d linear = regressor(s) * load.vector();
    const Vector6d reference = newton_euler(s, load);
    EXPECT_NEAR((direct - linear).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    EXPECT_NEAR((direct - reference).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  }
}

TEST(Regressor, SignAtRestIsTheSensorPushingTheLoadUp) {
  const InertialParameters load = InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
      InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
  SensorMotion s;
  s.g_sensor = Eigen::Vector3d(0.0, 0.0, -9.81);
  const Vector6d F = non_contact_wrench(s, load.vector());
  EXPECT_NEAR(F(2), 1.042 * 9.81, 1e-12);  // f_nc = −m·g_s
  EXPECT_NEAR(F.tail<3>().norm(), 0.0, 1e-12);  // com on the axis of gravity
  // Tilted so that gravity has an x component: τ = −m c × g.
  s.g_sensor = Eigen::Vector3d(9.81, 0.0, 0.0);
  const Vector6d G = non_contact_wrench(s, load.vector());
  EXPECT_NEAR((G.tail<3>() - (-1.042 * Eigen::Vector3d(0, 0, 0.038).cross(s.g_sensor))).norm(),
              0.0, 1e-12);
}

TEST(Regressor, JacobianMatchesCentralDifferences) {
  sim::RandomStream rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const SensorMotion s = random_motion(rng);
    const Vector10d phi = random_load(rng).vector();
    const NonContactJacobian J = non_contact_jacobian(s, phi);
    Eigen::Matrix<double, 19, 1> theta;
    theta << s.a_sensor, s.omega_sensor, s.domega_sensor, phi;
    auto eval = [&](const Eigen::Matrix<double, 19, 1>& th) {
      SensorMotion m = s;
      m.a_sensor = th.segment<3>(kThetaA);
      m.omega_sensor = th.segment<3>(kThetaOmega);
      m.domega_sensor = th.segment<3>(kThetaDomega);
      return non_contact_wrench(m, th.segment<10>(kThetaPhi));
    };
    NonContactJacobian numeric;
    for (int j = 0; j < kThetaSize; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(theta(j)));
      Eigen::Matrix<double, 19, 1> plus = theta, minus = theta;
      plus(j) += h;
      minus(j) -= h;
      numeric.col(j) = (eval(plus) - eval(minus)) / (2 * h);
    }
    // Central differences, h = 1e-6: measured ≤ 2.6e-9 over the trials.
    EXPECT_NEAR((J - numeric).cwiseAbs().maxCoeff(), 0.0, 8e-9) << "trial " << trial;
  }
}

TEST(Regressor, DoesNotAllocate) {
  sim::RandomStream rng(3);
  const SensorMotion s = random_motion(rng);
  const Vector10d phi = random_load(rng).vector();
  Vector6d F;
  NonContactJacobian J;
  test::AllocationCounter c;
  F = non_contact_wrench(s, phi);
  F += regressor(s) * phi;
  J = non_contact_jacobian(s, phi);
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(F.allFinite() && J.allFinite());
}

TEST(ToSensorMotion, RotatesBaseVectorsIntoSensorAxes) {
  // R_base_sensor = Rot(z, 90°): the sensor's x axis is the base's y axis, its y the base's −x.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const SensorMotion m = to_sensor_motion(R, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 2.0, -9.81));
  EXPECT_LT((m.a_sensor - Eigen::Vector3d(0.0, -1.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((m.g_sensor - Eigen::Vector3d(2.0, 0.0, -9.81)).norm(), 1e-15);
}

}  // namespace
}  // namespace loadcomp::load
