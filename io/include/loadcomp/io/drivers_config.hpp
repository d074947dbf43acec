#pragma once
/// @file The `drivers:` section of a cell configuration: which robot and F/T sensor loadcomp talks
/// to, and how (reference: docs/configuration.md, "drivers"; example: config/cell_kuka_ati.yaml).
/// The section has no default: without it, loadcomp talks to no hardware.

#include <string>

#include "loadcomp/core/types.hpp"

namespace loadcomp::io {

enum class RobotDriver {
  kNone,     ///< no `drivers.robot` section
  kKukaRsi,  ///< `type: kuka_rsi`: KUKA RobotSensorInterface, Ethernet RSI (XML over UDP)
  kAbbEgm,   ///< `type: abb_egm`: ABB Externally Guided Motion, position guidance (protobuf over UDP)
};

enum class SensorDriver {
  kNone,      ///< no `drivers.sensor` section
  kAtiNetFt,  ///< `type: ati_netft`: ATI Net F/T, Axia80 or NetBox, RDT over UDP
};

/// How the robot combines the RKorr values it receives (the mode given to RSI_ON in KRL).
enum class RsiCorrection {
  kAbsolute,  ///< #ABSOLUTE: each reply is the total correction from the pose at RSI_ON
  kRelative,  ///< #RELATIVE: each reply is added to the corrections so far
};

/// `drivers.robot` with `type: kuka_rsi`. The robot controller is the UDP client: it sends one
/// `<Rob>` datagram per interpolation cycle to address:port and expects the `<Sen>` answer before
/// its next cycle. Corrections are Cartesian (POSCORR) in the frame given to RSI_ON (#BASE).
struct KukaRsiConfig {
  std::string address = "0.0.0.0";  ///< IPv4 address loadcomp listens on (the ETHERNET config's IP_NUMBER is this PC)
  int port = 0;                     ///< UDP port, the ETHERNET config's PORT; required, 1…65535
  RsiCorrection correction = RsiCorrection::kAbsolute;
  double cycle = 0.004;             ///< s, `cycle: ipo_fast` (4 ms) or `ipo` (12 ms); `rate` must be 1/cycle
  std::string sen_type = "ImFree";  ///< <Sen Type="…">, the ETHERNET config's SENTYPE
  std::string correction_tag = "RKorr";  ///< the correction element, RECEIVE tags `<tag>.X` … `<tag>.C`
  /// Element that ends RSI_MOVECORR when 1 (a RECEIVE tag wired to a STOP object), written 0
  /// every cycle and 1 once loadcomp has brought the robot to rest at shutdown; "" for none.
  /// `Name` writes `<Name>1</Name>`, `Name.S` writes `<Name S="1"/>`.
  std::string stop_tag;
  int precision = 4;  ///< decimals written in RKorr (mm, deg), 1…9
  /// Bound on the total correction from the pose at the first cycle, per component: X, Y, Z (m,
  /// base axes) and A, B, C (rad, KUKA angles of the rotation R_ref·R_startᵀ). Clamped before
  /// sending; keep it inside the POSCORR limits of the RSI context.
  Vector6d max_correction = (Vector6d() << 0.5, 0.5, 0.5, 0.8, 0.8, 0.8).finished();
  double timeout = 0.1;           ///< s without a datagram, once the robot has started, that ends the run with an error
  double connect_timeout = 60.0;  ///< s to wait for the robot's first datagram
};

/// `drivers.robot` with `type: abb_egm`. The controller's UdpUc device is the UDP client: every
/// \SampleRate ms it sends an `EgmRobot` to address:port (the device's Remote Address and Remote
/// port number) and takes the newest `EgmSensor` answer: the TCP pose to go to, in the correction
/// frame of EGMActPose (the RAPID side: drivers/abb/, docs/abb_egm.md).
struct AbbEgmConfig {
  std::string address = "0.0.0.0";  ///< IPv4 address loadcomp listens on (the UdpUc device's Remote Address is this PC)
  int port = 0;                     ///< UDP port, the UdpUc device's Remote port number; required, 1…65535
  /// ms, EGMActPose's \SampleRate: 4 or a multiple of 4 up to 100; `rate` must be 1000/sample_rate.
  int sample_rate = 4;
  /// m per base axis: bound on |p_ref − p_start| of the TCP from the pose at the first cycle
  /// (clamped before sending).
  Eigen::Vector3d max_translation = Eigen::Vector3d::Constant(0.5);
  double max_rotation = 0.8;  ///< rad: bound on the angle of R_ref·R_startᵀ (clamped before sending)
  /// Send EgmSensor.speedRef: the reference's velocity over the last cycle (mm/s, deg/s), which
  /// EGM adds to its position correction (\PosCorrGain); false sends positions only.
  bool speed_reference = false;
  double timeout = 0.1;           ///< s without a datagram, once the robot has started, that ends the run with an error
  double connect_timeout = 60.0;  ///< s to wait for the first datagram that accepts motion

  double cycle() const noexcept { return sample_rate * 1e-3; }  ///< s
};

/// How the Net F/T streams RDT records.
enum class NetFtStreaming {
  kRealtime,  ///< command 0x0002: one record per datagram
  kBuffered,  ///< command 0x0003: comrdtbsiz records per datagram
};

/// `drivers.sensor` with `type: ati_netft`. loadcomp sends the RDT request to address:port and the
/// sensor streams to the port the request came from.
struct NetFtConfig {
  std::string address;  ///< IPv4 address of the sensor; required
  int port = 49152;     ///< RDT port
  /// Counts per N and per N·m of the active calibration (netftapi2.xml cfgcpf / cfgcpt when its
  /// units scfgfu / scfgtu are N and N-m; convert otherwise). Required: no default is safe.
  double counts_per_force = 0.0;
  double counts_per_torque = 0.0;
  NetFtStreaming streaming = NetFtStreaming::kRealtime;
  int start_attempts = 10;    ///< start requests sent before giving up on a silent sensor
  double start_wait = 0.1;    ///< s to wait for data after each start request
  bool bias_at_start = false; ///< send the software bias (0x0042) once the stream runs, at rest
};

/// The whole `drivers:` section.
struct DriversConfig {
  RobotDriver robot = RobotDriver::kNone;
  KukaRsiConfig kuka_rsi;  ///< used when robot == kKukaRsi
  AbbEgmConfig abb_egm;    ///< used when robot == kAbbEgm
  SensorDriver sensor = SensorDriver::kNone;
  NetFtConfig ati_netft;   ///< used when sensor == kAtiNetFt
  /// m and rad: |P_ref − P_actual| of the flange above either stops the motion and ends the run
  /// with an error (the robot does not follow: correction clamped, robot limits). Not checked in
  /// a dry run.
  double max_tracking_error = 0.05;
  double max_tracking_angle = 0.3;
  double stop_timeout = 3.0;  ///< s, at shutdown: longest time to bring the robot to rest
  int priority = 80;          ///< SCHED_FIFO priority of the control thread (1…99), when permitted

  /// s, the robot's cycle (KUKA: IPO cycle; ABB: \SampleRate), 0 without a robot.
  double robot_cycle() const noexcept {
    switch (robot) {
      case RobotDriver::kKukaRsi: return kuka_rsi.cycle;
      case RobotDriver::kAbbEgm: return abb_egm.cycle();
      case RobotDriver::kNone: break;
    }
    return 0.0;
  }
  bool present() const noexcept { return robot != RobotDriver::kNone || sensor != SensorDriver::kNone; }
};

}  // namespace loadcomp::io
