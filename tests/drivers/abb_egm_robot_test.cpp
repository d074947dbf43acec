// The ABB EGM driver against a controller played by the test with libprotobuf, on 127.0.0.1.

#include "loadcomp/drivers/abb_egm_robot.hpp"

#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "egm.pb.h"
#include "loadcomp/drivers/udp.hpp"
#include "read_cycle.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::drivers {
namespace {

using abb::egm::EgmMCIState;
using abb::egm::EgmMotorState;
using abb::egm::EgmRapidCtrlExecState;

/// What the controller reports in one cycle (mm, quaternion u0…u3).
struct Report {
  std::uint32_t seqno = 0, tm = 0;
  std::array<double, 3> pos{500.0, 0.0, 400.0};
  std::array<double, 4> orient{0.0, 1.0, 0.0, 0.0};  // z down
  std::array<double, 3> planned{600.0, 100.0, 300.0};  // never the feedback
  EgmMotorState::MotorStateType motors = EgmMotorState::MOTORS_ON;
  EgmMCIState::MCIStateType mci = EgmMCIState::MCI_RUNNING;
  EgmRapidCtrlExecState::RapidCtrlExecStateType rapid = EgmRapidCtrlExecState::RAPID_RUNNING;
  bool time = true;  ///< feedBack.time: EGM 1.1 (RobotWare 6.07 and later)
};

/// An ABB controller's UdpUc device played by the test.
class FakeController {
 public:
  explicit FakeController(int port) : socket_("127.0.0.1", 0), robot_(Endpoint::parse("127.0.0.1", port)) {}

  void send(const Report& r) {
    abb::egm::EgmRobot m;
    m.mutable_header()->set_seqno(r.seqno);
    m.mutable_header()->set_tm(r.tm);
    m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
    auto* f = m.mutable_feedback()->mutable_cartesian();
    f->mutable_pos()->set_x(r.pos[0]);
    f->mutable_pos()->set_y(r.pos[1]);
    f->mutable_pos()->set_z(r.pos[2]);
    f->mutable_orient()->set_u0(r.orient[0]);
    f->mutable_orient()->set_u1(r.orient[1]);
    f->mutable_orient()->set_u2(r.orient[2]);
    f->mutable_orient()->set_u3(r.orient[3]);
    for (int i = 0; i < 6; ++i) m.mutable_feedback()->mutable_joints()->add_joints(10.0 * i);
    if (r.time) {
      m.mutable_feedback()->mutable_time()->set_sec(1765772800);
      m.mutable_feedback()->mutable_time()->set_usec(4000 * r.seqno);
    }
    auto* p = m.mutable_planned()->mutable_cartesian();
    p->mutable_pos()->set_x(r.planned[0]);
    p->mutable_pos()->set_y(r.planned[1]);
    p->mutable_pos()->set_z(r.planned[2]);
    p->mutable_orient()->set_u0(1.0);
    p->mutable_orient()->set_u1(0.0);
    p->mutable_orient()->set_u2(0.0);
    p->mutable_orient()->set_u3(0.0);
    m.mutable_motorstate()->set_state(r.motors);
    m.mutable_mcistate()->set_state(r.mci);
    m.mutable_rapidexecstate()->set_state(r.rapid);
    m.set_mciconvergencemet(false);
    m.set_utilizationrate(20.0);
    send_bytes(m.SerializeAsString());
  }
  void send_bytes(const std::string& bytes) {
    socket_.send_to(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                                  bytes.size()),
                    robot_);
  }
  /// The next EgmSensor (waits up to 1 s); false if none.
  bool reply(abb::egm::EgmSensor& out) {
    const double deadline = monotonic_now() + 1.0;
    std::array<std::uint8_t, 2048> buffer{};
    while (monotonic_now() < deadline) {
      const std::array<int, 1> fds = {socket_.fd()};
      wait_readable(fds, 0.01);
      Received r;
      if (socket_.receive(buffer, r)) return out.ParseFromArray(buffer.data(), static_cast<int>(r.size));
    }
    return false;
  }

 private:
  UdpSocket socket_;
  Endpoint robot_;
};

