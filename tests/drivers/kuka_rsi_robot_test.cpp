#include "loadcomp/drivers/kuka_rsi_robot.hpp"

#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "loadcomp/drivers/udp.hpp"
#include "read_cycle.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::drivers {
namespace {

constexpr double kDegree = M_PI / 180.0;

/// A KUKA controller played by the test: sends <Rob> datagrams, reads the <Sen> replies.
class FakeController {
 public:
  explicit FakeController(int port)
      : socket_("127.0.0.1", 0), robot_(Endpoint::parse("127.0.0.1", port)) {}

  void send(const std::string& xml) {
    socket_.send_to(std::span<const std::uint8_t>(
                        reinterpret_cast<const std::uint8_t*>(xml.data()), xml.size()),
                    robot_);
  }
  void send_cycle(std::uint64_t ipoc, const rsi::Cartesian& rist, int delay = -1,
                  const rsi::Cartesian* rsol = nullptr) {
    std::string xml = "<Rob Type=\"KUKA\">";
    const char* names[6] = {"X", "Y", "Z", "A", "B", "C"};
    const auto frame = [&](const char* tag, const rsi::Cartesian& f) {
      xml += std::string("<") + tag;
      for (int i = 0; i < 6; ++i) xml += std::string(" ") + names[i] + "=\"" + std::to_string(f[i]) + "\"";
      xml += " />";
    };
    frame("RIst", rist);
    if (rsol != nullptr) frame("RSol", *rsol);
    if (delay >= 0) xml += "<Delay D=\"" + std::to_string(delay) + "\" />";
    xml += "<IPOC>" + std::to_string(ipoc) + "</IPOC></Rob>";
    send(xml);
  }
  /// The next reply (waits up to 1 s), "" if none.
  std::string reply() {
    const double deadline = monotonic_now() + 1.0;
    std::array<std::uint8_t, 2048> buffer{};
    while (monotonic_now() < deadline) {
      const std::array<int, 1> fds = {socket_.fd()};
      wait_readable(fds, 0.01);
      Received r;
      if (socket_.receive(buffer, r)) return std::string(reinterpret_cast<char*>(buffer.data()), r.size);
    }
    return "";
  }

