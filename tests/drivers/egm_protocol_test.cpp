// The EGM wire codec against hand-made bytes and against libprotobuf on the same messages.

#include "loadcomp/drivers/egm_protocol.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "egm.pb.h"
#include "egm_crosscheck.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::drivers::egm {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Appends the 8 little-endian bytes of x (wire type 1).
void f64(Bytes& b, double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

/// tag, length (varint), body.
void field(Bytes& b, std::uint8_t tag, const Bytes& body) {
  b.push_back(tag);
  for (std::size_t n = body.size();; n >>= 7) {
    b.push_back(static_cast<std::uint8_t>(n < 0x80 ? n : (n & 0x7f) | 0x80));
    if (n < 0x80) break;
  }
  b.insert(b.end(), body.begin(), body.end());
}

/// EgmCartesian or EgmEuler {x = 1, y = 2, z = 3}.
Bytes vector3(double x, double y, double z) {
  Bytes b;
  b.push_back(0x09), f64(b, x);
  b.push_back(0x11), f64(b, y);
  b.push_back(0x19), f64(b, z);
  return b;
}

Bytes quaternion(double u0, double u1, double u2, double u3) {
  Bytes b = vector3(u0, u1, u2);
  b.push_back(0x21), f64(b, u3);
  return b;
}

/// EgmPose {pos = 1, orient = 2}.
Bytes pose(const Bytes& pos, const Bytes& orient) {
  Bytes b;
  field(b, 0x0a, pos);
  field(b, 0x12, orient);
  return b;
}

/// An EgmRobot as RobotWare 6.10 sends it, written field by field: header {seqno 5, tm 1000,
/// mtype DATA}, feedBack {joints [10, -20.5] (unpacked), cartesian {pos (500, -1.5, 400.25) mm,
/// orient (0.5, 0.5, 0.5, -0.5)}, time {1700000000 s, 250000 µs}}, planned {cartesian {pos (501,
/// -1.5, 400.25), orient (0.5, 0.5, 0.5, -0.5)}}, motorState ON, mciState RUNNING,
/// mciConvergenceMet true, rapidExecState RUNNING, utilizationRate 12.5.
Bytes robot_datagram() {
  Bytes header = {0x08, 0x05, 0x10, 0xe8, 0x07, 0x18, 0x02};
  Bytes joints;
  joints.push_back(0x09), f64(joints, 10.0);
  joints.push_back(0x09), f64(joints, -20.5);
  Bytes time = {0x08, 0x80, 0xe2, 0xcf, 0xaa, 0x06, 0x10, 0x90, 0xa1, 0x0f};
  Bytes feedback;
  field(feedback, 0x0a, joints);
  field(feedback, 0x12, pose(vector3(500.0, -1.5, 400.25), quaternion(0.5, 0.5, 0.5, -0.5)));
  field(feedback, 0x22, time);
  Bytes planned;
  field(planned, 0x12, pose(vector3(501.0, -1.5, 400.25), quaternion(0.5, 0.5, 0.5, -0.5)));
  Bytes b;
  field(b, 0x0a, header);
  field(b, 0x12, feedback);
  field(b, 0x1a, planned);
  field(b, 0x22, {0x08, 0x01});
  field(b, 0x2a, {0x08, 0x03});
  b.insert(b.end(), {0x30, 0x01});
  field(b, 0x42, {0x08, 0x02});
  b.push_back(0x51), f64(b, 12.5);
  return b;
}

ParseError parse(const Bytes& b, RobotMessage& m) { return parse_robot_message(b, m); }

TEST(EgmProtocol, AHandMadeRobotDatagramReadsInTheWireUnits) {
  const Bytes b = robot_datagram();
  RobotMessage m;
  ASSERT_EQ(parse(b, m), ParseError::kNone);
  EXPECT_TRUE(m.header.has_seqno && m.header.has_tm && m.header.has_mtype);
  EXPECT_EQ(m.header.seqno, 5u);
  EXPECT_EQ(m.header.tm, 1000u);
  EXPECT_EQ(m.header.mtype, MessageType::kData);
  ASSERT_EQ(m.feedback.joints.count, 2u);
  EXPECT_EQ(m.feedback.joints.value[0], 10.0);
  EXPECT_EQ(m.feedback.joints.value[1], -20.5);
  const PoseMessage& f = m.feedback.cartesian;
  EXPECT_EQ(f.pos.value, (std::array<double, 3>{500.0, -1.5, 400.25}));  // mm, exactly
  EXPECT_EQ(f.orient.value, (std::array<double, 4>{0.5, 0.5, 0.5, -0.5}));  // u0 first
  EXPECT_FALSE(f.euler.present);
  EXPECT_EQ(m.feedback.time.sec, 1700000000u);
  EXPECT_EQ(m.feedback.time.usec, 250000u);
  EXPECT_EQ(m.planned.cartesian.pos.value[0], 501.0);  // planned is its own field
  EXPECT_EQ(m.motor_state.state, MotorState::kOn);
  EXPECT_EQ(m.mci_state.state, MciState::kRunning);
  EXPECT_TRUE(m.has_mci_convergence_met && m.mci_convergence_met);
  EXPECT_EQ(m.rapid_exec_state.state, RapidState::kRunning);
  EXPECT_TRUE(m.has_utilization_rate);
  EXPECT_EQ(m.utilization_rate, 12.5);
  EXPECT_FALSE(m.measured_force.present);

  // libprotobuf reads the same bytes to the same values.
  abb::egm::EgmRobot p;
  ASSERT_TRUE(p.ParseFromArray(b.data(), static_cast<int>(b.size())));
  EXPECT_EQ(p.header().seqno(), 5u);
  EXPECT_EQ(p.feedback().cartesian().pos().z(), 400.25);
  EXPECT_EQ(p.feedback().cartesian().orient().u3(), -0.5);
  EXPECT_EQ(p.utilizationrate(), 12.5);
}

TEST(EgmProtocol, ASensorMessageIsWrittenByteForByte) {
  SensorMessage s;
  s.seqno = 300;  // two-byte varint
  s.tm = 7;
  s.pos = {500.0, -1.5, 400.25};
  s.orient = {0.0, 1.0, 0.0, 0.0};  // z down: u0 = w = 0 first
  Bytes header = {0x08, 0xac, 0x02, 0x10, 0x07, 0x18, 0x03};  // seqno, tm, mtype CORRECTION
  Bytes cartesian = pose(vector3(500.0, -1.5, 400.25), quaternion(0.0, 1.0, 0.0, 0.0));
  Bytes planned;
  field(planned, 0x12, cartesian);
  Bytes expected;
  field(expected, 0x0a, header);
  field(expected, 0x12, planned);
  std::array<std::uint8_t, kMaxSensorMessageSize> out{};
  const std::size_t n = encode_sensor_message(s, out);
  ASSERT_EQ(n, expected.size());
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<long>(n)), expected);

  // With speedRef.cartesians: six unpacked doubles, mm/s then deg/s.
  s.has_speed = true;
  s.speed = {10.0, -20.0, 0.0, 1.0, 0.0, -2.5};
  Bytes speeds;
  for (const double v : s.speed) speeds.push_back(0x09), f64(speeds, v);
  Bytes speed_ref;
  field(speed_ref, 0x12, speeds);
  field(expected, 0x1a, speed_ref);
  const std::size_t m = encode_sensor_message(s, out);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<long>(m)), expected);
  EXPECT_LE(m, kMaxSensorMessageSize);

  std::array<std::uint8_t, 40> small{};
  EXPECT_EQ(encode_sensor_message(s, small), 0u);
  s.pos[1] = std::nan("");
  EXPECT_EQ(encode_sensor_message(s, out), 0u);
}

