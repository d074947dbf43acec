#pragma once
// Simulated payloads and scores for the contact-detection tests: the paper's 1 kg cylinder and
// a 25 kg payload on a large sensor, in the paper's free-motion test (open loop) and in hand
// guiding (closed loop, pushes and impacts), scored on what the admittance controller receives.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/sim/closed_loop.hpp"
#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::contact::scenarios {

/// A payload, the sensor that carries it and what the operator does to it.
struct Payload {
  std::string name;
  load::InertialParameters load;
  sim::FtSensorParams sensor;
  std::vector<sim::Push> pushes;
  std::vector<sim::Impact> impacts;
  double duration = 0.0;  ///< s, of the hand-guiding run
};

/// The paper's cylinder on the ATI Mini45 (sim::ClosedLoop's defaults), pushed 6–12 N in four
/// directions (as sim/scenarios/hand_guiding.yaml) and knocked twice with 40 N for 15 ms.
inline Payload light() {
  Payload p;
  p.name = "1 kg";
  p.load = sim::aluminium_cylinder();
  p.sensor.offset << 1.5, -2.0, 3.0, 0.05, -0.03, 0.02;
  const double r = 0.0575, z = 0.038;
  p.pushes = {{1.0, 2.0, 0.3, {12, 0, 0}, {0, r, z}},
              {3.5, 2.0, 0.3, {0, -8, 0}, {r, 0, z}},
              {6.0, 1.5, 0.3, {0, 0, 6}, {0, 0, 0.056}},
              {8.0, 2.0, 0.4, {-6, 6, 0}, {0, 0, z}}};
  p.impacts = {{11.5, 0.015, {0, 40, 0}, {0, -r, z}}, {13.0, 0.015, {-40, 0, 0}, {r, 0, 0.02}}};
  p.duration = 14.5;
  return p;
}

/// 25 kg, its centre of mass 15 cm out along the sensor's z (a solid cylinder 30 cm across and
/// 20 cm long on a 5 cm adapter), on a large sensor (±2500 N, ±400 N·m; σ 0.2 N, 0.01 N·m),
/// pushed 10–30 N and knocked with 40 N for 15 ms.
inline Payload heavy() {
  Payload p;
  p.name = "25 kg";
  const double m = 25.0, radius = 0.15, height = 0.2;
  p.load = load::InertialParameters::from_com_inertia(
      m, Eigen::Vector3d(0, 0, 0.15), load::InertialParameters::solid_cylinder_inertia(m, radius, height));
  p.sensor.noise_std << 0.2, 0.2, 0.2, 0.01, 0.01, 0.01;
  p.sensor.range << 2500, 2500, 2500, 400, 400, 400;
  p.sensor.offset << 4.0, -3.0, 6.0, 0.2, -0.15, 0.1;
  const double z = 0.15;
  p.pushes = {{1.0, 2.5, 0.3, {30, 0, 0}, {0, radius, z}},
              {4.0, 2.5, 0.3, {0, -20, 0}, {radius, 0, z}},
              {7.0, 2.0, 0.3, {0, 0, 10}, {0, 0, 0.25}},
              {9.5, 2.5, 0.4, {-15, 15, 0}, {0, 0, z}}};
  p.impacts = {{13.0, 0.015, {0, 40, 0}, {0, -radius, z}},
               {14.5, 0.015, {-40, 0, 0}, {radius, 0, 0.1}}};
  p.duration = 16.0;
  return p;
}

/// The common part of both runs: the payload, its sensor, the chain under test (its load,
/// gravity, reading sign, range and sample rate are set by ClosedLoop), the paper's 2 %
/// parameter error and pose noise (RobotParams' defaults: 10 µm, 1e-5 rad). seed ≠ 0 redraws
/// the robot's and the sensor's noise and the parameter error.
inline sim::ClosedLoopParams loop_params(const Payload& payload, const ContactEstimatorParams& chain,
                                         std::uint64_t seed) {
  sim::ClosedLoopParams p;
  p.load = payload.load;
  p.sensor = payload.sensor;
  p.pipeline.contact = chain;
  if (seed != 0) {
    p.robot.seed = seed;
    p.sensor.seed = seed + 1;
    p.parameter_seed = seed + 2;
  }
  return p;
}

/// The paper's free-motion test: open loop along MinimumJerkTrajectory::standard() (1 m/s,
/// 3 m/s², rotations up to 90°) after 1 s at rest, no contact.
inline sim::ClosedLoop free_motion(const Payload& payload, const ContactEstimatorParams& chain,
                                   std::uint64_t seed = 0) {
  sim::ClosedLoopParams p = loop_params(payload, chain, seed);
  p.mode = sim::LoopMode::kOpen;
  p.duration = 100.0;
  p.script_delay = 1.0;
  return sim::ClosedLoop(p, std::make_shared<trajectory::MinimumJerkTrajectory>(
                                trajectory::MinimumJerkTrajectory::standard()));
}

/// Hand guiding in closed loop: the payload's pushes and impacts.
inline sim::ClosedLoop hand_guiding(const Payload& payload, const ContactEstimatorParams& chain,
                                    std::uint64_t seed = 0) {
  sim::ClosedLoopParams p = loop_params(payload, chain, seed);
  p.duration = payload.duration;
  p.human.pushes = payload.pushes;
  p.human.impacts = payload.impacts;
  return sim::ClosedLoop(p);
}

/// s after a push ends or an impact starts during which an output is not a false positive.
inline constexpr double kGuard = 0.6;

