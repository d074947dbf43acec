// The whole cell over UDP on 127.0.0.1: drivers::CellRunner with the KUKA RSI or ABB EGM driver
// and the Net F/T driver against emulators::CellEmulator, each on its own thread, in real time.
// The tests of the robot's side run with both robots (CellWithEitherRobot).

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "loadcomp/io/csv.hpp"
#include "loadcomp/io/replay.hpp"
#include "loadcomp/control/pipeline.hpp"
#ifdef LOADCOMP_WITH_ABB_EGM
#include "loadcomp/drivers/abb_egm_robot.hpp"
#endif
#include "loadcomp/drivers/cell_runner.hpp"
#include "loadcomp/drivers/kuka_rsi_robot.hpp"
#include "loadcomp/drivers/netft_sensor.hpp"
#include "loadcomp/drivers/recorder.hpp"
#include "loadcomp/emulators/cell_emulator.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/trajectory/trajectory.hpp"
#include "support/temp_path.hpp"

namespace loadcomp {
namespace {

using drivers::CycleRecord;
using drivers::RunPhase;
using drivers::RunResult;
using emulators::EmulatorReport;
using emulators::EmulatorStop;
using emulators::RobotProtocol;

const Pose kStart{Eigen::Vector3d(0.5, 0.0, 0.4), Eigen::Quaterniond(0, 1, 0, 0)};  // z down
/// SCHED_FIFO priority of the runner's and the emulator's threads, when permitted (as in a cell:
/// both are paced by 4 ms deadlines; without it they share the cores with whatever runs).
constexpr int kPriority = 20;

/// The cell's configuration: 250 Hz, the sensor 3 cm below the flange, the paper's cylinder.
io::Config cell_config() {
  return io::parse_config(R"(
rate: 250
flange_to_sensor: {translation: [0, 0, 0.03], rotation: [1, 0, 0, 0]}
)");
}

struct CellSetup {
  emulators::CellEmulatorParams emulator;
  drivers::CellRunnerParams runner;
  io::KukaRsiConfig robot;  ///< the driver, when emulator.robot.protocol is KUKA RSI
  io::AbbEgmConfig egm;     ///< the driver, when it is ABB EGM
  io::NetFtConfig sensor;
  std::string record_path;   ///< "": records are collected in memory instead
  double shutdown_at = -1.0; ///< s of robot time at which request_shutdown() is called
  /// s after the start at which the runner's thread stops running for `stall` s, once (a
  /// starved loop: the datagrams of that time wait in the sockets); < 0: never.
  double stall_at = -1.0;
  double stall = 0.04;
};

CellSetup setup(double emulator_duration, double runner_duration,
                RobotProtocol protocol = RobotProtocol::kKukaRsi) {
  const io::Config config = cell_config();
  CellSetup s;
  emulators::CellEmulatorParams& e = s.emulator;
  e.robot.protocol = protocol;
  e.robot.address = "127.0.0.1";
  e.robot.stop_tag = "Stop";
  // A real controller stops after 100 late replies (0.4 s); a test machine shared with builds may
  // starve a thread longer than that, so the emulated one here waits for 1000 in a row.
  e.robot.timeout = 1000;
  e.robot.timeout_consecutive = true;
  e.sensor.port = 0;
  e.sensor.rate = 1000.0;
  e.world.start = kStart;
  e.world.robot.flange_to_sensor = config.differentiator.flange_to_sensor;
  e.world.robot.seed = 11;
  e.world.sensor.seed = 12;
  e.world.sensor.offset << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
  e.world.load = config.contact.compensation.load;
  // EGM ends a session \CommTimeout (1 s) after loadcomp's last reply: the emulated controller
  // runs that much longer.
  e.duration = emulator_duration + (protocol == RobotProtocol::kAbbEgm ? 1.5 : 0.0);
  s.runner.pipeline = config.pipeline_params();
  s.runner.duration = runner_duration;
  s.runner.connect_timeout = 2.0;
  // A real controller sends every cycle; the emulated one's thread can be starved on a machine
  // shared with builds, and its silence is not the cell's: the runner waits 0.5 s, not 0.1 s.
  s.runner.robot_timeout = 0.5;
  s.runner.priority = kPriority;
  s.robot.address = "127.0.0.1";
  s.robot.port = 0;
  s.robot.stop_tag = "Stop";
  s.egm.address = "127.0.0.1";
  s.egm.port = 0;
  s.sensor.address = "127.0.0.1";
  s.sensor.counts_per_force = e.sensor.counts_per_force;
  s.sensor.counts_per_torque = e.sensor.counts_per_torque;
  return s;
}

/// A push of `force` (N, base axes) at the load's origin, plateau from start + 0.3 s.
sim::Push push(double start, double duration, const Eigen::Vector3d& force) {
  sim::Push p;
  p.start = start;
  p.duration = duration;
  p.ramp = 0.3;
  p.force_base = force;
  return p;
}

struct Outcome {
  EmulatorReport emulator;
  RunResult result = RunResult::kRunning;
  std::string reason;
  std::vector<CycleRecord> records;
  drivers::SensorStats sensor;
  drivers::RobotStats robot;
  std::uint64_t cycles = 0;  ///< the runner's
  double wall = 0.0;  ///< s
};

#ifdef LOADCOMP_WITH_ABB_EGM
/// The EGM driver, with the emulated robot's program (CellEmulatorParams::program, which real
/// position guidance has not and the driver cannot see) told to the pipeline as the KUKA driver
/// tells RSol: the test knows it.
class EgmWithKnownProgram final : public drivers::Robot {
 public:
  EgmWithKnownProgram(const io::AbbEgmConfig& config, const emulators::CellEmulatorParams& e)
      : egm_(config), emulator_(e) {}
  std::uint16_t port() const { return egm_.local().port(); }

