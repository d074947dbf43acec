// Recursive least squares with forgetting: agreement with the batch fit on the same
// data, tracking of a mass step, bounded covariance without excitation, no allocation.

#include "loadcomp/load/recursive_identification.hpp"

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/estimation/smoother.hpp"
#include "loadcomp/identification/batch_identification.hpp"
#include "loadcomp/identification/excitation.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/pose_noise.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::load {
namespace {

using estimation::PoseDerivativeTrack;
using estimation::smooth_pose_derivatives;
using identification::BatchIdentification;
using identification::IdentificationParams;
using identification::IdentificationResult;
using identification::IdentificationStatus;

constexpr double kRate = 500.0;
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);
const Vector6d kTrueOffset = (Vector6d() << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02).finished();

InertialParameters cylinder(double mass = 1.042) {
  return InertialParameters::from_com_inertia(
      mass, Eigen::Vector3d(0.0, 0.0, 0.038),
      InertialParameters::solid_cylinder_inertia(mass, 0.0575, 0.036));
}

const identification::ExcitationTrajectory& excitation() {
  static const identification::ExcitationTrajectory traj{identification::ExcitationParams{}};
  return traj;
}

struct Data {
  std::vector<double> t;
  std::vector<SensorMotion> motion;  // RTS-smoothed estimates of the logged poses
  std::vector<Vector6d> reading;     // noisy, quantised, offset
};

/// The paper's noise levels; the load switches to `second` at t_switch.
Data simulate(const InertialParameters& first, const InertialParameters& second, double t_switch) {
  sim::FtSensorParams sp;
  sp.offset = kTrueOffset;
  sp.seed = 11;
  sim::FtSensor sensor_a(sp, first), sensor_b(sp, second);
  sim::PoseNoise noise(1e-5, 1e-5, 12);
  std::vector<estimation::FlangePoseSample> poses;
  Data d;
  const identification::ExcitationTrajectory& traj = excitation();
  for (int k = 0; k <= traj.duration() * kRate; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k / kRate);
    poses.push_back({x.t, noise.position(x.p_base), noise.orientation(x.q_base)});
    d.t.push_back(x.t);
    d.reading.push_back(x.t < t_switch ? sensor_a.read(x) : sensor_b.read(x));
  }
  const PoseDerivativeTrack track =
      smooth_pose_derivatives(poses, estimation::PoseDifferentiatorParams{});
  for (const auto& e : track.estimates) d.motion.push_back(to_sensor_motion(e, kGravity));
  return d;
}

TEST(RecursiveIdentification, ConvergesToTheBatchAnswerOnTheSameData) {
  const Data d = simulate(cylinder(), cylinder(), 1e9);
  BatchIdentification batch{IdentificationParams{}};
  RecursiveIdentificationParams p;
  p.forgetting = 1.0;
  RecursiveIdentification rls(p);
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    batch.add(d.motion[k], d.reading[k]);
    ASSERT_EQ(rls.update(d.motion[k], d.reading[k]), Status::kOk);
  }
  const IdentificationResult b = batch.solve();
  ASSERT_EQ(b.status, IdentificationStatus::kOk);
  IdentVector xb;
  xb << b.phi_unconstrained, b.offset;
  const IdentVector dx = rls.estimate() - xb;
  std::printf("RLS - batch: mass %.2e kg, h %.2e kg m, I %.2e kg m^2, offset %.2e N %.2e Nm\n",
              std::abs(dx(0)), dx.segment<3>(1).norm(), dx.segment<6>(4).norm(),
              dx.tail<6>().head<3>().norm(), dx.tail<3>().norm());
  // With λ = 1 the only difference is the prior (weight P₀⁻¹, negligible). Measured: mass
  // 1.8e-10 kg, h 1.8e-12 kg·m, I 6.7e-12 kg·m², offset 2.2e-9.
  EXPECT_LT(std::abs(dx(0)), 5e-10 * b.phi_unconstrained(0));
  EXPECT_LT(dx.segment<3>(1).norm(), 5e-12);
  EXPECT_LT(dx.segment<6>(4).norm(), 2e-11);
  EXPECT_LT(dx.tail<6>().norm(), 6e-9);
  // Its covariance is the batch's (AᵀWA)⁻¹ up to the variance factor σ̂².
  const IdentMatrix P_batch = b.covariance / b.variance_factor;
  EXPECT_NEAR(std::sqrt(rls.covariance()(0, 0)), std::sqrt(P_batch(0, 0)),
              1e-9 * std::sqrt(P_batch(0, 0)));  // measured 2.1e-10 of it
}

