#pragma once
/// @file The hardware of a cell played by the simulator behind real sockets: a KUKA controller
/// running RSI (a UDP client) and an ATI Net F/T (an RDT server), around sim::Robot,
/// sim::Payload, sim::FtSensor and sim::Human (what `loadcomp emulate` runs).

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

/// The controller's side of RSI.
struct RsiRobotEmulatorParams {
  std::string address = "127.0.0.1";  ///< where the <Rob> datagrams go (IP_NUMBER)
  int port = 0;                       ///< PORT; required
  double cycle = 0.004;               ///< s (IPO_FAST; 0.012 for IPO)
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
  RsiRobotEmulatorParams robot;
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
  kDuration,       ///< duration reached (RSI_OFF)
  kStopRequested,  ///< a reply set the stop flag: RSI_MOVECORR ended
  kTimeout,        ///< Timeout late replies: RSI stopped the robot (KSS "RSITimeout")
  kJump,           ///< the commanded TCP jumped beyond max_step in one cycle: robot stopped
  kInterrupted,    ///< the interrupt flag
};

const char* to_string(EmulatorStop stop) noexcept;

/// One robot cycle as the emulated controller saw it.
struct EmulatorSample {
  double t = 0.0;                ///< s since the first cycle
  Pose programmed;               ///< sensor frame, without corrections
  Pose commanded;                ///< sensor frame, with the correction in force
  Pose actual;                   ///< sensor frame, true (servo lag included)
  drivers::rsi::Cartesian correction{};  ///< in force this cycle (mm, deg; total, after HOLDON and POSCORR)
  bool reply_in_time = false;    ///< the previous cycle was answered before this one
  Eigen::Vector3d human_force_base = Eigen::Vector3d::Zero();  ///< N, the human's push
};

struct EmulatorReport {
  EmulatorStop stop = EmulatorStop::kDuration;
  std::string reason;
  std::uint64_t cycles = 0;
  std::uint64_t replies_in_time = 0;
  std::uint64_t late = 0;                 ///< the Delay counter: cycles without their reply in time
  std::uint64_t max_consecutive_late = 0;
  std::uint64_t bad_replies = 0;          ///< malformed, wrong Type, wrong IPOC
  std::uint64_t records_sent = 0;         ///< RDT records sent (a datagram sent twice counts once)
  std::uint64_t datagrams_dropped = 0, datagrams_duplicated = 0, datagrams_reordered = 0;
  std::uint64_t start_requests = 0, stop_requests = 0, bias_requests = 0;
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

/// The emulator of a cell configuration playing a scenario: the robot sends to
/// drivers.robot.address:port (0.0.0.0 → 127.0.0.1) with its cycle, correction mode, tags and
/// precision; the sensor listens on drivers.sensor.address:port with its counts per unit
/// (buffered datagrams of 10 records when streaming: buffered). The world is the scenario's,
/// except what belongs to the cell: flange_to_sensor, gravity, the reading convention and range
/// of the configuration, and its load (with the scenario's parameter_error as the difference
/// between the configured and the true load). The program is the scenario's trajectory in open
/// loop (after script_delay), rest at its start pose otherwise. Throws std::invalid_argument when
/// the configuration has no kuka_rsi robot or ati_netft sensor.
CellEmulatorParams emulator_params(const io::Config& config, const sim::Scenario& scenario);

/// The end-of-run summary, a few lines.
void print_emulator_report(const EmulatorReport& report, std::FILE* out);

}  // namespace loadcomp::emulators
