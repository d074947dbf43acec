// Pipeline::step and reset through every fault branch — missing pose and reading, stale pose and
// reading, invalid pose (non-finite, not unit, time back), invalid reading (NaN, time back),
// saturation (a new and a repeated reading), a step time that repeats or is NaN, a robot away
// from the reference (position, orientation) — plus a refused
// offset window, readings before the first pose, the latch and its release, with and without
// the servo model (the loop's own command), inside one
// allocation-counting scope; in the LOADCOMP_RT_CHECKS build the scope also closes Eigen's malloc
// guard. Each branch is checked to have run.

#include "loadcomp/control/pipeline.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/sim/closed_loop.hpp"  // aluminium_cylinder()
#include "loadcomp/sim/ft_sensor.hpp"
#include "support/allocation_counter.hpp"
#include "support/status_tally.hpp"

namespace loadcomp::control {
namespace {

constexpr double kDt = 0.002;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One step's inputs; a missing input is passed as a null pointer.
struct Step {
  double t = 0.0;
  bool has_pose = true, has_wrench = true;
  estimation::FlangePoseSample pose;
  WrenchSample wrench;
};

/// A robot at rest at one pose with an offset sensor (the simulator's twin, noiseless) under a
/// human push W_env on the load (sensor origin and axes).
class Script {
 public:
  Script() : sensor_(sensor_params(), sim::aluminium_cylinder()) {
    rest_.p_base = Eigen::Vector3d(0.5, 0.1, 0.4);
    rest_.q_base = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  }
  /// Appends `seconds` of steps with this push; returns the index of the first.
  std::size_t add(double seconds, const Vector6d& push = Vector6d::Zero()) {
    const std::size_t first = steps.size();
    for (long k = std::lround(seconds / kDt); k > 0; --k) {
      Step s;
      s.t = kDt * static_cast<double>(steps.size() + 1);
      rest_.t = s.t;
      s.pose = {s.t, rest_.p_base, rest_.q_base};
      s.wrench = {s.t, sensor_.read(rest_, push)};
      steps.push_back(s);
    }
    return first;
  }
  std::vector<Step> steps;

 private:
  static sim::FtSensorParams sensor_params() {
    sim::FtSensorParams p;
    p.noise_std.setZero();
    p.resolution.setZero();
    p.offset << 1.5, -0.7, 3.0, 0.02, -0.05, 0.01;
    return p;
  }
  trajectory::TrajectoryPoint rest_;
  sim::FtSensor sensor_;
};

/// A fault over `steps` steps of a push: apply(step, first step of the fault).
struct FaultCase {
  const char* name;
  std::uint32_t bit;
  int steps;
  std::function<void(Step&, const Step&)> apply;
};

/// Parameter: differentiator.servo.enabled (the scripted robot never follows the reference, so
/// the servo model runs away from it and is restarted where the held robot is).
class PipelineRealTime : public testing::TestWithParam<bool> {};

TEST_P(PipelineRealTime, EveryFaultBranchRunsWithoutAllocating) {
  static_assert(noexcept(std::declval<Pipeline&>().step(0.0, nullptr, nullptr)));
  static_assert(noexcept(std::declval<Pipeline&>().reset()));
  const Vector6d push = (Vector6d() << 12.0, 0, 0, 0, 0, 0).finished();
  const std::vector<FaultCase> cases = {
      {"pose missing", kFaultPoseMissing, 50, [](Step& s, const Step&) { s.has_pose = false; }},
      {"reading missing", kFaultWrenchMissing, 50,
       [](Step& s, const Step&) { s.has_wrench = false; }},
      {"pose stale", kFaultPoseStale, 50, [](Step& s, const Step& first) { s.pose = first.pose; }},
      {"reading stale", kFaultWrenchStale, 50,
       [](Step& s, const Step& first) { s.wrench = first.wrench; }},
      {"pose non-finite", kFaultPoseInvalid, 10,
       [](Step& s, const Step&) { s.pose.p_base_flange.x() = kNaN; }},
      {"pose not unit", kFaultPoseInvalid, 10,
       [](Step& s, const Step&) { s.pose.q_base_flange.coeffs() *= 1.01; }},
      {"pose time back", kFaultPoseInvalid, 10,
       [](Step& s, const Step& first) { s.pose.t = first.t - 0.1; }},
      {"reading NaN", kFaultWrenchInvalid, 10,
       [](Step& s, const Step&) { s.wrench.reading_sensor(2) = kNaN; }},
      {"reading time back", kFaultWrenchInvalid, 10,
       [](Step& s, const Step& first) { s.wrench.t = first.t - 0.1; }},
      {"saturated, then the same reading again", kFaultSaturated, 10,
       [](Step& s, const Step& first) {
         s.wrench = first.wrench;
         s.wrench.reading_sensor(0) = 200.0;  // beyond ±145 N
       }},
      {"step time repeats", kFaultTime, 1, [](Step& s, const Step&) { s.t -= kDt; }},
      {"step time NaN", kFaultTime, 1, [](Step& s, const Step&) { s.t = kNaN; }},
      {"robot far from the reference", kFaultTrackingPosition, 10,
       [](Step& s, const Step&) { s.pose.p_base_flange.x() += 1.0; }},
      {"robot turned from the reference", kFaultTrackingOrientation, 10,
       [](Step& s, const Step&) {
         s.pose.q_base_flange =
             s.pose.q_base_flange * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
       }},
  };

  Script script;
  const std::size_t before_pose = script.add(0.02);  // readings before any pose
  const std::size_t touched = script.add(0.3);
  script.add(0.3, (Vector6d() << 0, 3.0, 0, 0, 0, 0).finished());  // a touch: window refused
  script.add(1.0);                                                  // at rest: window accepted
  std::vector<std::size_t> fault_start, quiet_end;
  for (const FaultCase& c : cases) {
    script.add(0.5, push);
    fault_start.push_back(script.add(c.steps * kDt, push));
    quiet_end.push_back(script.add(1.0) + static_cast<std::size_t>(1.0 / kDt) - 1);
  }
  std::vector<Step>& s = script.steps;
  for (std::size_t k = before_pose; k < touched; ++k) s[k].has_pose = false;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Step first = s[fault_start[i]];
    for (int j = 0; j < cases[i].steps; ++j) cases[i].apply(s[fault_start[i] + j], first);
  }
  const Step after_reset = s.back();

