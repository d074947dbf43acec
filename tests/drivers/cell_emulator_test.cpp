#include "loadcomp/emulators/cell_emulator.hpp"

#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#ifdef LOADCOMP_WITH_ABB_EGM
#include "loadcomp/drivers/egm_protocol.hpp"
#endif
#include "loadcomp/drivers/netft_sensor.hpp"
#include "loadcomp/drivers/rsi_protocol.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/load/regressor.hpp"

namespace loadcomp::emulators {
namespace {

using drivers::monotonic_now;
using drivers::UdpSocket;

/// The emulated cell at rest, sending to `port`, its Net F/T on a port the system picks.
CellEmulatorParams params(int port, double duration) {
  CellEmulatorParams p;
  p.robot.port = port;
  p.robot.timeout = 10;
  p.sensor.port = 0;
  p.world.start = {Eigen::Vector3d(0.5, 0.0, 0.4), Eigen::Quaterniond(0, 1, 0, 0)};
  p.world.robot.flange_to_sensor.p = Eigen::Vector3d(0, 0, 0.03);
  p.world.sensor.offset << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
  p.duration = duration;
  return p;
}

/// Receives one datagram within 1 s.
bool receive(UdpSocket& socket, std::array<std::uint8_t, 8192>& buffer, drivers::Received& r) {
  const double deadline = monotonic_now() + 1.0;
  while (monotonic_now() < deadline) {
    const std::array<int, 1> fds = {socket.fd()};
    drivers::wait_readable(fds, 0.01);
    if (socket.receive(buffer, r)) return true;
  }
  return false;
}

TEST(CellEmulator, TheRobotStopsAfterTimeoutUnansweredCycles) {
  UdpSocket silent("127.0.0.1", 0);  // receives, never answers
  CellEmulatorParams p = params(silent.local().port(), 5.0);
  p.robot.timeout = 10;
  CellEmulator emulator(p);
  const double start = monotonic_now();
  const EmulatorReport report = emulator.run();
  EXPECT_LT(monotonic_now() - start, 1.0);
  EXPECT_EQ(report.stop, EmulatorStop::kTimeout);
  EXPECT_EQ(report.cycles, 10u);  // cycles 0…9 sent; the tenth missing reply stops RSI
  EXPECT_EQ(report.late, 10u);
  EXPECT_EQ(report.replies_in_time, 0u);
  EXPECT_NE(report.reason.find("Timeout 10"), std::string::npos);
  // The robot's datagrams were well-formed, IPOC beyond 2³² and 4 ms apart.
  std::array<std::uint8_t, 8192> buffer{};
  drivers::Received r;
  std::uint64_t previous = 0;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(receive(silent, buffer, r));
    drivers::rsi::RobotMessage m;
    ASSERT_EQ(drivers::rsi::parse_robot_message(
                  std::string_view(reinterpret_cast<const char*>(buffer.data()), r.size), m),
              drivers::rsi::ParseError::kNone);
    EXPECT_TRUE(m.has_rist && m.has_rsol && m.has_delay);
    EXPECT_GT(m.ipoc.value, std::uint64_t{1} << 32);
    if (k > 0) {
      EXPECT_EQ(m.ipoc.value - previous, 4u);
    }
    EXPECT_EQ(m.delay, k);
    previous = m.ipoc.value;
    EXPECT_NEAR(m.rist[0], 500.0, 0.1);  // the flange above the sensor: x 500 mm
    EXPECT_NEAR(m.rist[2], 430.0, 0.1);  // z 400 mm + 30 mm
  }
}

/// Answers the emulated robot with absolute corrections X = min(20, 0.5·k) mm, leaving cycle
/// `skip` unanswered; returns when the robot stops sending.
void answer(UdpSocket& socket, int skip) {
  std::array<std::uint8_t, 8192> buffer{};
  std::array<char, 512> out{};
  drivers::Received r;
  for (int k = 0; receive(socket, buffer, r); ++k) {
    drivers::rsi::RobotMessage m;
    if (drivers::rsi::parse_robot_message(
            std::string_view(reinterpret_cast<const char*>(buffer.data()), r.size), m) !=
        drivers::rsi::ParseError::kNone)
      continue;
    if (k == skip) continue;
    const drivers::rsi::Cartesian c{std::min(20.0, 0.5 * k), 0, 0, 0, 0, 0};
    const std::size_t n = drivers::rsi::encode_sensor_message({}, c, false, m.ipoc, out);
    socket.send_to(std::span<const std::uint8_t>(reinterpret_cast<std::uint8_t*>(out.data()), n),
                   r.from);
  }
}

TEST(CellEmulator, HoldOnZeroWithAbsoluteCorrectionsJumpsOnOneLateReply) {
  for (const bool holdon : {false, true}) {
    SCOPED_TRACE(holdon ? "HOLDON=1" : "HOLDON=0");
    UdpSocket pc("127.0.0.1", 0);
    CellEmulatorParams p = params(pc.local().port(), 0.6);
    p.robot.holdon = holdon;
    CellEmulator emulator(p);
    EmulatorReport report;
    std::thread robot([&] { report = emulator.run(); });
    answer(pc, 60);  // 20 mm reached at cycle 40
    robot.join();
    EXPECT_EQ(report.late, 1u);
    if (holdon) {
      EXPECT_EQ(report.stop, EmulatorStop::kDuration);  // the late cycle repeated 20 mm
      EXPECT_NEAR(report.log.back().correction[0], 20.0, 1e-9);
      EXPECT_NEAR(report.log.back().actual.p.x(), 0.52, 1e-3);  // the correction was followed
    } else {
      EXPECT_EQ(report.stop, EmulatorStop::kJump);  // 20 mm back to the start in one cycle
      EXPECT_NE(report.reason.find("in one cycle"), std::string::npos);
      EXPECT_EQ(report.cycles, 61u);
    }
  }
}

/// Runs the emulator on a thread while a drivers::NetFtSensor (config: its port filled in)
/// reads its stream for `seconds`; returns the emulator's report.
EmulatorReport stream(CellEmulator& emulator, io::NetFtConfig config, double seconds,
                      std::unique_ptr<drivers::NetFtSensor>& sensor) {
  config.address = "127.0.0.1";
  config.port = emulator.sensor_port();
  sensor = std::make_unique<drivers::NetFtSensor>(config);
  EmulatorReport report;
  std::thread robot([&] { report = emulator.run(); });
  sensor->start(monotonic_now());
  const double end = monotonic_now() + seconds;
  while (monotonic_now() < end) {
    const std::array<int, 1> fds = {sensor->fd()};
    drivers::wait_readable(fds, 0.01);
    sensor->service(monotonic_now());
  }
  robot.join();
  return report;
}

TEST(CellEmulator, TheSensorStreamsThePayloadsWeightAndTheOffsetInCounts) {
  UdpSocket pc("127.0.0.1", 0);
  CellEmulatorParams p = params(pc.local().port(), 0.4);
  p.robot.timeout = 1000;
  p.sensor.rate = 2000.0;
  CellEmulator emulator(p);
  io::NetFtConfig c;
  c.counts_per_force = p.sensor.counts_per_force;
  c.counts_per_torque = p.sensor.counts_per_torque;
  c.streaming = io::NetFtStreaming::kBuffered;
  std::unique_ptr<drivers::NetFtSensor> sensor;
  const EmulatorReport report = stream(emulator, c, 0.6, sensor);
  const drivers::WrenchReading& r = sensor->take();
  ASSERT_GT(r.samples, 500u);
  EXPECT_EQ(report.start_requests, 1u);
  EXPECT_EQ(sensor->stats().lost, 0u);
  EXPECT_EQ(sensor->stats().datagrams * 10, sensor->stats().samples);  // buffered by 10
  // At rest, z down, the cylinder's weight: the sensor holds it up, so it reads f = +m·g along
  // base z, i.e. −m·g along its own z (sensor_on_load), plus the offset.
  const Vector6d expected_nc = load::non_contact_wrench(
      load::to_sensor_motion(p.world.start.q.toRotationMatrix(), Eigen::Vector3d::Zero(),
                             Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), p.world.sensor.g_base),
      p.world.load.vector());
  const Vector6d expected = expected_nc + p.world.sensor.offset;
  EXPECT_NEAR(expected(2), 3.0 - 1.042 * 9.81, 1e-9);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.wrench_sensor(i), expected(i), i < 3 ? 0.01 : 5e-4) << i;
}

