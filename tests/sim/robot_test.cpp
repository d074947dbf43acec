// The simulated stiff position loop: step response against the closed form, consistency of the
// reported derivatives, and the reported pose (frames, noise, quaternion sign).

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/sim/robot.hpp"

namespace loadcomp::sim {
namespace {

constexpr double kH = 2e-4;  // s, the ClosedLoop default substep (500 Hz / 10)

/// Response of λ²/(s+λ)² to a unit ramp: R(t) = t − 2/λ + (t + 2/λ)e^{−λt}, 0 for t < 0.
double ramp_response(double t, double l) {
  return t <= 0.0 ? 0.0 : t - 2.0 / l + (t + 2.0 / l) * std::exp(-l * t);
}

TEST(Robot, PositionStepResponseIsTheCriticallyDampedLagExactly) {
  RobotParams p;
  Robot robot(p);
  robot.reset(Pose{});
  const double l = 2.0 * M_PI * p.bandwidth, step = 0.01;
  Pose ref;
  ref.p = Eigen::Vector3d(step, -2.0 * step, 0.0);
  double max_err = 0.0, overshoot = 0.0, t90 = -1.0;
  for (int k = 1; k <= 2500; ++k) {  // 0.5 s
    robot.step(ref, kH);
    const double t = k * kH;
    // The reference ramps over the first substep (first-order hold): R(t) − R(t − h), over h.
    const double expected = step * (ramp_response(t, l) - ramp_response(t - kH, l)) / kH;
    max_err = std::max(max_err, std::abs(robot.motion().p_base.x() - expected));
    overshoot = std::max(overshoot, robot.motion().p_base.x() - step);
    if (t90 < 0 && robot.motion().p_base.x() >= 0.9 * step) t90 = t;
    ASSERT_NEAR(robot.motion().p_base.y(), -2.0 * robot.motion().p_base.x(), 1e-15);
  }
  std::printf("step: max error %.3g m, overshoot %.3g m, 90 %% at %.4f s (3.89/λ = %.4f)\n", max_err,
              overshoot, t90, 3.89 / l);
  EXPECT_LT(max_err, 1e-12);
  EXPECT_LE(overshoot, 1e-15);
  EXPECT_NEAR(t90, 3.89 / l, 2 * kH);
  EXPECT_NEAR(robot.motion().p_base.x(), step, 1e-14);  // unit DC gain (measured 3.5e-17)
}

TEST(Robot, ReportedDerivativesAreThoseOfTheIntegratedMotion) {
  Robot robot(RobotParams{});
  robot.reset(Pose{});
  // A moving reference: a ramp in position and a rotation about a turning axis.
  std::vector<trajectory::TrajectoryPoint> m;
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * kH;
    Pose ref;
    ref.p = Eigen::Vector3d(0.2 * t, 0.05 * std::sin(3 * t), 0.0);
    ref.q = math::exp_pure(0.5 * Eigen::Vector3d(0.4 * t, 0.3 * std::sin(2 * t), 0.2 * t * t));
    robot.step(ref, kH);
    m.push_back(robot.motion());
  }
  double ev = 0, ea = 0, ew = 0, edw = 0;
  for (std::size_t k = 500; k + 1 < m.size(); ++k) {  // after the start-up (0.1 s)
    ev = std::max(ev, ((m[k + 1].p_base - m[k - 1].p_base) / (2 * kH) - m[k].v_base).norm());
    ea = std::max(ea, ((m[k + 1].v_base - m[k - 1].v_base) / (2 * kH) - m[k].a_base).norm());
    const Eigen::Vector3d w_fd =
        math::rotation_vector(m[k - 1].q_base.conjugate() * m[k + 1].q_base) / (2 * kH);
    ew = std::max(ew, (w_fd - m[k].omega_body).norm());
    edw = std::max(edw, ((m[k + 1].omega_body - m[k - 1].omega_body) / (2 * kH) - m[k].domega_body).norm());
  }
  std::printf("finite differences vs reported: v %.3g, a %.3g, ω %.3g, ω̇ %.3g\n", ev, ea, ew, edw);
  // Measured: 1.7e-8, 1.3e-5, 6.5e-8, 6.4e-4 (central differences over 2·0.2 ms).
  EXPECT_LT(ev, 5e-8);
  EXPECT_LT(ea, 4e-5);
  EXPECT_LT(ew, 2e-7);
  EXPECT_LT(edw, 2e-3);
}

TEST(Robot, OrientationStepSettlesOnTheReference) {
  Robot robot(RobotParams{});
  robot.reset(Pose{});
  Pose ref;
  ref.q = math::exp_pure(0.5 * Eigen::Vector3d(0.3, -0.2, 0.5));
  const double l = 2.0 * M_PI * 15.0;
  double max_err = 0.0;
  for (int k = 1; k <= 2500; ++k) {
    robot.step(ref, kH);
    const double t = k * kH;
    const double expected = (ramp_response(t, l) - ramp_response(t - kH, l)) / kH;
    const double angle = robot.motion().q_base.angularDistance(Eigen::Quaterniond::Identity());
    max_err = std::max(max_err, std::abs(angle / ref.q.angularDistance(Eigen::Quaterniond::Identity()) - expected));
  }
  std::printf("orientation step: max relative error vs the linear lag %.3g\n", max_err);
  EXPECT_LT(max_err, 0.01);  // a fixed-axis rotation is the linear lag up to the Euler substeps
  EXPECT_LT(robot.motion().q_base.angularDistance(ref.q), 1e-12);  // measured 2.5e-15
}

TEST(Robot, MeasurementComposesTheFlangeAndAppliesNoiseAndSign) {
  RobotParams p;
  p.position_noise = 0.0;
  p.rotation_noise = 0.0;
  p.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.01, 0.03);
  p.flange_to_sensor.q = math::exp_pure(Eigen::Vector3d(0.0, 0.0, 0.3));
  p.quaternion_sign = QuaternionSign::kAlternating;
  Robot robot(p);
  Pose s{Eigen::Vector3d(0.5, 0.1, 0.4), Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0)};
  robot.reset(s);
  const auto m0 = robot.measure(0.0), m1 = robot.measure(0.002);
  EXPECT_LT(m0.q_base_flange.coeffs().dot(m1.q_base_flange.coeffs()), 0.0);  // signs alternate
  const Eigen::Vector3d p_sensor = m0.p_base_flange + m0.q_base_flange * p.flange_to_sensor.p;
  EXPECT_LT((p_sensor - s.p).norm(), 1e-12);
  EXPECT_LT((m0.q_base_flange * p.flange_to_sensor.q).angularDistance(s.q), 1e-9);

  RobotParams noisy;
  noisy.position_resolution = 1e-6;
  Robot r2(noisy);
  r2.reset(s);
  double sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const auto m = r2.measure(k * 0.002);
    sum2 += (m.p_base_flange - s.p).squaredNorm();
    ASSERT_GE(m.q_base_flange.w(), 0.0);
    ASSERT_NEAR(m.p_base_flange.x() * 1e6, std::round(m.p_base_flange.x() * 1e6), 1e-8);  // 5.8e-11
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 1e-5, 3e-7);
}

TEST(Robot, RejectsBadParameters) {
  RobotParams p;
  p.bandwidth = 0.0;
  EXPECT_THROW(Robot{p}, std::invalid_argument);
  p = {};
  p.position_noise = -1.0;
  EXPECT_THROW(Robot{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::sim
