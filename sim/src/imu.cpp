#include "loadcomp/sim/imu.hpp"

#include <cmath>
#include <limits>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {
namespace {

/// A noise or random-walk density: finite and non-negative.
void require_density(double value, const char* field) {
  require_finite(value, field);
  require(value >= 0.0, field, "must be non-negative");
}

}  // namespace

void ImuParams::validate() const {
  require_unit(q_sensor_imu, "q_sensor_imu");
  require_finite(p_sensor_imu, "p_sensor_imu");
  require_positive(rate, "rate");
  require_density(gyro_noise_density, "gyro_noise_density");
  require_density(accel_noise_density, "accel_noise_density");
  require_finite(gyro_bias, "gyro_bias");
  require_finite(accel_bias, "accel_bias");
  require_density(gyro_bias_walk, "gyro_bias_walk");
  require_density(accel_bias_walk, "accel_bias_walk");
}

Imu::Imu(const Params& params, const Eigen::Vector3d& g_base)
    : params_(validated(params)),
      g_base_(g_base),
      q_imu_sensor_(params.q_sensor_imu.normalized().conjugate()),
      gyro_std_(params.gyro_noise_density * std::sqrt(0.5 * params.rate)),
      accel_std_(params.accel_noise_density * std::sqrt(0.5 * params.rate)),
      gyro_walk_std_(params.gyro_bias_walk / std::sqrt(params.rate)),
      accel_walk_std_(params.accel_bias_walk / std::sqrt(params.rate)),
      rng_(params.seed),
      gyro_bias_(params.gyro_bias),
      accel_bias_(params.accel_bias) {
  require_finite(g_base, "g_base");
}

ImuSample Imu::ideal(const trajectory::TrajectoryPoint& sensor) const noexcept {
  const Eigen::Quaterniond q_base_sensor = sensor.q_base.normalized();
  const Eigen::Vector3d& r = params_.p_sensor_imu;
  const Eigen::Vector3d& w = sensor.omega_body;
  const Eigen::Vector3d a_imu_base =
      sensor.a_base + q_base_sensor * (sensor.domega_body.cross(r) + w.cross(w.cross(r)));
  ImuSample s;
  s.t = sensor.t;
  s.gyro_imu = q_imu_sensor_ * w;
  s.specific_force_imu = q_imu_sensor_ * (q_base_sensor.conjugate() * (a_imu_base - g_base_));
  return s;
}

std::int64_t Imu::tick(double t) const noexcept {
  // A query at k/rate computed in floating point may fall a few ulps short of tick k.
  const double k = std::floor(t * params_.rate + 1e-6);
  if (!(k >= 0.0)) return -1;
  return k < 9e18 ? static_cast<std::int64_t>(k) : std::numeric_limits<std::int64_t>::max();
}

void Imu::draw(Eigen::Vector3d& n_gyro, Eigen::Vector3d& n_accel) noexcept {
  n_gyro = rng_.normal_vector<3>();
  n_accel = rng_.normal_vector<3>();
  gyro_bias_ += gyro_walk_std_ * rng_.normal_vector<3>();
  accel_bias_ += accel_walk_std_ * rng_.normal_vector<3>();
}

void Imu::measure(std::int64_t k, const trajectory::TrajectoryPoint& sensor) noexcept {
  Eigen::Vector3d n_gyro, n_accel;
  for (; next_tick_ < k; ++next_tick_) draw(n_gyro, n_accel);
  const Eigen::Vector3d b_gyro = gyro_bias_, b_accel = accel_bias_;
  draw(n_gyro, n_accel);
  sample_ = ideal(sensor);
  sample_.t = static_cast<double>(k) / params_.rate;
  sample_.gyro_imu += b_gyro + gyro_std_ * n_gyro;
  sample_.specific_force_imu += b_accel + accel_std_ * n_accel;
  next_tick_ = k + 1;
}

}  // namespace loadcomp::sim