  int fd() const noexcept override { return egm_.fd(); }
  drivers::RobotRead read(drivers::RobotCycle& cycle) noexcept override {
    const drivers::RobotRead r = egm_.read(cycle);
    if (r == drivers::RobotRead::kCycle) {
      cycle.has_program = true;
      cycle.program = {programmed_flange(0.0), programmed_flange(cycle.t)};
    }
    return r;
  }
  bool reply(const Pose* ref) noexcept override { return egm_.reply(ref); }
  void request_stop() noexcept override { egm_.request_stop(); }
  bool can_request_stop() const noexcept override { return egm_.can_request_stop(); }
  const Pose& commanded() const noexcept override { return egm_.commanded(); }
  bool clamped() const noexcept override { return egm_.clamped(); }
  double cycle_time() const noexcept override { return egm_.cycle_time(); }
  const drivers::RobotStats& stats() const noexcept override { return egm_.stats(); }
  std::string describe() const override { return egm_.describe(); }

 private:
  /// The program's flange pose at the emulator's time t (the driver's clock starts with it).
  Pose programmed_flange(double t) const noexcept {
    const trajectory::Trajectory& program = *emulator_.program;
    const double tau = std::clamp(t - emulator_.program_delay, 0.0, program.duration());
    const trajectory::TrajectoryPoint m = program.at(tau);
    return compose({m.p_base, m.q_base}, inverse(emulator_.world.robot.flange_to_sensor));
  }