io::AbbEgmConfig config() {
  io::AbbEgmConfig c;
  c.address = "127.0.0.1";
  c.port = 0;
  c.max_translation = Eigen::Vector3d(0.05, 0.05, 0.05);
  c.max_rotation = 0.2;
  return c;
}

using test_support::read_cycle;

Eigen::Vector3d pos_m(const abb::egm::EgmSensor& s) {
  const auto& p = s.planned().cartesian().pos();
  return Eigen::Vector3d(p.x(), p.y(), p.z()) * 1e-3;
}

Eigen::Quaterniond orient(const abb::egm::EgmSensor& s) {
  const auto& o = s.planned().cartesian().orient();
  return {o.u0(), o.u1(), o.u2(), o.u3()};
}

class AbbEgmRobotTest : public testing::Test {
 protected:
  AbbEgmRobotTest() : robot(config()), controller(robot.local().port()) {}

  /// Sends r, reads it as a cycle.
  RobotCycle cycle(const Report& r) {
    controller.send(r);
    RobotCycle c;
    EXPECT_EQ(read_cycle(robot, c), RobotRead::kCycle);
    return c;
  }

  AbbEgmRobot robot;
  FakeController controller;
  abb::egm::EgmSensor sent;
};

TEST_F(AbbEgmRobotTest, TheFeedbackIsTheMeasuredPoseInMetresAndTheRobotsClock) {
  Report r;
  r.tm = 4000000000u;  // near the 32-bit wrap
  r.pos = {512.5, -20.0, 400.0};
  const RobotCycle first = cycle(r);
  EXPECT_EQ(first.sequence, 1u);
  EXPECT_EQ(first.t, 0.0);
  EXPECT_TRUE(first.follows);
  EXPECT_TRUE(first.pose.p_base_flange.isApprox(Eigen::Vector3d(0.5125, -0.02, 0.4), 1e-15));
  EXPECT_EQ(first.pose.q_base_flange.coeffs(), Eigen::Quaterniond(0, 1, 0, 0).coeffs());
  ASSERT_TRUE(robot.reply(nullptr));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_EQ(sent.header().mtype(), abb::egm::EgmHeader::MSGTYPE_CORRECTION);
  EXPECT_EQ(sent.header().seqno(), 0u);
  EXPECT_EQ(pos_m(sent), first.pose.p_base_flange);  // a hold at the measured pose, not `planned`
  EXPECT_FALSE(sent.has_speedref());

  r.seqno = 1;
  r.tm += 300000000u;  // wraps: 300000 s later
  const RobotCycle second = cycle(r);
  EXPECT_NEAR(second.t, 300000.0, 1e-9);
  EXPECT_EQ(robot.stats().skipped, 74999999u);
}