 private:
  UdpSocket socket_;
  Endpoint robot_;
};

io::KukaRsiConfig config(io::RsiCorrection correction = io::RsiCorrection::kAbsolute) {
  io::KukaRsiConfig c;
  c.address = "127.0.0.1";
  c.port = 0;  // the system picks
  c.correction = correction;
  c.max_correction << 0.05, 0.05, 0.05, 0.2, 0.2, 0.2;
  return c;
}

using test_support::read_cycle;

constexpr std::uint64_t kIpoc = 4294967296ull + 1000;  // beyond 2³²
const rsi::Cartesian kDown = {500.0, 0.0, 400.0, 180.0, 0.0, 180.0};

/// A driver in absolute mode that has read the controller's first cycle, at kDown.
class KukaRsiRobotStarted : public testing::Test {
 protected:
  KukaRsiRobotStarted() : robot(config()), controller(robot.local().port()) {}
  void SetUp() override {
    controller.send_cycle(kIpoc, kDown);
    ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  }
  KukaRsiRobot robot;
  FakeController controller;
  RobotCycle c;
};

TEST(KukaRsiRobot, ReadsTheActualPoseOnTheRobotsClock) {
  KukaRsiRobot robot(config());
  FakeController controller(robot.local().port());
  controller.send_cycle(kIpoc, kDown, 0);
  RobotCycle c;
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  EXPECT_EQ(c.sequence, 1u);
  EXPECT_EQ(c.t, 0.0);
  EXPECT_EQ(c.pose.t, 0.0);
  EXPECT_TRUE(c.pose.p_base_flange.isApprox(Eigen::Vector3d(0.5, 0.0, 0.4), 1e-15));
  EXPECT_LT((c.pose.q_base_flange * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_EQ(c.late_replies, 0);
  EXPECT_TRUE(robot.reply(nullptr));
  EXPECT_FALSE(robot.reply(nullptr));  // one reply per cycle
  controller.reply();
  controller.send_cycle(kIpoc + 12, kDown, 2);  // two cycles not seen
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  EXPECT_DOUBLE_EQ(c.t, 0.012);
  EXPECT_EQ(c.skipped, 2u);
  EXPECT_EQ(c.late_replies, 2);
}

TEST(KukaRsiRobot, ReportsTheProgrammedMotionFromTheFirstRSol) {
  KukaRsiRobot robot(config());
  FakeController controller(robot.local().port());
  RobotCycle c;
  std::uint64_t ipoc = kIpoc;
  // One cycle at kDown with this RSol (none: nullptr); the program's start and pose (m).
  const auto cycle = [&](const rsi::Cartesian* rsol) {
    controller.send_cycle(ipoc, kDown, -1, rsol);
    ipoc += 4;
    ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
    robot.reply(nullptr);
    controller.reply();
  };
  cycle(nullptr);
  EXPECT_FALSE(c.has_program);
  const Eigen::Vector3d start(0.501, 0.0, 0.4);
  const rsi::Cartesian sol0 = {501.0, 0.0, 400.0, 180.0, 0.0, 180.0};
  cycle(&sol0);
  ASSERT_TRUE(c.has_program);
  EXPECT_TRUE(c.program.base_flange_start.p.isApprox(start, 1e-12));
  EXPECT_TRUE(c.program.base_flange_now.p.isApprox(start, 1e-12));
  // The program moves 20 mm along y and turns 10° about the base's z (A).
  const rsi::Cartesian sol1 = {501.0, 20.0, 400.0, 190.0, 0.0, 180.0};
  cycle(&sol1);
  ASSERT_TRUE(c.has_program);
  EXPECT_TRUE(c.program.base_flange_start.p.isApprox(start, 1e-12));
  EXPECT_TRUE(c.program.base_flange_now.p.isApprox(Eigen::Vector3d(0.501, 0.02, 0.4), 1e-12));
  const Eigen::Quaterniond turn =
      c.program.base_flange_now.q * c.program.base_flange_start.q.conjugate();
  EXPECT_NEAR(turn.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDegree, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-9);
  // The actual pose is still RIst, never RSol.
  EXPECT_TRUE(c.pose.p_base_flange.isApprox(Eigen::Vector3d(0.5, 0.0, 0.4), 1e-12));
}

TEST_F(KukaRsiRobotStarted, AnswersWithTheCorrectionFromTheFirstPoseAndTheIpocUnchanged) {
  // 10 mm along base x, 1° about base z.
  Pose ref{c.pose.p_base_flange + Eigen::Vector3d(0.01, 0.0, 0.0),
           Eigen::Quaterniond(Eigen::AngleAxisd(1.0 * kDegree, Eigen::Vector3d::UnitZ())) *
               c.pose.q_base_flange};
  ASSERT_TRUE(robot.reply(&ref));
  EXPECT_EQ(controller.reply(),
            "<Sen Type=\"ImFree\"><RKorr X=\"10.0000\" Y=\"0.0000\" Z=\"0.0000\" A=\"1.0000\" "
            "B=\"0.0000\" C=\"0.0000\" /><IPOC>4294968296</IPOC></Sen>");
  EXPECT_FALSE(robot.clamped());
  EXPECT_TRUE(robot.commanded().p.isApprox(ref.p, 1e-12));
  EXPECT_LT(robot.commanded().q.angularDistance(ref.q), 1e-9);
  // Absolute: the next reply states the total again; a hold repeats it.
  controller.send_cycle(kIpoc + 4, kDown);
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  ASSERT_TRUE(robot.reply(nullptr));
  EXPECT_NE(controller.reply().find("<RKorr X=\"10.0000\""), std::string::npos);
}

TEST(KukaRsiRobot, RelativeRepliesAreStepsThatSumToTheTotal) {
  KukaRsiRobot robot(config(io::RsiCorrection::kRelative));
  FakeController controller(robot.local().port());
  controller.send_cycle(kIpoc, kDown);
  RobotCycle c;
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  const Pose start{c.pose.p_base_flange, c.pose.q_base_flange};
  Pose ref{start.p + Eigen::Vector3d(0.0, 0.002, 0.0), start.q};
  ASSERT_TRUE(robot.reply(&ref));
  EXPECT_NE(controller.reply().find("<RKorr X=\"0.0000\" Y=\"2.0000\" Z=\"0.0000\""), std::string::npos);
  controller.send_cycle(kIpoc + 4, kDown);
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  ref.p.y() += 0.001;
  ASSERT_TRUE(robot.reply(&ref));
  EXPECT_NE(controller.reply().find("Y=\"1.0000\""), std::string::npos);
  controller.send_cycle(kIpoc + 8, kDown);
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  ASSERT_TRUE(robot.reply(&ref));  // no further motion: a zero step
  EXPECT_NE(controller.reply().find("<RKorr X=\"0.0000\" Y=\"0.0000\" Z=\"0.0000\" A=\"0.0000\""),
            std::string::npos);
  EXPECT_TRUE(robot.commanded().p.isApprox(start.p + Eigen::Vector3d(0.0, 0.003, 0.0), 1e-12));
}

TEST(KukaRsiRobot, RoundedStepsDoNotDrift) {
  io::KukaRsiConfig c = config(io::RsiCorrection::kRelative);
  c.precision = 1;  // 0.1 mm steps
  KukaRsiRobot robot(c);
  FakeController controller(robot.local().port());
  RobotCycle cycle;
  double sum = 0.0;
  Eigen::Vector3d start;
  for (int k = 0; k < 50; ++k) {
    controller.send_cycle(kIpoc + 4 * static_cast<std::uint64_t>(k), kDown);
    ASSERT_EQ(read_cycle(robot, cycle), RobotRead::kCycle);
    if (k == 0) start = cycle.pose.p_base_flange;
    const Pose ref{start + Eigen::Vector3d(0.00003 * (k + 1), 0.0, 0.0), cycle.pose.q_base_flange};
    ASSERT_TRUE(robot.reply(&ref));
    const std::string reply = controller.reply();
    const std::size_t x = reply.find("X=\"") + 3;
    sum += std::stod(reply.substr(x, reply.find('"', x) - x));
  }
  // 50 × 0.03 mm = 1.5 mm asked; what was sent, summed, is within half a step of it.
  EXPECT_NEAR(sum, 1.5, 0.05 + 1e-9);
  EXPECT_NEAR((robot.commanded().p - start).x() * 1e3, sum, 1e-9);
}

TEST_F(KukaRsiRobotStarted, ClampsEachComponentToItsLimit) {
  const Pose ref{c.pose.p_base_flange + Eigen::Vector3d(1.0, -0.01, 0.0), c.pose.q_base_flange};
  ASSERT_TRUE(robot.reply(&ref));
  EXPECT_NE(controller.reply().find("<RKorr X=\"50.0000\" Y=\"-10.0000\""), std::string::npos);
  EXPECT_TRUE(robot.clamped());
  EXPECT_EQ(robot.stats().clamped, 1u);
  // A non-finite reference holds instead.
  controller.send_cycle(kIpoc + 4, kDown);
  ASSERT_EQ(read_cycle(robot, c), RobotRead::kCycle);
  Pose bad = ref;
  bad.p.x() = std::nan("");
  ASSERT_TRUE(robot.reply(&bad));
  EXPECT_NE(controller.reply().find("<RKorr X=\"50.0000\" Y=\"-10.0000\""), std::string::npos);
}

TEST(KukaRsiRobot, StopRequestsReachTheRobotThroughTheStopTag) {
  io::KukaRsiConfig c = config();
  c.stop_tag = "Stop";
  KukaRsiRobot robot(c);
  ASSERT_TRUE(robot.can_request_stop());
  FakeController controller(robot.local().port());
  controller.send_cycle(kIpoc, kDown);
  RobotCycle cycle;
  ASSERT_EQ(read_cycle(robot, cycle), RobotRead::kCycle);
  robot.reply(nullptr);
  EXPECT_NE(controller.reply().find("<Stop>0</Stop>"), std::string::npos);
  robot.request_stop();
  controller.send_cycle(kIpoc + 4, kDown);
  ASSERT_EQ(read_cycle(robot, cycle), RobotRead::kCycle);
  robot.reply(nullptr);
  EXPECT_NE(controller.reply().find("<Stop>1</Stop>"), std::string::npos);
  EXPECT_FALSE(KukaRsiRobot(config()).can_request_stop());
}

TEST_F(KukaRsiRobotStarted, IgnoresStaleMalformedAndForeignDatagrams) {
  controller.send_cycle(kIpoc, kDown);  // the same IPOC again
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().stale, 1u);
  controller.send("<Rob><IPOC>4294968300</IPOC></Rob>");  // no RIst
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_NE(std::string(robot.stats().last_error).find("DEF_RIst"), std::string::npos);
  controller.send("<Rob><RIst X=\"1\"/>");
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().malformed, 2u);
  FakeController stranger(robot.local().port());
  stranger.send_cycle(kIpoc + 100, kDown);
  EXPECT_EQ(read_cycle(robot, c), RobotRead::kIgnored);
  EXPECT_EQ(robot.stats().foreign, 1u);
  EXPECT_EQ(robot.stats().cycles, 1u);
}

TEST_F(KukaRsiRobotStarted, ReadAndReplyDoNotAllocate) {
  robot.reply(nullptr);
  controller.send_cycle(kIpoc + 4, kDown);
  const std::array<int, 1> fds = {robot.fd()};
  wait_readable(fds, 1.0);
  std::size_t allocations = 0;
  RobotRead r = RobotRead::kNone;
  {
    test::AllocationCounter counter;
    r = robot.read(c);
    const Pose ref{c.pose.p_base_flange + Eigen::Vector3d(0.001, 0, 0), c.pose.q_base_flange};
    robot.reply(&ref);
    allocations = counter.count();
  }
  EXPECT_EQ(r, RobotRead::kCycle);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace loadcomp::drivers
