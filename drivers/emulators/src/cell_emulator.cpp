#include "loadcomp/emulators/cell_emulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/drivers/kuka_frames.hpp"
#include "loadcomp/drivers/netft_protocol.hpp"
#include "loadcomp/drivers/udp.hpp"
#include "loadcomp/sim/ft_sensor.hpp"
#include "loadcomp/sim/human.hpp"
#include "loadcomp/sim/payload.hpp"
#include "loadcomp/sim/robot.hpp"

#ifdef LOADCOMP_WITH_ABB_EGM
#include "egm.pb.h"
#endif

namespace loadcomp::emulators {
namespace {

namespace netft = drivers::netft;
namespace rsi = drivers::rsi;

constexpr double kDegree = M_PI / 180.0;
constexpr std::uint32_t kSaturationStatus = netft::kStatusErrorSummary | netft::kStatusSaturation;

/// q in the hemisphere of `reference`.
Eigen::Quaterniond near(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference) {
  return q.dot(reference) < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a * b.conjugate();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace

void RobotEmulatorParams::validate() const {
  drivers::Endpoint::parse(address, port);
  require(port > 0, "port", "must be 1 to 65535");
  require_positive(cycle, "cycle");
#ifndef LOADCOMP_WITH_ABB_EGM
  require(protocol != RobotProtocol::kAbbEgm, "protocol", "ABB EGM is not in this build");
#endif
  require_positive(comm_timeout, "comm_timeout");
  require(std::isfinite(run_delay) && run_delay >= 0.0, "run_delay", "must be non-negative");
  require_positive(lp_filter, "lp_filter");
  require_positive(max_speed, "max_speed");
  require_positive(max_angular_speed, "max_angular_speed");
  require_positive(ramp_out_time, "ramp_out_time");
  require(std::isfinite(motors_off_at), "motors_off_at", "must be finite (< 0: never)");
  require(timeout >= 1, "timeout", "must be at least 1");
  require(precision >= 1 && precision <= 9, "precision", "must be 1 to 9");
  require_positive(poscorr_limit, "poscorr_limit");
  require_positive(max_step, "max_step");
  require_positive(max_angle_step, "max_angle_step");
}

void NetFtEmulatorParams::validate() const {
  drivers::Endpoint::parse(address, port);
  require_positive(rate, "rate");
  require(buffer_size >= 1 && buffer_size <= static_cast<int>(netft::kMaxRecordsPerDatagram),
          "buffer_size", "must be 1 to 40");
  require_positive(counts_per_force, "counts_per_force");
  require_positive(counts_per_torque, "counts_per_torque");
  for (const double p : {drop_probability, duplicate_probability, reorder_probability})
    require(p >= 0.0 && p < 1.0, "drop/duplicate/reorder_probability", "must be in [0, 1)");
  for (const StatusWindow& w : status) require(w.end > w.start, "status", "needs start < end");
  for (const Silence& s : silences) require(s.end > s.start, "silences", "needs start < end");
}

void CellEmulatorParams::validate() const {
  require_valid(robot, "robot");
  require_valid(sensor, "sensor");
  require_valid(world, "world");
  require(std::isfinite(program_delay) && program_delay >= 0.0, "program_delay",
          "must be non-negative");
  require_positive(duration, "duration");
}

const char* to_string(EmulatorStop stop) noexcept {
  switch (stop) {
    case EmulatorStop::kDuration: return "duration reached (RSI_OFF)";
    case EmulatorStop::kStopRequested: return "stop requested by the reply (RSI_MOVECORR ended)";
    case EmulatorStop::kTimeout: return "RSI timeout: too many late replies";
    case EmulatorStop::kJump: return "commanded jump: the robot stopped";
    case EmulatorStop::kMotorsOff: return "motors off: the robot stopped";
    case EmulatorStop::kInterrupted: return "interrupted";
  }
  return "unknown";
}

struct CellEmulator::State {
  explicit State(const CellEmulatorParams& p)
      : params(p),
        robot_socket("0.0.0.0", 0),
        loadcomp(drivers::Endpoint::parse(p.robot.address, p.robot.port)),
        sensor_socket(p.sensor.address, p.sensor.port),
        robot(p.world.robot),
        ft(p.world.sensor, p.world.load),
        payload(p.world.load, p.world.mount, p.world.sensor.g_base),
        human(p.world.human),
        rng(p.sensor.seed) {
    const double step = std::min(0.5e-3, 1.0 / p.sensor.rate);
    substeps = static_cast<int>(std::ceil(p.robot.cycle / step - 1e-9));
    h = p.robot.cycle / substeps;
    cycle_ms = static_cast<std::uint64_t>(std::llround(p.robot.cycle * 1e3));
    const Pose start = program_at(0.0);
    robot.reset(start);
    payload.reset(robot.motion());
    command_previous = command = start;
    egm_goal = egm_filtered = egm_start = compose(start, inverse(p.world.robot.flange_to_sensor));
  }

  Pose program_at(double t) const {
    if (!params.program) return params.world.start;
    const double tau = std::clamp(t - params.program_delay, 0.0, params.program->duration());
    const trajectory::TrajectoryPoint m = params.program->at(tau);
    return {m.p_base, m.q_base.normalized()};
  }

  /// The environment's wrench on the load (load origin, load axes): the human and the
  /// saturating impacts of world.faults.
  Vector6d env_load(double t) const {
    const Eigen::Quaterniond& q = payload.q_base_load();
    Vector6d w = human.wrench_load(t, q);
    for (const sim::FaultInjection& f : params.world.faults) {
      if (f.kind != sim::FaultInjection::kSaturation || t <= f.start || t >= f.end) continue;
      w.head<3>() += q.conjugate() * (std::sin(M_PI * (t - f.start) / (f.end - f.start)) * f.force_base);
    }
    return w;
  }

  bool silent(double t) const {
    for (const Silence& s : params.sensor.silences)
      if (t >= s.start && t < s.end) return true;
    for (const sim::FaultInjection& f : params.world.faults)
      if (f.kind == sim::FaultInjection::kReadingMissing && t >= f.start && t < f.end) return true;
    return false;
  }

  void advance_to(double t) {
    while (t_plant + h <= t + 1e-12) {
      const double t_next = t_plant + h;
      const double s = std::clamp((t_next - t_command) / params.robot.cycle, 0.0, 1.0);
      const Eigen::Quaterniond q_to = command.q.dot(command_previous.q) < 0.0
                                          ? Eigen::Quaterniond(-command.q.coeffs())
                                          : command.q;
      const Pose target{command_previous.p + s * (command.p - command_previous.p),
                        command_previous.q.slerp(s, q_to)};
      const Vector6d env = env_load(t_plant);
      robot.step(target, h);
      payload.advance(robot.motion(), env, h);
      t_plant = t_next;
    }
  }

  void send_datagram(const std::uint8_t* data, std::size_t size) {
    const NetFtEmulatorParams& s = params.sensor;
    if (s.drop_probability > 0.0 && uniform(rng) < s.drop_probability) {
      ++report->datagrams_dropped;
      return;
    }
    if (held_size == 0 && s.reorder_probability > 0.0 && uniform(rng) < s.reorder_probability) {
      std::memcpy(held.data(), data, size);
      held_size = size;
      ++report->datagrams_reordered;
      return;
    }
    const std::span<const std::uint8_t> bytes(data, size);
    sensor_socket.send_to(bytes, client);
    if (s.duplicate_probability > 0.0 && uniform(rng) < s.duplicate_probability) {
      sensor_socket.send_to(bytes, client);
      ++report->datagrams_duplicated;
    }
    if (held_size > 0) {
      sensor_socket.send_to(std::span<const std::uint8_t>(held.data(), held_size), client);
      held_size = 0;
    }
  }

  void record_event(double t) {
    advance_to(t);
    const NetFtEmulatorParams& s = params.sensor;
    const Vector6d value = ft.read_wrench(t, payload.sensor_on_load());
    std::uint32_t status = ft.saturated() ? kSaturationStatus : 0u;
    for (const StatusWindow& w : s.status)
      if (t >= w.start && t < w.end) status |= w.status;
    for (int i = 0; i < 6; ++i) {
      const double scale = i < 3 ? s.counts_per_force : s.counts_per_torque;
      const double c = std::clamp(std::round(value(i) * scale), -2147483648.0, 2147483647.0);
      raw[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(c);
    }
    ++ft_sequence;
    if (!streaming || silent(t)) return;
    netft::Record record;
    record.rdt_sequence = ++rdt_sequence;
    record.ft_sequence = ft_sequence;
    record.status = status;
    for (std::size_t i = 0; i < 6; ++i)
      record.counts[i] = static_cast<std::int32_t>(
          std::clamp<std::int64_t>(raw[i] - bias[i], std::numeric_limits<std::int32_t>::min(),
                                   std::numeric_limits<std::int32_t>::max()));
    netft::encode_record(record, std::span<std::uint8_t, netft::kRecordSize>(
                                     batch.data() + batch_records * netft::kRecordSize,
                                     netft::kRecordSize));
    ++batch_records;
    ++report->records_sent;
    const std::size_t per_datagram = buffered ? static_cast<std::size_t>(s.buffer_size) : 1;
    if (batch_records >= per_datagram) {
      send_datagram(batch.data(), batch_records * netft::kRecordSize);
      batch_records = 0;
    }
  }

  void drain_sensor() {
    drivers::Received r;
    while (sensor_socket.receive(buffer, r)) {
      netft::Request request;
      if (!netft::decode_request(std::span<const std::uint8_t>(buffer.data(), r.size), request))
        continue;
      switch (static_cast<netft::Command>(request.command)) {
        case netft::Command::kStartRealtime:
        case netft::Command::kStartBuffered:
          streaming = true;
          buffered = request.command == static_cast<std::uint16_t>(netft::Command::kStartBuffered);
          client = r.from;
          rdt_sequence = 0;
          batch_records = 0;
          ++report->start_requests;
          break;
        case netft::Command::kStop:
          streaming = false;
          ++report->stop_requests;
          break;
        case netft::Command::kSetSoftwareBias:
          bias = raw;
          ++report->bias_requests;
          break;
        default: break;
      }
    }
  }

  /// Reads the replies; one to the last cycle counts when it arrived before t_deadline (s after t0).
  void drain_robot(double t_deadline) {
    drivers::Received r;
    while (robot_socket.receive(buffer, r)) {
      const std::string_view text(reinterpret_cast<const char*>(buffer.data()), r.size);
      rsi::SensorMessage m;
      const bool ok = !r.truncated &&
                      rsi::parse_sensor_message(text, params.robot.correction_tag,
                                                params.robot.stop_tag, m) == rsi::ParseError::kNone &&
                      m.type_text() == params.robot.sen_type && m.has_correction &&
                      k > 0 && m.ipoc.value == ipoc_of(k - 1);
      if (!ok) {
        ++report->bad_replies;
        continue;
      }
      if (r.t_kernel - t0 >= t_deadline) continue;  // too late for its cycle
      reply_ok = true;
      reply_value = m.correction;
      reply_stop = m.has_stop && m.stop;
    }
  }

  std::uint64_t ipoc_of(std::uint64_t cycle) const {
    return params.robot.first_ipoc + cycle * cycle_ms;
  }

  /// The robot's cycle k; false when the robot stops (report->stop set).
  bool cycle_event() {
    const RobotEmulatorParams& rp = params.robot;
    const double t = static_cast<double>(k) * rp.cycle;
    advance_to(t);
    EmulatorSample sample;
    sample.t = t;
    if (k > 0) {
      if (reply_ok) {
        value = reply_value;
        late_consecutive = 0;
        ++report->replies_in_time;
        sample.reply_in_time = true;
        if (reply_stop) {
          report->stop = EmulatorStop::kStopRequested;
          return false;
        }
      } else {
        ++report->late;
        ++late_consecutive;
        report->max_consecutive_late = std::max(report->max_consecutive_late, late_consecutive);
        if (!rp.holdon) value.fill(0.0);
        const std::uint64_t count = rp.timeout_consecutive ? late_consecutive : report->late;
        if (count >= static_cast<std::uint64_t>(rp.timeout)) {
          report->stop = EmulatorStop::kTimeout;
          report->reason = "RSI stopped the robot after " + std::to_string(count) +
                           (rp.timeout_consecutive ? " consecutive" : "") +
                           " late replies (Timeout " + std::to_string(rp.timeout) + ")";
          return false;
        }
      }
      reply_ok = false;
      // The correction in force: POSCORR clamps each component.
      const Eigen::Vector3d dp = Eigen::Vector3d(value[0], value[1], value[2]) * 1e-3;
      const Eigen::Vector3d dabc = Eigen::Vector3d(value[3], value[4], value[5]) * kDegree;
      if (rp.correction == io::RsiCorrection::kAbsolute) {
        total_p = dp;
        total_abc = dabc;
      } else {
        total_p += dp;
        total_abc = math::zyx_angles(math::from_zyx_angles(dabc) *
                                        math::from_zyx_angles(total_abc));
      }
      for (int i = 0; i < 3; ++i) {
        total_p(i) = std::clamp(total_p(i), -rp.poscorr_limit(i), rp.poscorr_limit(i));
        total_abc(i) = std::clamp(total_abc(i), -rp.poscorr_limit(i + 3), rp.poscorr_limit(i + 3));
      }
    }
    const Pose& flange_to_sensor = params.world.robot.flange_to_sensor;
    const Pose programmed = program_at(t);
    const Pose programmed_flange = compose(programmed, inverse(flange_to_sensor));
    const Pose commanded_flange{programmed_flange.p + total_p,
                                (math::from_zyx_angles(total_abc) * programmed_flange.q).normalized()};
    const Pose commanded_sensor = compose(commanded_flange, flange_to_sensor);
    const double jump = (commanded_sensor.p - command.p).norm();
    const double turn = angle_between(commanded_sensor.q, command.q);
    if (jump > rp.max_step || turn > rp.max_angle_step) {
      report->stop = EmulatorStop::kJump;
      report->reason = "the commanded TCP moved " + std::to_string(jump * 1e3) + " mm and " +
                       std::to_string(turn) + " rad in one cycle: robot stopped";
      return false;
    }
    command_previous = command;
    command = commanded_sensor;
    t_command = t;

    rsi::RobotMessage m;
    const estimation::FlangePoseSample measured = robot.measure(t);
    m.has_rist = true;
    const drivers::KukaFrame rist =
        drivers::kuka_from_pose({measured.p_base_flange, measured.q_base_flange});
    const drivers::KukaFrame rsol = drivers::kuka_from_pose(programmed_flange);
    std::copy(rist.begin(), rist.end(), m.rist.begin());
    m.has_rsol = true;
    std::copy(rsol.begin(), rsol.end(), m.rsol.begin());
    m.has_delay = true;
    m.delay = static_cast<std::int64_t>(report->late);
    m.ipoc = rsi::Ipoc::from_value(ipoc_of(k));
    const std::size_t n = rsi::encode_robot_message(m, rp.precision, out);
    robot_socket.send_to(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(out.data()), n),
        loadcomp);
    mark_sent();

    sample.programmed = programmed;
    sample.commanded = commanded_sensor;
    sample.actual = {robot.motion().p_base, robot.motion().q_base};
    for (int i = 0; i < 3; ++i) {
      sample.correction[static_cast<std::size_t>(i)] = total_p(i) * 1e3;
      sample.correction[static_cast<std::size_t>(i + 3)] = total_abc(i) / kDegree;
    }
    sample.human_force_base = human.force_base(t);
    report->log.push_back(sample);
    ++k;
    return true;
  }


  /// After a robot datagram was handed to the kernel: its time, the cycle count and the longest
  /// wall-clock interval between two of them.
  void mark_sent() {
    const double now = drivers::monotonic_now() - t0;
    if (report->cycles > 0)
      report->max_send_interval = std::max(report->max_send_interval, now - t_sent);
    t_sent = now;
    ++report->cycles;
  }

  /// EGM: reads the EgmSensor replies; the newest valid one before t_deadline (s after t0) is
  /// this cycle's, a later one waits for the next.
  void drain_egm(double t_deadline) {
#ifdef LOADCOMP_WITH_ABB_EGM
    drivers::Received r;
    while (robot_socket.receive(buffer, r)) {
      const bool parsed = !r.truncated && egm_in.ParseFromArray(buffer.data(), static_cast<int>(r.size));
      const auto& c = egm_in.planned().cartesian();
      const bool ok = parsed && egm_in.header().mtype() == abb::egm::EgmHeader::MSGTYPE_CORRECTION &&
                      c.has_pos() && (c.has_orient() || c.has_euler());
      if (!ok) {
        ++report->bad_replies;
        continue;
      }
      Pose target{Eigen::Vector3d(c.pos().x(), c.pos().y(), c.pos().z()) * 1e-3, {}};
      if (c.has_euler())  // Euler angles take priority (EGM's rule); x about X, y about Y, z about Z
        target.q = Eigen::AngleAxisd(c.euler().z() * kDegree, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(c.euler().y() * kDegree, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(c.euler().x() * kDegree, Eigen::Vector3d::UnitX());
      else
        target.q = Eigen::Quaterniond(c.orient().u0(), c.orient().u1(), c.orient().u2(), c.orient().u3());
      if (!target.p.allFinite() || !target.q.coeffs().allFinite() || target.q.norm() < 0.5) {
        ++report->bad_replies;
        continue;
      }
      target.q.normalize();
      const bool in_time = r.t_kernel - t0 < t_deadline;
      (in_time ? egm_target : egm_next) = target;
      (in_time ? egm_have_target : egm_have_next) = true;
      t_last_reply = r.t_kernel - t0;
      have_reply = true;
    }
#else
    (void)t_deadline;
#endif
  }

  /// EGM: the controller's cycle k; false when the session ends (report->stop set).
  bool egm_cycle_event() {
#ifdef LOADCOMP_WITH_ABB_EGM
    const RobotEmulatorParams& rp = params.robot;
    const double t = static_cast<double>(k) * rp.cycle;
    advance_to(t);
    EmulatorSample sample;
    sample.t = t;
    const Pose& flange_to_sensor = params.world.robot.flange_to_sensor;
    const bool motors_off = rp.motors_off_at >= 0.0 && t >= rp.motors_off_at;
    const bool running = !motors_off && !egm_ending && t >= rp.run_delay;
    if (running && !egm_started) {
      egm_started = true;
      egm_start = compose({robot.motion().p_base, robot.motion().q_base}, inverse(flange_to_sensor));
      t_run = t;
    }
    if (running) {
      if (egm_have_target) {
        egm_goal = egm_target;
        ++report->replies_in_time;
        sample.reply_in_time = true;
        late_consecutive = 0;
      } else {
        ++report->late;
        report->max_consecutive_late = std::max(report->max_consecutive_late, ++late_consecutive);
      }
      egm_have_target = egm_have_next;
      egm_target = egm_next;
      egm_have_next = false;
      const double silent_since = have_reply ? std::max(t_last_reply, t_run) : t_run;
      if (t - silent_since > rp.comm_timeout) {
        std::array<char, 32> seconds{};
        std::snprintf(seconds.data(), seconds.size(), "%.3g", rp.comm_timeout);
        report->reason = std::string("EGM error 41822: No data from the UdpUc device for ") +
                         seconds.data() + " s (\\CommTimeout)";
        if (!have_reply) {
          report->stop = EmulatorStop::kTimeout;
          report->reason += ": no EgmSensor ever came";
          return false;
        }
        report->stop = EmulatorStop::kStopRequested;
        report->reason += ", caught by the RAPID program: EGM ended with ";
        report->reason += rp.stop_mode == EgmStopMode::kHold ? "EGM_STOP_HOLD" : "EGM_STOP_RAMP_DOWN";
        if (rp.stop_mode == EgmStopMode::kHold) return false;
        egm_ending = true;  // ramp down: back to where EGM started
        t_ending = t;
        egm_ramp_from = egm_filtered;
      }
    } else if (!egm_started) {
      egm_goal = compose(program_at(0.0), inverse(flange_to_sensor));
    }
    if (motors_off && !egm_motors_off) {
      egm_motors_off = true;
      t_ending = t;
    }
    if (egm_motors_off && t - t_ending >= 0.5) {
      report->stop = EmulatorStop::kMotorsOff;
      std::array<char, 32> seconds{};
      std::snprintf(seconds.data(), seconds.size(), "%.3g", rp.motors_off_at);
      report->reason = std::string("the motors went off at ") + seconds.data() +
                       " s: the robot stopped, RAPID stopped";
      return false;
    }
    // The pose EGM moves to: loadcomp's target with the program's motion since its start
    // superposed as RSI superposes corrections on a KRL motion (control::ProgramMotion). Real
    // position guidance has no program of its own; this one moves the payload in free motion.
    const Pose program0 = compose(program_at(0.0), inverse(flange_to_sensor));
    const Pose program = compose(program_at(t), inverse(flange_to_sensor));
    Pose goal{egm_goal.p + (program.p - program0.p),
              (egm_goal.q * program0.q.conjugate() * program.q).normalized()};
    if (egm_ending) {
      const double s_ramp = std::min(1.0, (t - t_ending) / rp.ramp_out_time);
      goal = {egm_ramp_from.p + s_ramp * (egm_start.p - egm_ramp_from.p),
              egm_ramp_from.q.slerp(s_ramp, near(egm_start.q, egm_ramp_from.q))};
      if (s_ramp >= 1.0 && (robot.motion().p_base - compose(egm_start, flange_to_sensor).p).norm() < 1e-4)
        return false;
    }
    if (k == 0) egm_filtered = goal;
    if (!egm_motors_off) {
      // \LpFilter, then the speed limit.
      const double alpha = 1.0 - std::exp(-2.0 * M_PI * rp.lp_filter * rp.cycle);
      const Eigen::Vector3d p_f = egm_filtered.p + alpha * (goal.p - egm_filtered.p);
      const Eigen::Quaterniond q_f = egm_filtered.q.slerp(alpha, near(goal.q, egm_filtered.q));
      Eigen::Vector3d dp = p_f - egm_filtered.p;
      const double dp_max = rp.max_speed * rp.cycle;
      if (dp.norm() > dp_max) dp *= dp_max / dp.norm();
      const double turn = angle_between(q_f, egm_filtered.q);
      const double turn_max = rp.max_angular_speed * rp.cycle;
      egm_filtered = {egm_filtered.p + dp,
                      turn > turn_max ? egm_filtered.q.slerp(turn_max / turn, near(q_f, egm_filtered.q))
                                      : q_f};
      egm_filtered.q.normalize();
      command_previous = command;
      command = compose(egm_filtered, flange_to_sensor);
    } else {
      command_previous = command = {robot.motion().p_base, robot.motion().q_base};  // brakes
    }
    t_command = t;

    const estimation::FlangePoseSample measured = robot.measure(t);
    abb::egm::EgmRobot& m = egm_out;
    m.Clear();
    auto* header = m.mutable_header();
    header->set_seqno(static_cast<std::uint32_t>(k));
    header->set_tm(rp.first_tm + static_cast<std::uint32_t>(std::llround(t * 1e3)));
    header->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
    const auto set_pose = [](abb::egm::EgmPose* pose, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
      pose->mutable_pos()->set_x(p.x() * 1e3);
      pose->mutable_pos()->set_y(p.y() * 1e3);
      pose->mutable_pos()->set_z(p.z() * 1e3);
      pose->mutable_orient()->set_u0(q.w());
      pose->mutable_orient()->set_u1(q.x());
      pose->mutable_orient()->set_u2(q.y());
      pose->mutable_orient()->set_u3(q.z());
    };
    set_pose(m.mutable_feedback()->mutable_cartesian(), measured.p_base_flange, measured.q_base_flange);
    const double wall = drivers::monotonic_now();
    m.mutable_feedback()->mutable_time()->set_sec(static_cast<std::uint64_t>(wall));
    m.mutable_feedback()->mutable_time()->set_usec(
        static_cast<std::uint64_t>((wall - std::floor(wall)) * 1e6));
    set_pose(m.mutable_planned()->mutable_cartesian(), egm_filtered.p, egm_filtered.q);
    const bool on = !egm_motors_off;
    m.mutable_motorstate()->set_state(on ? abb::egm::EgmMotorState::MOTORS_ON
                                         : abb::egm::EgmMotorState::MOTORS_OFF);
    m.mutable_mcistate()->set_state(running ? abb::egm::EgmMCIState::MCI_RUNNING
                                            : abb::egm::EgmMCIState::MCI_STOPPED);
    m.mutable_rapidexecstate()->set_state(on ? abb::egm::EgmRapidCtrlExecState::RAPID_RUNNING
                                             : abb::egm::EgmRapidCtrlExecState::RAPID_STOPPED);
    m.set_mciconvergencemet((measured.p_base_flange - egm_filtered.p).norm() < 1e-3);
    m.set_utilizationrate(25.0);
    const int n = static_cast<int>(m.ByteSizeLong());
    if (n <= static_cast<int>(egm_bytes.size()) && m.SerializeToArray(egm_bytes.data(), n))
      robot_socket.send_to(std::span<const std::uint8_t>(egm_bytes.data(), static_cast<std::size_t>(n)),
                           loadcomp);
    mark_sent();

    sample.programmed = compose(program, flange_to_sensor);
    sample.commanded = command;
    sample.actual = {robot.motion().p_base, robot.motion().q_base};
    sample.human_force_base = human.force_base(t);
    report->log.push_back(sample);
    ++k;
    return true;
#else
    return false;
#endif
  }

  const CellEmulatorParams& params;
  drivers::UdpSocket robot_socket;
  drivers::Endpoint loadcomp;
  drivers::UdpSocket sensor_socket;
  sim::Robot robot;
  sim::FtSensor ft;
  sim::Payload payload;
  sim::Human human;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  EmulatorReport* report = nullptr;
  double t0 = 0.0;      ///< host time of cycle 0
  double t_sent = 0.0;  ///< s after t0: the last <Rob> handed to the kernel

  int substeps = 8;
  double h = 0.0005;
  double t_plant = 0.0;
  std::uint64_t cycle_ms = 4;
  std::uint64_t k = 0;  ///< next cycle
  Pose command_previous, command;  ///< servo targets (sensor frame) at the previous and this cycle
  double t_command = 0.0;
  bool reply_ok = false, reply_stop = false;
  rsi::Cartesian reply_value{}, value{};
  std::uint64_t late_consecutive = 0;
  Eigen::Vector3d total_p = Eigen::Vector3d::Zero();    ///< m
  Eigen::Vector3d total_abc = Eigen::Vector3d::Zero();  ///< rad

  bool streaming = false, buffered = false;
  drivers::Endpoint client;
  std::uint32_t rdt_sequence = 0, ft_sequence = 0;
  std::array<std::int64_t, 6> raw{}, bias{};
  std::array<std::uint8_t, netft::kMaxDatagramSize> batch{};
  std::size_t batch_records = 0;
  std::array<std::uint8_t, netft::kMaxDatagramSize> held{};
  std::size_t held_size = 0;

  std::array<std::uint8_t, rsi::kMaxDatagramSize> buffer{};
  std::array<char, 1024> out{};

  // EGM.
#ifdef LOADCOMP_WITH_ABB_EGM
  abb::egm::EgmSensor egm_in;
  abb::egm::EgmRobot egm_out;
#endif
  std::array<std::uint8_t, 1024> egm_bytes{};
  bool egm_have_target = false, egm_have_next = false;
  Pose egm_target, egm_next;  ///< flange poses received for this cycle and the next
  Pose egm_goal;              ///< the pose EGM goes to (the newest target)
  Pose egm_filtered;          ///< after \LpFilter and the speed limit
  Pose egm_start;             ///< where EGM started
  Pose egm_ramp_from;
  bool egm_started = false, egm_ending = false, egm_motors_off = false;
  bool have_reply = false;
  double t_last_reply = 0.0, t_run = 0.0, t_ending = 0.0;
};

CellEmulator::CellEmulator(const CellEmulatorParams& params)
    : params_(validated(params)), state_(std::make_unique<State>(params_)) {}

CellEmulator::~CellEmulator() = default;

int CellEmulator::sensor_port() const noexcept { return state_->sensor_socket.local().port(); }

EmulatorReport CellEmulator::run(const std::atomic<bool>* interrupt) {
  EmulatorReport report;
  report.log.reserve(static_cast<std::size_t>(params_.duration / params_.robot.cycle) + 2);
  State& s = *state_;
  s.report = &report;
  s.t0 = drivers::monotonic_now();
  const std::array<int, 2> sockets = {s.robot_socket.fd(), s.sensor_socket.fd()};
  std::uint64_t j = 1;  // next record
  const double cycle = params_.robot.cycle;
  for (;;) {
    const double t_cycle = static_cast<double>(s.k) * cycle;
    const double t_record = static_cast<double>(j) / params_.sensor.rate;
    // The reply window of the last cycle: until the next cycle, and at least 3/4 of a cycle
    // after that cycle's datagram left (when this process was late, the answer is not).
    const double t_deadline = s.k == 0 ? t_cycle : std::max(t_cycle, s.t_sent + 0.75 * cycle);
    if (t_cycle >= params_.duration) {
      report.stop = EmulatorStop::kDuration;
      break;
    }
    if (interrupt != nullptr && interrupt->load()) {
      report.stop = EmulatorStop::kInterrupted;
      break;
    }
    // Records after t_cycle wait for cycle k: its command sets the servo target from t_cycle on.
    const bool record_first = t_record < t_cycle;
    const double next = record_first ? t_record : t_deadline;
    const double now = drivers::monotonic_now() - s.t0;
    if (now < next) drivers::wait_readable(sockets, next - now);
    s.drain_sensor();
    if (params_.robot.protocol == RobotProtocol::kAbbEgm) s.drain_egm(t_deadline);
    else s.drain_robot(t_deadline);
    if (drivers::monotonic_now() - s.t0 < next) continue;
    if (record_first) {
      s.record_event(t_record);
      ++j;
    } else if (!(params_.robot.protocol == RobotProtocol::kAbbEgm ? s.egm_cycle_event()
                                                                  : s.cycle_event())) {
      break;
    }
  }
  if (report.reason.empty()) report.reason = to_string(report.stop);
  s.report = nullptr;
  return report;
}

CellEmulatorParams emulator_params(const io::Config& config, const sim::Scenario& scenario) {
  const io::DriversConfig& d = config.drivers;
  if (d.robot == io::RobotDriver::kNone)
    throw std::invalid_argument("drivers.robot: the emulator plays type: kuka_rsi or abb_egm");
  if (d.sensor != io::SensorDriver::kAtiNetFt)
    throw std::invalid_argument("drivers.sensor: the emulator plays type: ati_netft");
  CellEmulatorParams p;
  if (d.robot == io::RobotDriver::kAbbEgm) {
    p.robot.protocol = RobotProtocol::kAbbEgm;
    p.robot.address = d.abb_egm.address == "0.0.0.0" ? "127.0.0.1" : d.abb_egm.address;
    p.robot.port = d.abb_egm.port;
    p.robot.cycle = d.abb_egm.cycle();
  }
  const io::KukaRsiConfig& k = d.kuka_rsi;
  if (d.robot == io::RobotDriver::kKukaRsi) {
    p.robot.address = k.address == "0.0.0.0" ? "127.0.0.1" : k.address;
    p.robot.port = k.port;
    p.robot.cycle = k.cycle;
  }
  p.robot.correction = k.correction;
  p.robot.sen_type = k.sen_type;
  p.robot.correction_tag = k.correction_tag;
  p.robot.stop_tag = k.stop_tag;
  p.robot.precision = k.precision;
  const io::NetFtConfig& n = d.ati_netft;
  p.sensor.address = n.address;
  p.sensor.port = n.port;
  p.sensor.counts_per_force = n.counts_per_force;
  p.sensor.counts_per_torque = n.counts_per_torque;
  p.world = scenario.loop;
  p.world.robot.flange_to_sensor = config.differentiator.flange_to_sensor;
  p.world.sensor.g_base = config.gravity_base;
  p.world.sensor.reading = config.contact.compensation.reading;
  p.world.sensor.range = config.contact.sensor_range;
  p.world.load = sim::perturbed(config.contact.compensation.load, scenario.loop.parameter_error,
                                scenario.loop.parameter_seed);
  if (scenario.loop.mode == sim::LoopMode::kOpen) p.program = scenario.trajectory;
  p.program_delay = scenario.loop.script_delay;
  p.duration = scenario.loop.duration;
  return p;
}

void print_emulator_report(const EmulatorReport& r, std::FILE* out) {
  const auto n = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
  std::fprintf(out, "emulate: %s\n", r.reason.c_str());
  std::fprintf(out, "  robot: %llu cycles, %llu answered in time, %llu late (at most %llu in a "
                    "row), %llu bad replies\n",
               n(r.cycles),
               n(r.replies_in_time),
               n(r.late),
               n(r.max_consecutive_late),
               n(r.bad_replies));
  std::fprintf(out, "  sensor: %llu records sent; %llu start, %llu stop, %llu bias requests; "
                    "%llu datagrams dropped, %llu duplicated, %llu reordered\n",
               n(r.records_sent),
               n(r.start_requests),
               n(r.stop_requests),
               n(r.bias_requests),
               n(r.datagrams_dropped),
               n(r.datagrams_duplicated),
               n(r.datagrams_reordered));
}

}  // namespace loadcomp::emulators