TEST_F(AbbEgmRobotTest, ReferencesAreSentInMillimetresClampedAndInTheHemisphereOfThePrevious) {
  const RobotCycle c = cycle({});
  const Eigen::Vector3d p0 = c.pose.p_base_flange;
  const Eigen::Quaterniond q0 = c.pose.q_base_flange;
  // 10 mm along x and 0.1 rad about base z, asked with the negative quaternion.
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  Pose ref{p0 + Eigen::Vector3d(0.01, 0, 0), Eigen::Quaterniond(-(turn * q0).coeffs())};
  ASSERT_TRUE(robot.reply(&ref));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_TRUE(pos_m(sent).isApprox(ref.p, 1e-12));
  EXPECT_NEAR(sent.planned().cartesian().pos().x(), 510.0, 1e-9);
  EXPECT_GT(orient(sent).dot(q0), 0.0);  // brought to the feedback's hemisphere
  EXPECT_NEAR(orient(sent).angularDistance(turn * q0), 0.0, 1e-12);
  EXPECT_FALSE(robot.clamped());

  // 80 mm along y and 0.5 rad: clamped to 50 mm and 0.2 rad about the same axis.
  Report r;
  r.seqno = 1;
  r.tm = 4;
  r.orient = {-0.0, -1.0, -0.0, -0.0};  // the controller's sign flipped: the same orientation
  const RobotCycle d = cycle(r);
  EXPECT_GT(d.pose.q_base_flange.dot(q0), 0.0);  // the feedback stays in its hemisphere
  const Eigen::Quaterniond previous = orient(sent);
  const Eigen::Quaterniond big(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  ref = {p0 + Eigen::Vector3d(0, 0.08, 0), Eigen::Quaterniond(-(big * q0).coeffs())};
  ASSERT_TRUE(robot.reply(&ref));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_TRUE(robot.clamped());
  EXPECT_EQ(robot.stats().clamped, 1u);
  EXPECT_NEAR(pos_m(sent).y() - p0.y(), 0.05, 1e-12);
  const Eigen::AngleAxisd applied(orient(sent) * q0.conjugate());
  EXPECT_NEAR(applied.angle(), 0.2, 1e-9);
  EXPECT_NEAR(std::abs(applied.axis().x()), 1.0, 1e-9);
  EXPECT_GT(orient(sent).dot(previous), 0.0);  // the previous reply's hemisphere
  EXPECT_EQ(sent.header().seqno(), 1u);

  // A hold repeats the last pose commanded.
  r.seqno = 2;
  r.tm = 8;
  cycle(r);
  const Eigen::Vector3d held = pos_m(sent);
  ASSERT_TRUE(robot.reply(nullptr));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_TRUE(pos_m(sent).isApprox(held, 1e-15));
}

TEST_F(AbbEgmRobotTest, MotorsOffRapidOrEgmStoppedCommandNoMotionAndSayWhy) {
  Report r;
  r.mci = EgmMCIState::MCI_STOPPED;  // before EGMRunPose: the robot streams, EGM does not run
  RobotCycle c = cycle(r);
  EXPECT_FALSE(c.follows);
  EXPECT_NE(std::string(c.why_not).find("EGM stopped"), std::string::npos) << c.why_not;
  Pose ref{c.pose.p_base_flange + Eigen::Vector3d(0.02, 0, 0), c.pose.q_base_flange};
  ASSERT_TRUE(robot.reply(&ref));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_EQ(pos_m(sent), c.pose.p_base_flange);  // its own pose: no motion

  // The robot moved while EGM did not run (jogged): P₀ and the hold move with it.
  r.seqno = 1;
  r.tm = 4;
  r.pos = {520.0, 0.0, 400.0};
  r.mci = EgmMCIState::MCI_RUNNING;
  c = cycle(r);
  EXPECT_TRUE(c.follows);
  EXPECT_NEAR(robot.start_pose().p.x(), 0.52, 1e-12);
  ASSERT_TRUE(robot.reply(nullptr));
  ASSERT_TRUE(controller.reply(sent));
  EXPECT_NEAR(pos_m(sent).x(), 0.52, 1e-12);

  // Motors off and RAPID stopped later: the robot's own pose again, whatever is asked.
  for (const auto& [motors, rapid, text] :
       {std::tuple{EgmMotorState::MOTORS_OFF, EgmRapidCtrlExecState::RAPID_RUNNING, "motors off"},
        std::tuple{EgmMotorState::MOTORS_ON, EgmRapidCtrlExecState::RAPID_STOPPED, "RAPID stopped"}}) {
    r.seqno += 1;
    r.tm += 4;
    r.pos[0] += 1.0;
    r.motors = motors;
    r.rapid = rapid;
    c = cycle(r);
    EXPECT_FALSE(c.follows);
    EXPECT_NE(std::string(c.why_not).find(text), std::string::npos) << c.why_not;
    ref = {c.pose.p_base_flange + Eigen::Vector3d(0.02, 0, 0), c.pose.q_base_flange};
    ASSERT_TRUE(robot.reply(&ref));
    ASSERT_TRUE(controller.reply(sent));
    EXPECT_EQ(pos_m(sent), c.pose.p_base_flange);
  }
  EXPECT_NEAR(robot.start_pose().p.x(), 0.52, 1e-12);  // fixed once it followed
  EXPECT_EQ(robot.stats().not_following, 3u);
}

TEST_F(AbbEgmRobotTest, StaleMalformedAndForeignDatagramsAreNotCycles) {
  Report r;
  r.seqno = 10;
  cycle(r);
  robot.reply(nullptr);
  controller.send(r);  // the same seqno again
  RobotCycle c;
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().stale, 1u);
  controller.send_bytes(std::string("\x0a\x05\x08", 3));  // truncated
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  abb::egm::EgmRobot no_pose;
  no_pose.mutable_header()->set_seqno(11);
  no_pose.mutable_header()->set_tm(44);
  controller.send_bytes(no_pose.SerializeAsString());
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().malformed, 2u);
  EXPECT_NE(std::string(robot.stats().last_error).find("feedBack.cartesian"), std::string::npos);
  r.seqno = 11;
  r.time = false;  // RobotWare before 6.07
  controller.send(r);
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_NE(std::string(robot.stats().last_error).find("before 6.07"), std::string::npos);
  r.time = true;
  FakeController other(robot.local().port());
  r.seqno = 12;
  other.send(r);
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().foreign, 1u);
  EXPECT_FALSE(robot.reply(nullptr));  // nothing pending
}

