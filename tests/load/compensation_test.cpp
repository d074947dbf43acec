#include "loadcomp/load/compensation.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::load {
namespace {

InertialParameters cylinder() {
  return InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
      InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

sim::FtSensorParams exact_sensor(ReadingConvention reading, const Vector6d& offset) {
  sim::FtSensorParams p;
  p.reading = reading;
  p.noise_std.setZero();
  p.resolution.setZero();
  p.offset = offset;
  return p;
}

CompensationParams compensation_params(ReadingConvention reading) {
  CompensationParams p;
  p.load = cylinder();
  p.reading = reading;
  return p;
}

/// The exact motion of the sensor as the estimator would see it.
SensorMotion motion_of(const Compensation& comp, const trajectory::TrajectoryPoint& x) {
  return to_sensor_motion(x.q_base.toRotationMatrix(), x.a_base, x.omega_body, x.domega_body,
                          comp.params().g_base);
}

TEST(Compensation, RecoversTheHumanPushInBothConventions) {
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  const Vector6d offset = (Vector6d() << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02).finished();
  // A 10 N push along +x at the rim of the cylinder's top face.
  const Vector6d push =
      sim::FtSensor::contact_at(Eigen::Vector3d(10.0, 0.0, 0.0), Eigen::Vector3d(-0.0575, 0, 0.056));
  EXPECT_NEAR(push(4), 0.56, 1e-12);  // τ_y = z·f_x
  for (ReadingConvention conv : {ReadingConvention::kSensorOnLoad, ReadingConvention::kLoadOnSensor}) {
    sim::FtSensor sensor(exact_sensor(conv, offset), cylinder());
    CompensationParams p = compensation_params(conv);
    p.offset = offset;
    const Compensation comp(p);
    for (double t = 0.0; t < traj.duration(); t += 0.01) {
      const trajectory::TrajectoryPoint x = traj.at(t);
      const Vector6d reading = sensor.read(x, push);
      const Vector6d nc = comp.non_contact(motion_of(comp, x));
      ASSERT_NEAR((comp.contact(reading, nc) - push).cwiseAbs().maxCoeff(), 0.0, 1e-10);
      ASSERT_NEAR((comp.expected_reading(nc) - sensor.read(x)).cwiseAbs().maxCoeff(), 0.0, 1e-10);
    }
  }
}

TEST(Compensation, SignsAtRest) {
  // At rest upright, a sensor_on_load reading is +m·9.81 on z; a load_on_sensor one −m·9.81.
  trajectory::TrajectoryPoint rest;
  sim::FtSensor a(exact_sensor(ReadingConvention::kSensorOnLoad, Vector6d::Zero()), cylinder());
  sim::FtSensor b(exact_sensor(ReadingConvention::kLoadOnSensor, Vector6d::Zero()), cylinder());
  EXPECT_NEAR(a.read(rest)(2), 1.042 * 9.81, 1e-12);
  EXPECT_NEAR(b.read(rest)(2), -1.042 * 9.81, 1e-12);
  // Pushing the load down by 5 N (environment's force −5 N on z): the sensor then holds it with
  // m·g + 5 N, and the compensation returns the push, −5 N on z.
  const Vector6d down = sim::FtSensor::contact_at(Eigen::Vector3d(0, 0, -5.0), Eigen::Vector3d(0, 0, 0.056));
  EXPECT_NEAR(a.read(rest, down)(2), 1.042 * 9.81 + 5.0, 1e-12);
  const Compensation comp(compensation_params(ReadingConvention::kSensorOnLoad));
  const Vector6d nc = comp.non_contact(motion_of(comp, rest));
  EXPECT_NEAR(comp.contact(a.read(rest, down), nc)(2), -5.0, 1e-12);
}

TEST(Compensation, TareAtAStaticPoseIsThePapersEq30) {
  const trajectory::SinusoidTrajectory traj = trajectory::SinusoidTrajectory::standard();
  const Vector6d bias = (Vector6d() << 0.7, 0.2, -1.1, 0.01, 0.02, -0.03).finished();
  sim::FtSensor raw(exact_sensor(ReadingConvention::kSensorOnLoad, bias), cylinder());
  trajectory::TrajectoryPoint init = traj.at(0.0);
  init.v_base.setZero();
  init.a_base.setZero();
  init.omega_body.setZero();
  init.domega_body.setZero();
  const Vector6d tare = raw.read(init);  // the sensor's own zeroing at the static pose

  Compensation comp(compensation_params(ReadingConvention::kSensorOnLoad));
  comp.set_tared_at(init.q_base.toRotationMatrix());
  const Vector6d F_g_init = comp.pseudo_gravity(init.q_base.toRotationMatrix());
  const Vector6d push =
      sim::FtSensor::contact_at(Eigen::Vector3d(3.0, -4.0, 6.0), Eigen::Vector3d(0.03, 0.02, 0.05));
  for (double t = 0.0; t < 5.0; t += 0.05) {
    const trajectory::TrajectoryPoint x = traj.at(t);
    const Vector6d F_s = raw.read(x, push) - tare;
    const Vector6d F_nc = comp.non_contact(motion_of(comp, x));
    const Vector6d paper = F_s - F_nc + F_g_init;  // Eq. 30 as printed
    ASSERT_NEAR((comp.contact(F_s, F_nc) - push).cwiseAbs().maxCoeff(), 0.0, 1e-10);
    ASSERT_NEAR((paper + push).cwiseAbs().maxCoeff(), 0.0, 1e-10);  // paper's F_c = −push
  }
}

TEST(Compensation, ValidatesAndDoesNotAllocate) {
  CompensationParams p;
  try {
    Compensation c(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("load.mass"), std::string::npos);
  }
  p = compensation_params(ReadingConvention::kSensorOnLoad);
  p.g_base(0) = std::nan("");
  EXPECT_THROW(Compensation{p}, std::invalid_argument);

  const Compensation comp(compensation_params(ReadingConvention::kLoadOnSensor));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Vector6d out;
  test::AllocationCounter c;
  const SensorMotion m = to_sensor_motion(R, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(),
                                          Eigen::Vector3d::Ones(), comp.params().g_base);
  out = comp.contact(Vector6d::Ones(), comp.non_contact(m));
  out += comp.pseudo_gravity(R);
  EXPECT_EQ(c.count(), 0u);
  EXPECT_TRUE(out.allFinite());
}

}  // namespace
}  // namespace loadcomp::load