  Pipeline pipeline([this] {
    PipelineParams p;
    p.differentiator.servo.enabled = GetParam();
    p.contact.compensation.load = sim::aluminium_cylinder();
    // The scripted robot stands still under the push: the reference runs up to 0.13 m ahead.
    p.max_tracking_error_position = 0.5;
    return p;
  }());
  std::vector<std::uint32_t> faults(s.size(), 0);
  std::vector<char> latched(s.size(), 0);
  test::StatusTally contact, differentiator;
  bool ready_after_reset = false;
  {
    test::AllocationCounter allocations;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const PipelineOutput& out = pipeline.step(s[k].t, s[k].has_pose ? &s[k].pose : nullptr,
                                                s[k].has_wrench ? &s[k].wrench : nullptr);
      faults[k] = out.faults;
      latched[k] = out.latched;
      contact(out.contact_status);
      differentiator(out.differentiator_status);
    }
    pipeline.reset();
    ready_after_reset =
        pipeline.step(after_reset.t + kDt, &after_reset.pose, &after_reset.wrench).ready;
    EXPECT_EQ(allocations.count(), 0u);
  }

  for (std::size_t k = before_pose; k < touched; ++k) ASSERT_EQ(faults[k], kFaultPoseMissing) << k;
  EXPECT_GT(contact[Status::kNotAtRest], 0);  // the touched window
  EXPECT_GT(contact[Status::kInitialized], 0);
  EXPECT_GT(differentiator[Status::kNonFinite], 0);
  EXPECT_GT(differentiator[Status::kBadQuaternion], 0);
  EXPECT_GT(differentiator[Status::kTimeNotIncreasing], 0);
  EXPECT_GT(contact[Status::kTimeNotIncreasing], 0);
  EXPECT_GT(contact[Status::kSaturated], 0);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    ASSERT_FALSE(latched[fault_start[i] - 1]);  // moving under the push before the fault
    bool flagged = false;
    for (int j = 0; j < cases[i].steps; ++j)
      flagged |= (faults[fault_start[i] + j] & cases[i].bit) != 0;
    EXPECT_TRUE(flagged);
    EXPECT_TRUE(latched[fault_start[i] + cases[i].steps - 1]);
    EXPECT_FALSE(latched[quiet_end[i]]);  // released after the quiet second
  }
  EXPECT_TRUE(ready_after_reset);
}

INSTANTIATE_TEST_SUITE_P(Servo, PipelineRealTime, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& info) {
                           return info.param ? "WithTheServoModel" : "PoseOnly";
                         });

}  // namespace
}  // namespace loadcomp::control
