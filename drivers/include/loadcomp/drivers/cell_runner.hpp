#pragma once
/// @file The cell runner: control::Pipeline between a real robot and a real F/T sensor, in one
/// real-time thread paced by the robot's cycles (what `loadcomp run` executes).

#include <array>
#include <atomic>
#include <cstdint>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/drivers/ft_sensor.hpp"
#include "loadcomp/drivers/realtime.hpp"
#include "loadcomp/drivers/robot.hpp"
#include "loadcomp/drivers/spsc_queue.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::drivers {

struct CellRunnerParams {
  control::PipelineParams pipeline;  ///< differentiator.nominal_dt must be the robot's cycle
  bool dry_run = false;      ///< compute everything, command nothing (hold at the first pose)
  double duration = 0.0;     ///< s of robot time from the first cycle, then a normal stop; 0: none
  /// m and rad: the pipeline's tracking limits in the cell (they replace
  /// pipeline.max_tracking_error_*); the pipeline's tracking fault ends the run.
  double max_tracking_error = 0.05;  ///< m, ‖p_ref − p̂‖ of the sensor frame
  double max_tracking_angle = 0.3;   ///< rad, ∠(q_ref, q̂)
  double stop_timeout = 3.0;         ///< s to come to rest once stopping
  double robot_timeout = 0.1;        ///< s of robot silence, once started, that ends the run
  double connect_timeout = 60.0;     ///< s to wait for the robot's first cycle
  bool bias_at_start = false;        ///< bias the sensor once it streams (before the offset window)
  int priority = 0;                  ///< SCHED_FIFO priority of run()'s thread; 0: normal
  std::size_t queue_capacity = 4096; ///< cycle records buffered for the recorder (16 s at 250 Hz)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

enum class RunPhase : std::uint8_t {
  kConnecting,  ///< waiting for the robot's first cycle (the sensor stream is being started)
  kStarting,    ///< answering with holds until the sensor streams, the offset is known and the pipeline releases the motion
  kRunning,     ///< hand guiding (the pipeline may still stop on a fault and resume)
  kStopping,    ///< decelerating to rest at the pipeline's limits, answering every cycle
  kFinishing,   ///< at rest: asking the robot to leave external control, answering until it does
  kDone,
};

enum class RunResult : std::uint8_t {
  kRunning,              ///< not finished
  kCompleted,            ///< duration reached or shutdown requested, robot brought to rest
  kRobotNeverConnected,  ///< no cycle within connect_timeout
  kRobotSilent,          ///< the robot stopped sending (RSI stopped, network, robot error)
  kRobotStopped,         ///< the robot stopped following the replies (motors off, program or EGM stopped)
  kSensorFailed,         ///< the sensor never streamed
  kSensorFault,          ///< the sensor reported a hardware or configuration fault
  kTrackingError,        ///< the robot did not follow the reference
  kNotAtRest,            ///< not at rest within stop_timeout
};

const char* to_string(RunPhase phase) noexcept;
const char* to_string(RunResult result) noexcept;
/// 0 for kCompleted, 1 otherwise (the process exit code of `loadcomp run`).
int exit_code(RunResult result) noexcept;

/// Everything about one control cycle: what the pipeline got, what it gave, what was sent.
struct CycleRecord {
  std::uint64_t sequence = 0;
  double t = 0.0;           ///< s, robot time (the pipeline's step time)
  estimation::FlangePoseSample pose;       ///< as given to the pipeline
  bool has_program = false;                ///< the robot reported its own programmed motion
  control::ProgramMotion program;          ///< ... as given to the pipeline (when has_program)
  bool wrench_given = false;               ///< a reading was given (possibly the previous one)
  bool wrench_fresh = false;               ///< ... and it is new this cycle (then `wrench` was fed)
  control::WrenchSample wrench;            ///< the reading given
  estimation::PoseDerivatives estimate;    ///< the differentiator after the step
  contact::ContactEstimate contact;        ///< the contact estimator after the step
  Vector6d twist = Vector6d::Zero();       ///< the admittance controller's V
  Pose base_flange_ref;                    ///< the pipeline's flange reference
  Pose commanded;                          ///< what the robot was told (after clamping; hold in a dry run)
  bool clamped = false;
  std::uint32_t faults = 0;                ///< control::Fault bits
  bool latched = false, ready = false;
  RunPhase phase = RunPhase::kConnecting;
  RunResult pending = RunResult::kRunning; ///< the result the run is heading to
  std::int64_t late_replies = -1;          ///< the robot's count (−1: not reported)
  std::uint32_t skipped = 0;               ///< robot cycles missed before this one
  std::uint32_t samples = 0;               ///< sensor samples in this cycle's reading
  ReadingHealth health = ReadingHealth::kOk;
  std::uint32_t sensor_status = 0;
  SensorLink link = SensorLink::kIdle;
  double wrench_age = 0.0;     ///< s, receipt of the robot's datagram − centre of the reading
  double t_received = 0.0;     ///< s, host monotonic: kernel receipt of the robot's datagram
  double t_read = 0.0;         ///< s, host: the datagram read by the runner
  double t_replied = 0.0;      ///< s, host: the reply handed to the kernel
};

/// Per robot cycle (one datagram in, one reply out, on the calling thread):
///   1. the sensor's datagrams are drained and the reading of the last period taken
///      (ForceTorqueSensor::take: the mean of the samples, see the sensor's driver);
///   2. control::Pipeline::step(t, pose, reading) with t the robot's clock and the pose its
///      actual flange pose; the reading is given stamped with t when new, the previous one when
///      nothing new came (the pipeline's max_input_age then decides), none while the sensor is
///      not healthy, while stopping, or just after a bias;
///   3. the reply: the pipeline's flange reference, or a hold before it is ready and in a dry
///      run;
///   4. a CycleRecord is pushed to records() (dropped, and counted, when the queue is full).
/// Between cycles the thread sleeps in poll() on both sockets, so sensor datagrams are read as
/// they come with their kernel timestamps.
///
/// Cycles in which the robot does not follow (RobotCycle::follows false) are answered with a hold
/// (the driver sends the robot's own pose) and not given to the pipeline: before the first
/// following cycle the run is still connecting; after it they end the run (kRobotStopped).
/// Start-up: the sensor stream is requested before the first cycle; the pipeline holds the
/// reference at the first pose until the sensor streams and the offset is estimated at rest
/// (contact.offset.mode: estimate) and it releases the motion (kRunning).
/// Stops: the duration, request_shutdown() or the interrupt flag decelerate to rest (the reading
/// is withheld, which stops the pipeline at its acceleration limits) until the reference stands,
/// the robot is within 0.2 mm of it and its reported flange moved less than 0.1 mm and 1 mrad
/// over the last kRestCycles cycles (0.1 s at 4 ms), then the robot is asked to
/// leave external control (Robot::request_stop) and answered until it goes silent, and the result
/// is kCompleted; a sensor fault, a tracking error or a sensor that never streams stop the same
/// way with their result; robot silence ends at once. run() stops the sensor stream on return.
/// Tracking (not in a dry run): the pipeline's check of the reference last sent against the
/// estimated pose, with max_tracking_error and max_tracking_angle as its limits; its fault ends
/// the run with kTrackingError.
///
/// poll() is real-time safe: no allocation, no exceptions, no locks.
class CellRunner {
 public:
  using Params = CellRunnerParams;
  /// Cycles over which the robot must be still before a stop hands it back.
  static constexpr std::size_t kRestCycles = 25;

