#pragma once
/// @file The closed-loop simulator: robot, F/T sensor, load and human around control::Pipeline
/// (the whole of the paper's Fig. 2 with the plant simulated).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/load/inertial_parameters.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/human.hpp"
#include "loadcomp/sim/imu.hpp"
#include "loadcomp/sim/payload.hpp"
#include "loadcomp/sim/robot.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::sim {

/// The paper's test load: the aluminium cylinder (1.042 kg, 11.5 cm diameter, 3.6 cm high) with
/// its centre of mass 3.8 cm along the sensor's z (2 cm adapter + half the height).
load::InertialParameters aluminium_cylinder();

/// Φ with every entry scaled by 1 ± relative_error (seeded random signs), redrawn until it is
/// physical: the "2 % of nominal" uncertainty of Sec. V. relative_error 0 returns load.
load::InertialParameters perturbed(const load::InertialParameters& load, double relative_error,
                                   std::uint64_t seed);

enum class LoopMode {
  kClosed,  ///< the robot tracks the pipeline's reference
  kOpen,    ///< the robot follows the scripted trajectory; the reference is only logged
};

/// An injected fault over [start, end).
struct FaultInjection {
  enum Kind {
    kPoseMissing,     ///< no pose given to the pipeline (nullptr)
    kPoseStale,       ///< the pose's timestamp and value freeze at `start`
    kReadingMissing,  ///< no F/T reading (nullptr)
    kReadingStale,    ///< the reading's timestamp and value freeze
    kReadingNan,      ///< the reading is NaN
    kSaturation,      ///< a huge impact: a half-sine of `force_base` peak on the load's origin
    kRobotHeld,       ///< the robot ignores the reference and holds the pose it had at `start`
    kClockStuck,      ///< the step's time and every timestamp freeze at their value at `start`
    kEnablingReleased,  ///< the enabling input is released (pipeline.enabling_input)
    kImuMissing,      ///< no IMU sample reaches the pipeline (imu.enabled)
    kImuStale,        ///< the IMU repeats its sample at `start`, timestamp and values
    kImuNan,          ///< the IMU's samples are NaN
  };
  Kind kind = kPoseMissing;
  double start = 0.0, end = 0.0;  ///< s
  Eigen::Vector3d force_base = Eigen::Vector3d(600.0, 0.0, 0.0);  ///< N, for kSaturation
};

struct ClosedLoopParams {
  LoopMode mode = LoopMode::kClosed;
  double rate = 500.0;      ///< Hz, loop rate (pipeline and logging)
  double duration = 10.0;   ///< s; in open loop, at most script_delay + the script's duration
  /// s, open loop: the robot rests at the script's start this long before the script runs, so
  /// that the contact estimator's offset window (0.3 s at rest) fits before the first move.
  double script_delay = 1.0;
  int substeps = 10;        ///< plant integration steps per loop period
  Pose start;               ///< closed loop: initial sensor pose (open loop: the script's)
  RobotParams robot;
  FtSensorParams sensor;    ///< its g_base is used throughout
  CompliantMountParams mount;
  load::InertialParameters load = aluminium_cylinder();  ///< the true load
  double parameter_error = 0.02;  ///< relative error of the controller's Φ (see perturbed())
  std::uint64_t parameter_seed = 5;
  HumanParams human;
  /// An IMU on the sensor (imu.enabled; off by default): it sees the sensor frame's true motion,
  /// also on a compliant mount; gravity is sensor.g_base. Its samples go to the pipeline, which
  /// fuses them with pipeline.differentiator.imu.enabled.
  ImuParams imu;
  std::vector<FaultInjection> faults;
  /// The controller. ClosedLoop overwrites: differentiator.nominal_dt = 1/rate,
  /// differentiator.flange_to_sensor = robot.flange_to_sensor, contact.low_pass.sample_rate =
  /// rate, contact.compensation.load = perturbed(load), contact.compensation.g_base and
  /// .reading and contact.sensor_range from sensor, differentiator.imu.sensor_to_imu and .rate
  /// from imu and its .g_base from sensor; in open loop (the robot does not track the
  /// reference) the tracking limits are disabled.
  control::PipelineParams pipeline;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One loop period, recorded after the pipeline's step. Wrenches are at the sensor origin in
/// sensor axes.
struct StepRecord {
  double t = 0.0;
  trajectory::TrajectoryPoint truth;                 ///< true sensor-frame motion at t
  estimation::PoseDerivatives estimate;  ///< the pipeline's differentiator
  contact::ContactEstimate contact;      ///< the pipeline's contact estimator
  Pose reference;                        ///< P_ref of the sensor frame (output.base_sensor_ref)
  Vector6d reference_twist = Vector6d::Zero();         ///< the admittance controller's V
  Vector6d reference_acceleration = Vector6d::Zero();  ///< its (V[k] − V[k−1])/Δt
  Vector6d human = Vector6d::Zero();     ///< the true W_env (the human's wrench on the load)
  Vector6d reading = Vector6d::Zero();   ///< what the sensor reported (NaN when injected)
  ImuSample imu;                         ///< the IMU's newest reported sample (faults applied), t_k ≤ t
  bool has_imu = false;                  ///< imu.enabled (then imu holds a sample)
  std::uint32_t faults = 0;              ///< control::Fault bits
  bool latched = false;
  bool ready = false;
};

/// Per loop period at t_k = k/rate:
///   1. the robot reports its flange pose and the sensor its reading (faults applied); with
///      imu.enabled the IMU gives its newest sample (sim::Imu::sample_at at its own rate, from
///      the sensor frame's true motion over the last period: the plant's substep states,
///      interpolated linearly, slerp for q, at the IMU's tick);
///   2. a new IMU sample goes to control::Pipeline::imu (stamped with the frozen clock under
///      kClockStuck; the kImu* faults applied), then control::Pipeline::step(t_k, pose*,
///      reading*, enabled) gives the
///      reference (the enabling input is held except under kEnablingReleased);
///   3. the record is appended;
///   4. the plant advances to t_{k+1} in `substeps` steps: closed loop, the Robot tracks the
///      reference (first-order hold); open loop, it follows the script; the Payload integrates
///      the load with the human's wrench.
/// The log is preallocated for the whole run, so step() does not allocate.
class ClosedLoop {
 public:
  using Params = ClosedLoopParams;

