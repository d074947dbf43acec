#pragma once
/// @file ABB Externally Guided Motion (EGM 1.1, RobotWare 6.07 and later), position guidance: the
/// protobuf messages of drivers/proto/egm.proto on the wire, read and written without
/// libprotobuf so that the control cycle never allocates (docs/abb_egm.md, "Protocol").
///
///   controller → PC  EgmRobot   header{seqno, tm, mtype = DATA}, feedBack{joints, cartesian{pos,
///                               orient | euler}, externalJoints, time}, planned{…}, motorState,
///                               mciState, mciConvergenceMet, testSignals, rapidExecState,
///                               measuredForce, utilizationRate
///   PC → controller  EgmSensor  header{seqno, tm, mtype = CORRECTION}, planned{cartesian{pos,
///                               orient}}, [speedRef{cartesians}]
///
/// Units as on the wire: mm, degrees, mm/s, deg/s; quaternions u0 (scalar) u1 u2 u3.
///
/// The parser follows libprotobuf's proto2 rules exactly, so that both accept and reject the same
/// bytes and read the same values (tests/drivers/egm_protocol_test.cpp and the fuzz target
/// egm_robot_message check it against libprotobuf): fields in any order; a repeated field packed
/// or not; a field seen twice keeps the last value, a sub-message seen twice is merged; unknown
/// fields, known numbers with another wire type and enum values outside the schema are skipped
/// (an enum keeps its previous value); a sub-message present without one of its required fields,
/// field number 0, an end-group tag without its start, wire types 6 and 7, nesting deeper than
/// 100 and anything truncated are errors. Beyond libprotobuf: more than kMaxValues values in one
/// repeated field is an error. Never allocates, never throws.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace loadcomp::drivers::egm {

inline constexpr std::size_t kMaxDatagramSize = 8192;
/// Values kept per repeated field (joints, external joints, forces, test signals, speeds).
inline constexpr std::size_t kMaxValues = 16;
/// Nesting of sub-messages and groups (libprotobuf's default recursion limit).
inline constexpr int kMaxDepth = 100;

enum class MessageType : std::uint8_t {
  kUndefined = 0,
  kCommand = 1,
  kData = 2,            ///< controller → sensor
  kCorrection = 3,      ///< sensor → controller, position guidance
  kPathCorrection = 4,  ///< sensor → controller, path correction
};
enum class MotorState : std::uint8_t { kUndefined = 0, kOn = 1, kOff = 2 };
/// The EGM (motion correction interface) state: running while EGMRunPose executes.
enum class MciState : std::uint8_t { kUndefined = 0, kError = 1, kStopped = 2, kRunning = 3 };
enum class RapidState : std::uint8_t { kUndefined = 0, kStopped = 1, kRunning = 2 };

const char* to_string(MotorState state) noexcept;
const char* to_string(MciState state) noexcept;
const char* to_string(RapidState state) noexcept;

/// A message of one repeated double field (EgmJoints, EgmMeasuredForce, …): its values.
struct Values {
  bool present = false;
  std::array<double, kMaxValues> value{};
  std::uint8_t count = 0;
};

struct Header {
  bool present = false;
  bool has_seqno = false, has_tm = false, has_mtype = false;
  std::uint32_t seqno = 0;
  std::uint32_t tm = 0;  ///< ms
  MessageType mtype = MessageType::kUndefined;
};

/// EgmCartesian (x, y, z in mm) or EgmEuler (x, y, z in deg): all three are required.
struct Vector3 {
  bool present = false;
  std::uint8_t fields = 0;  ///< bit i: component i was read
  std::array<double, 3> value{};
};

/// EgmQuaternion u0 (scalar), u1, u2, u3: all four are required.
struct Quaternion {
  bool present = false;
  std::uint8_t fields = 0;
  std::array<double, 4> value{};
};

/// EgmClock: s and µs since 1970, both required.
struct Clock {
  bool present = false;
  std::uint8_t fields = 0;
  std::uint64_t sec = 0, usec = 0;
};

/// EgmPose in the correction frame of EGMActPose.
struct PoseMessage {
  bool present = false;
  Vector3 pos;  ///< mm
  Quaternion orient;
  Vector3 euler;  ///< deg
};

/// EgmFeedBack (measured) or EgmPlanned (the controller's plan).
struct Position {
  bool present = false;
  Values joints;  ///< deg
  PoseMessage cartesian;
  Values external_joints;
  Clock time;
};

/// A one-field state message (EgmMotorState, EgmMCIState, EgmRapidCtrlExecState).
template <typename State>
struct StateMessage {
  bool present = false;
  bool has_state = false;
  State state{};
};

struct RobotMessage {
  Header header;
  Position feedback;  ///< feedBack: the robot's measured position
  Position planned;   ///< the controller's planned position (never loadcomp's feedback)
  StateMessage<MotorState> motor_state;
  StateMessage<MciState> mci_state;
  bool has_mci_convergence_met = false;
  bool mci_convergence_met = false;
  Values test_signals;
  StateMessage<RapidState> rapid_exec_state;
  Values measured_force;  ///< the controller's force estimate (RobotWare's force control), if sent
  bool has_utilization_rate = false;
  double utilization_rate = 0.0;  ///< %
};

enum class ParseError : std::uint8_t {
  kNone,
  kTooLong,          ///< more than kMaxDatagramSize bytes
  kTruncated,        ///< a varint, a fixed value or a length runs past the end
  kBadVarint,        ///< a varint longer than 10 bytes
  kBadTag,           ///< field number 0, a tag longer than 5 bytes, an unmatched end-group
  kBadWireType,      ///< wire type 6 or 7, or a packed field whose length is not a multiple of 8
  kTooDeep,          ///< nested deeper than kMaxDepth
  kTooManyValues,    ///< more than kMaxValues values in a repeated field
  kMissingRequired,  ///< a present sub-message without one of its required fields
};

const char* to_string(ParseError error) noexcept;

/// Parses an EgmRobot datagram into out (reset first). On error `out` is unspecified.
ParseError parse_robot_message(std::span<const std::uint8_t> bytes, RobotMessage& out) noexcept;

/// An EgmSensor reply of position guidance: the pose to go to in the correction frame.
struct SensorMessage {
  std::uint32_t seqno = 0;
  std::uint32_t tm = 0;                      ///< ms
  std::array<double, 3> pos{};               ///< mm
  std::array<double, 4> orient{1, 0, 0, 0};  ///< u0 (scalar), u1, u2, u3
  bool has_speed = false;
  std::array<double, 6> speed{};  ///< mm/s (x y z), deg/s (rx ry rz)
};

/// The largest encoded SensorMessage.
inline constexpr std::size_t kMaxSensorMessageSize = 192;

/// Writes the EgmSensor of m (header seqno, tm and mtype CORRECTION; planned.cartesian pos and
/// orient; speedRef.cartesians when has_speed), byte for byte as libprotobuf serialises it.
/// Returns its length, 0 when `out` is too small or a value is not finite.
std::size_t encode_sensor_message(const SensorMessage& m, std::span<std::uint8_t> out) noexcept;

}  // namespace loadcomp::drivers::egm
