#include "loadcomp/drivers/egm_protocol.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "egm.pb.h"  // field numbers only: nothing of libprotobuf runs here

namespace loadcomp::drivers::egm {
namespace {

// Wire types.
constexpr std::uint32_t kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kStartGroup = 3,
                        kEndGroup = 4, kFixed32 = 5;

using abb::egm::EgmCartesian;
using abb::egm::EgmCartesianSpeed;
using abb::egm::EgmClock;
using abb::egm::EgmFeedBack;
using abb::egm::EgmHeader;
using abb::egm::EgmJoints;
using abb::egm::EgmMCIState;
using abb::egm::EgmMeasuredForce;
using abb::egm::EgmMotorState;
using abb::egm::EgmPlanned;
using abb::egm::EgmPose;
using abb::egm::EgmQuaternion;
using abb::egm::EgmRapidCtrlExecState;
using abb::egm::EgmRobot;
using abb::egm::EgmSensor;
using abb::egm::EgmSpeedRef;
using abb::egm::EgmTestSignals;

// EgmFeedBack and EgmPlanned share their numbering, the decoder relies on it.
constexpr bool same_field(int a, int b) { return a == b; }
static_assert(same_field(EgmFeedBack::kJointsFieldNumber, EgmPlanned::kJointsFieldNumber) &&
              same_field(EgmFeedBack::kCartesianFieldNumber, EgmPlanned::kCartesianFieldNumber) &&
              same_field(EgmFeedBack::kExternalJointsFieldNumber, EgmPlanned::kExternalJointsFieldNumber) &&
              same_field(EgmFeedBack::kTimeFieldNumber, EgmPlanned::kTimeFieldNumber));
static_assert(EgmJoints::kJointsFieldNumber == 1 && EgmTestSignals::kSignalsFieldNumber == 1 &&
              EgmMeasuredForce::kForceFieldNumber == 1 && EgmCartesianSpeed::kValueFieldNumber == 1);

/// Reads one message's fields from [p, end).
class Reader {
 public:
  Reader(const std::uint8_t* p, const std::uint8_t* end) : p_(p), end_(end) {}

  bool done() const noexcept { return p_ >= end_; }

  ParseError varint(std::uint64_t& value) noexcept {
    value = 0;
    for (int i = 0; i < 10; ++i) {
      if (p_ >= end_) return ParseError::kTruncated;
      const std::uint8_t b = *p_++;
      value |= static_cast<std::uint64_t>(b & 0x7f) << (7 * i);
      if ((b & 0x80) == 0) return ParseError::kNone;
    }
    return ParseError::kBadVarint;
  }

  /// A tag: at most 5 bytes, the bits beyond 32 dropped (as libprotobuf reads it), field number
  /// ≥ 1 and wire type.
  ParseError tag(std::uint32_t& field, std::uint32_t& wire) noexcept {
    std::uint32_t t = 0;
    for (int i = 0;; ++i) {
      if (i == 5) return ParseError::kBadTag;
      if (p_ >= end_) return ParseError::kTruncated;
      const std::uint8_t b = *p_++;
      t |= static_cast<std::uint32_t>(b & 0x7f) << (7 * i);
      if ((b & 0x80) == 0) break;
    }
    if ((t >> 3) == 0) return ParseError::kBadTag;
    field = t >> 3;
    wire = t & 7;
    return ParseError::kNone;
  }

  ParseError fixed64(double& value) noexcept {
    if (end_ - p_ < 8) return ParseError::kTruncated;
    std::uint64_t bits = 0;
    for (int i = 7; i >= 0; --i) bits = (bits << 8) | p_[i];
    p_ += 8;
    value = std::bit_cast<double>(bits);
    return ParseError::kNone;
  }

  /// The bytes of a length-delimited field, as a reader of their own.
  ParseError sub(Reader& out) noexcept {
    std::uint64_t n = 0;
    if (const ParseError e = varint(n); e != ParseError::kNone) return e;
    if (n > static_cast<std::uint64_t>(end_ - p_)) return ParseError::kTruncated;
    out = Reader(p_, p_ + n);
    p_ += n;
    return ParseError::kNone;
  }