  drivers::AbbEgmRobot egm_;
  emulators::CellEmulatorParams emulator_;
};
#endif

/// The robot's driver of the setup, listening before the controller starts; its port goes to
/// the emulator.
std::unique_ptr<drivers::Robot> make_robot(CellSetup& s) {
#ifdef LOADCOMP_WITH_ABB_EGM
  if (s.emulator.robot.protocol == RobotProtocol::kAbbEgm && s.emulator.program) {
    auto robot = std::make_unique<EgmWithKnownProgram>(s.egm, s.emulator);
    s.emulator.robot.port = robot->port();
    return robot;
  }
  if (s.emulator.robot.protocol == RobotProtocol::kAbbEgm) {
    auto robot = std::make_unique<drivers::AbbEgmRobot>(s.egm);
    s.emulator.robot.port = robot->local().port();
    return robot;
  }
#endif
  auto robot = std::make_unique<drivers::KukaRsiRobot>(s.robot);
  s.emulator.robot.port = robot->local().port();
  return robot;
}

Outcome run(CellSetup s) {
  const std::unique_ptr<drivers::Robot> driver = make_robot(s);
  drivers::Robot& robot = *driver;
  emulators::CellEmulator emulator(s.emulator);
  s.sensor.port = emulator.sensor_port();
  drivers::NetFtSensor sensor(s.sensor);
  drivers::CellRunner runner(s.runner, robot, sensor);
  Outcome out;
  out.records.reserve(static_cast<std::size_t>(s.emulator.duration * 250) + 100);
  std::atomic<bool> done{false};
  std::unique_ptr<drivers::Recorder> recorder;
  std::thread consumer;
  if (!s.record_path.empty()) {
    recorder = std::make_unique<drivers::Recorder>(runner.records(),
                                                   drivers::RecorderOptions{s.record_path, nullptr, 1.0});
  } else {
    consumer = std::thread([&] {
      CycleRecord r;
      for (;;) {
        const bool last = done.load();
        while (runner.records().pop(r)) {
          out.records.push_back(r);
          if (s.shutdown_at >= 0.0 && r.t >= s.shutdown_at) runner.request_shutdown();
        }
        if (last) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::thread control([&] {
    if (s.stall_at < 0.0) {
      out.result = runner.run();
      return;
    }
    // CellRunner::run() with one stall of its thread.
    drivers::make_realtime(kPriority);
    bool stalled = false;
    while ((out.result = runner.poll(robot.cycle_time())) == RunResult::kRunning) {
      if (stalled || std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < s.stall_at)
        continue;
      stalled = true;
      std::this_thread::sleep_for(std::chrono::duration<double>(s.stall));
    }
    sensor.stop();
  });
  std::thread controller([&] {
    drivers::make_realtime(kPriority);
    out.emulator = emulator.run();
  });
  controller.join();
  control.join();
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  if (consumer.joinable()) consumer.join();
  if (recorder) recorder->stop();
  out.reason = runner.reason();
  out.cycles = runner.cycles();
  out.sensor = sensor.stats();
  out.robot = robot.stats();
  // Shown with a failure: whether the emulated controller's thread was starved.
  std::printf("emulator: %llu cycles, longest interval between two robot datagrams %.1f ms\n",
              static_cast<unsigned long long>(out.emulator.cycles), out.emulator.max_send_interval * 1e3);
  return out;
}

/// Speed (m/s) of the true sensor position between the last two cycles of the emulator's log.
double final_speed(const EmulatorReport& r) {
  const std::size_t n = r.log.size();
  return (r.log[n - 1].actual.p - r.log[n - 2].actual.p).norm() / (r.log[n - 1].t - r.log[n - 2].t);
}

/// Speed (m/s) of the pipeline's flange reference between records k − 1 and k (robot time).
double reference_speed(const std::vector<CycleRecord>& r, std::size_t k) {
  return (r[k].base_flange_ref.p - r[k - 1].base_flange_ref.p).norm() / (r[k].t - r[k - 1].t);
}

/// The largest |Δv|/Δt of the flange reference over records [from, to).
double reference_acceleration(const std::vector<CycleRecord>& r, std::size_t from, std::size_t to) {
  double a = 0.0;
  for (std::size_t k = std::max<std::size_t>(from, 2); k < std::min(to, r.size()); ++k) {
    const Eigen::Vector3d v1 = (r[k].base_flange_ref.p - r[k - 1].base_flange_ref.p) / (r[k].t - r[k - 1].t);
    const Eigen::Vector3d v0 =
        (r[k - 1].base_flange_ref.p - r[k - 2].base_flange_ref.p) / (r[k - 1].t - r[k - 2].t);
    a = std::max(a, (v1 - v0).norm() / (r[k].t - r[k - 1].t));
  }
  return a;
}

/// The first record at or after robot time t.
std::size_t index_at(const std::vector<CycleRecord>& r, double t) {
  for (std::size_t k = 0; k < r.size(); ++k)
    if (r[k].t >= t) return k;
  return r.size();
}

std::size_t index_at(const EmulatorReport& r, double t) {
  for (std::size_t k = 0; k < r.log.size(); ++k)
    if (r.log[k].t >= t) return k;
  return r.log.size();
}

/// The tests of the robot's side, with each robot.
class CellWithEitherRobot : public testing::TestWithParam<RobotProtocol> {};

TEST_P(CellWithEitherRobot, APushMovesTheRobotAlongThePushAndItStopsWhenReleased) {
  CellSetup s = setup(6.0, 4.5, GetParam());
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(10.0, 0.0, 0.0))};
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  EXPECT_EQ(o.emulator.stop, EmulatorStop::kStopRequested) << o.emulator.reason;
  const Eigen::Vector3d moved = o.emulator.log.back().actual.p - kStart.p;
  std::printf("%s: 10 N push for 2 s: the sensor moved [%.1f, %.1f, %.1f] mm; %llu late replies\n",
              GetParam() == RobotProtocol::kAbbEgm ? "EGM" : "RSI", moved.x() * 1e3, moved.y() * 1e3,
              moved.z() * 1e3,
              static_cast<unsigned long long>(o.emulator.late));
  EXPECT_GT(moved.x(), 0.2);  // about 0.25 m/s (10 N / 40 N·s/m, the speed limit) for 1.4 s
  EXPECT_LT(moved.x(), 0.6);
  EXPECT_LT(std::abs(moved.y()), 0.01 * moved.x());
  EXPECT_LT(std::abs(moved.z()), 0.01 * moved.x());
  // Nothing moves before the push, and after it the robot comes to rest.
  const std::size_t before = index_at(o.emulator, 1.5);
  EXPECT_LT((o.emulator.log[before].actual.p - kStart.p).norm(), 1e-4);
  EXPECT_LT(final_speed(o.emulator), 2e-3);
  EXPECT_EQ(reference_speed(o.records, o.records.size() - 1), 0.0);
  EXPECT_EQ(o.robot.malformed, 0u);
  EXPECT_EQ(o.sensor.lost, 0u);
}

/// The paper's free-motion test, programmed: up to 1 m/s and 3 m/s² with rotations up to 90°,
/// after the offset window and the release; no human.
CellSetup free_motion(RobotProtocol protocol) {
  CellSetup s = setup(5.3, 0.0, protocol);
  trajectory::MinimumJerkTrajectory::Params m;
  m.p_start = kStart.p;
  m.q_start = kStart.q;
  m.rest = 0.3;
  m.moves = {{Eigen::Vector3d(0.45, 0.15, -0.15), Eigen::Vector3d::UnitX(), 0.8,
              Eigen::Vector3d::UnitY(), 0.6, 1.0},
             {Eigen::Vector3d(-0.45, -0.15, 0.15), Eigen::Vector3d::UnitY(), -0.6,
              Eigen::Vector3d::UnitX(), -0.8, 1.0}};
  s.emulator.program = std::make_shared<trajectory::MinimumJerkTrajectory>(m);
  s.emulator.program_delay = 1.2;
  s.runner.duration = 1.2 + s.emulator.program->duration() + 0.2;
  return s;
}

/// What loadcomp commanded in a free motion: the largest motion of the flange command from
/// where it started (mm, deg); and the emulated robot's peak speed and acceleration.
struct FreeMotionResult {
  double command = 0.0, command_angle = 0.0, peak_speed = 0.0, peak_acceleration = 0.0;
};

FreeMotionResult measure_free_motion(const Outcome& o, RobotProtocol protocol) {
  FreeMotionResult f;
  const std::vector<emulators::EmulatorSample>& l = o.emulator.log;
  for (std::size_t k = 1; k < l.size(); ++k)
    f.peak_speed = std::max(f.peak_speed, (l[k].programmed.p - l[k - 1].programmed.p).norm() / 0.004);
  for (std::size_t k = 2; k < l.size(); ++k)
    f.peak_acceleration = std::max(
        f.peak_acceleration, (l[k].actual.p - 2.0 * l[k - 1].actual.p + l[k - 2].actual.p).norm() / (0.004 * 0.004));
  const Pose& first = o.records.front().commanded;
  for (const CycleRecord& r : o.records) {
    f.command = std::max(f.command, (r.commanded.p - first.p).norm() * 1e3);
    f.command_angle = std::max(f.command_angle, r.commanded.q.angularDistance(first.q) * 180.0 / M_PI);
  }
  std::printf("%s: free motion up to %.2f m/s and %.2f m/s^2: largest command %.3f mm, %.4f deg\n",
              protocol == RobotProtocol::kAbbEgm ? "EGM" : "RSI", f.peak_speed,
              f.peak_acceleration, f.command, f.command_angle);
  return f;
}

/// The first record with a human input, if any, as a failure.
void expect_no_human_input(const Outcome& o) {
  for (const CycleRecord& r : o.records) {
    if ((r.contact.human.array() == 0.0).all()) continue;
    ADD_FAILURE() << "human input at t = " << r.t << ": " << r.contact.human.transpose()
                  << "; contact " << r.contact.contact.transpose() << "; threshold "
                  << r.contact.threshold.transpose() << "; samples " << r.samples << ", skipped "
                  << r.skipped << "; faults " << r.faults;
    return;
  }
}

TEST_P(CellWithEitherRobot, FreeMotionOfThePayloadMovesTheRobotByLessThanHalfAMillimetre) {
  const Outcome o = run(free_motion(GetParam()));
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  const FreeMotionResult f = measure_free_motion(o, GetParam());
  EXPECT_GT(f.peak_speed, 0.8);
  // The emulated robot moved as smoothly as its program (≈ 2.9 m/s² at most), whatever the
  // scheduling of the emulator's thread.
  EXPECT_LT(f.peak_acceleration, 3.5);
  EXPECT_LT(f.command, 0.5);
  expect_no_human_input(o);
  bool ran = false;
  for (const CycleRecord& r : o.records) ran = ran || r.phase == RunPhase::kRunning;
  EXPECT_TRUE(ran);
}

TEST_P(CellWithEitherRobot, AProgramThatEndsElsewhereLeavesTheRobotThereAndTheRunCompletes) {
  CellSetup s = free_motion(GetParam());
  trajectory::MinimumJerkTrajectory::Params m;
  m.p_start = kStart.p;
  m.q_start = kStart.q;
  m.rest = 0.3;
  m.moves = {{Eigen::Vector3d(0.2, -0.1, 0.05), Eigen::Vector3d::UnitX(), 0.3,
              Eigen::Vector3d::UnitY(), 0.2, 1.0}};
  s.emulator.program = std::make_shared<trajectory::MinimumJerkTrajectory>(m);
  s.runner.duration = 1.2 + s.emulator.program->duration() + 0.2;
  const Outcome o = run(s);
  // Stopped at rest where the program left it: caught up with the reference less the program.
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  const FreeMotionResult f = measure_free_motion(o, GetParam());
  EXPECT_LT(f.command, 0.5);
  EXPECT_GT((o.emulator.log.back().actual.p - kStart.p).norm(), 0.2);
  expect_no_human_input(o);
}

TEST_P(CellWithEitherRobot, AStarvedLoopInFreeMotionHoldsAndResumesWithoutMovingTheRobot) {
  CellSetup s = free_motion(GetParam());
  s.stall_at = 3.3;  // in the second move, at ≈ 0.6 m/s: 10 cycles wait in the socket
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  std::uint32_t faults = 0;
  double t_latched = -1.0, t_released = -1.0;
  for (const CycleRecord& r : o.records) {  // the latch of the stall (not an earlier one)
    if (t_latched < 0.0 && r.latched && r.t >= s.stall_at) t_latched = r.t, faults = r.faults;
    if (t_latched >= 0.0 && t_released < 0.0 && !r.latched) t_released = r.t;
  }
  std::printf("%s: a %.0f ms stall at %.1f s latched at %.3f s (faults 0x%x), released at %.3f s\n",
              GetParam() == RobotProtocol::kAbbEgm ? "EGM" : "RSI", s.stall * 1e3, s.stall_at,
              t_latched, faults, t_released);
  EXPECT_NE(faults & control::kFaultTime, 0u);  // the stalled step latched
  // Released once the robot stood still after its move (3.8 s) for resume_delay, before the end.
  EXPECT_GT(t_released, 3.8 + 0.2);
  EXPECT_LT(t_released, s.runner.duration);
  const FreeMotionResult f = measure_free_motion(o, GetParam());
  // The held reference moved to the robot less its program's motion: nowhere.
  EXPECT_LT(f.command, 0.5);
  EXPECT_LT(f.peak_acceleration, 3.5);
  expect_no_human_input(o);
}

TEST(Cell, SensorSilenceMidPushStopsTheRobotSmoothly) {
  CellSetup s = setup(5.0, 4.0);
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(0.0, 10.0, 0.0))};
  s.emulator.sensor.silences = {{2.3, 2.7}};
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  const std::vector<CycleRecord>& r = o.records;
  const std::size_t silent = index_at(r, 2.3);
  const double v0 = reference_speed(r, silent);
  EXPECT_GT(v0, 0.15);  // moving when the sensor went silent
  // Stopped within v²/2a at 1 m/s² plus the stale delay (max_input_age) and a few cycles.
  const std::size_t stopped = index_at(r, 2.3 + 0.02 + v0 / 1.0 + 0.05);
  EXPECT_EQ(reference_speed(r, stopped), 0.0);
  const double travel = (r[stopped].base_flange_ref.p - r[silent].base_flange_ref.p).norm();
  EXPECT_LT(travel, v0 * v0 / 2.0 + v0 * 0.04);
  EXPECT_LT(reference_acceleration(r, silent, stopped + 10), 1.0 * (1.0 + 1e-6));
  // It stays stopped while the human still pushes after the sensor is back: nothing runs away.
  // The one step allowed moves the held reference onto the robot's pose once both are at rest
  // (pipeline.resume_delay), by no more than the robot's lag behind it.
  std::size_t moves = 0;
  for (std::size_t k = stopped; k < index_at(r, 3.5); ++k) moves += reference_speed(r, k) > 0.0;
  EXPECT_LE(moves, 1u);
  EXPECT_LT((r[index_at(r, 3.5)].base_flange_ref.p - r[stopped].base_flange_ref.p).norm(), 1e-4);
  const emulators::EmulatorSample& later = o.emulator.log[index_at(o.emulator, 3.5)];
  EXPECT_LT((later.actual.p - later.commanded.p).norm(), 1e-4);  // the robot held it
  bool stale = false;
  for (const CycleRecord& r : o.records) stale = stale || (r.faults & control::kFaultWrenchStale);
  EXPECT_TRUE(stale);
  EXPECT_GT(o.sensor.start_requests, 1u);  // the silent stream was requested again
  std::printf("sensor silent at %.2f m/s: stopped in %.1f mm\n", v0, travel * 1e3);
}

TEST(Cell, LostReorderedAndDuplicatedSensorDatagramsDoNotDisturbThePush) {
  CellSetup s = setup(6.0, 4.5);
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(10.0, 0.0, 0.0))};
  s.emulator.sensor.drop_probability = 0.05;
  s.emulator.sensor.duplicate_probability = 0.05;
  s.emulator.sensor.reorder_probability = 0.05;
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  EXPECT_GT(o.sensor.lost, 0u);
  EXPECT_GT(o.sensor.duplicated, 0u);
  EXPECT_GT(o.sensor.out_of_order, 0u);
  const Eigen::Vector3d moved = o.emulator.log.back().actual.p - kStart.p;
  EXPECT_GT(moved.x(), 0.2);
  EXPECT_LT(std::abs(moved.y()), 0.01 * moved.x());
  bool faulted = false;
  for (const CycleRecord& r : o.records) faulted = faulted || (r.phase == RunPhase::kRunning && r.latched);
  EXPECT_FALSE(faulted);  // no cycle lacked a reading long enough to stop the motion
}

