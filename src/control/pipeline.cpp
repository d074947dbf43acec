#include "loadcomp/control/pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::control {
namespace {

/// m carried δ seconds with its derivatives: Eq. 26 for q, ω + ω̇·δ, v + a·δ; a, ω̇, σ held.
MotionEstimate carried(const MotionEstimate& m, double delta) noexcept {
  MotionEstimate e = m;
  e.q_base_sensor = math::integrate(m.q_base_sensor, m.omega_sensor, m.domega_sensor, delta);
  e.v_base_sensor += m.a_base_sensor * delta;
  e.omega_sensor += m.domega_sensor * delta;
  return e;
}

/// (1 − s)·a + s·b, slerp for q.
MotionEstimate between(const MotionEstimate& a, const MotionEstimate& b, double s) noexcept {
  const auto mix = [s](const Eigen::Vector3d& x, const Eigen::Vector3d& y) -> Eigen::Vector3d {
    return x + s * (y - x);
  };
  MotionEstimate m;
  m.q_base_sensor = a.q_base_sensor.slerp(s, b.q_base_sensor);
  m.v_base_sensor = mix(a.v_base_sensor, b.v_base_sensor);
  m.a_base_sensor = mix(a.a_base_sensor, b.a_base_sensor);
  m.omega_sensor = mix(a.omega_sensor, b.omega_sensor);
  m.domega_sensor = mix(a.domega_sensor, b.domega_sensor);
  m.a_base_sensor_std = mix(a.a_base_sensor_std, b.a_base_sensor_std);
  m.omega_sensor_std = mix(a.omega_sensor_std, b.omega_sensor_std);
  m.domega_sensor_std = mix(a.domega_sensor_std, b.domega_sensor_std);
  return m;
}

/// Faults after which robot_as_reference() may not be where the robot is now: the
/// differentiator's pose is not its current one, or the program in use is not this step's.
constexpr std::uint32_t kPoseFaults =
    kFaultPoseMissing | kFaultPoseStale | kFaultPoseInvalid | kFaultTime | kFaultProgramInvalid;

/// A pose from outside: kNonFinite, kBadQuaternion (|‖q‖ − 1| > kQuaternionNormTolerance) or kOk.
Status check(const Pose& pose) noexcept {
  if (!pose.p.allFinite() || !pose.q.coeffs().allFinite()) return Status::kNonFinite;
  if (std::abs(pose.q.norm() - 1.0) > kQuaternionNormTolerance) return Status::kBadQuaternion;
  return Status::kOk;
}

void require_limit(double value, const char* field) {
  require(value > 0.0, field, "must be positive (or +inf for no limit)");
}

}  // namespace

const char* fault_name(std::uint32_t bit) noexcept {
  switch (bit) {
    case kFaultPoseMissing: return "pose_missing";
    case kFaultPoseStale: return "pose_stale";
    case kFaultPoseInvalid: return "pose_invalid";
    case kFaultWrenchMissing: return "wrench_missing";
    case kFaultWrenchStale: return "wrench_stale";
    case kFaultWrenchInvalid: return "wrench_invalid";
    case kFaultSaturated: return "saturated";
    case kFaultTime: return "time";
    case kFaultTrackingPosition: return "tracking_position";
    case kFaultTrackingOrientation: return "tracking_orientation";
    case kFaultNotEnabled: return "not_enabled";
    case kFaultProgramInvalid: return "program_invalid";
    case kFaultImu: return "imu";
    default: return "";
  }
}

void PipelineSupervisionParams::validate() const {
  require_positive(max_input_age, "max_input_age");
  require_finite(resume_delay, "resume_delay");
  require(resume_delay >= 0.0, "resume_delay", "must be non-negative");
  require_limit(max_tracking_error_position, "max_tracking_error_position");
  require_limit(max_tracking_error_orientation, "max_tracking_error_orientation");
}

void PipelineParams::validate() const {
  differentiator.validate();
  contact.validate();
  admittance.validate();
  PipelineSupervisionParams::validate();
  require(std::abs(contact.low_pass.sample_rate * differentiator.nominal_dt - 1.0) < 1e-9,
          "contact.low_pass.sample_rate", "must equal the loop rate 1/differentiator.nominal_dt");
  require(max_input_age > differentiator.nominal_dt, "max_input_age",
          "must exceed the loop period differentiator.nominal_dt");
  require(!differentiator.imu.enabled || differentiator.imu.g_base == contact.compensation.g_base,
          "differentiator.imu.g_base", "must equal contact.compensation.g_base (the one gravity)");
}

