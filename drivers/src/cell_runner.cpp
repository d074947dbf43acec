#include "loadcomp/drivers/cell_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/drivers/udp.hpp"

namespace loadcomp::drivers {
namespace {

/// Rest at the end of a stop: over the last kRestCycles cycles (0.1 s at 4 ms) the reported
/// flange moved less than kStillDistance and kStillAngle (1 mm/s and 0.01 rad/s on average; the
/// differentiator's estimates are too noisy at rest for that), the reference did not move, and
/// the robot is within kCaughtUp of it.
constexpr std::size_t kRestCycles = CellRunner::kRestCycles;
constexpr double kStillDistance = 1e-4;  // m
constexpr double kStillAngle = 1e-3;     // rad
constexpr double kCaughtUp = 2e-4;       // m
/// Cycles answered after asking the robot to leave external control, before giving up on it.
constexpr std::uint32_t kFinishingCycles = 50;
/// s after a bias request during which readings are withheld (records in flight are unbiased).
constexpr double kBiasSettling = 0.05;

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) noexcept {
  const Eigen::Quaterniond d = a * b.conjugate();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

constexpr std::uint32_t kTrackingFaults =
    control::kFaultTrackingPosition | control::kFaultTrackingOrientation;

/// The pipeline checks the tracking with the cell's limits (none in a dry run: nothing is sent).
control::PipelineParams pipeline_params(const CellRunnerParams& params) {
  control::PipelineParams p = params.pipeline;
  const double inf = std::numeric_limits<double>::infinity();
  p.max_tracking_error_position = params.dry_run ? inf : params.max_tracking_error;
  p.max_tracking_error_orientation = params.dry_run ? inf : params.max_tracking_angle;
  return p;
}

}  // namespace

void CellRunnerParams::validate() const {
  pipeline.validate();
  require(!pipeline.enabling_input, "pipeline.enabling_input",
          "no robot driver reads an enabling input yet: wire the enabling device into the "
          "robot's own safety circuit (its stop ends the run) and leave this false");
  require(std::isfinite(duration) && duration >= 0.0, "duration", "must be non-negative");
  require_positive(max_tracking_error, "max_tracking_error");
  require_positive(max_tracking_angle, "max_tracking_angle");
  require_positive(stop_timeout, "stop_timeout");
  require_positive(robot_timeout, "robot_timeout");
  require_positive(connect_timeout, "connect_timeout");
  require(priority >= 0 && priority <= 99, "priority", "must be 0 (none) to 99");
  require(queue_capacity > 0, "queue_capacity", "must be positive");
}

const char* to_string(RunPhase phase) noexcept {
  switch (phase) {
    case RunPhase::kConnecting: return "connecting";
    case RunPhase::kStarting: return "starting";
    case RunPhase::kRunning: return "running";
    case RunPhase::kStopping: return "stopping";
    case RunPhase::kFinishing: return "finishing";
    case RunPhase::kDone: return "done";
  }
  return "unknown";
}

const char* to_string(RunResult result) noexcept {
  switch (result) {
    case RunResult::kRunning: return "running";
    case RunResult::kCompleted: return "completed";
    case RunResult::kRobotNeverConnected: return "robot never connected";
    case RunResult::kRobotSilent: return "robot silent";
    case RunResult::kRobotStopped: return "robot stopped";
    case RunResult::kSensorFailed: return "sensor never streamed";
    case RunResult::kSensorFault: return "sensor fault";
    case RunResult::kTrackingError: return "tracking error";
    case RunResult::kNotAtRest: return "not at rest in time";
  }
  return "unknown";
}

int exit_code(RunResult result) noexcept { return result == RunResult::kCompleted ? 0 : 1; }

CellRunner::CellRunner(const Params& params, Robot& robot, ForceTorqueSensor& sensor)
    : params_(validated(params)),
      robot_(robot),
      sensor_(sensor),
      pipeline_(pipeline_params(params_)),
      records_(params.queue_capacity) {
  require(std::abs(params_.pipeline.differentiator.nominal_dt - robot.cycle_time()) < 1e-9,
          "pipeline.differentiator.nominal_dt",
          "must equal the robot's cycle of " + std::to_string(robot.cycle_time()) + " s");
}

void CellRunner::set_reason(const char* format, ...) noexcept {
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(reason_.data(), reason_.size(), format, args);
  va_end(args);
}

void CellRunner::begin_stop(RunResult result, double now) noexcept {
  if (phase_ >= RunPhase::kStopping) return;
  pending_ = result;
  phase_ = RunPhase::kStopping;
  t_stop_ = now;
}

void CellRunner::finish(RunResult result) noexcept {
  result_ = result;
  phase_ = RunPhase::kDone;
}

RunResult CellRunner::run(const std::atomic<bool>* interrupt) {
  interrupt_ = interrupt;
  realtime_ = make_realtime(params_.priority);
  const double period = robot_.cycle_time();
  while (poll(period) == RunResult::kRunning) {
  }
  sensor_.stop();
  return result_;
}

RunResult CellRunner::poll(double timeout) noexcept {
  if (phase_ == RunPhase::kDone) return result_;
  double now = monotonic_now();
  if (!started_) {
    started_ = true;
    t_begin_ = now;
    sensor_.start(now);
  }
  const std::array<int, 2> sockets = {robot_.fd(), sensor_.fd()};
  const double t_asleep = now;
  wait_readable(sockets, timeout);
  now = monotonic_now();
  // Time this thread was not running (it woke far later than asked, e.g. a stalled VM) is not
  // the robot's silence: the robot's datagrams of that time, if any, are read just below.
  const double overslept = now - t_asleep - std::max(timeout, 0.0);
  if (overslept > 2.0 * robot_.cycle_time()) {
    t_last_cycle_ += overslept;
    t_begin_ += overslept;
  }
  sensor_.service(now);
  bool have_cycle = false;
  for (RobotRead r; (r = robot_.read(cycle_)) != RobotRead::kNone;)
    have_cycle = have_cycle || r == RobotRead::kCycle;
  if (have_cycle) {
    sensor_.service(now);  // what came while the robot's datagrams were read
    on_cycle(cycle_, now);
  }
  if (phase_ == RunPhase::kDone) return result_;

  if (phase_ < RunPhase::kStopping &&
      (shutdown_.load(std::memory_order_relaxed) ||
       (interrupt_ != nullptr && interrupt_->load(std::memory_order_relaxed)))) {
    set_reason("shutdown requested");
    begin_stop(RunResult::kCompleted, now);
  }
  if (cycles_ == 0) {
    if (sensor_.link() == SensorLink::kFailed) {
      set_reason("no data from the F/T sensor (%s) after %llu start requests",
                 "drivers.sensor.address", static_cast<unsigned long long>(sensor_.stats().start_requests));
      finish(RunResult::kSensorFailed);
    } else if (now - t_begin_ > params_.connect_timeout) {
      if (robot_.stats().cycles > 0)
        set_reason("the robot sends but has not followed the replies within %.3g s "
                   "(drivers.robot.connect_timeout): %s", params_.connect_timeout, why_not_);
      else
        set_reason("no datagram from the robot within %.3g s (drivers.robot.connect_timeout): is "
                   "its program running and its remote address and port this computer's?",
                   params_.connect_timeout);
      finish(RunResult::kRobotNeverConnected);
    }
  } else if (now - t_last_cycle_ > params_.robot_timeout) {
    if (phase_ == RunPhase::kFinishing) {
      finish(pending_);  // the robot left external control, as asked
    } else {
      set_reason("the robot stopped sending for %.3g s after %llu cycles (its program stopped, "
                 "network, or the robot's timeout after late replies; drivers.robot.timeout)",
                 now - t_last_cycle_, static_cast<unsigned long long>(cycles_));
      finish(RunResult::kRobotSilent);
    }
  }
  return result_;
}

const control::WrenchSample* CellRunner::select_wrench(const WrenchReading& reading,
                                                       const RobotCycle& cycle,
                                                       double now) noexcept {
  if (reading.samples > 0) {
    health_ = reading.health;
    wrench_host_time_ = reading.t;
    if (reading.health == ReadingHealth::kOk) {
      wrench_ = {cycle.t, reading.wrench_sensor};
      have_wrench_ = true;
    } else if (reading.health == ReadingHealth::kFault && phase_ < RunPhase::kStopping) {
      set_reason("the F/T sensor reports status 0x%08x: %s", reading.status,
                 sensor_.describe_status(reading.status));
      begin_stop(RunResult::kSensorFault, now);
    }
  }
  if (phase_ >= RunPhase::kStopping || !have_wrench_ || health_ != ReadingHealth::kOk)
    return nullptr;
  if (t_bias_ >= 0.0 && now - t_bias_ < kBiasSettling) return nullptr;
  return &wrench_;
}

void CellRunner::on_cycle(const RobotCycle& c, double now) noexcept {
  t_last_cycle_ = now;
  if (!c.follows) {
    robot_.reply(nullptr);
    if (cycles_ == 0) {
      why_not_ = c.why_not;
      return;
    }
    set_reason("the robot stopped following the replies: %s", c.why_not);
    finish(RunResult::kRobotStopped);
    return;
  }
  ++cycles_;
  recent_[recent_count_++ % kRestCycles] = {c.pose.p_base_flange, c.pose.q_base_flange};
  if (phase_ == RunPhase::kConnecting) phase_ = RunPhase::kStarting;

  if (params_.bias_at_start && t_bias_ < 0.0 && sensor_.link() == SensorLink::kStreaming) {
    sensor_.bias();
    t_bias_ = now;
  }
  if (phase_ < RunPhase::kStopping) {
    if (sensor_.link() == SensorLink::kFailed) {
      set_reason("the F/T sensor never streamed (%llu start requests)",
                 static_cast<unsigned long long>(sensor_.stats().start_requests));
      begin_stop(RunResult::kSensorFailed, now);
    } else if (params_.duration > 0.0 && c.t >= params_.duration) {
      set_reason("duration of %.6g s reached", params_.duration);
      begin_stop(RunResult::kCompleted, now);
    }
  }
  const WrenchReading& reading = sensor_.take();
  const control::WrenchSample* wrench = select_wrench(reading, c, now);
  const control::PipelineOutput& out =
      pipeline_.step(c.t, &c.pose, wrench, false, c.has_program ? &c.program : nullptr);
  if ((out.faults & kTrackingFaults) != 0 && phase_ < RunPhase::kStopping) {
    set_reason("the robot does not follow: %.1f mm and %.3f rad from the reference "
               "(drivers.max_tracking_error, max_tracking_angle; correction clamped at "
               "drivers.robot.max_correction?)",
               out.tracking_error_position * 1e3, out.tracking_error_orientation);
    begin_stop(RunResult::kTrackingError, now);
  }
  robot_.reply(!params_.dry_run && out.ready ? &out.base_flange_ref : nullptr);
  const double t_replied = monotonic_now();

  if (phase_ == RunPhase::kStarting && out.ready && !out.latched &&
      pipeline_.contact_estimator().estimate().offset_ready)
    phase_ = RunPhase::kRunning;
  if (phase_ == RunPhase::kStopping) {
    const Pose& oldest = recent_[recent_count_ % kRestCycles];  // kRestCycles − 1 cycles ago
    const bool still = recent_count_ >= kRestCycles &&
                       (c.pose.p_base_flange - oldest.p).norm() < kStillDistance &&
                       angle_between(c.pose.q_base_flange, oldest.q) < kStillAngle;
    // A robot that did not follow is not waited for: only its own motion has to end. The
    // robot's own program moved it by (now − start) besides the reference (ProgramMotion).
    Eigen::Vector3d p_robot = c.pose.p_base_flange;
    if (c.has_program) p_robot -= c.program.base_flange_now.p - c.program.base_flange_start.p;
    const bool caught_up = params_.dry_run || !out.ready || pending_ == RunResult::kTrackingError ||
                           (out.base_flange_ref.p - p_robot).norm() < kCaughtUp;
    const bool late = now - t_stop_ > params_.stop_timeout;
    if ((pipeline_.admittance().at_rest() && still && caught_up) || late) {
      if (late && pending_ == RunResult::kCompleted) {
        set_reason("not at rest within drivers.stop_timeout = %.3g s", params_.stop_timeout);
        pending_ = RunResult::kNotAtRest;
      }
      phase_ = RunPhase::kFinishing;
      finishing_cycles_ = 0;
      if (robot_.can_request_stop()) robot_.request_stop();
    }
  } else if (phase_ == RunPhase::kFinishing) {
    if (!robot_.can_request_stop() || ++finishing_cycles_ > kFinishingCycles) finish(pending_);
  }

  CycleRecord& r = record_;
  r.sequence = c.sequence;
  r.t = c.t;
  r.pose = c.pose;
  r.has_program = c.has_program;
  r.program = c.program;
  r.wrench_given = wrench != nullptr;
  r.wrench_fresh = wrench != nullptr && wrench->t == c.t;
  r.wrench = wrench_;
  r.estimate = pipeline_.differentiator().estimate();
  r.contact = pipeline_.contact_estimator().estimate();
  r.twist = pipeline_.admittance().reference().twist;
  r.base_flange_ref = out.base_flange_ref;
  r.commanded = robot_.commanded();
  r.clamped = robot_.clamped();
  r.faults = out.faults;
  r.latched = out.latched;
  r.ready = out.ready;
  r.phase = phase_;
  r.pending = phase_ >= RunPhase::kStopping ? pending_ : RunResult::kRunning;
  r.late_replies = c.late_replies;
  r.skipped = c.skipped;
  r.samples = reading.samples;
  r.health = reading.samples > 0 ? reading.health : health_;
  r.sensor_status = reading.samples > 0 ? reading.status : 0;
  r.link = sensor_.link();
  r.wrench_age = wrench_host_time_ > 0.0 ? c.t_received - wrench_host_time_
                                         : std::numeric_limits<double>::quiet_NaN();
  r.t_received = c.t_received;
  r.t_read = now;
  r.t_replied = t_replied;
  if (!records_.push(r)) ++dropped_;
}

}  // namespace loadcomp::drivers
