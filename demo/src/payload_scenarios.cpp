#include "loadcomp/demo/payload_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::demo::scenarios {

Payload light() {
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

Payload heavy() {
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

sim::ClosedLoopParams loop_params(const Payload& payload, const contact::ContactEstimatorParams& chain,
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

sim::ClosedLoop free_motion(const Payload& payload, const contact::ContactEstimatorParams& chain,
                            std::uint64_t seed,
                            const estimation::PoseDifferentiatorParams& differentiator) {
  sim::ClosedLoopParams p = loop_params(payload, chain, seed);
  p.pipeline.differentiator = differentiator;
  p.mode = sim::LoopMode::kOpen;
  p.duration = 100.0;
  p.script_delay = 1.0;
  return sim::ClosedLoop(p, std::make_shared<trajectory::MinimumJerkTrajectory>(
                                trajectory::MinimumJerkTrajectory::standard()));
}

sim::ClosedLoopParams hand_guiding_params(const Payload& payload,
                                          const contact::ContactEstimatorParams& chain,
                                          std::uint64_t seed,
                                          const estimation::PoseDifferentiatorParams& differentiator) {
  sim::ClosedLoopParams p = loop_params(payload, chain, seed);
  p.pipeline.differentiator = differentiator;
  p.duration = payload.duration;
  p.human.pushes = payload.pushes;
  p.human.impacts = payload.impacts;
  return p;
}

sim::ClosedLoop hand_guiding(const Payload& payload, const contact::ContactEstimatorParams& chain,
                             std::uint64_t seed,
                             const estimation::PoseDifferentiatorParams& differentiator) {
  return sim::ClosedLoop(hand_guiding_params(payload, chain, seed, differentiator));
}

void score_free_motion(const std::vector<sim::StepRecord>& log, Scores& s) {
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

void score_hand_guiding(const std::vector<sim::StepRecord>& log, const Payload& payload,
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
  Eigen::Vector3d residual2 = Eigen::Vector3d::Zero();
  int residuals = 0;
  for (const sim::StepRecord& r : log) {
    if (!r.contact.offset_ready) continue;
    if (r.t >= 1.5) {
      residual2 += (r.contact.contact.head<3>() - r.human.head<3>()).cwiseAbs2();
      ++residuals;
    }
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
  s.hand_guiding_residual = residuals > 0 ? std::sqrt(residual2.maxCoeff() / residuals) : 0.0;
}

bool refused(const std::vector<sim::StepRecord>& log) {
  for (const sim::StepRecord& r : log)
    if (r.contact.offset_ready) return false;
  return true;
}

Scores evaluate(const Payload& payload, const contact::ContactEstimatorParams& chain,
                const estimation::PoseDifferentiatorParams& differentiator) {
  Scores s;
  sim::ClosedLoop fm = free_motion(payload, chain, 0, differentiator);
  const std::vector<sim::StepRecord>& fm_log = fm.run();
  score_free_motion(fm_log, s);
  sim::ClosedLoop hg = hand_guiding(payload, chain, 0, differentiator);
  const std::vector<sim::StepRecord>& hg_log = hg.run();
  score_hand_guiding(hg_log, payload, s);
  s.offset_refused = refused(fm_log) || refused(hg_log);
  return s;
}

void print_header() {
  std::printf("| chain | payload | free RMS f / τ | free peak f / τ | free-motion FP | detection | "
              "delay mean / max | hand-guiding FP | impact: filtered / human |\n"
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

void print_row(const std::string& chain, const Payload& payload, const Scores& s) {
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

}  // namespace loadcomp::demo::scenarios