TEST(CellEmulator, TransportFaultsAreInjected) {
  UdpSocket pc("127.0.0.1", 0);
  CellEmulatorParams p = params(pc.local().port(), 0.5);
  p.robot.timeout = 1000;
  p.sensor.rate = 4000.0;
  p.sensor.drop_probability = 0.05;
  p.sensor.duplicate_probability = 0.05;
  p.sensor.reorder_probability = 0.05;
  p.sensor.status = {{0.2, 0.3, 0x40000000u}};
  CellEmulator emulator(p);
  io::NetFtConfig c;
  c.counts_per_force = c.counts_per_torque = 1e6;
  std::unique_ptr<drivers::NetFtSensor> sensor;
  const EmulatorReport report = stream(emulator, c, 0.7, sensor);
  const drivers::SensorStats& s = sensor->stats();
  EXPECT_GT(report.datagrams_dropped, 0u);
  EXPECT_GT(report.datagrams_duplicated, 0u);
  EXPECT_GT(report.datagrams_reordered, 0u);
  // A record held back arrives after its successor: counted lost at the gap, then dropped as
  // out of order. At the ends of the stream one of either may go unseen.
  const double dropped = static_cast<double>(report.datagrams_dropped);
  const double reordered = static_cast<double>(report.datagrams_reordered);
  EXPECT_EQ(s.duplicated, report.datagrams_duplicated);
  EXPECT_NEAR(static_cast<double>(s.out_of_order), reordered, 1.0);
  EXPECT_NEAR(static_cast<double>(s.lost), dropped + reordered, 2.0);
  EXPECT_NEAR(static_cast<double>(s.samples),
              static_cast<double>(report.records_sent) - dropped - reordered, 2.0);
  EXPECT_GT(s.unhealthy, 300u);  // 0.1 s of faults at 4 kHz, less what was dropped
  EXPECT_EQ(s.last_bad_status, 0x40000000u);
}


