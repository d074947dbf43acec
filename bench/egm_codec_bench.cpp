/// @file The robot codecs of one control cycle, side by side: loadcomp's EGM wire codec against
/// libprotobuf on the same EgmRobot (parsed into a reused message) and EgmSensor, and the KUKA
/// RSI XML codec on the equivalent <Rob> / <Sen>.
/// Run: loadcomp_bench --benchmark_filter='Codec' --benchmark_repetitions=10
///        --benchmark_report_aggregates_only=true

#include <array>
#include <string>

#include <benchmark/benchmark.h>

#include "egm.pb.h"
#include "loadcomp/drivers/egm_protocol.hpp"
#include "loadcomp/drivers/rsi_protocol.hpp"

namespace {

namespace egm = loadcomp::drivers::egm;
namespace rsi = loadcomp::drivers::rsi;

/// An EgmRobot as RobotWare 6.10 sends it: header, feedBack (6 joints, pose, time), planned
/// (the same), the three states, convergence, utilizationRate.
std::string robot_bytes() {
  abb::egm::EgmRobot m;
  m.mutable_header()->set_seqno(123456);
  m.mutable_header()->set_tm(98765432);
  m.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_DATA);
  for (auto* p : {m.mutable_feedback()->mutable_cartesian(), m.mutable_planned()->mutable_cartesian()}) {
    p->mutable_pos()->set_x(512.345678);
    p->mutable_pos()->set_y(-20.5);
    p->mutable_pos()->set_z(430.25);
    p->mutable_orient()->set_u0(0.0123);
    p->mutable_orient()->set_u1(0.9998);
    p->mutable_orient()->set_u2(-0.0101);
    p->mutable_orient()->set_u3(0.0087);
  }
  for (int i = 0; i < 6; ++i) {
    m.mutable_feedback()->mutable_joints()->add_joints(10.5 * i);
    m.mutable_planned()->mutable_joints()->add_joints(10.5 * i);
  }
  m.mutable_feedback()->mutable_time()->set_sec(1765772800);
  m.mutable_feedback()->mutable_time()->set_usec(123456);
  m.mutable_planned()->mutable_time()->set_sec(1765772800);
  m.mutable_planned()->mutable_time()->set_usec(123456);
  m.mutable_motorstate()->set_state(abb::egm::EgmMotorState::MOTORS_ON);
  m.mutable_mcistate()->set_state(abb::egm::EgmMCIState::MCI_RUNNING);
  m.mutable_rapidexecstate()->set_state(abb::egm::EgmRapidCtrlExecState::RAPID_RUNNING);
  m.set_mciconvergencemet(false);
  m.set_utilizationrate(31.5);
  return m.SerializeAsString();
}

void CodecEgmRobotLoadcomp(benchmark::State& state) {
  const std::string bytes = robot_bytes();
  const std::span<const std::uint8_t> in(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  egm::RobotMessage m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(egm::parse_robot_message(in, m));
    benchmark::DoNotOptimize(m.feedback.cartesian.pos.value[0]);
  }
  state.SetLabel(std::to_string(bytes.size()) + " bytes");
}
BENCHMARK(CodecEgmRobotLoadcomp);

void CodecEgmRobotLibprotobuf(benchmark::State& state) {
  const std::string bytes = robot_bytes();
  abb::egm::EgmRobot m;  // reused: its sub-messages and repeated fields keep their storage
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())));
    benchmark::DoNotOptimize(m.feedback().cartesian().pos().x());
  }
}
BENCHMARK(CodecEgmRobotLibprotobuf);

void CodecEgmSensorLoadcomp(benchmark::State& state) {
  egm::SensorMessage s;
  s.pos = {512.345678, -20.5, 430.25};
  s.orient = {0.0123, 0.9998, -0.0101, 0.0087};
  std::array<std::uint8_t, egm::kMaxSensorMessageSize> out{};
  for (auto _ : state) {
    ++s.seqno;
    benchmark::DoNotOptimize(egm::encode_sensor_message(s, out));
  }
}
BENCHMARK(CodecEgmSensorLoadcomp);

void CodecEgmSensorLibprotobuf(benchmark::State& state) {
  abb::egm::EgmSensor s;
  std::array<std::uint8_t, egm::kMaxSensorMessageSize> out{};
  std::uint32_t seqno = 0;
  for (auto _ : state) {
    s.mutable_header()->set_seqno(++seqno);
    s.mutable_header()->set_tm(7);
    s.mutable_header()->set_mtype(abb::egm::EgmHeader::MSGTYPE_CORRECTION);
    auto* c = s.mutable_planned()->mutable_cartesian();
    c->mutable_pos()->set_x(512.345678);
    c->mutable_pos()->set_y(-20.5);
    c->mutable_pos()->set_z(430.25);
    c->mutable_orient()->set_u0(0.0123);
    c->mutable_orient()->set_u1(0.9998);
    c->mutable_orient()->set_u2(-0.0101);
    c->mutable_orient()->set_u3(0.0087);
    benchmark::DoNotOptimize(s.SerializeToArray(out.data(), static_cast<int>(out.size())));
  }
}
BENCHMARK(CodecEgmSensorLibprotobuf);

void CodecRsiRobot(benchmark::State& state) {
  const std::string xml =
      "<Rob Type=\"KUKA\"><RIst X=\"512.3457\" Y=\"-20.5000\" Z=\"430.2500\" A=\"-178.1234\" "
      "B=\"1.2345\" C=\"179.8765\" /><RSol X=\"512.3457\" Y=\"-20.5000\" Z=\"430.2500\" "
      "A=\"-178.1234\" B=\"1.2345\" C=\"179.8765\" /><Delay D=\"0\" /><IPOC>4294968296</IPOC></Rob>";
  rsi::RobotMessage m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rsi::parse_robot_message(xml, m));
    benchmark::DoNotOptimize(m.rist[0]);
  }
}
BENCHMARK(CodecRsiRobot);

void CodecRsiSensor(benchmark::State& state) {
  const rsi::Ipoc ipoc = rsi::Ipoc::from_value(4294968296ull);
  rsi::SenFormat format;
  format.stop_tag = "Stop";
  const rsi::Cartesian correction{12.3456, -0.5, 0.25, 0.1234, -0.0101, 0.0087};
  std::array<char, 512> out{};
  for (auto _ : state) benchmark::DoNotOptimize(rsi::encode_sensor_message(format, correction, false, ipoc, out));
}
BENCHMARK(CodecRsiSensor);

}  // namespace
