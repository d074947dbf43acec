#pragma once
/// @file The hardware of a cell played by the simulator behind real sockets: a KUKA controller
/// running RSI or an ABB controller running EGM (UDP clients) and an ATI Net F/T (an RDT
/// server), around sim::Robot, sim::Payload, sim::FtSensor and sim::Human (what
/// `loadcomp emulate` runs).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "loadcomp/drivers/rsi_protocol.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/sim/scenario.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::emulators {

/// The robot controller's protocol.
enum class RobotProtocol {
  kKukaRsi,  ///< KUKA RSI: <Rob> / <Sen> XML, corrections added to the programmed pose
  kAbbEgm,   ///< ABB EGM position guidance: EgmRobot / EgmSensor protobuf, the pose to go to
};

/// What the robot does when the RAPID program ends EGM (EGMRunPose's and EGMStop's mode).
enum class EgmStopMode {
  kHold,      ///< EGM_STOP_HOLD: the robot stays where it is
  kRampDown,  ///< EGM_STOP_RAMP_DOWN: the robot returns to where EGM started over RampOutTime
};

/// The controller's side: the address, port and cycle for both protocols, then each one's own.
struct RobotEmulatorParams {
  RobotProtocol protocol = RobotProtocol::kKukaRsi;
  std::string address = "127.0.0.1";  ///< where the datagrams go (RSI: IP_NUMBER; EGM: the UdpUc Remote Address)
  int port = 0;                       ///< PORT / Remote port number; required
  double cycle = 0.004;               ///< s (RSI: IPO_FAST 4 ms, IPO 12 ms; EGM: \SampleRate)

  // KUKA RSI.
  io::RsiCorrection correction = io::RsiCorrection::kAbsolute;
  std::string sen_type = "ImFree";    ///< SENTYPE: a reply of another Type is discarded
  std::string correction_tag = "RKorr";
  std::string stop_tag;               ///< "" none; 1 in a reply ends RSI_MOVECORR
  /// The ETHERNET object's Timeout: late replies (a cycle without a reply to its IPOC) after
  /// which RSI stops the robot.
  int timeout = 100;
  bool timeout_consecutive = false;  ///< count only consecutive late replies (true) or all (false)
  /// HOLDON of the RECEIVE elements: a late cycle repeats the previous correction (true) or
  /// takes zero (false).
  bool holdon = true;
  int precision = 4;  ///< decimals of RIst / RSol (the ETHERNET object's Precision)
  std::uint64_t first_ipoc = (std::uint64_t{1} << 32) + 1000;  ///< beyond 2³², +cycle ms each cycle
  /// POSCORR limits per component: X Y Z (m) and A B C (rad); a correction beyond is clamped.
  Vector6d poscorr_limit = (Vector6d() << 0.5, 0.5, 0.5, 1.0, 1.0, 1.0).finished();
  double max_step = 0.01;       ///< m of commanded TCP motion in one cycle beyond which the robot stops
  double max_angle_step = 0.1;  ///< rad, the same for rotation

