// RecursiveIdentification::update and reset on every branch (exciting motion, rest with the
// anti-windup clamp, non-finite input, an input whose update overflows) inside one
// allocation-counting scope; in the LOADCOMP_RT_CHECKS build the scope also closes Eigen's
// malloc guard.

#include "loadcomp/load/recursive_identification.hpp"

#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/sim/closed_loop.hpp"  // aluminium_cylinder()
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/status_tally.hpp"

namespace loadcomp::load {
namespace {

TEST(RecursiveIdentificationRealTime, EveryBranchRunsWithoutAllocating) {
  static_assert(noexcept(std::declval<RecursiveIdentification&>().update(
      std::declval<const SensorMotion&>(), std::declval<const Vector6d&>())));
  RecursiveIdentification rls{RecursiveIdentificationParams{}};
  sim::FtSensor sensor(sim::FtSensorParams{}, sim::aluminium_cylinder());
  const auto traj = trajectory::SinusoidTrajectory::standard(2.0);
  const Eigen::Vector3d g_base(0.0, 0.0, -9.81);
  std::vector<SensorMotion> motions;
  std::vector<Vector6d> readings;
  for (int k = 0; k < 1500; ++k) {  // 2 s of motion, then 1 s at rest
    const trajectory::TrajectoryPoint x = traj.at(k < 1000 ? k * 0.002 : 2.0);
    motions.push_back(to_sensor_motion(x.q_base.toRotationMatrix(), x.a_base, x.omega_body,
                                       x.domega_body, g_base));
    readings.push_back(sensor.read(x));
  }
  SensorMotion non_finite = motions[0], overflowing = motions[0];
  non_finite.g_sensor.x() = std::numeric_limits<double>::quiet_NaN();
  overflowing.a_sensor.setConstant(1e160);  // A·P·Aᵀ overflows
  Vector6d nan_reading = readings[0];
  nan_reading(4) = std::numeric_limits<double>::quiet_NaN();

  test::StatusTally tally;
  IdentVector x_rest;
  {
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < motions.size(); ++k) tally(rls.update(motions[k], readings[k]));
    x_rest = rls.estimate();
    tally(rls.update(non_finite, readings[0]));
    tally(rls.update(motions[0], nan_reading));
    tally(rls.update(overflowing, readings[0]));
    rls.reset();  // then at rest from the prior: the unexcited directions hit the clamp
    for (std::size_t k = 1000; k < motions.size(); ++k) tally(rls.update(motions[k], readings[k]));
    EXPECT_EQ(allocations.count(), 0u);
  }
  EXPECT_EQ(tally[Status::kOk], 1500 + 500);
  EXPECT_EQ(tally[Status::kNonFinite], 3);
  EXPECT_TRUE(x_rest.allFinite());
  // The clamp acted: without it (max_std far above) the same samples wind P up past max_std.
  RecursiveIdentificationParams unclamped;
  unclamped.max_std *= 100.0;
  RecursiveIdentification free_rls(unclamped);
  for (std::size_t k = 1000; k < motions.size(); ++k) free_rls.update(motions[k], readings[k]);
  const IdentVector max_std = RecursiveIdentificationParams{}.max_std;
  EXPECT_GT((free_rls.std_dev() - max_std).maxCoeff(), 0.0);
  EXPECT_LE((rls.std_dev() - max_std).maxCoeff(), 1e-12 * max_std.maxCoeff());
}

}  // namespace
}  // namespace loadcomp::load