  /// Skips a field of `wire` type whose tag was just read (groups up to their end tag).
  ParseError skip(std::uint32_t field, std::uint32_t wire, int depth) noexcept {
    switch (wire) {
      case kVarint: {
        std::uint64_t v = 0;
        return varint(v);
      }
      case kFixed64:
        if (end_ - p_ < 8) return ParseError::kTruncated;
        p_ += 8;
        return ParseError::kNone;
      case kLengthDelimited: {
        Reader ignored(nullptr, nullptr);
        return sub(ignored);
      }
      case kFixed32:
        if (end_ - p_ < 4) return ParseError::kTruncated;
        p_ += 4;
        return ParseError::kNone;
      case kStartGroup: {
        if (depth + 1 > kMaxDepth) return ParseError::kTooDeep;
        for (;;) {
          if (done()) return ParseError::kTruncated;
          std::uint32_t f = 0, w = 0;
          if (const ParseError e = tag(f, w); e != ParseError::kNone) return e;
          if (w == kEndGroup) return f == field ? ParseError::kNone : ParseError::kBadTag;
          if (const ParseError e = skip(f, w, depth + 1); e != ParseError::kNone) return e;
        }
      }
      case kEndGroup: return ParseError::kBadTag;  // an end without its start
      default: return ParseError::kBadWireType;
    }
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// Parses a message's fields: handle(field, wire, reader) returns true when it consumed a field
/// of the message, false for a field to skip (unknown number or wire type).
template <typename Handle>
ParseError parse_fields(Reader& r, int depth, Handle&& handle) noexcept {
  while (!r.done()) {
    std::uint32_t field = 0, wire = 0;
    if (const ParseError e = r.tag(field, wire); e != ParseError::kNone) return e;
    ParseError e = ParseError::kNone;
    if (!handle(field, wire, e)) e = r.skip(field, wire, depth);
    if (e != ParseError::kNone) return e;
  }
  return ParseError::kNone;
}

/// Parses the length-delimited sub-message whose tag was just read, with parse(reader, depth).
template <typename Parse>
ParseError sub_message(Reader& r, int depth, Parse&& parse) noexcept {
  if (depth + 1 > kMaxDepth) return ParseError::kTooDeep;
  Reader inner(nullptr, nullptr);
  if (const ParseError e = r.sub(inner); e != ParseError::kNone) return e;
  return parse(inner, depth + 1);
}

/// A repeated double field number 1, packed or not, appended to v.
ParseError parse_values(Reader& r, int depth, Values& v) noexcept {
  v.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (field != 1) return false;
    if (wire == kFixed64) {
      if (v.count >= kMaxValues) return e = ParseError::kTooManyValues, true;
      e = r.fixed64(v.value[v.count]);
      if (e == ParseError::kNone) ++v.count;
      return true;
    }
    if (wire != kLengthDelimited) return false;
    Reader packed(nullptr, nullptr);
    if ((e = r.sub(packed)) != ParseError::kNone) return true;
    while (!packed.done() && e == ParseError::kNone) {
      if (v.count >= kMaxValues) return e = ParseError::kTooManyValues, true;
      e = packed.fixed64(v.value[v.count]);
      if (e == ParseError::kNone) ++v.count;
      else e = ParseError::kBadWireType;  // a length that is not a multiple of 8
    }
    return true;
  });
}

/// Doubles at field numbers 1…N, each required.
template <std::size_t N>
ParseError parse_doubles(Reader& r, int depth, std::uint8_t& fields,
                         std::array<double, N>& value) noexcept {
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (field < 1 || field > N || wire != kFixed64) return false;
    e = r.fixed64(value[field - 1]);
    fields |= static_cast<std::uint8_t>(1u << (field - 1));
    return true;
  });
}

ParseError parse_vector3(Reader& r, int depth, Vector3& v) noexcept {
  static_assert(EgmCartesian::kXFieldNumber == 1 && EgmCartesian::kZFieldNumber == 3);
  v.present = true;
  return parse_doubles(r, depth, v.fields, v.value);
}