  // ABB EGM.
  /// s, EGMSetupUC's \CommTimeout: no EgmSensor for this long while EGM runs raises error
  /// 41822 ("No data from the UdpUc device", ERR_UDPUC_COMM) and ends the session.
  double comm_timeout = 1.0;
  double run_delay = 0.1;   ///< s from the first EgmRobot to EGMRunPose (mciState STOPPED until then)
  double lp_filter = 20.0;  ///< Hz, EGMActPose's \LpFilter: first-order low-pass of the target pose
  /// m/s and rad/s the filtered target may move at (the effect of \MaxSpeedDeviation, here in
  /// Cartesian space): faster targets are followed at this speed.
  double max_speed = 2.0;
  double max_angular_speed = 4.0;
  EgmStopMode stop_mode = EgmStopMode::kHold;
  double ramp_out_time = 0.5;  ///< s, \RampOutTime of EGM_STOP_RAMP_DOWN
  /// s at which the motors go off (the enabling device released): the robot stops where it is,
  /// motorState OFF, mciState STOPPED, RAPID STOPPED; < 0: never.
  double motors_off_at = -1.0;
  std::uint32_t first_tm = 123456;  ///< header.tm of the first EgmRobot, ms (+ cycle each cycle)

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// A scheduled status word of the emulated sensor, OR-ed into every record in [start, end).
struct StatusWindow {
  double start = 0.0, end = 0.0;  ///< s
  std::uint32_t status = 0;
};

/// An interval in which the emulated sensor sends nothing.
struct Silence {
  double start = 0.0, end = 0.0;  ///< s
};

struct NetFtEmulatorParams {
  std::string address = "127.0.0.1";  ///< the sensor's address (it binds there)
  int port = 49152;                   ///< RDT port (0: any, see CellEmulator::sensor_port)
  double rate = 1000.0;               ///< Hz, records (the Net F/T streams up to 7000)
  int buffer_size = 10;               ///< records per datagram when buffered (0x0003) is asked
  double counts_per_force = 1e6;      ///< counts per N
  double counts_per_torque = 1e6;     ///< counts per N·m
  /// Transport faults, per datagram, seeded: lost, sent twice, or held back and sent after the
  /// next one.
  double drop_probability = 0.0, duplicate_probability = 0.0, reorder_probability = 0.0;
  std::uint64_t seed = 9;
  std::vector<StatusWindow> status;
  std::vector<Silence> silences;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct CellEmulatorParams {
  RobotEmulatorParams robot;
  NetFtEmulatorParams sensor;
  /// The world: start (sensor pose), robot (servo bandwidth, pose noise, flange_to_sensor),
  /// sensor (noise, resolution, offset, drift, range, reading sign), load (the true one),
  /// mount, human (pushes, impacts) and faults (reading_missing → a silence, saturation → an
  /// impact; the others act on the controller's inputs and are ignored here).
  sim::ClosedLoopParams world;
  /// The robot's programmed motion of the sensor frame (the corrections add to it); null: at
  /// rest at world.start.
  std::shared_ptr<const trajectory::Trajectory> program;
  double program_delay = 1.0;  ///< s at rest at the program's start before it runs
  double duration = 10.0;      ///< s, then RSI_OFF: the robot stops sending

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

enum class EmulatorStop {
  kDuration,       ///< duration reached (RSI_OFF; EGM: the RAPID program ends)
  /// RSI: a reply set the stop flag, RSI_MOVECORR ended. EGM: the replies stopped after the
  /// session had been answered; error 41822 after \CommTimeout, caught by the RAPID program,
  /// which ends EGM with its stop mode (loadcomp's way of handing the robot back).
  kStopRequested,
  /// RSI: Timeout late replies, RSI stopped the robot (KSS "RSITimeout"). EGM: error 41822 and
  /// no reply ever came.
  kTimeout,
  kJump,           ///< RSI: the commanded TCP jumped beyond max_step in one cycle: robot stopped
  kMotorsOff,      ///< EGM: the motors went off (motors_off_at); the controller still sends
  kInterrupted,    ///< the interrupt flag
};

const char* to_string(EmulatorStop stop) noexcept;

/// One robot cycle as the emulated controller saw it.
struct EmulatorSample {
  double t = 0.0;                ///< s since the first cycle
  Pose programmed;               ///< sensor frame, without corrections
  Pose commanded;                ///< sensor frame, with the correction in force
  Pose actual;                   ///< sensor frame, true (servo lag included)
  drivers::rsi::Cartesian correction{};  ///< RSI: in force this cycle (mm, deg; total, after HOLDON and POSCORR)
  bool reply_in_time = false;    ///< the previous cycle was answered before this one
  Eigen::Vector3d human_force_base = Eigen::Vector3d::Zero();  ///< N, the human's push
};

struct EmulatorReport {
  EmulatorStop stop = EmulatorStop::kDuration;
  std::string reason;
  std::uint64_t cycles = 0;
  std::uint64_t replies_in_time = 0;
  std::uint64_t late = 0;                 ///< cycles without their reply in time (RSI: the Delay counter)
  std::uint64_t max_consecutive_late = 0;
  std::uint64_t bad_replies = 0;          ///< malformed, wrong Type, wrong IPOC (EGM: not a CORRECTION with a pose)
  std::uint64_t records_sent = 0;         ///< RDT records sent (a datagram sent twice counts once)
  std::uint64_t datagrams_dropped = 0, datagrams_duplicated = 0, datagrams_reordered = 0;
  std::uint64_t start_requests = 0, stop_requests = 0, bias_requests = 0;
  /// s, the longest wall-clock time between two robot datagrams sent (the cycle, unless this
  /// process was starved).
  double max_send_interval = 0.0;
  std::vector<EmulatorSample> log;        ///< one per cycle sent
};

/// Plays the cell in real time from construction to run()'s end. Events, in time order:
///  - robot cycle k at t_k = k·cycle: the plant is advanced to t_k; the reply to cycle k−1
///    counts if it arrived (kernel time) before t_k — or, when this process sent cycle k−1 late,
///    within 3/4 of a cycle after sending it — with that cycle's IPOC, the right Type and a
///    parsable correction, else the cycle is late (Delay + 1; HOLDON decides the value; Timeout
///    stops the robot). The correction in force is clamped to the POSCORR limits and added to
///    the programmed pose (absolute: the total; relative: the sum of all) as
///    p = p_prog + X, R = R(A, B, C)·R_prog (the same assumption as drivers::KukaRsiRobot), a
///    commanded jump beyond max_step stops the robot, then <Rob> is sent with RIst (the flange
///    pose with the robot's noise), RSol (the programmed flange pose), Delay and the IPOC.
///    Over the next cycle the servo target moves linearly from the previous command to this
///    one (the interpolator's first-order hold), through sim::Robot's critically damped lag.
///  - EGM instead: every cycle the newest EgmSensor received (libprotobuf: mtype CORRECTION,
///    planned.cartesian pos and orient; Euler angles win when both are sent) is the TCP pose to
///    go to, taken only while EGM runs (mciState RUNNING from run_delay on). The target with the
///    program's motion since its start superposed as RSI's (control::ProgramMotion; a test
///    device for motion loadcomp does not command, as EGMMoveL path corrections would carry; the
///    EGM driver cannot see it) goes through EGM's first-order \LpFilter and the
///    speed limit to the servo. No EgmSensor for comm_timeout while running is error 41822: the
///    session ends (kStopRequested when replies had come, kTimeout when none ever did), and
///    EGM_STOP_RAMP_DOWN then drives the robot back to where EGM started over ramp_out_time.
///    EgmRobot carries header (seqno from 0, tm from first_tm, DATA), feedBack.cartesian (the
///    flange with the robot's noise, the quaternion's sign as sim::Robot reports it) and time,
///    planned.cartesian (the filtered target, never the measurement), motorState, mciState,
///    rapidExecState, mciConvergenceMet (within 1 mm) and utilizationRate; no joints (the
///    emulator has no kinematics). motors_off_at stops the robot, sends the states OFF /
///    STOPPED for 0.5 s more and ends (kMotorsOff).
///  - sensor record j at j/rate while streaming: sim::FtSensor on the payload's wrench of the
///    robot's actual motion (sim::Payload, the human's wrench on it), quantised to counts, with
///    status bit 17 (| bit 31) when saturated and the status windows; the transport faults.
///  - requests on the RDT port: 0x0002 / 0x0003 start streaming to the sender (rdt_sequence
///    restarts at 1), 0x0000 stops, 0x0042 biases (the current counts become zero).
/// The plant steps at h = cycle / ⌈cycle / min(0.5 ms, 1/rate)⌉; records after t_k wait for
/// cycle k, whose command drives the servo from t_k on.
class CellEmulator {
 public:
  /// Validates and binds the sensor's socket and the robot's client socket; throws
  /// std::invalid_argument / std::runtime_error naming the field or the endpoint.
  explicit CellEmulator(const CellEmulatorParams& params);
  ~CellEmulator();

  /// Runs until a stop (EmulatorStop); the interrupt flag (may be null) ends it early.
  EmulatorReport run(const std::atomic<bool>* interrupt = nullptr);

  int sensor_port() const noexcept;
  const CellEmulatorParams& params() const noexcept { return params_; }

 private:
  struct State;
  CellEmulatorParams params_;
  std::unique_ptr<State> state_;
};

/// The emulator of a cell configuration playing a scenario: the robot (KUKA RSI or ABB EGM, as
/// configured) sends to drivers.robot.address:port (0.0.0.0 → 127.0.0.1) with its cycle (RSI:
/// correction mode, tags and precision; EGM: \SampleRate); the sensor listens on drivers.sensor.address:port with its counts per unit
/// (buffered datagrams of 10 records when streaming: buffered). The world is the scenario's,
/// except what belongs to the cell: flange_to_sensor, gravity, the reading convention and range
/// of the configuration, and its load (with the scenario's parameter_error as the difference
/// between the configured and the true load). The program is the scenario's trajectory in open
/// loop (after script_delay), rest at its start pose otherwise. Throws std::invalid_argument when
/// the configuration has no robot or no ati_netft sensor, or an abb_egm robot in a build without
/// EGM.
CellEmulatorParams emulator_params(const io::Config& config, const sim::Scenario& scenario);

/// The end-of-run summary, a few lines.
void print_emulator_report(const EmulatorReport& report, std::FILE* out);

}  // namespace loadcomp::emulators
