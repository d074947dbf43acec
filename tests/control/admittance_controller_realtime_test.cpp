// AdmittanceController::update (both forms), reset, stop and resume on every branch (not ready,
// free motion, speed, acceleration and workspace limits, locked axes, stopping, each rejection;
// base and sensor angular axes) inside one allocation-counting scope; in the LOADCOMP_RT_CHECKS
// build the scope also closes Eigen's malloc guard.

#include "loadcomp/control/admittance_controller.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"
#include "support/status_tally.hpp"

namespace loadcomp::control {
namespace {

struct LimitFlags {
  int speed = 0, acceleration = 0, workspace = 0, stopping = 0;
  void add(const AdmittanceReference& r) {
    speed += r.speed_limited;
    acceleration += r.acceleration_limited;
    workspace += r.at_workspace_limit;
    stopping += r.stopping;
  }
};

TEST(AdmittanceControllerRealTime, EveryBranchRunsWithoutAllocating) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AdmittanceControllerParams base;
  base.inertia(0, 1) = base.inertia(1, 0) = 2.0;  // a coupled (non-diagonal) model
  base.workspace_min = Eigen::Vector3d(-0.05, -1.0, -1.0);
  base.workspace_max = Eigen::Vector3d(0.05, 1.0, 1.0);
  AdmittanceControllerParams sensor_axes = base;
  sensor_axes.angular_axes = AngularAxes::kSensor;
  sensor_axes.axis_enabled = {true, true, false, true, true, false};
  AdmittanceController controllers[] = {AdmittanceController(base),
                                        AdmittanceController(sensor_axes)};
  Pose start;
  start.p = Eigen::Vector3d(0.0, 0.2, 0.4);
  start.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  Pose bad_start = start;
  bad_start.q.coeffs() *= 1.1;
  Pose nan_start = start;
  nan_start.p.x() = nan;
  const Vector6d push = (Vector6d() << 60.0, 20.0, -30.0, 3.0, -2.0, 1.0).finished();
  const Vector6d nan_push = Vector6d::Constant(nan);
  Eigen::Quaterniond not_unit = start.q;
  not_unit.coeffs() *= 1.1;
  const Eigen::Quaterniond nan_q(nan, 0.0, 0.0, 0.0);

  test::StatusTally tally;
  LimitFlags flags;
  {
    test::AllocationCounter allocations;
    for (AdmittanceController& c : controllers) {
      tally(c.update(push, 0.002));  // before reset
      tally(c.reset(bad_start));
      tally(c.reset(nan_start));
      tally(c.reset(start));
      for (int k = 0; k < 1500; ++k) {  // a sudden hard push into the x wall
        tally(k % 2 ? c.update(push, 0.002) : c.update(push, start.q, 0.002));
        flags.add(c.reference());
      }
      tally(c.update(nan_push, 0.002));
      tally(c.update(push, nan_q, 0.002));
      tally(c.update(push, not_unit, 0.002));
      tally(c.update(push, nan));
      tally(c.update(push, 0.0));
      c.stop();
      for (int k = 0; k < 300; ++k) {
        tally(c.update(nan_push, 0.002));  // the input is not used while stopping
        flags.add(c.reference());
      }
      c.resume();
      for (int k = 0; k < 100; ++k) tally(c.update(-push, 0.01));
      tally(c.reset(start));
    }
    EXPECT_EQ(allocations.count(), 0u);
  }
  EXPECT_EQ(tally[Status::kNotReady], 2);
  EXPECT_EQ(tally[Status::kBadQuaternion], 2 * 2);
  EXPECT_EQ(tally[Status::kNonFinite], 2 * 4);
  EXPECT_EQ(tally[Status::kTimeNotIncreasing], 2);
  EXPECT_EQ(tally[Status::kInitialized], 2 * 2);
  EXPECT_EQ(tally[Status::kOk], 2 * (1500 + 300 + 100));
  EXPECT_GT(flags.speed, 0);
  EXPECT_GT(flags.acceleration, 0);
  EXPECT_GT(flags.workspace, 0);
  EXPECT_EQ(flags.stopping, 2 * 300);
}

}  // namespace
}  // namespace loadcomp::control
