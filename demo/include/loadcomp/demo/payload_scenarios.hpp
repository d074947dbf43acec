#pragma once
/// @file The payloads of the contact-detection experiments and their scores: the paper's 1 kg
/// cylinder and a 25 kg payload on a large sensor, in the paper's free-motion test (open loop)
/// and in hand guiding (closed loop, pushes and impacts), scored on what the admittance
/// controller receives. Used by the demo's heavy-payload section and by the contact tests.

#include <cstdint>
#include <string>
#include <vector>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/sim/closed_loop.hpp"

namespace loadcomp::demo::scenarios {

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
Payload light();

/// 25 kg, its centre of mass 15 cm out along the sensor's z (a solid cylinder 30 cm across and
/// 20 cm long on a 5 cm adapter), on a large sensor (±2500 N, ±400 N·m; σ 0.2 N, 0.01 N·m),
/// pushed 10–30 N and knocked with 40 N for 15 ms.
Payload heavy();

/// The common part of both runs: the payload, its sensor, the chain under test (its load,
/// gravity, reading sign, range and sample rate are set by ClosedLoop), the paper's 2 %
/// parameter error and pose noise (RobotParams' defaults: 10 µm, 1e-5 rad). seed ≠ 0 redraws
/// the robot's and the sensor's noise and the parameter error.
sim::ClosedLoopParams loop_params(const Payload& payload, const contact::ContactEstimatorParams& chain,
                                  std::uint64_t seed);

/// The paper's free-motion test: open loop along MinimumJerkTrajectory::standard() (1 m/s,
/// 3 m/s², rotations up to 90°) after 1 s at rest, no contact, with this differentiator.
sim::ClosedLoop free_motion(const Payload& payload, const contact::ContactEstimatorParams& chain,
                            std::uint64_t seed = 0,
                            const estimation::PoseDifferentiatorParams& differentiator = {});

/// Hand guiding in closed loop: the payload's pushes and impacts, with this differentiator.
sim::ClosedLoopParams hand_guiding_params(const Payload& payload,
                                          const contact::ContactEstimatorParams& chain,
                                          std::uint64_t seed = 0,
                                          const estimation::PoseDifferentiatorParams& differentiator = {});
/// sim::ClosedLoop(hand_guiding_params(…)).
sim::ClosedLoop hand_guiding(const Payload& payload, const contact::ContactEstimatorParams& chain,
                             std::uint64_t seed = 0,
                             const estimation::PoseDifferentiatorParams& differentiator = {});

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
  /// N, RMS of the raw contact force − the true human force after 1.5 s of hand guiding (worst
  /// axis)
  double hand_guiding_residual = 0.0;
  int undetected_pushes = 0;
  bool offset_refused = false;   ///< a rest window was refused in either run
};

/// The free-motion scores of `log`.
void score_free_motion(const std::vector<sim::StepRecord>& log, Scores& s);
/// The hand-guiding scores of `log` for the payload's pushes and impacts.
void score_hand_guiding(const std::vector<sim::StepRecord>& log, const Payload& payload, Scores& s);
/// True when no step of `log` had the offset (the rest window was refused throughout).
bool refused(const std::vector<sim::StepRecord>& log);

/// Both runs for one payload, chain and differentiator.
Scores evaluate(const Payload& payload, const contact::ContactEstimatorParams& chain,
                const estimation::PoseDifferentiatorParams& differentiator = {});

/// The markdown table of scores: its header, then one row per payload and chain.
void print_header();
void print_row(const std::string& chain, const Payload& payload, const Scores& s);

}  // namespace loadcomp::demo::scenarios
