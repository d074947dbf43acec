// PoseDifferentiator::update, command, restart_servo and reset on every branch (start, steady
// samples, sign flips, each rejection, a restart after a gap; with and without the servo model)
// inside one allocation-counting scope; in the LOADCOMP_RT_CHECKS build the scope also closes
// Eigen's malloc guard.

#include "loadcomp/estimation/pose_differentiator.hpp"

#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/status_tally.hpp"

namespace loadcomp::estimation {
namespace {

TEST(PoseDifferentiatorRealTime, EveryBranchRunsWithoutAllocating) {
  static_assert(noexcept(
      std::declval<PoseDifferentiator&>().update(std::declval<const FlangePoseSample&>())));
  static_assert(noexcept(std::declval<PoseDifferentiator&>().reset()));
  PoseDifferentiatorParams params;
  params.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.01, 0.05);
  params.flange_to_sensor.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  PoseDifferentiator diff(params);
  const auto traj = trajectory::SinusoidTrajectory::standard(4.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  std::vector<FlangePoseSample> samples;
  for (int k = 0; k < 1500; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k * 0.002);
    FlangePoseSample s{x.t, x.p_base, x.q_base};
    if (k % 7 == 3) s.q_base_flange.coeffs() *= -1.0;      // the other sign of the same pose
    if (k >= 1000) s.t += 0.6;                              // a gap beyond max_dt: restart
    samples.push_back(s);
  }
  FlangePoseSample non_finite = samples[300], not_unit = samples[300], back = samples[300];
  non_finite.t += 1e-4;
  non_finite.p_base_flange.y() = nan;
  not_unit.t += 1e-4;
  not_unit.q_base_flange.coeffs() *= 1.01;
  back.t -= 0.01;

  test::StatusTally tally;
  {
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      tally(diff.update(samples[k]));
      if (k == 300) {
        tally(diff.update(non_finite));
        tally(diff.update(not_unit));
        tally(diff.update(back));
        tally(diff.update(samples[k]));  // the same time again
      }
    }
    diff.reset();
    tally(diff.update(samples[0]));
    tally(diff.update(samples[1]));
    EXPECT_EQ(allocations.count(), 0u);
  }
  EXPECT_EQ(tally[Status::kInitialized], 3);  // first sample, after the gap, after reset()
  EXPECT_EQ(tally[Status::kOk], 1500 - 2 + 1);
  EXPECT_EQ(tally[Status::kNonFinite], 1);
  EXPECT_EQ(tally[Status::kBadQuaternion], 1);
  EXPECT_EQ(tally[Status::kTimeNotIncreasing], 2);
}

TEST(PoseDifferentiatorRealTime, TheServoModelRunsWithoutAllocatingAndRejectsBadReferences) {
  static_assert(noexcept(
      std::declval<PoseDifferentiator&>().command(std::declval<const FlangePoseSample&>())));
  static_assert(noexcept(std::declval<PoseDifferentiator&>().restart_servo()));
  PoseDifferentiatorParams params;
  params.model = DifferentiatorModel::kConstantJerk;
  params.angular.filter = AngularFilter::kEskf;
  params.servo.enabled = true;
  params.servo.delay = 0.004;
  params.flange_to_sensor.p = Eigen::Vector3d(0.0, 0.01, 0.05);
  PoseDifferentiator diff(params);
  const auto traj = trajectory::SinusoidTrajectory::standard(4.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<FlangePoseSample> samples;
  for (int k = 0; k < 1500; ++k) {
    const trajectory::TrajectoryPoint x = traj.at(k * 0.002);
    samples.push_back({x.t, x.p_base, x.q_base});
  }
  FlangePoseSample non_finite = samples[300], not_unit = samples[300], back = samples[290];
  non_finite.q_base_flange.x() = nan;
  not_unit.q_base_flange.coeffs() *= 1.01;

  test::StatusTally tally;
  {
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      tally(diff.update(samples[k]));
      if (k == 300) {
        const Pose before = diff.servo().input(samples[k].t + 0.01);
        tally(diff.command(non_finite));
        tally(diff.command(not_unit));
        tally(diff.command(back));
        EXPECT_EQ(diff.servo().input(samples[k].t + 0.01).p, before.p);  // untouched
        EXPECT_EQ(diff.servo().input(samples[k].t + 0.01).q.coeffs(), before.q.coeffs());
      }
      tally(diff.command(samples[k]));
      if (k == 700) diff.restart_servo();
    }
    diff.reset();
    tally(diff.update(samples[0]));
    tally(diff.command(samples[0]));
    EXPECT_EQ(allocations.count(), 0u);
  }
  EXPECT_EQ(tally[Status::kInitialized], 2);  // first sample, after reset()
  EXPECT_EQ(tally[Status::kOk], 2 * 1500 - 1 + 1);
  EXPECT_EQ(tally[Status::kNonFinite], 1);
  EXPECT_EQ(tally[Status::kBadQuaternion], 1);
  EXPECT_EQ(tally[Status::kTimeNotIncreasing], 1);
  EXPECT_TRUE(diff.estimate().a_base_sensor.allFinite());
}

}  // namespace
}  // namespace loadcomp::estimation