ParseError parse_quaternion(Reader& r, int depth, Quaternion& q) noexcept {
  static_assert(EgmQuaternion::kU0FieldNumber == 1 && EgmQuaternion::kU3FieldNumber == 4);
  q.present = true;
  return parse_doubles(r, depth, q.fields, q.value);
}

ParseError parse_clock(Reader& r, int depth, Clock& c) noexcept {
  c.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (wire != kVarint) return false;
    if (field == EgmClock::kSecFieldNumber) {
      e = r.varint(c.sec);
      c.fields |= 1;
    } else if (field == EgmClock::kUsecFieldNumber) {
      e = r.varint(c.usec);
      c.fields |= 2;
    } else {
      return false;
    }
    return true;
  });
}

ParseError parse_pose(Reader& r, int depth, PoseMessage& pose) noexcept {
  pose.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (wire != kLengthDelimited) return false;
    if (field == EgmPose::kPosFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_vector3(s, d, pose.pos); });
    else if (field == EgmPose::kOrientFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_quaternion(s, d, pose.orient); });
    else if (field == EgmPose::kEulerFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_vector3(s, d, pose.euler); });
    else
      return false;
    return true;
  });
}

ParseError parse_position(Reader& r, int depth, Position& position) noexcept {
  position.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (wire != kLengthDelimited) return false;
    if (field == EgmFeedBack::kJointsFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_values(s, d, position.joints); });
    else if (field == EgmFeedBack::kCartesianFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_pose(s, d, position.cartesian); });
    else if (field == EgmFeedBack::kExternalJointsFieldNumber)
      e = sub_message(r, depth,
                      [&](Reader& s, int d) { return parse_values(s, d, position.external_joints); });
    else if (field == EgmFeedBack::kTimeFieldNumber)
      e = sub_message(r, depth, [&](Reader& s, int d) { return parse_clock(s, d, position.time); });
    else
      return false;
    return true;
  });
}

ParseError parse_header(Reader& r, int depth, Header& h) noexcept {
  h.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (wire != kVarint) return false;
    std::uint64_t v = 0;
    if (field == EgmHeader::kSeqnoFieldNumber) {
      e = r.varint(v);
      h.seqno = static_cast<std::uint32_t>(v);
      h.has_seqno = true;
    } else if (field == EgmHeader::kTmFieldNumber) {
      e = r.varint(v);
      h.tm = static_cast<std::uint32_t>(v);
      h.has_tm = true;
    } else if (field == EgmHeader::kMtypeFieldNumber) {
      e = r.varint(v);
      const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
      if (abb::egm::EgmHeader_MessageType_IsValid(value)) {  // else skipped, as libprotobuf does
        h.mtype = static_cast<MessageType>(value);
        h.has_mtype = true;
      }
    } else {
      return false;
    }
    return true;
  });
}

/// A state message: its enum field 1, values in [0, max].
template <typename State>
ParseError parse_state(Reader& r, int depth, StateMessage<State>& m, int max) noexcept {
  m.present = true;
  return parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
    if (field != 1 || wire != kVarint) return false;
    std::uint64_t v = 0;
    e = r.varint(v);
    const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(v));
    if (value >= 0 && value <= max) {
      m.state = static_cast<State>(value);
      m.has_state = true;
    }
    return true;
  });
}

bool complete(const Vector3& v) noexcept { return !v.present || v.fields == 0b111; }
bool complete(const Quaternion& q) noexcept { return !q.present || q.fields == 0b1111; }
bool complete(const Clock& c) noexcept { return !c.present || c.fields == 0b11; }
bool complete(const Position& p) noexcept {
  return complete(p.cartesian.pos) && complete(p.cartesian.orient) &&
         complete(p.cartesian.euler) && complete(p.time);
}
template <typename State>
bool complete(const StateMessage<State>& m) noexcept {
  return !m.present || m.has_state;
}

// Encoding.

class Writer {
 public:
  Writer(std::uint8_t* p, std::uint8_t* end) : p_(p), end_(end) {}
  bool ok() const noexcept { return ok_; }
  std::uint8_t* position() const noexcept { return p_; }