Pipeline::Pipeline(const Params& params)
    : params_(validated(params)),
      differentiator_(params.differentiator),
      contact_(params.contact),
      admittance_(params.admittance) {}

void Pipeline::reset() noexcept {
  differentiator_.reset();
  contact_.reset();
  started_ = reference_started_ = running_ = latched_ = held_ = acknowledged_ = false;
  offset_hold_ = offset_restarted_ = have_pose_ = have_wrench_ = have_program_ = false;
  have_imu_ = imu_rejected_ = false;
  previous_faults_ = kFaultNone;
  history_size_ = 0;
  output_ = PipelineOutput{};
}

bool Pipeline::acknowledge() noexcept {
  if (!latched_ || output_.faults != kFaultNone) return false;
  acknowledged_ = true;
  output_.awaiting_acknowledge = false;
  return true;
}

bool Pipeline::request_offset_estimation() noexcept {
  if (!running_) return false;
  offset_hold_ = true;
  offset_restarted_ = false;
  output_.estimating_offset = true;
  return true;
}

Status Pipeline::imu(const ImuSample& sample) noexcept {
  const Status s = differentiator_.imu(sample);
  imu_rejected_ = !(accepted(s) || s == Status::kNotReady);  // kNotReady: no pose yet
  if (!imu_rejected_) {
    have_imu_ = true;
    t_imu_ = sample.t;
  }
  return s;
}

std::uint32_t Pipeline::check_imu(double t) const noexcept {
  if (!params_.differentiator.imu.enabled || !differentiator_.initialized()) return kFaultNone;
  if (imu_rejected_ || !have_imu_ || t - t_imu_ > params_.max_input_age) return kFaultImu;
  return kFaultNone;
}

std::uint32_t Pipeline::feed_program(const ProgramMotion* program) noexcept {
  output_.program_status = Status::kOk;
  if (program == nullptr) {
    have_program_ = false;
    return kFaultNone;
  }
  Status s = check(program->base_flange_start);
  if (s == Status::kOk) s = check(program->base_flange_now);
  output_.program_status = s;
  if (s != Status::kOk) return kFaultProgramInvalid;  // the program in force stays
  have_program_ = true;
  program_ = *program;
  program_.base_flange_start.q.normalize();
  program_.base_flange_now.q.normalize();
  return kFaultNone;
}

std::uint32_t Pipeline::feed_pose(double t, const estimation::FlangePoseSample* pose) noexcept {
  if (pose == nullptr) return kFaultPoseMissing;
  std::uint32_t faults = kFaultNone;
  if (!(have_pose_ && pose->t == t_pose_)) {  // a new sample (a repeated one is not re-fed)
    if (pose->t > t) {
      faults |= kFaultTime;
    } else {
      output_.differentiator_status = differentiator_.update(*pose);
      if (accepted(output_.differentiator_status)) {
        if (output_.differentiator_status == Status::kInitialized) history_size_ = 0;
        have_pose_ = true;
        t_pose_ = pose->t;
        history_head_ = (history_head_ + 1) % kHistory;
        history_[static_cast<std::size_t>(history_head_)] = differentiator_.estimate();
        history_size_ = std::min(history_size_ + 1, kHistory);
      } else {
        faults |= kFaultPoseInvalid;
      }
    }
  }
  if (!have_pose_ || t - t_pose_ > params_.max_input_age) faults |= kFaultPoseStale;
  return faults;
}

void Pipeline::motion_at(double t) noexcept {
  const auto at = [this](int age) -> const estimation::PoseDerivatives& {
    return history_[static_cast<std::size_t>((history_head_ - age + kHistory) % kHistory)];
  };
  const estimation::PoseDerivatives& newest = at(0);
  const double a = params_.max_input_age;
  const double t_eval = std::isfinite(t) ? std::clamp(t, newest.t - a, newest.t + a) : newest.t;
  output_.reading_alignment = t_eval - newest.t;
  if (t_eval >= newest.t || history_size_ == 1) {
    reading_motion_ = carried(newest, t_eval - newest.t);
    return;
  }
  for (int age = 1; age < history_size_; ++age) {
    const estimation::PoseDerivatives& older = at(age);
    if (older.t <= t_eval) {
      const estimation::PoseDerivatives& newer = at(age - 1);
      reading_motion_ = between(older, newer, (t_eval - older.t) / (newer.t - older.t));
      return;
    }
  }
  const estimation::PoseDerivatives& oldest = at(history_size_ - 1);
  reading_motion_ = carried(oldest, t_eval - oldest.t);
}