struct Scores {
  // Free motion, from t = 1.5 s (worst axis).
  double residual_rms_force = 0.0, residual_peak_force = 0.0;     ///< N, raw contact estimate
  double residual_rms_torque = 0.0, residual_peak_torque = 0.0;   ///< N·m
  int free_motion_false = 0;   ///< samples with a nonzero human output in free motion
  // Hand guiding.
  double detection_share = 0.0;  ///< push samples whose human force points along the push
  double delay_max = -1.0, delay_mean = -1.0;  ///< s, push start → first human force along it
  int hand_guiding_false = 0;    ///< nonzero human samples outside pushes and their guards
  double impact_leak = 0.0;      ///< N, largest ‖human force‖ within kGuard of an impact
  double impact_filtered = 0.0;  ///< N, largest ‖filtered force‖ there (before the dead-zone)
  int undetected_pushes = 0;
  bool offset_refused = false;   ///< a rest window was refused in either run
};

inline void score_free_motion(const std::vector<sim::StepRecord>& log, Scores& s) {
  Vector6d sum_sq = Vector6d::Zero(), peak = Vector6d::Zero();
  int n = 0;
  for (const sim::StepRecord& r : log) {
    if (!r.contact.offset_ready) continue;
    s.free_motion_false += r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    if (r.t < 1.5) continue;
    const Vector6d e = r.contact.contact - r.human;
    sum_sq += e.cwiseAbs2();
    peak = peak.cwiseMax(e.cwiseAbs());
    ++n;
  }
  const Vector6d rms = (sum_sq / std::max(n, 1)).cwiseSqrt();
  s.residual_rms_force = rms.head<3>().maxCoeff();
  s.residual_rms_torque = rms.tail<3>().maxCoeff();
  s.residual_peak_force = peak.head<3>().maxCoeff();
  s.residual_peak_torque = peak.tail<3>().maxCoeff();
}

inline void score_hand_guiding(const std::vector<sim::StepRecord>& log, const Payload& payload,
                               Scores& s) {
  int push_samples = 0, detected = 0;
  double delay_sum = 0.0;
  int delays = 0;
  for (const sim::Push& p : payload.pushes) {
    const Eigen::Vector3d u = p.force_base.normalized();
    double delay = -1.0;
    for (const sim::StepRecord& r : log) {
      if (r.t <= p.start || r.t >= p.start + p.duration) continue;
      ++push_samples;
      const Eigen::Vector3d input_base = r.truth.q_base * r.contact.human.head<3>();
      const bool along = input_base.dot(u) > 0.0;
      detected += along;
      if (along && delay < 0.0) delay = r.t - p.start;
    }
    if (delay < 0.0) {
      ++s.undetected_pushes;
      continue;
    }
    s.delay_max = std::max(s.delay_max, delay);
    delay_sum += delay;
    ++delays;
  }
  s.detection_share = push_samples > 0 ? static_cast<double>(detected) / push_samples : 0.0;
  s.delay_mean = delays > 0 ? delay_sum / delays : -1.0;
  for (const sim::StepRecord& r : log) {
    if (!r.contact.offset_ready) continue;
    const bool nonzero = r.contact.human.cwiseAbs().maxCoeff() > 0.0;
    bool guarded = false;
    for (const sim::Push& p : payload.pushes)
      guarded |= r.t > p.start && r.t < p.start + p.duration + kGuard;
    for (const sim::Impact& i : payload.impacts) {
      if (r.t <= i.time || r.t >= i.time + kGuard) continue;
      guarded = true;
      s.impact_leak = std::max(s.impact_leak, r.contact.human.head<3>().norm());
      s.impact_filtered = std::max(s.impact_filtered, r.contact.filtered.head<3>().norm());
    }
    s.hand_guiding_false += nonzero && !guarded;
  }
}

inline bool refused(const std::vector<sim::StepRecord>& log) {
  for (const sim::StepRecord& r : log)
    if (r.contact.offset_ready) return false;
  return true;
}

/// Both runs for one payload and chain.
inline Scores evaluate(const Payload& payload, const ContactEstimatorParams& chain) {
  Scores s;
  sim::ClosedLoop fm = free_motion(payload, chain);
  const std::vector<sim::StepRecord>& fm_log = fm.run();
  score_free_motion(fm_log, s);
  sim::ClosedLoop hg = hand_guiding(payload, chain);
  const std::vector<sim::StepRecord>& hg_log = hg.run();
  score_hand_guiding(hg_log, payload, s);
  s.offset_refused = refused(fm_log) || refused(hg_log);
  return s;
}

inline void print_header() {
  std::printf("| chain | payload | free RMS f / τ | free peak f / τ | free-motion FP | detection | "
              "delay mean / max | hand-guiding FP | impact: filtered / human |\n"
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

inline void print_row(const std::string& chain, const Payload& payload, const Scores& s) {
  std::printf("| %s | %s | %.3f N / %.4f N·m | %.2f N / %.3f N·m | %d | %.3f | %.0f / %.0f ms%s | %d | "
              "%.2f N / %.2f N |%s\n",
              chain.c_str(), payload.name.c_str(), s.residual_rms_force, s.residual_rms_torque,
              s.residual_peak_force, s.residual_peak_torque, s.free_motion_false, s.detection_share,
              1e3 * s.delay_mean, 1e3 * s.delay_max,
              s.undetected_pushes > 0 ? (" (" + std::to_string(s.undetected_pushes) + " missed)").c_str()
                                      : "",
              s.hand_guiding_false, s.impact_filtered, s.impact_leak,
              s.offset_refused ? " offset refused" : "");
}

}  // namespace loadcomp::contact::scenarios
