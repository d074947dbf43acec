#include "loadcomp/control/pipeline.hpp"

#include <cmath>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::control {

void PipelineParams::validate() const {
  differentiator.validate();
  contact.validate();
  admittance.validate();
  require_positive(max_input_age, "max_input_age");
  require_finite(resume_delay, "resume_delay");
  require(resume_delay >= 0.0, "resume_delay", "must be non-negative");
  require(std::abs(contact.low_pass.sample_rate * differentiator.nominal_dt - 1.0) < 1e-9,
                "contact.low_pass.sample_rate", "must equal the loop rate 1/differentiator.nominal_dt");
}

Pipeline::Pipeline(const Params& params)
    : params_(validated(params)),
      differentiator_(params.differentiator),
      contact_(params.contact),
      admittance_(params.admittance) {}

void Pipeline::reset() noexcept {
  differentiator_.reset();
  contact_.reset();
  started_ = reference_started_ = have_pose_ = have_wrench_ = false;
  output_ = PipelineOutput{};
}

std::uint32_t Pipeline::feed_pose(double t, const estimation::FlangePoseSample* pose) noexcept {
  if (pose == nullptr) return kFaultPoseMissing;
  std::uint32_t faults = kFaultNone;
  if (!(have_pose_ && pose->t == t_pose_)) {  // a new sample (a repeated one is not re-fed)
    output_.differentiator_status = differentiator_.update(*pose);
    if (accepted(output_.differentiator_status)) {
      have_pose_ = true;
      t_pose_ = pose->t;
    } else {
      faults |= kFaultPoseInvalid;
    }
  }
  if (!have_pose_ || t - t_pose_ > params_.max_input_age) faults |= kFaultPoseStale;
  return faults;
}

std::uint32_t Pipeline::feed_wrench(double t, const WrenchSample* wrench) noexcept {
  if (wrench == nullptr) return kFaultWrenchMissing;
  if (!differentiator_.initialized()) return kFaultNone;  // nothing to compensate with yet
  std::uint32_t faults = kFaultNone;
  if (!(have_wrench_ && wrench->t == t_wrench_)) {
    const Status s = contact_.update(wrench->t, wrench->reading_sensor, differentiator_.estimate());
    output_.contact_status = s;
    if (s == Status::kNonFinite || s == Status::kTimeNotIncreasing) {
      faults |= kFaultWrenchInvalid;
    } else {
      have_wrench_ = true;
      t_wrench_ = wrench->t;
      if (s == Status::kSaturated) faults |= kFaultSaturated;
    }
  } else if (contact_.estimate().saturated) {
    faults |= kFaultSaturated;  // the newest reading is still the saturated one
  }
  if (!have_wrench_ || t - t_wrench_ > params_.max_input_age) faults |= kFaultWrenchStale;
  return faults;
}

const PipelineOutput& Pipeline::step(double t, const estimation::FlangePoseSample* pose,
                                     const WrenchSample* wrench) noexcept {
  PipelineOutput& out = output_;
  if (!std::isfinite(t) || (started_ && !(t > t_step_))) {
    out.faults = kFaultTime;
    out.latched = true;
    admittance_.stop();
    return out;
  }
  out.t = t;
  out.faults = feed_pose(t, pose) | feed_wrench(t, wrench);

  const estimation::PoseDerivatives& motion = differentiator_.estimate();
  if (!reference_started_ && differentiator_.initialized()) {
    out.admittance_status = admittance_.reset({motion.p_base_sensor, motion.q_base_sensor});
    reference_started_ = accepted(out.admittance_status);
  } else if (reference_started_) {
    const contact::ContactEstimate& contact = contact_.estimate();
    const bool quiet = out.faults == kFaultNone && contact.offset_ready &&
                       (contact.human.array() == 0.0).all();
    if (out.faults != kFaultNone) {
      out.latched = true;
      admittance_.stop();
    }
    if (!out.latched || !quiet) {
      t_quiet_ = t;
    } else if (t - t_quiet_ >= params_.resume_delay) {
      out.latched = false;
      admittance_.resume();
    }
    const Vector6d input =
        out.latched || !contact.offset_ready ? Vector6d::Zero().eval() : contact.human;
    out.admittance_status = admittance_.update(input, motion.q_base_sensor, t - t_step_);
  }
  started_ = true;
  t_step_ = t;

  out.ready = reference_started_;
  if (out.ready) {
    const AdmittanceReference& ref = admittance_.reference();
    const Pose& flange_to_sensor = params_.differentiator.flange_to_sensor;
    out.base_sensor_ref = {ref.p_base_ref, ref.q_base_ref};
    out.base_flange_ref.q = ref.q_base_ref * flange_to_sensor.q.conjugate();
    out.base_flange_ref.p = ref.p_base_ref - out.base_flange_ref.q * flange_to_sensor.p;
  }
  return out;
}

}  // namespace loadcomp::control
