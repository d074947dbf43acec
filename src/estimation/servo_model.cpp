#include "loadcomp/estimation/servo_model.hpp"

#include <algorithm>
#include <cmath>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/estimation/so3.hpp"
#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::estimation {

void ServoModelParams::validate() const {
  require_positive(natural_frequency, "servo.natural_frequency");
  require_positive(damping_ratio, "servo.damping_ratio");
  require(std::isfinite(delay) && delay >= 0.0 && delay <= kMaxDelay, "servo.delay",
          "must be within [0, 0.1] s");
}

ServoModel::ServoModel(const Params& params)
    : params_(validated(params)), omega_n_(2.0 * M_PI * params.natural_frequency) {
  reset(0.0, Pose{});
}

void ServoModel::reset(double t, const Pose& base_sensor) noexcept {
  t_ = t;
  motion_ = ServoMotion{};
  motion_.p_base_sensor = base_sensor.p;
  motion_.q_base_sensor = base_sensor.q.normalized();
  head_ = 0;
  count_ = 1;
  newest_is_reset_ = true;
  ring_[0] = {t, {base_sensor.p, motion_.q_base_sensor}};
}

bool ServoModel::command(double t, const Pose& base_sensor_ref) noexcept {
  const Command& newest = at(0);
  if (t < newest.t) return false;
  // Each reference in the hemisphere of the one before, so that slerp takes the short way.
  const Command c{t, {base_sensor_ref.p, math::same_hemisphere(base_sensor_ref.q.normalized(),
                                                                newest.pose.q)}};
  if (t == newest.t && !newest_is_reset_) {
    ring_[head_] = c;
    update_accelerations();
    return true;
  }
  newest_is_reset_ = false;
  head_ = (head_ + 1) % kCapacity;
  ring_[head_] = c;
  count_ = std::min(count_ + 1, kCapacity);
  update_accelerations();
  return true;
}

Pose ServoModel::input(double t) const noexcept {
  const double s = t - params_.delay;
  std::size_t age = 0;
  while (age + 1 < count_ && at(age).t > s) ++age;
  const Command& sent = at(age);
  if (sent.t > s || age + 1 == count_) return sent.pose;  // before the oldest, or the oldest
  // Toward `sent` from the one before, over the interval between the two.
  const Command& before = at(age + 1);
  const double interval = sent.t - before.t;
  const double w = interval > 0.0 ? std::min(1.0, (s - sent.t) / interval) : 1.0;
  return {before.pose.p + w * (sent.pose.p - before.pose.p), before.pose.q.slerp(w, sent.pose.q)};
}

void ServoModel::update_accelerations() noexcept {
  const Pose u = input(t_);
  const double k = omega_n_ * omega_n_, c = 2.0 * params_.damping_ratio * omega_n_;
  motion_.a_base_sensor = k * (u.p - motion_.p_base_sensor) - c * motion_.v_base_sensor;
  motion_.domega_sensor =
      k * so3::log(motion_.q_base_sensor.conjugate() * u.q) - c * motion_.omega_sensor;
}

void ServoModel::advance(double t) noexcept {
  if (!(t > t_)) return;
  const double k = omega_n_ * omega_n_, c = 2.0 * params_.damping_ratio * omega_n_;
  const int n = std::max(1, static_cast<int>(std::ceil((t - t_) / kMaxSubstep - 1e-9)));
  const double h = (t - t_) / n;
  Eigen::Vector3d p = motion_.p_base_sensor, v = motion_.v_base_sensor, w = motion_.omega_sensor;
  Eigen::Quaterniond q = motion_.q_base_sensor;
  for (int i = 0; i < n; ++i) {
    const double t0 = t_ + i * h;
    const Pose u0 = input(t0), um = input(t0 + 0.5 * h), u1 = input(t0 + h);
    // Position: RK4 on (p, v).
    auto acc = [&](const Pose& u, const Eigen::Vector3d& pp, const Eigen::Vector3d& vv) {
      return Eigen::Vector3d(k * (u.p - pp) - c * vv);
    };
    const Eigen::Vector3d k1v = acc(u0, p, v), k1p = v;
    const Eigen::Vector3d k2v = acc(um, p + 0.5 * h * k1p, v + 0.5 * h * k1v), k2p = v + 0.5 * h * k1v;
    const Eigen::Vector3d k3v = acc(um, p + 0.5 * h * k2p, v + 0.5 * h * k2v), k3p = v + 0.5 * h * k2v;
    const Eigen::Vector3d k4v = acc(u1, p + h * k3p, v + h * k3v), k4p = v + h * k3v;
    p += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    // Orientation: RK4 on (φ, ω) about q, φ̇ = ω.
    auto dw = [&](const Pose& u, const Eigen::Vector3d& phi, const Eigen::Vector3d& ww) {
      return Eigen::Vector3d(k * so3::log((q * so3::exp(phi)).conjugate() * u.q) - c * ww);
    };
    const Eigen::Vector3d z = Eigen::Vector3d::Zero();
    const Eigen::Vector3d l1w = dw(u0, z, w), l1f = w;
    const Eigen::Vector3d l2w = dw(um, 0.5 * h * l1f, w + 0.5 * h * l1w), l2f = w + 0.5 * h * l1w;
    const Eigen::Vector3d l3w = dw(um, 0.5 * h * l2f, w + 0.5 * h * l2w), l3f = w + 0.5 * h * l2w;
    const Eigen::Vector3d l4w = dw(u1, h * l3f, w + h * l3w), l4f = w + h * l3w;
    q = (q * so3::exp(h / 6.0 * (l1f + 2.0 * l2f + 2.0 * l3f + l4f))).normalized();
    w += h / 6.0 * (l1w + 2.0 * l2w + 2.0 * l3w + l4w);
  }
  t_ = t;
  motion_.p_base_sensor = p;
  motion_.v_base_sensor = v;
  motion_.q_base_sensor = q;
  motion_.omega_sensor = w;
  update_accelerations();
}

}  // namespace loadcomp::estimation
