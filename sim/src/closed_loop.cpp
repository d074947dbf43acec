#include "loadcomp/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {
namespace {

/// A stale input: while `stale`, the value `fresh` had at the first stale call (kept in `held`);
/// otherwise `fresh`, and the hold ends.
template <typename T>
const T& hold(bool stale, const T& fresh, T& held, bool& holding) noexcept {
  if (!stale) {
    holding = false;
    return fresh;
  }
  if (!holding) held = fresh, holding = true;
  return held;
}

}  // namespace

load::InertialParameters aluminium_cylinder() {
  return load::InertialParameters::from_com_inertia(
      1.042, Eigen::Vector3d(0.0, 0.0, 0.02 + 0.018),
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036));
}

load::InertialParameters perturbed(const load::InertialParameters& load, double relative_error,
                                   std::uint64_t seed) {
  if (relative_error == 0.0) return load;
  std::mt19937_64 rng(seed);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Vector10d phi = load.vector();
    for (int j = 0; j < 10; ++j) phi(j) *= (rng() & 1u) ? 1.0 + relative_error : 1.0 - relative_error;
    try {
      return load::InertialParameters::from_vector(phi);
    } catch (const std::invalid_argument&) {  // not physical: draw again
    }
  }
  throw std::invalid_argument("parameter_error: no physical perturbation found");
}

void ClosedLoopParams::validate() const {
  require_positive(rate, "rate");
  require_positive(duration, "duration");
  require(std::isfinite(script_delay) && script_delay >= 0.0, "script_delay",
                "must be non-negative");
  require(substeps >= 1, "substeps", "must be at least 1");
  require_finite(start.p, "start.position");
  require_unit(start.q, "start.orientation");
  robot.validate();
  sensor.validate();
  mount.validate();
  load.validate("load");
  require(std::isfinite(parameter_error) && parameter_error >= 0.0 && parameter_error < 0.5,
                "parameter_error", "must be in [0, 0.5)");
  human.validate();
  imu.validate();
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const std::string f = "faults[" + std::to_string(i) + "]";
    require(std::isfinite(faults[i].start) && std::isfinite(faults[i].end) &&
                      faults[i].end > faults[i].start,
                  f, "needs finite start < end");
    require_finite(faults[i].force_base, f + ".force");
  }
}

control::PipelineParams ClosedLoop::controller_params(const Params& p,
                                                      const load::InertialParameters& model) {
  control::PipelineParams c = p.pipeline;
  c.differentiator.nominal_dt = 1.0 / p.rate;
  c.differentiator.flange_to_sensor = p.robot.flange_to_sensor;
  c.contact.low_pass.sample_rate = p.rate;
  c.contact.compensation.load = model;
  c.contact.compensation.g_base = p.sensor.g_base;
  c.contact.compensation.reading = p.sensor.reading;
  c.contact.sensor_range = p.sensor.range;
  c.differentiator.imu.sensor_to_imu = {p.imu.p_sensor_imu, p.imu.q_sensor_imu};
  c.differentiator.imu.rate = p.imu.rate;
  c.differentiator.imu.g_base = p.sensor.g_base;
  if (p.mode == LoopMode::kOpen)
    c.max_tracking_error_position = c.max_tracking_error_orientation = control::kNoLimit;
  return c;
}

ClosedLoop::ClosedLoop(const Params& params, std::shared_ptr<const trajectory::Trajectory> script)
    : params_(validated(params)),
      script_(std::move(script)),
      model_load_(perturbed(params.load, params.parameter_error, params.parameter_seed)),
      pipeline_(controller_params(params, model_load_)),
      robot_(params.robot),
      sensor_(params.sensor, params.load),
      payload_(params.load, params.mount, params.sensor.g_base),
      human_(params.human),
      imu_(params.imu, params.sensor.g_base) {
  if (params_.mode == LoopMode::kOpen && !script_)
    throw std::invalid_argument("mode: open loop needs a trajectory");
  double duration = params_.duration;
  if (params_.mode == LoopMode::kOpen)
    duration = std::min(duration, params_.script_delay + script_->duration());
  steps_ = static_cast<int>(std::floor(duration * params_.rate + 1e-9)) + 1;
  if (params_.mode == LoopMode::kOpen) {
    robot_.set_motion(script_at(0.0));
  } else {
    robot_.reset(params_.start);
  }
  reference_ = {robot_.motion().p_base, robot_.motion().q_base};
  payload_.reset(robot_.motion());
  period_.reserve(static_cast<std::size_t>(params_.substeps) + 1);
  period_.push_back(robot_.motion());
  period_.back().t = 0.0;
  log_.reserve(static_cast<std::size_t>(steps_));
}

bool ClosedLoop::active(FaultInjection::Kind kind, double t) const noexcept {
  for (const FaultInjection& f : params_.faults)
    if (f.kind == kind && t >= f.start && t < f.end) return true;
  return false;
}

Vector6d ClosedLoop::env_load(double t) const noexcept {
  const Eigen::Quaterniond& q = payload_.q_base_load();
  Vector6d w = human_.wrench_load(t, q);
  for (const FaultInjection& f : params_.faults) {
    if (f.kind != FaultInjection::kSaturation || t <= f.start || t >= f.end) continue;
    w.head<3>() += q.conjugate() * (std::sin(M_PI * (t - f.start) / (f.end - f.start)) * f.force_base);
  }
  return w;
}

trajectory::TrajectoryPoint ClosedLoop::script_at(double t) const {
  trajectory::TrajectoryPoint m = script_->at(std::clamp(t - params_.script_delay, 0.0, script_->duration()));
  m.t = t;
  return m;
}

