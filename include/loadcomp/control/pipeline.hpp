#pragma once
/// @file The whole control scheme of the paper's Fig. 2 in one real-time block: pose
/// differentiator → contact estimator → admittance controller, with the supervision a robot
/// needs (faults, latch, resume, enabling input, offset re-estimation).

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/control/admittance_controller.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/core/motion.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::control {

/// How motion resumes after a fault latched (`pipeline.resume`).
enum class ResumeMode {
  kAutomatic,    ///< once no fault remains and the human input has been zero for resume_delay
  kAcknowledge,  ///< the same, counted from an acknowledge() accepted while no fault remained
};

/// The supervision settings (the `pipeline:` keys of the configuration).
struct PipelineSupervisionParams {
  /// s: a pose or reading whose timestamp is older than this at the step's time is stale; a
  /// step more than this after the previous one is a stalled loop (kFaultTime). Also the bound
  /// on the reading/pose alignment. Default 20 ms: 10 periods at 500 Hz, 5 RSI cycles of 4 ms.
  double max_input_age = 0.02;
  /// s: after a fault, the faults must stay clear and the human input zero for this long before
  /// motion resumes (so a threshold still wide after a restart cannot release it early).
  double resume_delay = 0.2;
  ResumeMode resume = ResumeMode::kAutomatic;
  /// m and rad: ‖p_ref − p̂‖ and the angle between q_ref and q̂ (the reference last sent and the
  /// measured sensor pose, less the robot's own programmed motion) above these are a tracking
  /// fault; kNoLimit (+inf) disables. A stiff
  /// robot lags a ramp of speed v by v·2/λ (critically damped loop G = λ²/(s+λ)²: 21 ms at
  /// 15 Hz, 5.3 mm at 0.25 m/s) plus v·T for a transport delay T (RSI 8–12 ms round trip, EGM
  /// up to ≈ 25 ms: 6 mm). The defaults are twice that worst case at the admittance's default
  /// speed limits: 2·0.25 m/s·46 ms ≈ 25 mm and 2·0.5 rad/s·46 ms ≈ 0.05 rad. Scale them with
  /// max_linear_speed and max_angular_speed.
  double max_tracking_error_position = 0.025;
  double max_tracking_error_orientation = 0.05;
  /// true: an enabling input (a three-position enabling switch, a digital input of the robot)
  /// must be held for motion; step()'s `enabled` argument carries it. false: it is ignored.
  bool enabling_input = false;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct PipelineParams : PipelineSupervisionParams {
  estimation::PoseDifferentiatorParams differentiator;  ///< its flange_to_sensor is used throughout
  contact::ContactEstimatorParams contact;              ///< low_pass.sample_rate = the loop rate
  AdmittanceControllerParams admittance;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One F/T reading: [f; τ] in sensor axes, in the configured reading convention, at time t.
struct WrenchSample {
  double t = 0.0;                               ///< s, when the sensor measured it (pipeline clock)
  Vector6d reading_sensor = Vector6d::Zero();   ///< N, N·m
};

/// The robot's own programmed motion under loadcomp's corrections (KUKA: a KRL motion with RSI
/// corrections superposed, RSol): its programmed flange pose now and at the reference's start.
/// For a flange reference ref the robot goes to
///   p = ref.p + (now.p − start.p),   q = ref.q · start.q⁻¹ · now.q   (base frame),
/// so the measured pose {p̂, q̂} stands for the reference {p̂ − (now.p − start.p), q̂ · now.q⁻¹ ·
/// start.q}: the tracking error and the held reference's moves to the robot use that one.
/// Both poses are checked like a measured one: finite, |‖q‖ − 1| ≤ kQuaternionNormTolerance
/// (then q is normalised). A program that fails is kFaultProgramInvalid and is not used: the
/// last accepted one stays in force.
struct ProgramMotion {
  Pose base_flange_start;  ///< programmed flange pose when the corrections started (base frame)
  Pose base_flange_now;    ///< programmed flange pose of this step (base frame)
};

/// Fault bits of PipelineOutput::faults. Any fault latches and stops the motion at the
/// acceleration limits.
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultPoseMissing = 1u << 0,     ///< no pose given this step
  kFaultPoseStale = 1u << 1,       ///< newest pose older than max_input_age
  kFaultPoseInvalid = 1u << 2,     ///< the differentiator rejected it (non-finite, not unit, time back)
  kFaultWrenchMissing = 1u << 3,   ///< no reading given this step
  kFaultWrenchStale = 1u << 4,     ///< newest reading older than max_input_age
  kFaultWrenchInvalid = 1u << 5,   ///< the contact estimator rejected the reading
  kFaultSaturated = 1u << 6,       ///< a reading component at or beyond the sensor's range
  /// The clock contract is broken: the step's time is non-finite, not after the previous
  /// step's, or more than max_input_age after it (a stalled loop); or an input is stamped
  /// after the step's time (that input is not used).
  kFaultTime = 1u << 7,
  kFaultTrackingPosition = 1u << 8,     ///< ‖p_ref − p̂‖ > max_tracking_error_position
  kFaultTrackingOrientation = 1u << 9,  ///< ∠(q_ref, q̂) > max_tracking_error_orientation
  kFaultNotEnabled = 1u << 10,          ///< enabling_input configured and not held
  /// The step's ProgramMotion was rejected (non-finite, a quaternion not unit): the last
  /// accepted program stays in use; without it the tracking error and the held reference's
  /// move to the robot would take the program's motion for the robot's.
  kFaultProgramInvalid = 1u << 11,
  /// differentiator.imu.enabled: no IMU sample given within max_input_age, or the last one
  /// given was rejected (non-finite, time not after the previous one).
  kFaultImu = 1u << 12,
};
inline constexpr int kFaultCount = 13;  ///< bits 0 … kFaultCount − 1 are used

/// The name of one fault bit ("pose_missing", …; "" for anything else).
const char* fault_name(std::uint32_t bit) noexcept;

/// What a supervisor or an HMI reads about faults. Counters run from the construction or the
/// last reset().
struct FaultLog {
  std::uint32_t first = kFaultNone;  ///< the faults of the step that latched last (the first ones)
  double t_latched = 0.0;            ///< s, the time of that step (for kFaultTime: the last valid one)
  std::uint32_t since_latch = kFaultNone;  ///< every fault seen from that latch to its release
  std::uint64_t latches = 0;               ///< latches
  std::array<std::uint64_t, kFaultCount> events{};  ///< per bit: steps where it rose
  std::array<std::uint64_t, kFaultCount> steps{};   ///< per bit: steps where it was set
};

/// The result of a step. The reference is the pose to send to the robot's position controller.
struct PipelineOutput {
  double t = 0.0;
  Pose base_sensor_ref;   ///< P_ref of the sensor frame in the base frame
  Pose base_flange_ref;   ///< the same reference for the flange (what most robots take)
  std::uint32_t faults = kFaultNone;  ///< faults of this step (Fault bits)
  bool latched = false;   ///< a fault latched: motion is held until the resume rules release it
  /// Motion is held: latched, an offset re-estimation, or the wait before the release.
  bool held = false;
  /// Latched, ResumeMode::kAcknowledge, no acknowledgement taken yet.
  bool awaiting_acknowledge = false;
  /// An offset re-estimation was requested and has not completed: motion is held.
  bool estimating_offset = false;
  bool ready = false;     ///< started: a pose has initialised the reference
  double tracking_error_position = 0.0;     ///< m, ‖p_ref − p̂‖ at this step (0 before ready)
  double tracking_error_orientation = 0.0;  ///< rad, ∠(q_ref, q̂)
  /// s, the reading's timestamp minus the newest pose's, over which the motion was carried to
  /// the reading (clamped to ±max_input_age).
  double reading_alignment = 0.0;
  FaultLog fault_log;
  Status differentiator_status = Status::kNotReady;
  Status contact_status = Status::kNotReady;
  Status admittance_status = Status::kNotReady;
  /// The step's ProgramMotion: kOk (used, or none given), kNonFinite or kBadQuaternion
  /// (rejected: kFaultProgramInvalid).
  Status program_status = Status::kOk;
};

/// Per step at time t (s), with the newest pose and reading (nullptr when missing):
///   1. a pose newer than the last one goes to the PoseDifferentiator (Sec. III);
///   2. a reading newer than the last one goes to the ContactEstimator (Sec. IV) with the
///      differentiator's estimate evaluated at the reading's time (below); its `human` wrench
///      is the admittance input;
///   3. the AdmittanceController (Eq. 1) integrates over Δt = t − t_previous into P_ref.
///
/// Clock contract. One monotonic clock (e.g. CLOCK_MONOTONIC in s) for t, FlangePoseSample::t
/// and WrenchSample::t. An input's timestamp is the instant it was measured on that clock, not
/// when it arrived: the driver maps the device's time onto it (RSI's IPOC, EGM's header time:
/// t = device time + offset with offset = the minimum of t_received − device time; a sensor
/// without a usable clock, e.g. Net F/T RDT: t = t_received − its known latency). No input may
/// be stamped after the step's t (kFaultTime); t advances by the loop period, paced by the
/// robot's datagrams. Since the F/T reading and the robot's pose arrive with different delays,
/// the motion handed to the contact estimator is the estimate at the reading's timestamp: the
/// last kHistory pose estimates are kept; between two of them the motion is interpolated
/// (slerp for q, linear for the rest), beyond the newest (or oldest) it is carried with its own
/// derivatives (Eq. 26: q ⊗ exp(½(ω·δ + ½ω̇·δ²)), ω + ω̇·δ, v + a·δ; a, ω̇ and the σ held),
/// with |δ| ≤ max_input_age.
///
/// Start. The reference starts at the first accepted pose and holds still until the contact
/// estimator's offset is known (by offset_mode: estimated at rest, tared at the first reading's
/// pose, or fixed). From then on the pipeline runs and faults latch.
///
/// Faults. A missing, stale or invalid input, a saturated sensor, a broken clock contract, a
/// tracking error beyond its limits, or a released enabling input sets its bit in `faults` and
/// latches: AdmittanceController::stop decelerates the reference to rest within the acceleration
/// limits (on a kFaultTime step, whose time cannot be used, by one nominal period
/// differentiator.nominal_dt; a stalled step integrates over that period too) and holds it.
/// Once the held reference and the robot have been at rest (‖v̂‖, ‖ω̂‖ within the offset
/// estimation's max_speed, max_angular_speed, with a current pose) for resume_delay, the held
/// reference is moved once to the measured pose p̂, q̂ (less the robot's own programmed motion,
/// ProgramMotion): a robot that was held back (an obstacle,
/// its own protective stop) is not left pressing toward a reference ahead of it, and does not
/// jump there when it can move again; that also clears its tracking fault. Release: no fault, the offset known, the reference at
/// rest and the human input zero (inside the dead-zone) without a break for resume_delay — with
/// ResumeMode::kAcknowledge counted from an acknowledge() taken while no fault remained (a new
/// fault voids it). On release the reference restarts at rest from the measured pose, so the
/// robot never moves back to a stale reference. A robot that recovers while the reference still
/// decelerates follows it (at most the tracking limit plus the stopping distance v²/2a ahead).
///
/// The loop's own command (differentiator.servo.enabled): each step hands the flange reference it
/// outputs to the differentiator (PoseDifferentiator::command), stamped with the step's time: the
/// known input of its servo model from then on. When the held reference is moved to the measured
/// pose, the servo model restarts there too (it followed the references, not the held robot).
///
/// Offset re-estimation (request_offset_estimation()): motion is held (decelerate, then hold);
/// once the reference is at rest the contact estimator estimates F_o again from a rest window
/// (its OffsetEstimator refuses windows while the robot still settles or the load is touched,
/// and starts again); when it completes, motion resumes under the release rule above (the
/// request itself is the acknowledgement). Faults latch independently meanwhile.
///
/// step(), reset(), acknowledge() and request_offset_estimation() are real-time safe: no
/// allocation, no exceptions, no I/O, no locks; call them all from the thread that steps (an HMI
/// hands its requests over, e.g. through an atomic flag).
class Pipeline {
 public:
  using Params = PipelineParams;
  static constexpr int kHistory = 32;  ///< pose estimates kept for the alignment

  /// Validates params; throws std::invalid_argument naming the field.
  explicit Pipeline(const Params& params);

  /// `enabled`: the enabling input is held; used only with params.enabling_input (then a
  /// released input, including the default false, is kFaultNotEnabled). `program`: the robot's
  /// own programmed motion this step, nullptr when its program stands still (ProgramMotion);
  /// an invalid one is kFaultProgramInvalid and leaves the program last accepted in use.
  const PipelineOutput& step(double t, const estimation::FlangePoseSample* pose,
                             const WrenchSample* wrench, bool enabled = false,
                             const ProgramMotion* program = nullptr) noexcept;
  /// An IMU sample (differentiator.imu.enabled; otherwise ignored), to be given before the
  /// step of the same loop period (PoseDifferentiator::imu). Its status is returned; a
  /// rejected sample, or none within max_input_age, is kFaultImu at the next step.
  Status imu(const ImuSample& sample) noexcept;
  /// Forgets everything (fault log included): the next accepted pose restarts the reference.
  void reset() noexcept;
  /// ResumeMode::kAcknowledge: takes the acknowledgement of the latch when the last step had no
  /// fault; returns whether it was taken (false: nothing latched, or a fault remains).
  bool acknowledge() noexcept;
  /// Holds the motion and estimates the sensor's offset again once at rest. Returns false (and
  /// does nothing) before the pipeline runs (reference started, offset known).
  bool request_offset_estimation() noexcept;

  const PipelineOutput& output() const noexcept { return output_; }
  const estimation::PoseDifferentiator& differentiator() const noexcept { return differentiator_; }
  const contact::ContactEstimator& contact_estimator() const noexcept { return contact_; }
  const AdmittanceController& admittance() const noexcept { return admittance_; }
  /// The motion handed to the contact estimator with the last reading (at its timestamp).
  const MotionEstimate& reading_motion() const noexcept { return reading_motion_; }
  const Params& params() const noexcept { return params_; }

 private:
  std::uint32_t feed_program(const ProgramMotion* program) noexcept;
  std::uint32_t feed_pose(double t, const estimation::FlangePoseSample* pose) noexcept;
  std::uint32_t feed_wrench(double t, const WrenchSample* wrench) noexcept;
  /// `measured`: this step's robot_as_reference().
  std::uint32_t check_tracking(const Pose& measured) noexcept;
  std::uint32_t check_imu(double t) const noexcept;
  void record(std::uint32_t faults, double t) noexcept;
  /// `robot`: this step's robot_as_reference().
  void supervise(std::uint32_t faults, double t, const Pose& robot) noexcept;
  /// The estimated sensor pose as the reference that puts the robot there (ProgramMotion);
  /// computed once per step, once the inputs are fed.
  Pose robot_as_reference() const noexcept;
  /// The differentiator's estimate at time t (see the class comment).
  void motion_at(double t) noexcept;
  void publish() noexcept;

  Params params_;
  estimation::PoseDifferentiator differentiator_;
  contact::ContactEstimator contact_;
  AdmittanceController admittance_;
  bool started_ = false;            ///< a step has run (t_step_ valid)
  bool reference_started_ = false;  ///< the admittance reference was reset to a pose
  bool running_ = false;            ///< reference started and the offset known once: faults latch
  bool latched_ = false;
  bool held_ = false;               ///< motion held (stop in force) until the release
  bool settled_ = false;            ///< ... and the held reference was moved to the robot at rest
  bool acknowledged_ = false;       ///< kAcknowledge: the latch was acknowledged without a fault
  bool offset_hold_ = false;        ///< a re-estimation was requested and has not completed
  bool offset_restarted_ = false;   ///< ... and the contact estimator has been restarted
  double t_step_ = 0.0;
  bool have_imu_ = false, imu_rejected_ = false;
  double t_imu_ = 0.0;     ///< timestamp of the newest IMU sample taken
  bool have_pose_ = false;
  double t_pose_ = 0.0;    ///< timestamp of the newest accepted pose
  bool have_wrench_ = false;
  double t_wrench_ = 0.0;  ///< timestamp of the newest accepted reading
  double t_quiet_ = 0.0;   ///< while held: since when the release conditions hold
  double t_rest_ = 0.0;    ///< while held: since when the reference and the robot are at rest
  std::uint32_t previous_faults_ = kFaultNone;
  std::array<estimation::PoseDerivatives, kHistory> history_;  ///< ring, newest at history_head_
  int history_size_ = 0;
  int history_head_ = 0;
  MotionEstimate reading_motion_;
  /// A ProgramMotion is in force: this step's, or the last accepted one if this step's was
  /// rejected (false when the step gave none).
  bool have_program_ = false;
  ProgramMotion program_;  ///< ... its quaternions normalised
  PipelineOutput output_;
};

}  // namespace loadcomp::control