  void byte(std::uint8_t b) noexcept {
    if (p_ >= end_) ok_ = false;
    else *p_++ = b;
  }
  void varint(std::uint64_t v) noexcept {
    while (v >= 0x80) {
      byte(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    byte(static_cast<std::uint8_t>(v));
  }
  void tag(int field, std::uint32_t wire) noexcept {
    varint((static_cast<std::uint32_t>(field) << 3) | wire);
  }
  void fixed64(int field, double x) noexcept {
    if (!std::isfinite(x)) ok_ = false;
    tag(field, kFixed64);
    const auto bits = std::bit_cast<std::uint64_t>(x);
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  /// A length-delimited field whose body write(w) is `size` bytes long.
  template <typename Write>
  void message(int field, std::size_t size, Write&& write) noexcept {
    tag(field, kLengthDelimited);
    varint(size);
    write();
  }

 private:
  std::uint8_t* p_;
  std::uint8_t* end_;
  bool ok_ = true;
};

std::size_t varint_size(std::uint64_t v) noexcept {
  std::size_t n = 1;
  while (v >= 0x80) v >>= 7, ++n;
  return n;
}

/// Tag (one byte for field numbers below 16), length and body.
std::size_t field_size(std::size_t body) noexcept { return 1 + varint_size(body) + body; }

}  // namespace

const char* to_string(MotorState state) noexcept {
  switch (state) {
    case MotorState::kUndefined: return "undefined";
    case MotorState::kOn: return "on";
    case MotorState::kOff: return "off";
  }
  return "unknown";
}

const char* to_string(MciState state) noexcept {
  switch (state) {
    case MciState::kUndefined: return "undefined";
    case MciState::kError: return "error";
    case MciState::kStopped: return "stopped";
    case MciState::kRunning: return "running";
  }
  return "unknown";
}

const char* to_string(RapidState state) noexcept {
  switch (state) {
    case RapidState::kUndefined: return "undefined";
    case RapidState::kStopped: return "stopped";
    case RapidState::kRunning: return "running";
  }
  return "unknown";
}

const char* to_string(ParseError error) noexcept {
  switch (error) {
    case ParseError::kNone: return "ok";
    case ParseError::kTooLong: return "datagram too long";
    case ParseError::kTruncated: return "truncated protobuf";
    case ParseError::kBadVarint: return "varint longer than 10 bytes";
    case ParseError::kBadTag: return "bad field tag";
    case ParseError::kBadWireType: return "bad wire type";
    case ParseError::kTooDeep: return "nested too deep";
    case ParseError::kTooManyValues: return "too many values in a repeated field";
    case ParseError::kMissingRequired: return "a required field is missing";
  }
  return "unknown";
}

ParseError parse_robot_message(std::span<const std::uint8_t> bytes, RobotMessage& out) noexcept {
  if (bytes.size() > kMaxDatagramSize) return ParseError::kTooLong;
  out = RobotMessage{};
  Reader r(bytes.data(), bytes.data() + bytes.size());
  constexpr int depth = 0;
  const ParseError error =
      parse_fields(r, depth, [&](std::uint32_t field, std::uint32_t wire, ParseError& e) {
        if (field == EgmRobot::kMciConvergenceMetFieldNumber && wire == kVarint) {
          std::uint64_t v = 0;
          e = r.varint(v);
          out.mci_convergence_met = v != 0;
          out.has_mci_convergence_met = true;
          return true;
        }
        if (field == EgmRobot::kUtilizationRateFieldNumber && wire == kFixed64) {
          e = r.fixed64(out.utilization_rate);
          out.has_utilization_rate = true;
          return true;
        }
        if (wire != kLengthDelimited) return false;
        const auto nested = [&](auto&& parse) { e = sub_message(r, depth, parse); };
        switch (field) {
          case EgmRobot::kHeaderFieldNumber:
            nested([&](Reader& s, int d) { return parse_header(s, d, out.header); });
            return true;
          case EgmRobot::kFeedBackFieldNumber:
            nested([&](Reader& s, int d) { return parse_position(s, d, out.feedback); });
            return true;
          case EgmRobot::kPlannedFieldNumber:
            nested([&](Reader& s, int d) { return parse_position(s, d, out.planned); });
            return true;
          case EgmRobot::kMotorStateFieldNumber:
            nested([&](Reader& s, int d) {
              return parse_state(s, d, out.motor_state, abb::egm::EgmMotorState_MotorStateType_MotorStateType_MAX);
            });
            return true;
          case EgmRobot::kMciStateFieldNumber:
            nested([&](Reader& s, int d) {
              return parse_state(s, d, out.mci_state, abb::egm::EgmMCIState_MCIStateType_MCIStateType_MAX);
            });
            return true;
          case EgmRobot::kTestSignalsFieldNumber:
            nested([&](Reader& s, int d) { return parse_values(s, d, out.test_signals); });
            return true;
          case EgmRobot::kRapidExecStateFieldNumber:
            nested([&](Reader& s, int d) {
              return parse_state(s, d, out.rapid_exec_state,
                                 abb::egm::EgmRapidCtrlExecState_RapidCtrlExecStateType_RapidCtrlExecStateType_MAX);
            });
            return true;
          case EgmRobot::kMeasuredForceFieldNumber:
            nested([&](Reader& s, int d) { return parse_values(s, d, out.measured_force); });
            return true;
          default: return false;
        }
      });
  if (error != ParseError::kNone) return error;
  const bool initialised = complete(out.feedback) && complete(out.planned) &&
                           complete(out.motor_state) && complete(out.mci_state) &&
                           complete(out.rapid_exec_state);
  return initialised ? ParseError::kNone : ParseError::kMissingRequired;
}

std::size_t encode_sensor_message(const SensorMessage& m, std::span<std::uint8_t> out) noexcept {
  constexpr auto mtype = static_cast<std::uint32_t>(abb::egm::EgmHeader_MessageType_MSGTYPE_CORRECTION);
  static_assert(mtype == static_cast<std::uint32_t>(MessageType::kCorrection));
  const std::size_t header = 1 + varint_size(m.seqno) + 1 + varint_size(m.tm) + 1 + varint_size(mtype);
  constexpr std::size_t pos = 3 * 9, orient = 4 * 9, speeds = 6 * 9;
  const std::size_t cartesian = field_size(pos) + field_size(orient);
  const std::size_t planned = field_size(cartesian);
  const std::size_t speed_ref = field_size(speeds);

  Writer w(out.data(), out.data() + out.size());
  w.message(EgmSensor::kHeaderFieldNumber, header, [&] {
    w.tag(EgmHeader::kSeqnoFieldNumber, kVarint);
    w.varint(m.seqno);
    w.tag(EgmHeader::kTmFieldNumber, kVarint);
    w.varint(m.tm);
    w.tag(EgmHeader::kMtypeFieldNumber, kVarint);
    w.varint(mtype);
  });
  w.message(EgmSensor::kPlannedFieldNumber, planned, [&] {
    w.message(EgmPlanned::kCartesianFieldNumber, cartesian, [&] {
      w.message(EgmPose::kPosFieldNumber, pos, [&] {
        for (int i = 0; i < 3; ++i) w.fixed64(EgmCartesian::kXFieldNumber + i, m.pos[static_cast<std::size_t>(i)]);
      });
      w.message(EgmPose::kOrientFieldNumber, orient, [&] {
        for (int i = 0; i < 4; ++i)
          w.fixed64(EgmQuaternion::kU0FieldNumber + i, m.orient[static_cast<std::size_t>(i)]);
      });
    });
  });
  if (m.has_speed) {
    w.message(EgmSensor::kSpeedRefFieldNumber, speed_ref, [&] {
      w.message(EgmSpeedRef::kCartesiansFieldNumber, speeds, [&] {
        for (const double v : m.speed) w.fixed64(EgmCartesianSpeed::kValueFieldNumber, v);
      });
    });
  }
  return w.ok() ? static_cast<std::size_t>(w.position() - out.data()) : 0;
}

}  // namespace loadcomp::drivers::egm
