// The load on the sensor: rigid (Eq. 28 with contact) and on a compliant mount (oscillates at
// its natural frequency, the residual of the paper's Fig. 6).

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/sim/closed_loop.hpp"  // aluminium_cylinder()
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/payload.hpp"

namespace loadcomp::sim {
namespace {

trajectory::TrajectoryPoint rest_pose() {
  trajectory::TrajectoryPoint s;
  s.p_base = Eigen::Vector3d(0.5, 0.0, 0.4);
  s.q_base = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);  // sensor z down
  return s;
}

TEST(Payload, RigidLoadFeelsEq28MinusTheContact) {
  const load::InertialParameters phi = aluminium_cylinder();
  Payload payload(phi, CompliantMountParams{});
  FtSensorParams sp;
  sp.noise_std.setZero();
  sp.resolution.setZero();
  FtSensor sensor(sp, phi);
  const trajectory::MinimumJerkTrajectory traj = trajectory::MinimumJerkTrajectory::standard();
  const Vector6d env = FtSensor::contact_at(Eigen::Vector3d(1.0, -2.0, 3.0), Eigen::Vector3d(0, 0.05, 0.04));
  for (double t = 0.0; t < traj.duration(); t += 0.01) {
    payload.advance(traj.at(t), env, 0.01);
    ASSERT_LT((payload.sensor_on_load() - (sensor.non_contact(traj.at(t)) - env)).norm(), 1e-12);
    ASSERT_LT((sensor.read(traj.at(t), env) - sensor.read_wrench(t, payload.sensor_on_load())).norm(), 1e-12);
  }
}

TEST(Payload, CompliantMountStartsAtRestAtItsStaticDeflection) {
  CompliantMountParams m;
  m.enabled = true;
  Payload payload(aluminium_cylinder(), m);
  const trajectory::TrajectoryPoint s = rest_pose();
  payload.reset(s);
  Payload rigid(aluminium_cylinder(), CompliantMountParams{});
  rigid.reset(s);
  double dev = 0.0;
  for (int k = 0; k < 5000; ++k) {
    payload.advance(s, Vector6d::Zero(), 2e-4);
    dev = std::max(dev, (payload.sensor_on_load() - rigid.sensor_on_load()).norm());
  }
  std::printf("static deflection %.4f mm; max deviation from the rigid wrench over 1 s %.3g\n",
              1e3 * payload.deflection().norm(), dev);
  EXPECT_NEAR(payload.deflection().z(), 1.042 * 9.81 / (1.042 * std::pow(2 * M_PI * 20.0, 2)),
              1e-15);  // measured 2.6e-17 m
  EXPECT_LT(dev, 1e-10);  // measured 4.3e-13 N
}

TEST(Payload, CompliantMountRingsAtItsNaturalFrequency) {
  CompliantMountParams m;
  m.enabled = true;
  m.frequency = 20.0;
  m.damping_ratio = 0.05;
  Payload payload(aluminium_cylinder(), m);
  const trajectory::TrajectoryPoint s = rest_pose();
  payload.reset(s);
  const double h = 2e-4;
  const double f_rest = payload.sensor_on_load()(2);
  // A 15 ms, 40 N vertical knock through the centre of mass (along the sensor's z axis).
  std::vector<double> fz;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * h;
    Vector6d env = Vector6d::Zero();
    if (t < 0.015) env(2) = 40.0 * std::sin(M_PI * t / 0.015);
    payload.advance(s, env, h);
    fz.push_back(payload.sensor_on_load()(2) - f_rest);
  }
  // Zero crossings after the knock, and the decay of the peaks.
  std::vector<double> crossings, peaks;
  for (std::size_t k = static_cast<std::size_t>(0.05 / h); k + 1 < fz.size(); ++k) {
    if ((fz[k] < 0) != (fz[k + 1] < 0)) crossings.push_back((k + fz[k] / (fz[k] - fz[k + 1])) * h);
    if (k > 0 && fz[k] > fz[k - 1] && fz[k] >= fz[k + 1] && fz[k] > 0) peaks.push_back(fz[k]);
  }
  ASSERT_GT(crossings.size(), 20u);
  const double f = 0.5 * (crossings.size() - 1) / (crossings.back() - crossings.front());
  const int n = static_cast<int>(peaks.size()) - 1;
  const double delta = std::log(peaks.front() / peaks.back()) / n;
  const double zeta = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
  std::printf("ringing: %.3f Hz (expected %.3f), ζ %.4f, first peak %.2f N\n", f,
              20.0 * std::sqrt(1 - 0.05 * 0.05), zeta, peaks.front());
  // Measured: 0.013 Hz and 3.0e-5 off.
  EXPECT_NEAR(f, 20.0 * std::sqrt(1 - 0.05 * 0.05), 0.04);
  EXPECT_NEAR(zeta, 0.05, 1e-4);
}

}  // namespace
}  // namespace loadcomp::sim