std::uint32_t Pipeline::feed_wrench(double t, const WrenchSample* wrench) noexcept {
  if (wrench == nullptr) return kFaultWrenchMissing;
  if (!differentiator_.initialized()) return kFaultNone;  // nothing to compensate with yet
  std::uint32_t faults = kFaultNone;
  if (!(have_wrench_ && wrench->t == t_wrench_)) {
    if (wrench->t > t) {
      faults |= kFaultTime;
    } else {
      motion_at(wrench->t);
      const Status s = contact_.update(wrench->t, wrench->reading_sensor, reading_motion_);
      output_.contact_status = s;
      if (s == Status::kNonFinite || s == Status::kTimeNotIncreasing ||
          s == Status::kBadQuaternion) {
        faults |= kFaultWrenchInvalid;
      } else {
        have_wrench_ = true;
        t_wrench_ = wrench->t;
        if (s == Status::kSaturated) faults |= kFaultSaturated;
      }
    }
  } else if (contact_.estimate().saturated) {
    faults |= kFaultSaturated;  // the newest reading is still the saturated one
  }
  if (!have_wrench_ || t - t_wrench_ > params_.max_input_age) faults |= kFaultWrenchStale;
  return faults;
}

Pose Pipeline::robot_as_reference() const noexcept {
  const estimation::PoseDerivatives& m = differentiator_.estimate();
  const Pose base_sensor{m.p_base_sensor, m.q_base_sensor};
  if (!have_program_) return base_sensor;
  const Pose& flange_to_sensor = params_.differentiator.flange_to_sensor;
  const Pose& start = program_.base_flange_start;
  const Pose& now = program_.base_flange_now;
  const Pose base_flange = compose(base_sensor, inverse(flange_to_sensor));
  const Pose base_flange_ref{base_flange.p - (now.p - start.p),
                             (base_flange.q * now.q.conjugate() * start.q).normalized()};
  return compose(base_flange_ref, flange_to_sensor);
}

std::uint32_t Pipeline::check_tracking(const Pose& measured) noexcept {
  PipelineOutput& out = output_;
  out.tracking_error_position = out.tracking_error_orientation = 0.0;
  if (!reference_started_ || !differentiator_.initialized()) return kFaultNone;
  const AdmittanceReference& ref = admittance_.reference();  // what the robot was last sent
  out.tracking_error_position = (ref.p_base_ref - measured.p).norm();
  out.tracking_error_orientation = ref.q_base_ref.angularDistance(measured.q);
  std::uint32_t faults = kFaultNone;
  if (!(out.tracking_error_position <= params_.max_tracking_error_position))
    faults |= kFaultTrackingPosition;
  if (!(out.tracking_error_orientation <= params_.max_tracking_error_orientation))
    faults |= kFaultTrackingOrientation;
  return faults;
}

void Pipeline::record(std::uint32_t faults, double t) noexcept {
  FaultLog& log = output_.fault_log;
  for (int i = 0; i < kFaultCount; ++i) {
    const std::uint32_t bit = 1u << i;
    if ((faults & bit) == 0) continue;
    ++log.steps[static_cast<std::size_t>(i)];
    if ((previous_faults_ & bit) == 0) ++log.events[static_cast<std::size_t>(i)];
  }
  previous_faults_ = faults;
  if (!running_ || faults == kFaultNone) return;
  if (!latched_) {
    latched_ = true;
    log.first = faults;
    log.t_latched = t;
    log.since_latch = kFaultNone;
    ++log.latches;
  }
  log.since_latch |= faults;
  acknowledged_ = false;
}