/// The libprotobuf message of a SensorMessage.
abb::egm::EgmSensor protobuf_of(const SensorMessage& s) {
  abb::egm::EgmSensor p;
  p.mutable_header()->set_seqno(s.seqno);
  p.mutable_header()->set_tm(s.tm);
  p.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_CORRECTION);
  auto* c = p.mutable_planned()->mutable_cartesian();
  c->mutable_pos()->set_x(s.pos[0]);
  c->mutable_pos()->set_y(s.pos[1]);
  c->mutable_pos()->set_z(s.pos[2]);
  c->mutable_orient()->set_u0(s.orient[0]);
  c->mutable_orient()->set_u1(s.orient[1]);
  c->mutable_orient()->set_u2(s.orient[2]);
  c->mutable_orient()->set_u3(s.orient[3]);
  if (s.has_speed)
    for (const double v : s.speed) p.mutable_speedref()->mutable_cartesians()->add_value(v);
  return p;
}

TEST(EgmProtocol, SensorMessagesEqualLibprotobufsSerialisation) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> value(-2000.0, 2000.0);
  std::uniform_int_distribution<std::uint32_t> counter(0, 0xffffffffu);
  std::array<std::uint8_t, kMaxSensorMessageSize> out{};
  for (int trial = 0; trial < 2000; ++trial) {
    SensorMessage s;
    s.seqno = trial < 5 ? static_cast<std::uint32_t>(trial) : counter(rng);
    s.tm = counter(rng) >> (trial % 32);
    for (double& x : s.pos) x = value(rng);
    for (double& x : s.orient) x = value(rng) / 2000.0;
    s.has_speed = trial % 2 == 1;
    for (double& x : s.speed) x = value(rng);
    const std::size_t n = encode_sensor_message(s, out);
    std::string expected;
    ASSERT_TRUE(protobuf_of(s).SerializeToString(&expected));
    ASSERT_EQ(std::string(reinterpret_cast<const char*>(out.data()), n), expected) << trial;
  }
}

