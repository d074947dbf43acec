// Uses the installed loadcomp: parses a configuration, then
//  1. differentiates a flange pose that translates at constant velocity and turns at constant
//     rate, and checks the estimated velocities;
//  2. runs the whole pipeline (differentiator → contact estimator → admittance controller) on a
//     robot that follows its reference, with the F/T reading of the configured load at rest and a
//     10 N push along x from 1 s to 3 s, and checks that the reference moved along the push.
// Exits 0 when both hold.
//   app [config.yaml]   (default: the inline configuration below)
#include <cmath>
#include <cstdio>
#include <exception>

#include <Eigen/Geometry>

#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/io/config.hpp"
#include "loadcomp/load/compensation.hpp"

namespace {

constexpr char kConfig[] = R"(
rate: 500
flange_to_sensor:
  translation: [0.0, 0.0, 0.05]   # m, sensor 5 cm along the flange z axis
differentiator:
  max_dt: 0.1
)";

bool differentiate(const loadcomp::io::Config& config) {
  loadcomp::estimation::PoseDifferentiator differentiator(config.differentiator);
  const Eigen::Vector3d v_base_flange(0.1, -0.2, 0.05);  // m/s
  const double omega_z = 0.3;                             // rad/s about base (and sensor) z
  const double dt = config.differentiator.nominal_dt;
  for (int k = 0; k <= 1000; ++k) {
    loadcomp::estimation::FlangePoseSample sample;
    sample.t = k * dt;
    sample.p_base_flange = v_base_flange * sample.t;
    sample.q_base_flange = Eigen::AngleAxisd(omega_z * sample.t, Eigen::Vector3d::UnitZ());
    if (!loadcomp::accepted(differentiator.update(sample))) {
      std::fprintf(stderr, "sample %d rejected\n", k);
      return false;
    }
  }
  // The sensor sits on the flange z axis, which is the rotation axis: same linear velocity.
  const loadcomp::estimation::PoseDerivatives& estimate = differentiator.estimate();
  const double v_error = (estimate.v_base_sensor - v_base_flange).norm();
  const double omega_error = (estimate.omega_sensor - omega_z * Eigen::Vector3d::UnitZ()).norm();
  std::printf("velocity error %.3g m/s, angular velocity error %.3g rad/s\n", v_error,
              omega_error);
  return v_error < 1e-3 && omega_error < 1e-3;
}

bool guide_by_hand(const loadcomp::io::Config& config) {
  const loadcomp::control::PipelineParams params = config.pipeline_params();
  loadcomp::control::Pipeline pipeline(params);
  // The reading of the load at rest, sensor z up: s·F_nc + F_o; a push W on the load reads −s·W.
  const loadcomp::load::Compensation model(params.contact.compensation);
  const Eigen::Matrix3d R_base_sensor = params.differentiator.flange_to_sensor.q.toRotationMatrix();
  const loadcomp::Vector6d at_rest = model.expected_reading(model.non_contact(
      loadcomp::load::to_sensor_motion(R_base_sensor, Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                       params.contact.compensation.g_base)));
  loadcomp::Vector6d push = loadcomp::Vector6d::Zero();
  push(0) = 10.0;  // N along sensor (and base) x

  const double dt = 1.0 / config.rate;
  loadcomp::Pose flange;  // the robot follows the reference exactly
  Eigen::Vector3d p_start = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 4.0 / dt; ++k) {
    const double t = k * dt;
    const loadcomp::estimation::FlangePoseSample pose{t, flange.p, flange.q};
    loadcomp::control::WrenchSample reading{t, at_rest};
    if (t >= 1.0 && t < 3.0) reading.reading_sensor -= model.sign() * push;
    const loadcomp::control::PipelineOutput& out = pipeline.step(t, &pose, &reading);
    if (out.faults != loadcomp::control::kFaultNone) {
      std::fprintf(stderr, "fault 0x%x at t = %g s\n", out.faults, t);
      return false;
    }
    if (k == 0) p_start = out.base_flange_ref.p;
    flange = out.base_flange_ref;
  }
  const Eigen::Vector3d moved = flange.p - p_start;
  std::printf("hand guiding: a 10 N push along x for 2 s moved the reference by [%.3f, %.3f, "
              "%.3f] m\n", moved.x(), moved.y(), moved.z());
  return moved.x() > 0.1 && moved.tail<2>().norm() < 0.01 * moved.x();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const loadcomp::io::Config config = argc > 1 ? loadcomp::io::load_config(argv[1])
                                                 : loadcomp::io::parse_config(kConfig, "inline");
    const bool differentiated = differentiate(config);
    const bool guided = guide_by_hand(config);
    return differentiated && guided ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