TEST(AbbEgmRobot, SpeedReferencesAreTheCommandedVelocityOverTheCycle) {
  io::AbbEgmConfig c = config();
  c.speed_reference = true;
  AbbEgmRobot robot(c);
  FakeController controller(robot.local().port());
  abb::egm::EgmSensor sent;
  Report r;
  controller.send(r);
  RobotCycle cycle;
  ASSERT_EQ(read_cycle(robot, cycle), RobotRead::kCycle);
  const Pose p0{cycle.pose.p_base_flange, cycle.pose.q_base_flange};
  robot.reply(&p0);
  ASSERT_TRUE(controller.reply(sent));
  ASSERT_EQ(sent.speedref().cartesians().value_size(), 6);
  for (const double v : sent.speedref().cartesians().value()) EXPECT_EQ(v, 0.0);
  r.seqno = 1;
  r.tm = 4;
  controller.send(r);
  ASSERT_EQ(read_cycle(robot, cycle), RobotRead::kCycle);
  // 1 mm along y and 0.004 rad about z in one 4 ms cycle: 250 mm/s and 1 rad/s.
  const Pose ref{p0.p + Eigen::Vector3d(0, 0.001, 0),
                 Eigen::Quaterniond(Eigen::AngleAxisd(0.004, Eigen::Vector3d::UnitZ())) * p0.q};
  robot.reply(&ref);
  ASSERT_TRUE(controller.reply(sent));
  const auto& v = sent.speedref().cartesians().value();
  EXPECT_NEAR(v[0], 0.0, 1e-9);
  EXPECT_NEAR(v[1], 250.0, 1e-9);
  EXPECT_NEAR(v[5], 1.0 / M_PI * 180.0, 1e-6);  // deg/s
  EXPECT_NEAR(v[3], 0.0, 1e-9);
}

TEST_F(AbbEgmRobotTest, ReadingAndReplyingDoNotAllocateOverManyCycles) {
  Report r;
  std::size_t allocations = 0, cycles = 0;
  RobotCycle c;
  for (int k = 0; k < 600; ++k) {
    r.seqno = static_cast<std::uint32_t>(k);
    r.tm = static_cast<std::uint32_t>(4 * k);
    r.pos[0] = 500.0 + 0.01 * k;
    r.motors = k % 100 == 50 ? EgmMotorState::MOTORS_OFF : EgmMotorState::MOTORS_ON;
    controller.send(r);  // serialised by libprotobuf outside the counted scope
    const std::array<int, 1> fds = {robot.fd()};
    wait_readable(fds, 1.0);
    {
      test::AllocationCounter counter;
      if (robot.read(c) == RobotRead::kCycle) {
        ++cycles;
        const Pose ref{c.pose.p_base_flange + Eigen::Vector3d(0.001, 0, 0), c.pose.q_base_flange};
        robot.reply(&ref);
      }
      allocations += counter.count();  // from the first cycle: no warm-up needed
    }
    controller.reply(sent);
  }
  EXPECT_EQ(cycles, 600u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace loadcomp::drivers