/// A random EgmRobot with every field of the schema, some left out.
abb::egm::EgmRobot random_robot(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> value(-1e4, 1e4);
  std::bernoulli_distribution coin(0.7);
  std::uniform_int_distribution<int> count(0, 7), state(0, 3);
  std::uniform_int_distribution<std::uint64_t> big;
  abb::egm::EgmRobot m;
  if (coin(rng)) {
    auto* h = m.mutable_header();
    if (coin(rng)) h->set_seqno(static_cast<std::uint32_t>(big(rng)));
    if (coin(rng)) h->set_tm(static_cast<std::uint32_t>(big(rng)));
    if (coin(rng)) h->set_mtype(static_cast<abb::egm::EgmHeader::MessageType>(state(rng)));
  }
  const auto position = [&](auto* p) {
    if (coin(rng)) {
      const int n = count(rng);
      auto* joints = p->mutable_joints();
      for (int i = 0; i < n; ++i) joints->add_joints(value(rng));
    }
    if (coin(rng)) {
      auto* c = p->mutable_cartesian();
      if (coin(rng)) c->mutable_pos()->set_x(value(rng)), c->mutable_pos()->set_y(value(rng)),
          c->mutable_pos()->set_z(value(rng));
      if (coin(rng)) c->mutable_orient()->set_u0(value(rng)), c->mutable_orient()->set_u1(value(rng)),
          c->mutable_orient()->set_u2(value(rng)), c->mutable_orient()->set_u3(value(rng));
      if (!coin(rng)) c->mutable_euler()->set_x(value(rng)), c->mutable_euler()->set_y(value(rng)),
          c->mutable_euler()->set_z(value(rng));
    }
    if (!coin(rng)) p->mutable_externaljoints()->add_joints(value(rng));
    if (coin(rng)) p->mutable_time()->set_sec(big(rng)), p->mutable_time()->set_usec(big(rng) >> 40);
  };
  if (coin(rng)) position(m.mutable_feedback());
  if (coin(rng)) position(m.mutable_planned());
  if (coin(rng)) m.mutable_motorstate()->set_state(static_cast<abb::egm::EgmMotorState::MotorStateType>(state(rng) % 3));
  if (coin(rng)) m.mutable_mcistate()->set_state(static_cast<abb::egm::EgmMCIState::MCIStateType>(state(rng)));
  if (coin(rng)) m.set_mciconvergencemet(coin(rng));
  if (!coin(rng)) m.mutable_testsignals()->add_signals(value(rng));
  if (coin(rng))
    m.mutable_rapidexecstate()->set_state(
        static_cast<abb::egm::EgmRapidCtrlExecState::RapidCtrlExecStateType>(state(rng) % 3));
  if (!coin(rng))
    for (int i = 0; i < 6; ++i) m.mutable_measuredforce()->add_force(value(rng));
  if (coin(rng)) m.set_utilizationrate(value(rng));
  return m;
}

/// Everything the codec read equals what libprotobuf read.
void expect_same(const RobotMessage& a, const abb::egm::EgmRobot& b) {
  const char* difference = crosscheck::first_difference(a, b);
  EXPECT_EQ(difference, nullptr) << (difference ? difference : "");
}

