#pragma once
/// @file The whole control scheme of the paper's Fig. 2 in one real-time block: pose
/// differentiator → contact estimator → admittance controller, with fault handling.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/control/admittance_controller.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::control {

struct PipelineParams {
  estimation::PoseDifferentiatorParams differentiator;  ///< its flange_to_sensor is used throughout
  contact::ContactEstimatorParams contact;              ///< low_pass.sample_rate = the loop rate
  AdmittanceControllerParams admittance;
  /// s: a pose or reading whose timestamp is older than this at the step's time is stale.
  double max_input_age = 0.02;
  /// s: after a fault, the faults must stay clear and the human input zero for this long before
  /// motion resumes (so a threshold still wide after a restart cannot release it early).
  double resume_delay = 0.2;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One F/T reading: [f; τ] in sensor axes, in the configured reading convention, at time t.
struct WrenchSample {
  double t = 0.0;                               ///< s
  Vector6d reading_sensor = Vector6d::Zero();   ///< N, N·m
};

/// Fault bits of PipelineOutput::faults. Any fault stops the motion at the acceleration limits.
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultPoseMissing = 1u << 0,     ///< no pose given this step
  kFaultPoseStale = 1u << 1,       ///< newest pose older than max_input_age
  kFaultPoseInvalid = 1u << 2,     ///< the differentiator rejected the pose (non-finite, not unit, time back)
  kFaultWrenchMissing = 1u << 3,   ///< no reading given this step
  kFaultWrenchStale = 1u << 4,     ///< newest reading older than max_input_age
  kFaultWrenchInvalid = 1u << 5,   ///< the contact estimator rejected the reading
  kFaultSaturated = 1u << 6,       ///< a reading component at or beyond the sensor's range
  kFaultTime = 1u << 7,            ///< the step's time is not after the previous step's
};

/// The result of a step. The reference is the pose to send to the robot's position controller.
struct PipelineOutput {
  double t = 0.0;
  Pose base_sensor_ref;   ///< P_ref of the sensor frame in the base frame
  Pose base_flange_ref;   ///< the same reference for the flange (what most robots take)
  std::uint32_t faults = kFaultNone;  ///< faults of this step (Fault bits)
  bool latched = false;   ///< stopped by a fault; resumes once faults clear and human is zero
  bool ready = false;     ///< started: a pose has initialised the reference
  Status differentiator_status = Status::kNotReady;
  Status contact_status = Status::kNotReady;
  Status admittance_status = Status::kNotReady;
};

/// Per step at time t (s), with the newest pose and reading (nullptr when missing):
///   1. a pose newer than the last one goes to the PoseDifferentiator (Sec. III);
///   2. a reading newer than the last one goes, with the differentiator's estimate, to the
///      ContactEstimator (Sec. IV), whose `human` wrench is the admittance input;
///   3. the AdmittanceController (Eq. 1) integrates over Δt = t − t_previous into P_ref.
/// The reference starts at the first accepted pose and holds still until the contact estimator's
/// offset is known. A missing, stale or invalid input, a saturated sensor, or a step time that
/// does not increase sets a fault bit and stops the motion smoothly (AdmittanceController::stop,
/// within the acceleration limits); motion resumes only when no fault remains and the human
/// input has stayed zero (inside the dead-zone) for resume_delay. step() and reset() are
/// real-time safe: no allocation, no exceptions, no I/O.
class Pipeline {
 public:
  using Params = PipelineParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit Pipeline(const Params& params);

  const PipelineOutput& step(double t, const estimation::FlangePoseSample* pose,
                             const WrenchSample* wrench) noexcept;
  /// Forgets everything: the next accepted pose restarts the reference.
  void reset() noexcept;

  const PipelineOutput& output() const noexcept { return output_; }
  const estimation::PoseDifferentiator& differentiator() const noexcept { return differentiator_; }
  const contact::ContactEstimator& contact_estimator() const noexcept { return contact_; }
  const AdmittanceController& admittance() const noexcept { return admittance_; }
  const Params& params() const noexcept { return params_; }

 private:
  std::uint32_t feed_pose(double t, const estimation::FlangePoseSample* pose) noexcept;
  std::uint32_t feed_wrench(double t, const WrenchSample* wrench) noexcept;

  Params params_;
  estimation::PoseDifferentiator differentiator_;
  contact::ContactEstimator contact_;
  AdmittanceController admittance_;
  bool started_ = false;            ///< a step has run (t_step_ valid)
  bool reference_started_ = false;  ///< the admittance reference was reset to a pose
  double t_step_ = 0.0;
  bool have_pose_ = false;
  double t_pose_ = 0.0;    ///< timestamp of the newest accepted pose
  bool have_wrench_ = false;
  double t_wrench_ = 0.0;  ///< timestamp of the newest accepted reading
  double t_quiet_ = 0.0;   ///< while latched: since when faults are clear and the input zero
  PipelineOutput output_;
};

}  // namespace loadcomp::control