#ifdef LOADCOMP_WITH_ABB_EGM
namespace egm = drivers::egm;

CellEmulatorParams egm_params(int port, double duration) {
  CellEmulatorParams p = params(port, duration);
  p.robot.protocol = RobotProtocol::kAbbEgm;
  p.robot.comm_timeout = 0.2;
  p.robot.run_delay = 0.1;
  return p;
}

TEST(CellEmulator, TheEgmControllerRaises41822WhenNoReplyComes) {
  UdpSocket silent("127.0.0.1", 0);
  CellEmulator emulator(egm_params(silent.local().port(), 5.0));
  const double start = monotonic_now();
  const EmulatorReport report = emulator.run();
  EXPECT_LT(monotonic_now() - start, 1.0);
  EXPECT_EQ(report.stop, EmulatorStop::kTimeout);
  EXPECT_NE(report.reason.find("41822"), std::string::npos) << report.reason;
  // EGMRunPose at 0.1 s, \CommTimeout 0.2 s later: cycles 0…75.
  EXPECT_EQ(report.cycles, 76u);
  // Paced in real time: the longest interval is at least about the mean one, 4 ms.
  EXPECT_GE(report.max_send_interval, 0.5 * 0.004);
  std::array<std::uint8_t, 8192> buffer{};
  drivers::Received r;
  for (std::uint32_t k = 0; k < 76; ++k) {
    ASSERT_TRUE(receive(silent, buffer, r));
    egm::RobotMessage m;
    ASSERT_EQ(egm::parse_robot_message(std::span<const std::uint8_t>(buffer.data(), r.size), m),
              egm::ParseError::kNone);
    EXPECT_EQ(m.header.seqno, k);
    EXPECT_EQ(m.header.tm, 123456u + 4 * k);
    EXPECT_EQ(m.header.mtype, egm::MessageType::kData);
    EXPECT_EQ(m.motor_state.state, egm::MotorState::kOn);
    EXPECT_EQ(m.mci_state.state, k < 25 ? egm::MciState::kStopped : egm::MciState::kRunning) << k;
    EXPECT_EQ(m.rapid_exec_state.state, egm::RapidState::kRunning);
    EXPECT_TRUE(m.feedback.time.present && m.has_utilization_rate);
    EXPECT_NEAR(m.feedback.cartesian.pos.value[0], 500.0, 0.1);  // the flange: x 500 mm
    EXPECT_NEAR(m.feedback.cartesian.pos.value[2], 430.0, 0.1);  // z 400 mm + 30 mm
    EXPECT_NEAR(std::abs(m.feedback.cartesian.orient.value[1]), 1.0, 1e-3);  // z down
  }
}