TEST(EgmProtocol, RandomRobotMessagesReadAsLibprotobufReadsThem) {
  const google::protobuf::LogSilencer quiet;  // libprotobuf logs each message it refuses
  std::mt19937_64 rng(5);
  int initialised = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const abb::egm::EgmRobot m = random_robot(rng);
    const std::string bytes = m.SerializePartialAsString();
    const Bytes b(bytes.begin(), bytes.end());
    RobotMessage r;
    const ParseError e = parse(b, r);
    abb::egm::EgmRobot back;
    const bool ok = back.ParseFromString(bytes);  // fails when a required field is missing
    ASSERT_EQ(e == ParseError::kNone, ok) << trial << ": " << to_string(e);
    if (!ok) {
      EXPECT_EQ(e, ParseError::kMissingRequired);
      continue;
    }
    ++initialised;
    SCOPED_TRACE(trial);
    expect_same(r, back);
  }
  EXPECT_GT(initialised, 300);
}

TEST(EgmProtocol, MutatedDatagramsAreAcceptedAndReadAsLibprotobufDoes) {
  // Bytes flipped, inserted and cut in real datagrams: both parsers agree on every one.
  const google::protobuf::LogSilencer quiet;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), edits(1, 4), kind(0, 2);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    abb::egm::EgmRobot m = random_robot(rng);
    std::string s = m.SerializePartialAsString();
    for (int k = edits(rng); k > 0 && !s.empty(); --k) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng);
      switch (kind(rng)) {
        case 0: s[at] = static_cast<char>(byte(rng)); break;
        case 1: s.insert(s.begin() + static_cast<long>(at), static_cast<char>(byte(rng))); break;
        default: s.resize(at); break;
      }
    }
    const Bytes b(s.begin(), s.end());
    RobotMessage r;
    const ParseError e = parse(b, r);
    abb::egm::EgmRobot back;
    const bool ok = back.ParseFromString(s);
    if (e == ParseError::kTooManyValues) continue;  // beyond the codec's capacity, by design
    if ((e == ParseError::kNone) != ok) {
      std::string hex;
      for (const unsigned char c : s) hex += "0123456789abcdef"[c >> 4], hex += "0123456789abcdef"[c & 15], hex += ' ';
      FAIL() << trial << ": " << to_string(e) << " vs " << ok << ": " << hex;
    }
    if (!ok) continue;
    ++accepted;
    SCOPED_TRACE(trial);
    expect_same(r, back);
  }
  EXPECT_GT(accepted, 2000);
}

