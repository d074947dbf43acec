// drivers::CellRunner against a robot and a sensor played by the test on one thread: start-up,
// the end of a run for each reason, and the real-time path without allocation.

#include "loadcomp/drivers/cell_runner.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/drivers/kuka_frames.hpp"
#include "loadcomp/drivers/kuka_rsi_robot.hpp"
#include "loadcomp/drivers/netft_sensor.hpp"
#include "loadcomp/drivers/rsi_protocol.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/load/regressor.hpp"
#include "support/allocation_counter.hpp"

namespace loadcomp::drivers {
namespace {

constexpr std::uint64_t kIpoc = 4294967296ull + 4;
const KukaFrame kRist = {500.0, 0.0, 430.0, 180.0, 0.0, 180.0};  // flange 3 cm above the sensor, z down

/// A controller and a Net F/T played by the test, and the runner between them.
class Bench {
 public:
  explicit Bench(CellRunnerParams params = runner_params(), bool sensor_answers = true)
      : controller_("127.0.0.1", 0), fake_sensor_("127.0.0.1", 0), sensor_answers_(sensor_answers) {
    io::KukaRsiConfig r;
    r.address = "127.0.0.1";
    r.port = 0;
    robot_ = std::make_unique<KukaRsiRobot>(r);
    io::NetFtConfig n;
    n.address = "127.0.0.1";
    n.port = fake_sensor_.local().port();
    n.counts_per_force = n.counts_per_torque = 1e6;
    n.start_attempts = 3;
    n.start_wait = 0.02;
    sensor_ = std::make_unique<NetFtSensor>(n);
    runner_ = std::make_unique<CellRunner>(params, *robot_, *sensor_);
    robot_endpoint_ = Endpoint::parse("127.0.0.1", robot_->local().port());
    // The reading at rest: the cylinder's weight, z down, plus an offset.
    const io::Config config = io::parse_config("rate: 250\n");
    const Vector6d nc = load::non_contact_wrench(
        load::to_sensor_motion(pose_from_kuka(kRist).q.toRotationMatrix(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d(0, 0, -9.81)),
        config.contact.compensation.load.vector());
    rest_ = nc + (Vector6d() << 0.5, -0.2, 0.1, 0.01, 0.0, -0.01).finished();
    for (std::uint64_t k = 0; k < rob_.size(); ++k) rob_[k] = datagram(kIpoc + 4 * k, kRist);
  }

  static CellRunnerParams runner_params() {
    const io::Config config = io::parse_config("rate: 250\nflange_to_sensor: {translation: [0, 0, 0.03]}\n");
    CellRunnerParams p;
    p.pipeline = config.pipeline_params();
    p.connect_timeout = 0.3;
    p.queue_capacity = 64;  // nobody reads the records here; a full queue only counts drops
    return p;
  }

  static std::string datagram(std::uint64_t ipoc, const KukaFrame& f) {
    rsi::RobotMessage m;
    m.ipoc = rsi::Ipoc::from_value(ipoc);
    m.has_rist = true;
    std::copy(f.begin(), f.end(), m.rist.begin());
    std::array<char, 1024> out{};
    return std::string(out.data(), rsi::encode_robot_message(m, 4, out));
  }

  /// One robot cycle k: the sensor sends `records` records of rest_ + extra (once started),
  /// the controller its datagram (pose f, or the pre-built one at rest), the runner polls.
  RunResult cycle(std::uint64_t k, const Vector6d& extra = Vector6d::Zero(), int records = 4,
                  const std::string* rob = nullptr) {
    pump_sensor(extra, records);
    const std::string& d = rob != nullptr ? *rob : rob_[k % rob_.size()];
    controller_.send_to(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(d.data()), d.size()),
                        robot_endpoint_);
    const RunResult r = runner_->poll(0.01);
    Received received;
    last_reply_size_ = controller_.receive(reply_, received) ? received.size : 0;
    return r;
  }

