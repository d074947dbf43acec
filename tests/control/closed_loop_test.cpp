// The whole pipeline in closed loop with the simulated robot, sensor, load and operator
// (sim::ClosedLoop on the built-in hand_guiding scenario and variants of it).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/scenario.hpp"

namespace loadcomp::sim {
namespace {

using Log = std::vector<StepRecord>;

std::size_t index_at(const Log& log, double t) {
  const auto it = std::lower_bound(log.begin(), log.end(), t,
                                   [](const StepRecord& r, double x) { return r.t < x; });
  return static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - log.begin(), log.size() - 1));
}
Eigen::Vector3d ref_position(const Log& log, double t) { return log[index_at(log, t)].reference.p; }

double peak(const Log& log, double t0, double t1, double (*f)(const StepRecord&)) {
  double m = 0.0;
  for (std::size_t k = index_at(log, t0); k < log.size() && log[k].t <= t1; ++k) m = std::max(m, f(log[k]));
  return m;
}
double true_speed(const StepRecord& r) { return r.truth.v_base.norm(); }
double ref_speed(const StepRecord& r) { return r.reference_twist.head<3>().norm(); }
double ref_accel(const StepRecord& r) { return r.reference_acceleration.head<3>().norm(); }
double ref_angular_accel(const StepRecord& r) { return r.reference_acceleration.tail<3>().norm(); }

TEST(ClosedLoop, HandGuidingFollowsPushesAndIgnoresImpacts) {
  const Scenario sc = builtin_scenario("hand_guiding");
  ClosedLoop loop = make_closed_loop(sc);
  const Log& log = loop.run();
  ASSERT_EQ(static_cast<int>(log.size()), loop.steps());
  for (const StepRecord& r : log) ASSERT_EQ(r.faults, 0u) << r.t;

  const std::vector<Push>& pushes = sc.loop.human.pushes;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Push& push = pushes[i];
    const double t0 = push.start;
    const double t1 = i + 1 < pushes.size() ? pushes[i + 1].start : push.start + push.duration + 1.5;
    const Eigen::Vector3d d = ref_position(log, t1) - ref_position(log, t0);
    const Eigen::Vector3d u = push.force_base.normalized();
    const double along = d.dot(u), across = (d - along * u).norm();
    const double v_ref = peak(log, t0, t1, ref_speed), v_true = peak(log, t0, t1, true_speed);
    // A free body with damping D_d moves by impulse/D: ∫f dt = |f|·(duration − ramp).
    const double free = push.force_base.norm() * (push.duration - push.ramp) / 40.0;
    std::printf("push %.1f s: along %.4f m (%.2f of impulse/D), across %.4f m, peak speed ref %.4f "
                "true %.4f m/s\n", push.start, along, along / free, across, v_ref, v_true);
    // Measured: 0.84–0.89 of impulse/D (the dead-zone eats F_th, the 0.25 m/s limit the rest).
    EXPECT_GT(along, 0.6 * free);
    EXPECT_LT(along, free);
    EXPECT_LT(across, 0.3 * along);
    EXPECT_LE(v_ref, 0.25 + 1e-9);
    EXPECT_LE(v_true, 0.25 + 1e-9);
  }
  EXPECT_LE(peak(log, 0.0, 100.0, ref_accel), 1.0 + 1e-6);
  for (const Impact& impact : sc.loop.human.impacts) {
    const double t0 = impact.time - 0.01;
    const double moved = (ref_position(log, impact.time + 1.5) - ref_position(log, t0)).norm();
    const double peak_moved = [&] {
      double m = 0.0;
      for (std::size_t k = index_at(log, t0); log[k].t < impact.time + 1.5; ++k)
        m = std::max(m, (log[k].truth.p_base - log[index_at(log, t0)].truth.p_base).norm());
      return m;
    }();
    std::printf("impact %.1f s: reference moved %.5f m, robot peak %.5f m\n", impact.time, moved,
                peak_moved);
    // Measured: 0.07 and 0.14 mm (what of the 0.38 N·s impulse passes the rate limit, the
    // low-pass and the dead-zone, over D_d = 40 N·s/m).
    EXPECT_LT(peak_moved, 0.0005);
  }
}

