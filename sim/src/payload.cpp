#include "loadcomp/sim/payload.hpp"

#include <cmath>

#include <Eigen/LU>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {

void CompliantMountParams::validate() const {
  require_positive(frequency, "mount.frequency");
  require_positive(rotational_frequency, "mount.rotational_frequency");
  require(std::isfinite(damping_ratio) && damping_ratio >= 0.0, "mount.damping_ratio",
                "must be non-negative");
}

Payload::Payload(const load::InertialParameters& load, const CompliantMountParams& mount,
                 const Eigen::Vector3d& g_base)
    : body_(RigidBody::of(validated(load, "load"))), mount_(validated(mount)), g_base_(g_base) {
  require_finite(g_base, "g_base");
  // M's columns: the wrench for unit a and ω̇ with ω = 0, g = 0 (it is linear in them).
  Matrix6d M;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    M.col(j) = newton_euler_wrench(body_, Eigen::Vector3d::Unit(j), zero, zero, zero);
    M.col(3 + j) = newton_euler_wrench(body_, zero, zero, Eigen::Vector3d::Unit(j), zero);
  }
  M_inv_ = M.inverse();
  const double m = body_.mass;
  const Eigen::Vector3d I = M.bottomRightCorner<3, 3>().diagonal();  // about the sensor origin
  const double wt = 2.0 * M_PI * mount_.frequency, wr = 2.0 * M_PI * mount_.rotational_frequency;
  for (int i = 0; i < 3; ++i) {
    k_(i) = m * wt * wt;
    d_(i) = 2.0 * mount_.damping_ratio * m * wt;
    k_(3 + i) = I(i) * wr * wr;
    d_(3 + i) = 2.0 * mount_.damping_ratio * I(i) * wr;
  }
}

Eigen::Vector3d Payload::deflection() const {
  return sensor_.q_base.conjugate() * (p_L_ - sensor_.p_base);
}

Eigen::Vector3d Payload::angular_deflection() const {
  return math::rotation_vector(sensor_.q_base.conjugate() * q_L_);
}

Vector6d Payload::spring_wrench(const trajectory::TrajectoryPoint& s) const {
  const Eigen::Quaterniond q_S_inv = s.q_base.conjugate();
  const Eigen::Vector3d dp = q_S_inv * (p_L_ - s.p_base);
  const Eigen::Vector3d dv = q_S_inv * (v_L_ - s.v_base) - s.omega_body.cross(dp);
  const Eigen::Quaterniond q_SL = q_S_inv * q_L_;
  const Eigen::Vector3d dth = math::rotation_vector(q_SL);
  const Eigen::Vector3d dw = q_SL * omega_L_ - s.omega_body;
  Vector6d w;
  w.head<3>() = -k_.head<3>().cwiseProduct(dp) - d_.head<3>().cwiseProduct(dv);
  w.tail<3>() = -k_.tail<3>().cwiseProduct(dth) - d_.tail<3>().cwiseProduct(dw);
  return w;
}

Vector6d Payload::load_to_sensor(const Vector6d& w_load) const {
  if (!mount_.enabled) return w_load;
  const Eigen::Quaterniond q_SL = sensor_.q_base.conjugate() * q_L_;
  Vector6d w;
  w.head<3>() = q_SL * w_load.head<3>();
  w.tail<3>() = q_SL * w_load.tail<3>() + deflection().cross(w.head<3>());
  return w;
}

void Payload::reset(const trajectory::TrajectoryPoint& sensor) {
  sensor_ = sensor;
  env_.setZero();
  p_L_ = sensor.p_base;
  q_L_ = sensor.q_base;
  v_L_ = sensor.v_base;
  omega_L_ = sensor.omega_body;
  if (mount_.enabled) {
    // Static deflection: the spring holds the load against gravity, K·δ = −F_nc(rest), iterated
    // because the gravity direction in L axes depends on δθ.
    for (int it = 0; it < 4; ++it) {
      const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
      const Vector6d w_load =  // on L, L axes
          newton_euler_wrench(body_, zero, zero, zero, q_L_.conjugate() * g_base_);
      const Eigen::Quaterniond q_SL = sensor.q_base.conjugate() * q_L_;
      const Vector6d w_S = (Vector6d() << q_SL * w_load.head<3>(), q_SL * w_load.tail<3>()).finished();
      const Vector6d delta = -w_S.cwiseQuotient(k_);
      p_L_ = sensor.p_base + sensor.q_base * delta.head<3>();
      q_L_ = sensor.q_base * math::exp_pure(0.5 * delta.tail<3>());
    }
  }
  advance(sensor, Vector6d::Zero(), 0.0);
}

void Payload::advance(const trajectory::TrajectoryPoint& sensor, const Vector6d& env_load, double h) {
  if (!mount_.enabled) {
    sensor_ = sensor;
    p_L_ = sensor.p_base;
    q_L_ = sensor.q_base;
    const Eigen::Quaterniond q_sensor_base = sensor.q_base.normalized().conjugate();
    sensor_on_load_ = newton_euler_wrench(body_, q_sensor_base * sensor.a_base, sensor.omega_body,
                                          sensor.domega_body, q_sensor_base * g_base_) -
                      env_load;
    return;
  }
  if (h > 0.0) {
    // Accelerations from the state and the sensor motion at the start of the step.
    const Vector6d spring_S = spring_wrench(sensor_);
    const Eigen::Quaterniond q_LS = q_L_.conjugate() * sensor_.q_base;
    Vector6d w;
    w << q_LS * spring_S.head<3>(), q_LS * spring_S.tail<3>();
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    w += env_load - newton_euler_wrench(body_, zero, omega_L_, zero, q_L_.conjugate() * g_base_);
    const Vector6d acc = M_inv_ * w;  // [a_L in L axes; ω̇_L]
    v_L_ += (q_L_ * acc.head<3>()) * h;
    p_L_ += v_L_ * h;
    q_L_ = math::integrate(q_L_, omega_L_, acc.tail<3>(), h);
    omega_L_ += acc.tail<3>() * h;
  }
  sensor_ = sensor;
  const Vector6d f = spring_wrench(sensor_);
  sensor_on_load_.head<3>() = f.head<3>();
  sensor_on_load_.tail<3>() = f.tail<3>() + deflection().cross(f.head<3>());
}

}  // namespace loadcomp::sim