  std::string last_reply() const { return std::string(reinterpret_cast<const char*>(reply_.data()), last_reply_size_); }

  void pump_sensor(const Vector6d& extra, int records) {
    Received r;
    std::array<std::uint8_t, 64> request{};
    while (fake_sensor_.receive(request, r)) {
      netft::Request q;
      if (netft::decode_request(std::span<const std::uint8_t>(request.data(), r.size), q) &&
          (q.command == 0x0002 || q.command == 0x0003)) {
        client_ = r.from;
        streaming_ = sensor_answers_;
      }
    }
    if (!streaming_) return;
    for (int i = 0; i < records; ++i) {
      netft::Record rec;
      rec.rdt_sequence = ++sequence_;
      const Vector6d w = rest_ + extra;
      for (int j = 0; j < 6; ++j) rec.counts[static_cast<std::size_t>(j)] = static_cast<std::int32_t>(std::lround(w(j) * 1e6));
      std::array<std::uint8_t, netft::kRecordSize> bytes{};
      netft::encode_record(rec, bytes);
      fake_sensor_.send_to(bytes, client_);
    }
  }

  CellRunner& runner() { return *runner_; }
  const Vector6d& rest() const { return rest_; }

 private:
  UdpSocket controller_, fake_sensor_;
  bool sensor_answers_;
  std::unique_ptr<KukaRsiRobot> robot_;
  std::unique_ptr<NetFtSensor> sensor_;
  std::unique_ptr<CellRunner> runner_;
  Endpoint robot_endpoint_, client_;
  bool streaming_ = false;
  std::uint32_t sequence_ = 0;
  Vector6d rest_;
  std::array<std::string, 1024> rob_;
  std::array<std::uint8_t, 2048> reply_{};
  std::size_t last_reply_size_ = 0;
};

TEST(CellRunner, HoldsUntilTheOffsetIsKnownThenRunsWithoutAllocating) {
  Bench bench;
  std::uint64_t k = 0;
  for (; k < 220 && bench.runner().phase() != RunPhase::kRunning; ++k)
    ASSERT_EQ(bench.cycle(k), RunResult::kRunning);
  ASSERT_EQ(bench.runner().phase(), RunPhase::kRunning);
  // 0.5 s of rest window at 250 Hz: 125 cycles with a reading.
  EXPECT_GE(k, 126u);
  EXPECT_NE(bench.last_reply().find("<RKorr X=\"0.0000\" Y=\"0.0000\" Z=\"0.0000\""), std::string::npos);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    for (std::uint64_t end = k + 200; k < end; ++k) bench.cycle(k);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(bench.runner().cycles(), k);
  EXPECT_EQ(bench.runner().phase(), RunPhase::kRunning);
  EXPECT_GT(bench.runner().dropped_records(), 0u);  // nobody reads the queue here
}

TEST(CellRunner, ARobotThatNeverSendsEndsTheRun) {
  Bench bench;
  RunResult r = RunResult::kRunning;
  const double deadline = monotonic_now() + 2.0;
  while (r == RunResult::kRunning && monotonic_now() < deadline) {
    bench.pump_sensor(Vector6d::Zero(), 1);
    r = bench.runner().poll(0.01);
  }
  EXPECT_EQ(r, RunResult::kRobotNeverConnected);
  EXPECT_NE(std::string(bench.runner().reason()).find("connect_timeout"), std::string::npos);
}

TEST(CellRunner, ASensorThatNeverStreamsEndsTheRun) {
  Bench bench(Bench::runner_params(), false);
  RunResult r = RunResult::kRunning;
  const double deadline = monotonic_now() + 1.0;  // 3 start requests, 20 ms apart
  for (std::uint64_t k = 0; r == RunResult::kRunning && monotonic_now() < deadline; ++k) {
    r = bench.cycle(k);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(r, RunResult::kSensorFailed);
  EXPECT_NE(std::string(bench.runner().reason()).find("3 start requests"), std::string::npos)
      << bench.runner().reason();
}

TEST(CellRunner, ATrackingErrorStopsTheMotionAndEndsTheRun) {
  CellRunnerParams p = Bench::runner_params();
  p.max_tracking_error = 0.005;
  Bench bench(p);
  std::uint64_t k = 0;
  for (; k < 220 && bench.runner().phase() != RunPhase::kRunning; ++k) bench.cycle(k);
  ASSERT_EQ(bench.runner().phase(), RunPhase::kRunning);
  // A 20 N push along sensor x; the robot (the test) reports it never moves.
  const Vector6d push = (Vector6d() << 20.0, 0, 0, 0, 0, 0).finished();
  RunResult r = RunResult::kRunning;
  bool stopping = false;
  for (std::uint64_t end = k + 500; k < end && r == RunResult::kRunning; ++k) {
    r = bench.cycle(k, push);
    stopping = stopping || bench.runner().phase() == RunPhase::kStopping;
  }
  EXPECT_TRUE(stopping);
  EXPECT_EQ(r, RunResult::kTrackingError);
  EXPECT_NE(std::string(bench.runner().reason()).find("does not follow"), std::string::npos);
}

TEST(CellRunner, ADryRunAnswersWithZeroCorrectionsWhileThePipelineMoves) {
  CellRunnerParams p = Bench::runner_params();
  p.dry_run = true;
  p.max_tracking_error = 0.005;  // not checked in a dry run
  Bench bench(p);
  std::uint64_t k = 0;
  for (; k < 220 && bench.runner().phase() != RunPhase::kRunning; ++k) bench.cycle(k);
  ASSERT_EQ(bench.runner().phase(), RunPhase::kRunning);
  const Vector6d push = (Vector6d() << 20.0, 0, 0, 0, 0, 0).finished();
  for (std::uint64_t end = k + 200; k < end; ++k) {
    ASSERT_EQ(bench.cycle(k, push), RunResult::kRunning);
    ASSERT_NE(bench.last_reply().find("<RKorr X=\"0.0000\" Y=\"0.0000\" Z=\"0.0000\" A=\"0.0000\" "
                                      "B=\"0.0000\" C=\"0.0000\" />"),
              std::string::npos);
  }
  const Pose& ref = bench.runner().pipeline().output().base_flange_ref;
  EXPECT_GT((ref.p - pose_from_kuka(kRist).p).norm(), 0.05);
}

TEST(CellRunner, ARobotThatFallsSilentEndsTheRun) {
  Bench bench;
  for (std::uint64_t k = 0; k < 20; ++k) bench.cycle(k);
  RunResult r = RunResult::kRunning;
  const double start = monotonic_now();
  while (r == RunResult::kRunning && monotonic_now() - start < 1.0) r = bench.runner().poll(0.01);
  EXPECT_EQ(r, RunResult::kRobotSilent);
  EXPECT_LT(monotonic_now() - start, 0.2);  // robot_timeout 0.1 s
  EXPECT_NE(std::string(bench.runner().reason()).find("after 20 cycles"), std::string::npos);
}

TEST(CellRunner, RefusesAPipelineThatDoesNotRunAtTheRobotsCycle) {
  CellRunnerParams p = Bench::runner_params();
  const io::Config config = io::parse_config("rate: 500\n");
  p.pipeline = config.pipeline_params();
  EXPECT_THROW(Bench bench(p), std::invalid_argument);
  p = Bench::runner_params();
  p.stop_timeout = 0.0;
  EXPECT_THROW(Bench bench(p), std::invalid_argument);
}

TEST(CellRunner, RefusesAnEnablingInputNoDriverReads) {
  CellRunnerParams p = Bench::runner_params();
  p.pipeline.enabling_input = true;  // the cell would never move
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pipeline.enabling_input"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace loadcomp::drivers