TEST(RecursiveIdentification, TracksAStepChangeOfTheMass) {
  const double t_step = 12.0;
  // 0.5 kg more, at the same centre of mass and with the same shape.
  const Data d = simulate(cylinder(), cylinder(1.542), t_step);
  RecursiveIdentificationParams p;
  p.forgetting = 0.998;  // 1 s memory
  RecursiveIdentification rls(p);
  double worst_before = 0.0, worst_after = 0.0, settle = -1.0;
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    ASSERT_EQ(rls.update(d.motion[k], d.reading[k]), Status::kOk);
    const double m = rls.estimate()(0), t = d.t[k];
    if (t > 6.0 && t < t_step) worst_before = std::max(worst_before, std::abs(m - 1.042) / 1.042);
    if (t > t_step + 6.0 && t < 21.0) worst_after = std::max(worst_after, std::abs(m - 1.542) / 1.542);
    if (t > t_step && settle < 0.0 && std::abs(m - 1.542) < 0.01 * 1.542) settle = t - t_step;
  }
  std::printf("mass step: worst error %.3f %% before, %.3f %% after; within 1 %% after %.2f s\n",
              100 * worst_before, 100 * worst_after, settle);
  // The old data fade as λ^k = e^(−t/τ), τ = 1 s: the 0.5 kg step is within 1 % (15 g) after
  // ≈ τ·ln(0.5/0.015) = 3.5 s if every sample informed the mass alike; the excitation's
  // information varies in time and couples m with h = m·c and I_s. Measured: within 1 % after
  // 4.0 s; worst error 0.10 % before (6–12 s), 0.21 % after (18–21 s).
  EXPECT_LT(worst_before, 0.005);
  EXPECT_LT(worst_after, 0.005);
  EXPECT_GT(settle, 0.0);
  EXPECT_LT(settle, 7.0);
}

TEST(RecursiveIdentification, CovarianceStaysBoundedAndSymmetricWithoutExcitation) {
  RecursiveIdentificationParams p;
  p.forgetting = 0.99;  // fast forgetting: without the clamp P would grow by 1e4 per 1000 samples
  RecursiveIdentification rls(p);
  const InertialParameters load = cylinder();
  SensorMotion rest;
  rest.g_sensor = Eigen::Vector3d(0.0, 0.0, 9.81);  // sensor z down
  const Vector6d r = non_contact_wrench(rest, load.vector()) + kTrueOffset;
  const IdentVector max_var = p.max_std.cwiseAbs2();
  for (int k = 0; k < 50000; ++k) {
    ASSERT_EQ(rls.update(rest, r), Status::kOk);
    const IdentMatrix& P = rls.covariance();
    ASSERT_TRUE(P.allFinite()) << k;
    ASSERT_TRUE((P.diagonal().array() <= max_var.array() * (1.0 + 1e-12)).all()) << k;
    ASSERT_EQ(P, P.transpose()) << k;
  }
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<IdentMatrix>(rls.covariance()).eigenvalues()(0), 0.0);
  // The reading is explained: the unexcited directions did not drift the prediction.
  EXPECT_LT((identification_regressor(rest, p.reading) * rls.estimate() - r).norm(),
            1e-12);  // measured 1.5e-14
}

TEST(RecursiveIdentification, UpdateIsRealTimeSafe) {
  RecursiveIdentification rls{RecursiveIdentificationParams{}};
  static_assert(noexcept(rls.update(std::declval<const SensorMotion&>(), std::declval<const Vector6d&>())));
  const identification::ExcitationTrajectory& traj = excitation();
  std::vector<SensorMotion> motions;
  for (int k = 0; k < 200; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(5.0 + k / kRate);
    motions.push_back(to_sensor_motion(x.q_base.toRotationMatrix(), x.a_base, x.omega_body,
                                       x.domega_body, kGravity));
  }
  const Vector6d r = Vector6d::Constant(1.0);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    for (const SensorMotion& m : motions) rls.update(m, r);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(RecursiveIdentification, RejectsNonFiniteInputAndBadParameters) {
  RecursiveIdentification rls{RecursiveIdentificationParams{}};
  SensorMotion m;
  m.g_sensor = kGravity;
  Vector6d r = Vector6d::Zero();
  r(3) = NAN;
  const IdentVector x0 = rls.estimate();
  EXPECT_EQ(rls.update(m, r), Status::kNonFinite);
  EXPECT_EQ(rls.estimate(), x0);
  EXPECT_EQ(rls.updates(), 0);
  RecursiveIdentificationParams p;
  p.forgetting = 1.5;
  EXPECT_THROW(RecursiveIdentification{p}, std::invalid_argument);
  p = {};
  p.max_std(4) = 0.5 * p.initial_std(4);
  EXPECT_THROW(RecursiveIdentification{p}, std::invalid_argument);
}

}  // namespace
}  // namespace loadcomp::load
