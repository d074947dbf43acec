// ContactEstimator::update, reset, set_offset and set_tared_at on every branch (offset window
// refused, collecting, accepted; steady samples; saturation during and after the offset
// estimation; each rejection) inside one allocation-counting scope; in the LOADCOMP_RT_CHECKS
// build the scope also closes Eigen's malloc guard.

#include "loadcomp/contact/contact_estimator.hpp"

#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/sim/closed_loop.hpp"  // aluminium_cylinder()
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/allocation_counter.hpp"
#include "support/motion.hpp"
#include "support/status_tally.hpp"

namespace loadcomp::contact {
namespace {

struct Sample {
  double t;
  Vector6d reading;
  MotionEstimate motion;
};

TEST(ContactEstimatorRealTime, EveryBranchRunsWithoutAllocating) {
  static_assert(noexcept(std::declval<ContactEstimator&>().update(
      0.0, std::declval<const Vector6d&>(), std::declval<const MotionEstimate&>())));
  ContactEstimatorParams params;
  params.compensation.load = sim::aluminium_cylinder();
  ContactEstimator est(params);
  sim::FtSensorParams sensor_params;
  sensor_params.offset << 0.5, -0.4, 1.0, 0.01, -0.02, 0.005;
  sim::FtSensor sensor(sensor_params, sim::aluminium_cylinder());
  const auto traj = trajectory::MinimumJerkTrajectory::standard();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // 0.2 s inside a move (refused), 0.6 s at rest (the window), 1 s of moves; all the true motion.
  std::vector<Sample> samples;
  auto add = [&](double t_traj) {
    const trajectory::TrajectoryPoint x = traj.at(t_traj);
    const double t = 0.002 * static_cast<double>(samples.size());
    samples.push_back({t, sensor.read(x), test::exact_motion(x)});
  };
  for (int k = 0; k < 100; ++k) add(1.0 + k * 0.002);
  for (int k = 0; k < 300; ++k) add(0.1);
  for (int k = 0; k < 500; ++k) add(0.6 + k * 0.002);
  const std::size_t steady = samples.size() - 100;
  Sample saturated = samples.back(), non_finite = samples.back(), not_unit = samples.back();
  saturated.t += 0.002;
  saturated.reading(0) = 200.0;  // beyond ±145 N
  non_finite.t += 0.004;
  non_finite.motion.omega_sensor.z() = nan;
  not_unit.t += 0.004;
  not_unit.motion.q_base_sensor.coeffs() *= 1.01;

  test::StatusTally tally;
  {
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      tally(est.update(samples[k].t, samples[k].reading, samples[k].motion));
      if (k == steady) tally(est.update(samples[k].t, samples[k].reading, samples[k].motion));
    }
    tally(est.update(saturated.t, saturated.reading, saturated.motion));
    tally(est.update(non_finite.t, non_finite.reading, non_finite.motion));
    tally(est.update(not_unit.t, not_unit.reading, not_unit.motion));
    tally(est.update(saturated.t, samples[0].reading, samples[0].motion));  // the same t again
    est.reset();  // the offset is estimated again: a saturated reading restarts the window
    tally(est.update(saturated.t, saturated.reading, saturated.motion));
    est.set_offset(sensor_params.offset);
    tally(est.update(not_unit.t + 0.002, samples[0].reading, samples[0].motion));
    est.set_tared_at(samples[0].motion.q_base_sensor);
    tally(est.update(not_unit.t + 0.004, samples[0].reading, samples[0].motion));
    EXPECT_EQ(allocations.count(), 0u);
  }
  EXPECT_GT(tally[Status::kNotAtRest], 50);
  EXPECT_GT(tally[Status::kNotReady], 200);
  EXPECT_EQ(tally[Status::kInitialized], 1);
  EXPECT_GT(tally[Status::kOk], 400);
  EXPECT_EQ(tally[Status::kSaturated], 2);
  EXPECT_EQ(tally[Status::kNonFinite], 1);
  EXPECT_EQ(tally[Status::kBadQuaternion], 1);
  EXPECT_EQ(tally[Status::kTimeNotIncreasing], 2);
}

}  // namespace
}  // namespace loadcomp::contact