TEST(Cell, SaturationStopsTheMotionUntilThePushEnds) {
  CellSetup s = setup(5.5, 4.5);
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(-10.0, 0.0, 0.0))};
  s.emulator.sensor.status = {{2.4, 2.5, 0x80020000u}};
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  const std::vector<CycleRecord>& r = o.records;
  const std::size_t k = index_at(r, 2.4);
  EXPECT_GT(reference_speed(r, k), 0.15);
  EXPECT_EQ(reference_speed(r, index_at(r, 2.4 + 0.3 + 0.05)), 0.0);
  EXPECT_LT(reference_acceleration(r, k, k + 100), 1.0 * (1.0 + 1e-6));
  bool saturated = false;
  for (const CycleRecord& r : o.records) saturated = saturated || r.health == drivers::ReadingHealth::kSaturated;
  EXPECT_TRUE(saturated);
}

TEST(Cell, ASensorFaultBringsTheRobotToRestAndEndsTheRun) {
  CellSetup s = setup(5.0, 0.0);
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(0.0, 0.0, 10.0))};
  s.emulator.sensor.status = {{2.4, 5.0, 0x40000000u}};
  const Outcome o = run(s);
  EXPECT_EQ(o.result, RunResult::kSensorFault);
  EXPECT_EQ(drivers::exit_code(o.result), 1);
  EXPECT_NE(o.reason.find("0x40000000"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("CPU or RAM"), std::string::npos) << o.reason;
  EXPECT_EQ(o.emulator.stop, EmulatorStop::kStopRequested);
  EXPECT_LT(final_speed(o.emulator), 2e-3);
  EXPECT_LT(o.emulator.log.back().t, 3.3);  // stopped (≤ 0.25 s) and handed back
}