void Pipeline::supervise(std::uint32_t faults, double t, const Pose& robot) noexcept {
  if (offset_hold_) {
    if (!offset_restarted_ && admittance_.at_rest()) {
      contact_.restart_offset_estimation();
      offset_restarted_ = true;
    } else if (offset_restarted_ && !contact_.estimating_offset()) {
      offset_hold_ = offset_restarted_ = false;
    }
  }
  if (!held_ && (latched_ || offset_hold_)) {
    held_ = true;
    settled_ = false;
  }
  if (held_) admittance_.stop();
  // Once the reference and the robot have been at rest for resume_delay, the held reference
  // moves to the robot: a robot that was held back (an obstacle, its own stop) neither presses
  // on nor moves on later.
  const estimation::PoseDerivatives& measured = differentiator_.estimate();
  const contact::OffsetEstimatorParams& rest = params_.contact.offset_estimation;
  const bool at_rest = held_ && (faults & kPoseFaults) == 0 && admittance_.at_rest() &&
                       measured.v_base_sensor.norm() <= rest.max_speed &&
                       measured.omega_sensor.norm() <= rest.max_angular_speed;
  if (!at_rest) {
    t_rest_ = t;
  } else if (!settled_ && t - t_rest_ >= params_.resume_delay &&
             accepted(admittance_.reset(robot))) {
    admittance_.stop();
    differentiator_.restart_servo();  // the model followed the references, not the robot
    settled_ = true;
  }
  const contact::ContactEstimate& contact = contact_.estimate();
  const bool releasable = held_ && !offset_hold_ && faults == kFaultNone &&
                          contact.offset_ready && (contact.human.array() == 0.0).all() &&
                          admittance_.at_rest() &&
                          (!latched_ || params_.resume == ResumeMode::kAutomatic || acknowledged_);
  if (!releasable) {
    t_quiet_ = t;
    return;
  }
  // Not before the robot, too, was at rest (settled_): a reference restarted on a robot still
  // moving (its own program, its lag) would jump by the robot's motion since.
  if (t - t_quiet_ < params_.resume_delay || !settled_) return;
  // Restart at rest from the measured pose: the robot is not sent back to the held reference.
  if (accepted(admittance_.reset(robot))) held_ = latched_ = acknowledged_ = false;
}

void Pipeline::publish() noexcept {
  PipelineOutput& out = output_;
  out.ready = reference_started_;
  out.latched = latched_;
  out.held = held_;
  out.awaiting_acknowledge =
      latched_ && params_.resume == ResumeMode::kAcknowledge && !acknowledged_;
  out.estimating_offset = offset_hold_;
  if (!out.ready) return;
  const AdmittanceReference& ref = admittance_.reference();
  const Pose& flange_to_sensor = params_.differentiator.flange_to_sensor;
  out.base_sensor_ref = {ref.p_base_ref, ref.q_base_ref};
  out.base_flange_ref = compose(out.base_sensor_ref, inverse(flange_to_sensor));
}

const PipelineOutput& Pipeline::step(double t, const estimation::FlangePoseSample* pose,
                                     const WrenchSample* wrench, bool enabled,
                                     const ProgramMotion* program) noexcept {
  PipelineOutput& out = output_;
  std::uint32_t faults = feed_program(program);
  double dt = params_.differentiator.nominal_dt;  // the stop of a step whose time is unusable
  if (!std::isfinite(t) || (started_ && !(t > t_step_))) {
    faults |= kFaultTime;  // the pose and the reading are not fed: their age cannot be judged
  } else {
    if (started_ && t - t_step_ <= params_.max_input_age) {
      dt = t - t_step_;
    } else if (started_) {
      faults |= kFaultTime;  // a stalled loop
    }
    started_ = true;
    t_step_ = t;
    faults |= feed_pose(t, pose) | feed_wrench(t, wrench) | check_imu(t);
  }
  // The robot as a reference, from this step's pose and program, for every use below
  // (restart_servo() leaves the estimated pose where it was, to rounding).
  const Pose robot = robot_as_reference();
  faults |= check_tracking(robot);
  if (params_.enabling_input && !enabled) faults |= kFaultNotEnabled;
  out.t = t_step_;
  out.faults = faults;

  const estimation::PoseDerivatives& motion = differentiator_.estimate();
  const contact::ContactEstimate& contact = contact_.estimate();
  running_ = running_ || (reference_started_ && contact.offset_ready);
  record(faults, t_step_);
  if (!reference_started_ && differentiator_.initialized()) {
    out.admittance_status = admittance_.reset(robot);
    reference_started_ = accepted(out.admittance_status);
  } else if (reference_started_) {
    supervise(faults, t_step_, robot);
    const Vector6d input =
        held_ || !contact.offset_ready ? Vector6d::Zero().eval() : contact.human;
    out.admittance_status = admittance_.update(input, motion.q_base_sensor, dt);
  }
  publish();
  // The reference goes to the robot now: the servo model's input from this time on.
  if (out.ready) differentiator_.command({t_step_, out.base_flange_ref.p, out.base_flange_ref.q});
  return out;
}

}  // namespace loadcomp::control