TEST(ClosedLoop, StandsStillWithoutAnOperator) {
  Scenario sc = builtin_scenario("hand_guiding");
  sc.loop.human = {};
  sc.loop.duration = 10.0;
  ClosedLoop loop = make_closed_loop(sc);
  const Log& log = loop.run();
  double drift = 0.0, turn = 0.0, robot = 0.0;
  int human = 0;
  const StepRecord& first = log[index_at(log, 0.0)];
  ASSERT_TRUE(first.ready);  // the reference starts at the first (noisy) pose
  for (const StepRecord& r : log) {
    drift = std::max(drift, (r.reference.p - first.reference.p).norm());
    turn = std::max(turn, r.reference.q.angularDistance(first.reference.q));
    robot = std::max(robot, (r.truth.p_base - first.reference.p).norm());
    human += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
  }
  std::printf("no operator: reference drift %.3g m, %.3g rad, robot offset %.3g m, human nonzero %d\n",
              drift, turn, robot, human);
  EXPECT_LT(robot, 1e-4);  // the start pose's measurement noise only
  EXPECT_EQ(drift, 0.0);
  EXPECT_EQ(turn, 0.0);
  EXPECT_EQ(human, 0);
}

// A push along x from 1 s to 5 s, a fault from 2.5 s, a second push from 6.5 s.
struct FaultCase {
  FaultInjection::Kind kind;
  const char* name;
  std::uint32_t expected;  // a Fault bit the pipeline must raise
  double latency = 0.03;   // s, from the injection to the first fault
  double duration = 0.2;   // s, of the injection
  bool imu = false;        // a simulated IMU on the sensor, fused by the pipeline
};

class ClosedLoopFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(ClosedLoopFault, StopsWithinLimitsAndResumesOnlyAfterReleaseAtZero) {
  const FaultCase& fc = GetParam();
  Scenario sc = builtin_scenario("hand_guiding");
  sc.loop.duration = 9.0;
  sc.loop.human = {};
  sc.loop.human.pushes = {{1.0, 4.0, 0.3, Eigen::Vector3d(8, 0, 0), Eigen::Vector3d(0, 0, 0.038)},
                          {6.5, 2.0, 0.3, Eigen::Vector3d(8, 0, 0), Eigen::Vector3d(0, 0, 0.038)}};
  sc.loop.pipeline.enabling_input = fc.kind == FaultInjection::kEnablingReleased;
  sc.loop.imu.enabled = sc.loop.pipeline.differentiator.imu.enabled = fc.imu;
  FaultInjection f;
  f.kind = fc.kind;
  f.start = 2.5;
  f.end = f.start + fc.duration;
  sc.loop.faults = {f};
  ClosedLoop loop = make_closed_loop(sc);
  const Log& log = loop.run();