TEST(Cell, ARobotThatDoesNotFollowEndsTheRun) {
  // Also after a starved loop in the first push: its latch holds the reference and moves it
  // onto the robot, which clears the tracking error; the second push runs it ahead again.
  for (const double stall_at : {-1.0, 1.7}) {
    CellSetup s = setup(5.0, 0.0);
    s.emulator.world.human.pushes = {push(1.5, 1.0, Eigen::Vector3d(10.0, 0.0, 0.0)),
                                     push(3.4, 1.2, Eigen::Vector3d(10.0, 0.0, 0.0))};
    s.emulator.robot.poscorr_limit.head<3>().setConstant(0.005);  // the controller stops at 5 mm
    s.stall_at = stall_at;
    const Outcome o = run(s);
    EXPECT_EQ(o.result, RunResult::kTrackingError) << "stall at " << stall_at << " s";
    EXPECT_NE(o.reason.find("does not follow"), std::string::npos) << o.reason;
    EXPECT_LT(o.emulator.log.back().actual.p.x() - kStart.p.x(), 0.0051);
  }
}

TEST(Cell, ARobotThatStopsSendingEndsTheRunWithAnError) {
  CellSetup s = setup(1.5, 0.0);  // RSI_OFF after 1.5 s, no stop asked
  const Outcome o = run(s);
  EXPECT_EQ(o.result, RunResult::kRobotSilent);
  EXPECT_NE(o.reason.find("stopped sending"), std::string::npos) << o.reason;
  EXPECT_EQ(o.emulator.stop, EmulatorStop::kDuration);
  EXPECT_LT(o.wall, 2.5);
}

