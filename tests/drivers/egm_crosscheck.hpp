#pragma once
/// @file The EGM codec's reading of a datagram against libprotobuf's, field by field (used by
/// tests/drivers/egm_protocol_test.cpp and fuzz/egm_robot_message_fuzzer.cpp).

#include <cstddef>

#include "egm.pb.h"
#include "loadcomp/drivers/egm_protocol.hpp"

namespace loadcomp::drivers::egm::crosscheck {

inline bool same_values(const Values& v, const google::protobuf::RepeatedField<double>& p, bool present) {
  if (v.present != present || v.count != static_cast<std::size_t>(p.size())) return false;
  for (int i = 0; i < p.size(); ++i)
    if (!(v.value[static_cast<std::size_t>(i)] == p[i] ||
          (v.value[static_cast<std::size_t>(i)] != v.value[static_cast<std::size_t>(i)] && p[i] != p[i])))
      return false;
  return true;
}

/// Equal doubles, NaN equal to NaN (the bytes may carry any double).
inline bool same(double a, double b) { return a == b || (a != a && b != b); }

template <typename Message>
bool same_vector3(const Vector3& v, bool present, const Message& m) {
  return v.present == present &&
         (!present || (same(v.value[0], m.x()) && same(v.value[1], m.y()) && same(v.value[2], m.z())));
}

/// nullptr when `a` (the codec) and `b` (libprotobuf) read the same, else the first field that
/// differs.
template <typename Message>
const char* position_difference(const Position& a, const Message& b, bool present) {
  if (a.present != present) return "position present";
  if (!same_values(a.joints, b.joints().joints(), b.has_joints())) return "joints";
  if (!same_values(a.external_joints, b.externaljoints().joints(), b.has_externaljoints()))
    return "externalJoints";
  const auto& c = b.cartesian();
  if (a.cartesian.present != b.has_cartesian()) return "cartesian present";
  if (!same_vector3(a.cartesian.pos, c.has_pos(), c.pos())) return "cartesian.pos";
  if (!same_vector3(a.cartesian.euler, c.has_euler(), c.euler())) return "cartesian.euler";
  const auto& q = a.cartesian.orient;
  if (q.present != c.has_orient() ||
      (q.present && !(same(q.value[0], c.orient().u0()) && same(q.value[1], c.orient().u1()) &&
                      same(q.value[2], c.orient().u2()) && same(q.value[3], c.orient().u3()))))
    return "cartesian.orient";
  if (a.time.present != b.has_time() || a.time.sec != b.time().sec() || a.time.usec != b.time().usec())
    return "time";
  return nullptr;
}

inline const char* first_difference(const RobotMessage& a, const abb::egm::EgmRobot& b) {
  const auto& h = b.header();
  if (a.header.present != b.has_header() || a.header.has_seqno != h.has_seqno() ||
      a.header.seqno != h.seqno() || a.header.has_tm != h.has_tm() || a.header.tm != h.tm() ||
      a.header.has_mtype != h.has_mtype() || static_cast<int>(a.header.mtype) != static_cast<int>(h.mtype()))
    return "header";
  if (const char* d = position_difference(a.feedback, b.feedback(), b.has_feedback())) return d;
  if (const char* d = position_difference(a.planned, b.planned(), b.has_planned())) return d;
  if (a.motor_state.present != b.has_motorstate() ||
      static_cast<int>(a.motor_state.state) != static_cast<int>(b.motorstate().state()))
    return "motorState";
  if (a.mci_state.present != b.has_mcistate() ||
      static_cast<int>(a.mci_state.state) != static_cast<int>(b.mcistate().state()))
    return "mciState";
  if (a.rapid_exec_state.present != b.has_rapidexecstate() ||
      static_cast<int>(a.rapid_exec_state.state) != static_cast<int>(b.rapidexecstate().state()))
    return "rapidExecState";
  if (a.has_mci_convergence_met != b.has_mciconvergencemet() ||
      a.mci_convergence_met != b.mciconvergencemet())
    return "mciConvergenceMet";
  if (!same_values(a.test_signals, b.testsignals().signals(), b.has_testsignals())) return "testSignals";
  if (!same_values(a.measured_force, b.measuredforce().force(), b.has_measuredforce()))
    return "measuredForce";
  if (a.has_utilization_rate != b.has_utilizationrate() || !same(a.utilization_rate, b.utilizationrate()))
    return "utilizationRate";
  return nullptr;
}

}  // namespace loadcomp::drivers::egm::crosscheck