/// Answers the emulated EGM controller with the TCP pose start + min(20, 0.5·k) mm along x
/// for `answered` cycles, then falls silent; returns when the controller stops sending.
void answer_egm(UdpSocket& socket, int answered) {
  std::array<std::uint8_t, 8192> buffer{};
  std::array<std::uint8_t, egm::kMaxSensorMessageSize> out{};
  drivers::Received r;
  for (int k = 0; receive(socket, buffer, r); ++k) {
    egm::RobotMessage m;
    if (k >= answered || egm::parse_robot_message(std::span<const std::uint8_t>(buffer.data(), r.size), m) !=
                             egm::ParseError::kNone)
      continue;
    egm::SensorMessage s;
    s.seqno = static_cast<std::uint32_t>(k);
    s.pos = {500.0 + std::min(20.0, 0.5 * k), 0.0, 430.0};
    s.orient = {0.0, 1.0, 0.0, 0.0};
    const std::size_t n = egm::encode_sensor_message(s, out);
    socket.send_to(std::span<const std::uint8_t>(out.data(), n), r.from);
  }
}

TEST(CellEmulator, EgmStopHoldKeepsThePoseAndRampDownDrivesBackToTheStart) {
  for (const EgmStopMode mode : {EgmStopMode::kHold, EgmStopMode::kRampDown}) {
    SCOPED_TRACE(mode == EgmStopMode::kHold ? "EGM_STOP_HOLD" : "EGM_STOP_RAMP_DOWN");
    UdpSocket pc("127.0.0.1", 0);
    CellEmulatorParams p = egm_params(pc.local().port(), 3.0);
    p.robot.stop_mode = mode;
    p.robot.ramp_out_time = 0.3;
    CellEmulator emulator(p);
    EmulatorReport report;
    std::thread robot([&] { report = emulator.run(); });
    answer_egm(pc, 150);  // 20 mm reached at cycle 40, then 0.6 s at rest
    robot.join();
    EXPECT_EQ(report.stop, EmulatorStop::kStopRequested) << report.reason;
    EXPECT_NE(report.reason.find("41822"), std::string::npos);
    const double x = report.log.back().actual.p.x();
    if (mode == EgmStopMode::kHold) {
      EXPECT_NEAR(x, 0.52, 2e-4);  // where loadcomp left it
    } else {
      EXPECT_NEAR(x, 0.50, 2e-4);  // back to where EGM started: 20 mm against the operator
      EXPECT_LT(report.log.back().t, 3.0);
    }
    EXPECT_EQ(report.bad_replies, 0u);
  }
}
#endif

}  // namespace
}  // namespace loadcomp::emulators