TEST(Cell, ADryRunSendsZeroCorrections) {
  CellSetup s = setup(5.0, 4.0);
  s.runner.dry_run = true;
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(10.0, 0.0, 0.0))};
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  for (const emulators::EmulatorSample& k : o.emulator.log)
    for (const double c : k.correction) ASSERT_EQ(c, 0.0);
  double ref = 0.0;
  for (const CycleRecord& r : o.records) ref = std::max(ref, (r.base_flange_ref.p - r.pose.p_base_flange).norm());
  EXPECT_GT(ref, 0.1);  // the pipeline moved its reference all the same
}

TEST(Cell, AShutdownDeceleratesKeepsAnsweringAndHandsTheRobotBack) {
  CellSetup s = setup(6.0, 0.0);
  s.emulator.world.human.pushes = {push(1.5, 3.0, Eigen::Vector3d(10.0, 0.0, 0.0))};
  s.shutdown_at = 2.5;  // mid-push, at full speed
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  EXPECT_NE(o.reason.find("shutdown"), std::string::npos);
  EXPECT_EQ(o.emulator.stop, EmulatorStop::kStopRequested);
  const EmulatorReport& e = o.emulator;
  EXPECT_LT(final_speed(e), 2e-3);
  const std::size_t k = index_at(o.records, 2.5);
  EXPECT_GT(reference_speed(o.records, k), 0.2);
  EXPECT_LT(reference_acceleration(o.records, k, o.records.size()), 1.0 * (1.0 + 1e-6));
  EXPECT_LT(e.log.back().t, 3.2);
}