  std::uint32_t seen = 0;
  std::size_t first = 0, stopped = 0, resumed = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const StepRecord& r = log[k];
    seen |= r.faults;
    if (r.faults != 0 && first == 0) first = k;
    if (first > 0 && stopped == 0 && r.reference_twist.norm() == 0.0) stopped = k;
    if (stopped > 0 && resumed == 0 && !r.latched) resumed = k;
  }
  ASSERT_GT(stopped, 0u);
  ASSERT_GT(resumed, 0u);
  const double t_first = log[first].t, t_stopped = log[stopped].t, t_resumed = log[resumed].t;
  const double a_max = peak(log, 0.0, 100.0, ref_accel);
  const double alpha_max = peak(log, 0.0, 100.0, ref_angular_accel);
  // Once stopped, the reference moves only to the robot (at rest: once, by its measurement
  // noise, or to where an obstacle held it); once it has settled (0.1 s, ten time constants of
  // its 15 Hz loop) and the fault is over, the robot does not move.
  double moved_latched = 0.0, robot_latched = 0.0;
  const std::size_t calm = index_at(log, std::max(t_stopped + 0.1, f.end));
  for (std::size_t k = stopped + 1; k < resumed; ++k)
    moved_latched += (log[k].reference.p - log[k - 1].reference.p).norm();
  for (std::size_t k = calm; k <= resumed; ++k)
    robot_latched = std::max(robot_latched, (log[k].truth.p_base - log[calm].truth.p_base).norm());
  const double jump = (log[resumed].reference.p - log[resumed].truth.p_base).norm();
  const double moved_after = (ref_position(log, 9.0) - ref_position(log, 6.5)).x();
  std::printf("%s: faults 0x%x first %.3f stopped %.3f resumed %.3f; a_max %.4f, alpha_max %.4f; "
              "reference moved while latched %.3g m, robot %.3g m after the fault, restart %.3g m "
              "from the robot; second push %.4f m\n",
              fc.name, seen, t_first, t_stopped, t_resumed, a_max, alpha_max, moved_latched,
              robot_latched, jump, moved_after);
  EXPECT_NE(seen & fc.expected, 0u);
  EXPECT_GE(t_first, 2.5);
  EXPECT_LT(t_first, 2.5 + fc.latency);
  // v ≤ 0.25 m/s stops at 1 m/s² within 0.25 s (ω ≤ 0.5 rad/s at 2 rad/s²).
  EXPECT_LT(t_stopped - t_first, 0.26);
  EXPECT_LE(a_max, 1.0 + 1e-6);
  EXPECT_LE(alpha_max, 2.0 + 1e-6);
  // Still pushed after the fault clears: stays stopped until the push is released.
  EXPECT_GT(t_resumed, 5.0);
  EXPECT_LT(t_resumed, 6.4);
  if (fc.kind != FaultInjection::kRobotHeld) {
    EXPECT_LT(moved_latched, 1e-4);
  }
  EXPECT_LT(robot_latched, 1e-4);
  EXPECT_LT(jump, 1e-4);
  EXPECT_GT(moved_after, 0.1);
  if (fc.imu) {  // the estimates stay finite, and the samples are fused again after the fault
    for (const StepRecord& r : log) {
      ASSERT_TRUE(r.estimate.a_base_sensor.allFinite() && r.estimate.omega_sensor.allFinite() &&
                  r.estimate.domega_sensor.allFinite())
          << r.t;
    }
    EXPECT_TRUE(log[index_at(log, f.end + 0.1)].estimate.imu);
    EXPECT_TRUE(log.back().estimate.imu);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ClosedLoopFault,
    ::testing::Values(
        FaultCase{FaultInjection::kPoseMissing, "pose_missing", control::kFaultPoseMissing},
        FaultCase{FaultInjection::kPoseStale, "pose_stale", control::kFaultPoseStale},
        FaultCase{FaultInjection::kReadingMissing, "reading_missing", control::kFaultWrenchMissing},
        FaultCase{FaultInjection::kReadingStale, "reading_stale", control::kFaultWrenchStale},
        FaultCase{FaultInjection::kReadingNan, "reading_nan", control::kFaultWrenchInvalid},
        FaultCase{FaultInjection::kSaturation, "saturation", control::kFaultSaturated, 0.03, 0.015},
        FaultCase{FaultInjection::kClockStuck, "clock_stuck", control::kFaultTime},
        FaultCase{FaultInjection::kEnablingReleased, "enabling_released",
                  control::kFaultNotEnabled},
        // Held for 1 s, beyond the stop: the reference must not stay ahead of it.
        FaultCase{FaultInjection::kRobotHeld, "robot_held", control::kFaultTrackingPosition, 0.15,
                  1.0},
        // The IMU's samples stop, repeat or turn NaN while the pipeline fuses them.
        FaultCase{FaultInjection::kImuMissing, "imu_missing", control::kFaultImu, 0.03, 0.2, true},
        FaultCase{FaultInjection::kImuStale, "imu_stale", control::kFaultImu, 0.03, 0.2, true},
        FaultCase{FaultInjection::kImuNan, "imu_nan", control::kFaultImu, 0.03, 0.2, true}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace loadcomp::sim