TEST(EgmProtocol, ProtobufRulesPackedFieldsMergesUnknownFieldsAndEnums) {
  Bytes b;
  // feedBack.joints packed [1, 2], then unpacked 3: one field of three values.
  Bytes packed = {0x0a, 16};
  f64(packed, 1.0), f64(packed, 2.0);
  packed.push_back(0x09), f64(packed, 3.0);
  Bytes feedback;
  field(feedback, 0x0a, packed);
  field(b, 0x12, feedback);
  // header twice: merged, the later seqno wins, tm kept from the first.
  field(b, 0x0a, {0x08, 0x01, 0x10, 0x09});
  field(b, 0x0a, {0x08, 0x02});
  // An unknown field of each wire type, a known number with another wire type, a group.
  b.insert(b.end(), {0xf8, 0x01, 0x7f});               // field 31 varint
  b.push_back(0xf9), b.push_back(0x01), f64(b, 1.0);   // field 31 fixed64
  b.insert(b.end(), {0xfd, 0x01, 1, 2, 3, 4});        // field 31 fixed32
  b.insert(b.end(), {0xfa, 0x01, 2, 0xaa, 0xbb});     // field 31 bytes
  b.insert(b.end(), {0xfb, 0x01, 0x08, 0x01, 0xfc, 0x01});  // group 31 { varint }
  b.insert(b.end(), {0x50, 0x05});                    // utilizationRate as a varint: skipped
  // motorState ON, then an out-of-schema value: ON stays.
  field(b, 0x22, {0x08, 0x01});
  field(b, 0x22, {0x08, 0x07});
  RobotMessage m;
  ASSERT_EQ(parse(b, m), ParseError::kNone);
  ASSERT_EQ(m.feedback.joints.count, 3u);
  EXPECT_EQ(m.feedback.joints.value[2], 3.0);
  EXPECT_EQ(m.header.seqno, 2u);
  EXPECT_EQ(m.header.tm, 9u);
  EXPECT_FALSE(m.has_utilization_rate);
  EXPECT_EQ(m.motor_state.state, MotorState::kOn);
  abb::egm::EgmRobot p;
  ASSERT_TRUE(p.ParseFromArray(b.data(), static_cast<int>(b.size())));
  expect_same(m, p);

  // Errors.
  const auto error = [](Bytes x) {
    RobotMessage r;
    return parse_robot_message(x, r);
  };
  EXPECT_EQ(error({0x0a, 0x05, 0x08}), ParseError::kTruncated);
  EXPECT_EQ(error({0x00, 0x01}), ParseError::kBadTag);   // field 0
  EXPECT_EQ(error({0xfc, 0x01}), ParseError::kBadTag);   // end group without start
  EXPECT_EQ(error({0x0e}), ParseError::kBadWireType);    // wire type 6
  EXPECT_EQ(error({0x08, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01}),
            ParseError::kBadVarint);
  EXPECT_EQ(error({0x22, 0x00}), ParseError::kMissingRequired);  // motorState without state
  Bytes no_z;
  Bytes xy;
  xy.push_back(0x09), f64(xy, 1.0), xy.push_back(0x11), f64(xy, 2.0);
  Bytes pose_xy, fb;
  field(pose_xy, 0x0a, xy);
  field(fb, 0x12, pose_xy);
  field(no_z, 0x12, fb);
  EXPECT_EQ(error(no_z), ParseError::kMissingRequired);  // feedBack.cartesian.pos without z
  Bytes many;
  for (std::size_t i = 0; i <= kMaxValues; ++i) many.push_back(0x09), f64(many, 1.0);
  Bytes force;
  field(force, 0x4a, many);
  EXPECT_EQ(error(force), ParseError::kTooManyValues);
  Bytes deep = {0x7b};  // groups nested beyond the limit: field 15 start group, 101 times
  for (int i = 0; i < kMaxDepth; ++i) deep.push_back(0x7b);
  EXPECT_EQ(error(deep), ParseError::kTooDeep);
  EXPECT_EQ(error(Bytes(kMaxDatagramSize + 1, 0)), ParseError::kTooLong);
}

TEST(EgmProtocol, ParsingAndWritingDoNotAllocate) {
  const Bytes b = robot_datagram();
  RobotMessage m;
  SensorMessage s;
  s.has_speed = true;
  std::array<std::uint8_t, kMaxSensorMessageSize> out{};
  std::size_t allocations = 0, bytes = 0;
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 1000; ++i) {
      if (parse_robot_message(b, m) != ParseError::kNone) return;
      s.pos[0] = m.feedback.cartesian.pos.value[0] + i;
      bytes += encode_sensor_message(s, out);
    }
    allocations = counter.count();
  }
  EXPECT_GT(bytes, 0u);
  EXPECT_EQ(allocations, 0u);
}

TEST(EgmProtocol, LibprotobufReusingItsMessageAllocatesOnlyForUnknownFields) {
  // Why the cycle path has its own codec: a reused EgmRobot keeps its sub-messages and repeated
  // fields, so libprotobuf parses known fields without allocating after the first message, but
  // every field it does not know (a newer RobotWare's) is stored in a newly allocated
  // UnknownFieldSet entry, each cycle. The codec skips them and never allocates.
  Bytes known = robot_datagram();
  Bytes unknown = known;
  unknown.insert(unknown.end(), {0xfa, 0x01, 3, 'a', 'b', 'c'});  // field 31, 3 bytes
  abb::egm::EgmRobot reused;
  RobotMessage m;
  const auto allocations = [&](const Bytes& b) {
    if (!reused.ParseFromArray(b.data(), static_cast<int>(b.size()))) return std::size_t{9999};
    test::AllocationCounter counter;
    for (int i = 0; i < 100; ++i) reused.ParseFromArray(b.data(), static_cast<int>(b.size()));
    return counter.count();
  };
  EXPECT_EQ(allocations(known), 0u);
  EXPECT_GE(allocations(unknown), 100u);
  std::size_t codec = 0;
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 100; ++i) parse_robot_message(unknown, m);
    codec = counter.count();
  }
  EXPECT_EQ(codec, 0u);
  EXPECT_EQ(parse_robot_message(unknown, m), ParseError::kNone);
}

}  // namespace
}  // namespace loadcomp::drivers::egm