TEST_P(CellWithEitherRobot, TheRecordingReplaysToTheSameHumanWrenchAndReference) {
  CellSetup s = setup(5.0, 4.0, GetParam());
  s.emulator.world.human.pushes = {push(1.5, 1.5, Eigen::Vector3d(6.0, -6.0, 0.0))};
  s.record_path = test::temp_path("cell_test", "recording_" +
                                  std::to_string(static_cast<int>(GetParam())) + ".csv");
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;

  // 1. `loadcomp replay` of the recording: the same human wrench on every row it writes.
  const io::Config config = cell_config();
  io::ReplayOptions options;
  options.differentiator = config.differentiator;
  options.contact = config.contact;
  const std::string replayed = test::temp_path("cell_test", "replayed_" +
                                               std::to_string(static_cast<int>(GetParam())) + ".csv");
  const io::ReplayReport report = io::replay(s.record_path, replayed, options);
  EXPECT_GT(report.rows_written, 800u);
  std::vector<std::string> human = {"human_fx", "human_fy", "human_fz", "human_tx", "human_ty", "human_tz"};
  std::vector<std::string> columns = {"t"};
  columns.insert(columns.end(), human.begin(), human.end());
  io::CsvReader recorded(s.record_path, columns), replay(replayed, columns);
  std::vector<double> a(7), b(7);
  std::size_t compared = 0, pushed = 0;
  ASSERT_TRUE(replay.next(b));
  while (recorded.next(a)) {
    if (a[0] != b[0]) continue;  // a row replay skipped: no reading fed that cycle
    for (int i = 1; i < 7; ++i) {
      char x[io::kMaxNumberChars], y[io::kMaxNumberChars];
      *io::format_g9(a[i], x) = '\0';
      *io::format_g9(b[i], y) = '\0';
      ASSERT_STREQ(x, y) << columns[i] << " at t = " << a[0];  // replay writes 9 digits
    }
    pushed += std::abs(a[1]) > 1.0;
    ++compared;
    if (!replay.next(b)) break;
  }
  EXPECT_EQ(compared, report.rows_written);
  EXPECT_GT(pushed, 100u);

  // 2. The pipeline fed the recorded inputs gives the recorded reference, bit for bit.
  std::vector<std::string> in = {"t", "px", "py", "pz", "qw", "qx", "qy", "qz", "fx", "fy", "fz",
                                 "tx", "ty", "tz", "wrench_given", "ref_px", "ref_py", "ref_pz",
                                 "ref_qw", "ref_qx", "ref_qy", "ref_qz"};
  in.insert(in.end(), human.begin(), human.end());
  for (const char* pose : {"prog0_", "prog_"})
    for (const char* name : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) in.push_back(std::string(pose) + name);
  io::CsvReader rows(s.record_path, in);
  std::vector<double> v(in.size());
  control::Pipeline pipeline(config.pipeline_params());
  control::WrenchSample wrench;
  bool have_wrench = false;
  std::size_t steps = 0, programs = 0;
  double moved = 0.0;
  while (rows.next(v)) {
    const estimation::FlangePoseSample pose{v[0], Eigen::Vector3d(v[1], v[2], v[3]),
                                            Eigen::Quaterniond(v[4], v[5], v[6], v[7])};
    if (!std::isnan(v[8])) {
      wrench = {v[0], Eigen::Map<const Vector6d>(v.data() + 8)};
      have_wrench = true;
    }
    const auto pose_at = [&v](std::size_t i) {
      return Pose{Eigen::Vector3d(v[i], v[i + 1], v[i + 2]),
                  Eigen::Quaterniond(v[i + 3], v[i + 4], v[i + 5], v[i + 6])};
    };
    const control::ProgramMotion program{pose_at(28), pose_at(35)};
    const bool has_program = !std::isnan(v[28]);
    programs += has_program;
    const control::PipelineOutput& out =
        pipeline.step(v[0], &pose, v[14] != 0.0 && have_wrench ? &wrench : nullptr, false,
                      has_program ? &program : nullptr);
    const Pose& ref = out.base_flange_ref;
    ASSERT_EQ(ref.p, Eigen::Vector3d(v[15], v[16], v[17])) << "t = " << v[0];
    ASSERT_EQ(ref.q.coeffs(), Eigen::Quaterniond(v[18], v[19], v[20], v[21]).coeffs()) << v[0];
    ASSERT_EQ(pipeline.contact_estimator().estimate().human, Eigen::Map<const Vector6d>(v.data() + 22));
    moved = std::max(moved, (ref.p - Eigen::Vector3d(v[1], v[2], v[3])).norm());
    ++steps;
  }
  EXPECT_EQ(steps, o.cycles);
  // The emulated KUKA sends RSol (its program, at rest here); EGM has none.
  EXPECT_EQ(programs, GetParam() == RobotProtocol::kKukaRsi ? steps : 0u);
  EXPECT_GT(moved, 0.005);  // the reference did move during the run
  std::remove(s.record_path.c_str());
  std::remove(replayed.c_str());
}