trajectory::TrajectoryPoint ClosedLoop::period_motion(double t) const noexcept {
  if (t <= period_.front().t) return period_.front();
  if (t >= period_.back().t) return period_.back();
  std::size_t j = 1;
  while (period_[j].t < t) ++j;
  const trajectory::TrajectoryPoint &a = period_[j - 1], &b = period_[j];
  const double s = (t - a.t) / (b.t - a.t);
  trajectory::TrajectoryPoint m;
  m.t = t;
  m.p_base = a.p_base + s * (b.p_base - a.p_base);
  m.q_base = a.q_base.slerp(s, math::same_hemisphere(b.q_base, a.q_base));
  m.v_base = a.v_base + s * (b.v_base - a.v_base);
  m.a_base = a.a_base + s * (b.a_base - a.a_base);
  m.omega_body = a.omega_body + s * (b.omega_body - a.omega_body);
  m.domega_body = a.domega_body + s * (b.domega_body - a.domega_body);
  return m;
}

bool ClosedLoop::step() {
  if (k_ >= steps_) return false;
  const double dt = 1.0 / params_.rate;
  const double t = k_ * dt;
  if (active(FaultInjection::kClockStuck, t)) {
    if (!clock_stuck_) t_clock_stuck_ = t, clock_stuck_ = true;
  } else {
    clock_stuck_ = false;
  }
  const double t_clock = clock_stuck_ ? t_clock_stuck_ : t;  // what the controller's clock says

  // 1. Measurements.
  const estimation::FlangePoseSample pose = robot_.measure(t_clock);
  const estimation::FlangePoseSample* pose_in =
      &hold(active(FaultInjection::kPoseStale, t), pose, frozen_pose_, pose_frozen_);
  if (active(FaultInjection::kPoseMissing, t)) pose_in = nullptr;

  control::WrenchSample wrench{t_clock, sensor_.read_wrench(t, payload_.sensor_on_load())};
  if (active(FaultInjection::kReadingNan, t))
    wrench.reading_sensor.setConstant(std::numeric_limits<double>::quiet_NaN());
  const control::WrenchSample* wrench_in =
      &hold(active(FaultInjection::kReadingStale, t), wrench, frozen_wrench_, wrench_frozen_);
  if (active(FaultInjection::kReadingMissing, t)) wrench_in = nullptr;

  if (params_.imu.enabled && imu_.due(t)) {  // a new sample goes to the pipeline once
    ImuSample imu = imu_.sample_at(t, [this](double t_k) { return period_motion(t_k); });
    if (clock_stuck_) imu.t = t_clock;
    if (active(FaultInjection::kImuNan, t)) {
      imu.gyro_imu.setConstant(std::numeric_limits<double>::quiet_NaN());
      imu.specific_force_imu.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    const ImuSample& reported =
        hold(active(FaultInjection::kImuStale, t), imu, frozen_imu_, imu_frozen_);
    if (!active(FaultInjection::kImuMissing, t)) {
      reported_imu_ = reported;
      pipeline_.imu(reported_imu_);
    }
  }

  // 2. Control.
  const bool enabled = !active(FaultInjection::kEnablingReleased, t);
  const control::PipelineOutput& out = pipeline_.step(t_clock, pose_in, wrench_in, enabled);

  // 3. Record.
  StepRecord r;
  r.t = t;
  r.truth = robot_.motion();
  r.truth.t = t;
  r.estimate = pipeline_.differentiator().estimate();
  r.contact = pipeline_.contact_estimator().estimate();
  r.reference = out.base_sensor_ref;
  r.reference_twist = pipeline_.admittance().reference().twist;
  r.reference_acceleration = pipeline_.admittance().reference().acceleration;
  r.human = payload_.load_to_sensor(env_load(t));
  r.reading = wrench.reading_sensor;
  r.has_imu = params_.imu.enabled;
  if (r.has_imu) r.imu = reported_imu_;
  r.faults = out.faults;
  r.latched = out.latched;
  r.ready = out.ready;
  log_.push_back(r);

  // 4. Plant to t + dt.
  const int n = params_.substeps;
  const double h = dt / n;
  if (active(FaultInjection::kRobotHeld, t)) {
    if (!robot_held_) held_ = {robot_.motion().p_base, robot_.motion().q_base}, robot_held_ = true;
  } else {
    robot_held_ = false;
  }
  const Pose target = robot_held_                                           ? held_
                      : (params_.mode == LoopMode::kClosed && out.ready) ? out.base_sensor_ref
                                                                          : reference_;
  const Eigen::Quaterniond q_from = reference_.q;
  const Eigen::Quaterniond q_to = math::same_hemisphere(target.q, q_from);
  period_.clear();
  period_.push_back(robot_.motion());
  period_.back().t = t;
  for (int j = 1; j <= n; ++j) {
    const double tj = t + j * h;
    const Vector6d env = env_load(tj - h);
    if (params_.mode == LoopMode::kClosed) {
      const double s = static_cast<double>(j) / n;
      const Pose r_j{reference_.p + s * (target.p - reference_.p), q_from.slerp(s, q_to)};
      robot_.step(r_j, h);
    } else {
      robot_.set_motion(script_at(tj));
    }
    payload_.advance(robot_.motion(), env, h);
    period_.push_back(robot_.motion());
    period_.back().t = tj;
  }
  reference_ = {target.p, q_to};
  ++k_;
  return true;
}

const std::vector<StepRecord>& ClosedLoop::run() {
  while (step()) {
  }
  return log_;
}

}  // namespace loadcomp::sim