  /// Validates; open loop needs a script. Throws std::invalid_argument naming the field.
  explicit ClosedLoop(const Params& params, std::shared_ptr<const trajectory::Trajectory> script = nullptr);

  /// One loop period; false (and nothing done) once the run is complete.
  bool step();
  /// Steps to the end; returns the log.
  const std::vector<StepRecord>& run();

  const std::vector<StepRecord>& log() const noexcept { return log_; }
  int steps() const noexcept { return steps_; }  ///< loop periods in the whole run
  const control::Pipeline& pipeline() const noexcept { return pipeline_; }
  const Robot& robot() const noexcept { return robot_; }
  const Payload& payload() const noexcept { return payload_; }
  const load::InertialParameters& model_load() const noexcept { return model_load_; }
  const Params& params() const noexcept { return params_; }

 private:
  static control::PipelineParams controller_params(const Params& p,
                                                   const load::InertialParameters& model);
  bool active(FaultInjection::Kind kind, double t) const noexcept;
  Vector6d env_load(double t) const noexcept;
  trajectory::TrajectoryPoint script_at(double t) const;  ///< the script delayed by script_delay, at time t
  /// The sensor frame's true motion at t within the last period (clamped to it).
  trajectory::TrajectoryPoint period_motion(double t) const noexcept;

  Params params_;
  std::shared_ptr<const trajectory::Trajectory> script_;
  load::InertialParameters model_load_;
  control::Pipeline pipeline_;
  Robot robot_;
  FtSensor sensor_;
  Payload payload_;
  Human human_;
  Imu imu_;
  /// The sensor frame's true motion at the substep instants of the last period (t − 1/rate … t).
  std::vector<trajectory::TrajectoryPoint> period_;
  int steps_ = 0;
  int k_ = 0;
  Pose reference_;  ///< what the robot tracks
  estimation::FlangePoseSample frozen_pose_;
  control::WrenchSample frozen_wrench_;
  bool pose_frozen_ = false, wrench_frozen_ = false;
  ImuSample frozen_imu_;
  bool imu_frozen_ = false;
  ImuSample reported_imu_;  ///< the IMU's last sample that reached the pipeline
  Pose held_;  ///< kRobotHeld: what the robot tracks instead of the reference
  bool robot_held_ = false;
  double t_clock_stuck_ = 0.0;  ///< kClockStuck: the frozen clock
  bool clock_stuck_ = false;
  std::vector<StepRecord> log_;
};

}  // namespace loadcomp::sim