#ifdef LOADCOMP_WITH_ABB_EGM
INSTANTIATE_TEST_SUITE_P(Robots, CellWithEitherRobot,
                         testing::Values(RobotProtocol::kKukaRsi, RobotProtocol::kAbbEgm),
                         [](const testing::TestParamInfo<RobotProtocol>& p) {
                           return p.param == RobotProtocol::kAbbEgm ? "AbbEgm" : "KukaRsi";
                         });

TEST(CellWithEgm, MotorsOffMidPushEndTheRunAndNothingMoves) {
  CellSetup s = setup(5.0, 0.0, RobotProtocol::kAbbEgm);
  s.emulator.world.human.pushes = {push(1.5, 2.0, Eigen::Vector3d(10.0, 0.0, 0.0))};
  s.emulator.robot.motors_off_at = 2.4;  // mid-push: the enabling device released
  const Outcome o = run(s);
  EXPECT_EQ(o.result, RunResult::kRobotStopped) << o.reason;
  EXPECT_NE(o.reason.find("motors off"), std::string::npos) << o.reason;
  EXPECT_EQ(o.emulator.stop, EmulatorStop::kMotorsOff) << o.emulator.reason;
  EXPECT_GT(o.robot.not_following, 0u);
  // The robot braked at the motors' stop and stood: loadcomp commanded nothing more.
  const std::size_t off = index_at(o.emulator, 2.4);
  const emulators::EmulatorSample& last = o.emulator.log.back();
  EXPECT_GT(o.emulator.log[off].actual.p.x() - kStart.p.x(), 0.05);  // it had been moving
  EXPECT_LT((last.actual.p - o.emulator.log[off].actual.p).norm(), 0.02);
  EXPECT_LT(final_speed(o.emulator), 1e-6);
}

TEST(CellWithEgm, ARobotThatStartsEgmLateIsWaitedFor) {
  CellSetup s = setup(5.0, 3.5, RobotProtocol::kAbbEgm);
  s.emulator.robot.run_delay = 1.0;  // the controller streams 1 s before EGMRunPose
  s.emulator.world.human.pushes = {push(2.0, 1.0, Eigen::Vector3d(0.0, 10.0, 0.0))};
  const Outcome o = run(s);
  ASSERT_EQ(o.result, RunResult::kCompleted) << o.reason << "; emulator: " << o.emulator.reason;
  EXPECT_GE(o.robot.not_following, 240u);  // 1 s at 4 ms, answered with the robot's own pose
  EXPECT_GE(o.records.front().t, 1.0);     // the pipeline started with EGM
  const Eigen::Vector3d moved = o.emulator.log.back().actual.p - kStart.p;
  EXPECT_GT(moved.y(), 0.05);
}

TEST(CellWithEgm, ARobotThatNeverFollowsEndsTheWaitWithItsStates) {
  CellSetup s = setup(3.0, 0.0, RobotProtocol::kAbbEgm);
  s.emulator.robot.run_delay = 10.0;  // EGMRunPose never comes
  s.runner.connect_timeout = 1.0;
  const Outcome o = run(s);
  EXPECT_EQ(o.result, RunResult::kRobotNeverConnected);
  EXPECT_NE(o.reason.find("sends but has not followed"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("EGM stopped"), std::string::npos) << o.reason;
  EXPECT_EQ(o.cycles, 0u);
}
#else
INSTANTIATE_TEST_SUITE_P(Robots, CellWithEitherRobot, testing::Values(RobotProtocol::kKukaRsi));
#endif

}  // namespace
}  // namespace loadcomp
