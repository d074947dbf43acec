// Uses the installed loadcomp: parses a configuration, then differentiates a flange pose that
// translates at constant velocity and turns at constant rate. Exits 0 when the estimated
// velocities match the motion.
//   app [config.yaml]   (default: the inline configuration below)
#include <cmath>
#include <cstdio>
#include <exception>

#include <Eigen/Geometry>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/io/config.hpp"

namespace {

constexpr char kConfig[] = R"(
rate: 500
flange_to_sensor:
  translation: [0.0, 0.0, 0.05]   # m, sensor 5 cm along the flange z axis
differentiator:
  max_dt: 0.1
)";

}  // namespace

int main(int argc, char** argv) {
  try {
    const loadcomp::io::Config config = argc > 1 ? loadcomp::io::load_config(argv[1])
                                                 : loadcomp::io::parse_config(kConfig, "inline");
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
        return 1;
      }
    }
    // The sensor sits on the flange z axis, which is the rotation axis: same linear velocity.
    const loadcomp::estimation::PoseDerivatives& estimate = differentiator.estimate();
    const double v_error = (estimate.v_base_sensor - v_base_flange).norm();
    const double omega_error = (estimate.omega_sensor - omega_z * Eigen::Vector3d::UnitZ()).norm();
    std::printf("velocity error %.3g m/s, angular velocity error %.3g rad/s\n", v_error,
                omega_error);
    return v_error < 1e-3 && omega_error < 1e-3 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