  /// Validates; throws std::invalid_argument naming the field.
  CellRunner(const Params& params, Robot& robot, ForceTorqueSensor& sensor);

  /// Real-time scheduling (params.priority), then poll() until the run ends; stops the sensor
  /// stream. `interrupt` (may be null) set to true asks for a normal stop (a signal handler).
  RunResult run(const std::atomic<bool>* interrupt = nullptr);
  /// One wake-up: waits up to `timeout` s for a datagram and handles what came.
  RunResult poll(double timeout) noexcept;
  /// Asks for a normal stop (thread-safe).
  void request_shutdown() noexcept { shutdown_.store(true, std::memory_order_relaxed); }

  SpscQueue<CycleRecord>& records() noexcept { return records_; }
  RunPhase phase() const noexcept { return phase_; }
  RunResult result() const noexcept { return result_; }
  /// Why the run ended (or is ending), for the user: names the cause and the setting involved.
  const char* reason() const noexcept { return reason_.data(); }
  /// Cycles given to the pipeline (the robot following).
  std::uint64_t cycles() const noexcept { return cycles_; }
  std::uint64_t dropped_records() const noexcept { return dropped_; }
  const RealtimeStatus& realtime() const noexcept { return realtime_; }
  const control::Pipeline& pipeline() const noexcept { return pipeline_; }
  const Params& params() const noexcept { return params_; }

 private:
  void on_cycle(const RobotCycle& cycle, double now) noexcept;
  /// Writes reason() (printf format; no allocation for the formats used here).
  void set_reason(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
  /// Starts the stop towards `result` unless a stop is already under way.
  void begin_stop(RunResult result, double now) noexcept;
  void finish(RunResult result) noexcept;
  /// Updates the newest reading from this cycle's and returns what the pipeline gets.
  const control::WrenchSample* select_wrench(const WrenchReading& reading,
                                             const RobotCycle& cycle, double now) noexcept;

  Params params_;
  Robot& robot_;
  ForceTorqueSensor& sensor_;
  control::Pipeline pipeline_;
  SpscQueue<CycleRecord> records_;
  std::atomic<bool> shutdown_{false};
  const std::atomic<bool>* interrupt_ = nullptr;
  RealtimeStatus realtime_;

  RunPhase phase_ = RunPhase::kConnecting;
  RunResult result_ = RunResult::kRunning;
  RunResult pending_ = RunResult::kRunning;  ///< result once stopped
  std::array<char, 256> reason_{};
  bool started_ = false;          ///< poll() ran once (the sensor was started)
  double t_begin_ = 0.0;          ///< host time of the first poll
  double t_last_cycle_ = 0.0;     ///< host time of the newest cycle
  const char* why_not_ = "";      ///< why the robot did not follow, before it ever did
  double t_stop_ = 0.0;           ///< host time the stop began
  double t_bias_ = -1.0;          ///< host time of the bias request (−1: none)
  std::uint64_t cycles_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint32_t finishing_cycles_ = 0;
  std::array<Pose, kRestCycles> recent_;  ///< the flange poses of the last cycles (a ring)
  std::size_t recent_count_ = 0;          ///< poses written to recent_
  bool have_wrench_ = false;
  control::WrenchSample wrench_;  ///< the newest reading, stamped with its cycle's time
  ReadingHealth health_ = ReadingHealth::kOk;
  double wrench_host_time_ = 0.0; ///< host time of the newest reading's centre
  RobotCycle cycle_;
  CycleRecord record_;
};

}  // namespace loadcomp::drivers
