#include "loadcomp/sim/robot.hpp"

#include <cmath>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {

void RobotParams::validate() const {
  require_positive(bandwidth, "bandwidth");
  require_pose(flange_to_sensor, "flange_to_sensor");
  require(std::isfinite(position_noise) && position_noise >= 0.0, "position_noise",
                "must be non-negative");
  require(std::isfinite(rotation_noise) && rotation_noise >= 0.0, "rotation_noise",
                "must be non-negative");
  require(std::isfinite(position_resolution) && position_resolution >= 0.0,
                "position_resolution", "must be non-negative");
  require(std::isfinite(quaternion_resolution) && quaternion_resolution >= 0.0,
                "quaternion_resolution", "must be non-negative");
}

Robot::Robot(const Params& params)
    : params_(validated(params)),
      lambda_(2.0 * M_PI * params.bandwidth),
      rng_(params.seed) {
  reset(Pose{});
}

void Robot::reset(const Pose& base_sensor) {
  motion_ = trajectory::TrajectoryPoint{};
  motion_.p_base = base_sensor.p;
  motion_.q_base = base_sensor.q.normalized();
  ref_ = {motion_.p_base, motion_.q_base};
}

void Robot::set_motion(const trajectory::TrajectoryPoint& base_sensor) {
  motion_ = base_sensor;
  ref_ = {motion_.p_base, motion_.q_base};
}

void Robot::step(const Pose& base_sensor_ref, double dt) {
  const double l = lambda_;
  const double decay = std::exp(-l * dt);
  // Position, per axis: e = p − r with r(τ) = r0 + ṙτ solves ë + 2λė + λ²e = −2λṙ, so
  // e = e_p + (A + Bτ)e^{−λτ}, e_p = −2ṙ/λ, A = e0 − e_p, B = ė0 + λA.
  const Eigen::Vector3d r_dot = (base_sensor_ref.p - ref_.p) / dt;
  const Eigen::Vector3d e0 = motion_.p_base - ref_.p;
  const Eigen::Vector3d e_dot0 = motion_.v_base - r_dot;
  const Eigen::Vector3d e_p = -2.0 * r_dot / l;
  const Eigen::Vector3d A = e0 - e_p;
  const Eigen::Vector3d B = e_dot0 + l * A;
  motion_.p_base = base_sensor_ref.p + e_p + (A + B * dt) * decay;
  motion_.v_base = r_dot + (e_dot0 - l * dt * B) * decay;
  motion_.a_base = (-l * B - l * e_dot0 + l * l * dt * B) * decay;

  // Orientation: ω̇ from the state at the start, held over the step.
  const Eigen::Quaterniond q_ref_end = math::same_hemisphere(base_sensor_ref.q, motion_.q_base);
  const Eigen::Vector3d e = math::rotation_vector(motion_.q_base.conjugate() * ref_.q);
  const Eigen::Vector3d domega = l * l * e - 2.0 * l * motion_.omega_body;
  motion_.q_base = math::integrate(motion_.q_base, motion_.omega_body, domega, dt);
  motion_.omega_body += domega * dt;
  const Eigen::Vector3d e_end = math::rotation_vector(motion_.q_base.conjugate() * q_ref_end);
  motion_.domega_body = l * l * e_end - 2.0 * l * motion_.omega_body;

  motion_.t += dt;
  ref_ = {base_sensor_ref.p, q_ref_end};
}

Pose Robot::flange() const {
  const Pose& fs = params_.flange_to_sensor;
  Pose f;
  f.q = (motion_.q_base * fs.q.conjugate()).normalized();
  f.p = motion_.p_base - f.q * fs.p;
  return f;
}

estimation::FlangePoseSample Robot::measure(double t) {
  const Pose f = flange();
  estimation::FlangePoseSample s;
  s.t = t;
  const Eigen::Vector3d n_p = rng_.normal_vector<3>();
  const Eigen::Vector3d n_q = rng_.normal_vector<3>();
  s.p_base_flange = f.p + params_.position_noise * n_p;
  Eigen::Quaterniond q = f.q * math::exp_pure(0.5 * params_.rotation_noise * n_q);
  if (params_.position_resolution > 0.0)
    s.p_base_flange = (s.p_base_flange / params_.position_resolution).array().round().matrix() *
                      params_.position_resolution;
  if (params_.quaternion_resolution > 0.0) {
    Eigen::Vector4d c = q.coeffs() / params_.quaternion_resolution;
    q.coeffs() = c.array().round().matrix() * params_.quaternion_resolution;
    q.normalize();
  }
  bool negative = false;
  switch (params_.quaternion_sign) {
    case QuaternionSign::kPositive: negative = false; break;
    case QuaternionSign::kNegative: negative = true; break;
    case QuaternionSign::kAlternating: negative = (flip_ = !flip_); break;
    case QuaternionSign::kRandom: negative = (rng_.bits() & 1u) != 0; break;
  }
  if ((q.w() < 0.0) != negative) q.coeffs() = -q.coeffs();
  s.q_base_flange = q;
  return s;
}

}  // namespace loadcomp::sim
