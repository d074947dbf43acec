#include "loadcomp/estimation/imu_fusion.hpp"

#include <cmath>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::estimation {
namespace {

void validate_channel(const ImuChannelParams& c, const std::string& name) {
  require_positive(c.noise_density, name + ".noise_density");
  require_positive(c.bias_std, name + ".bias_std");
  require_positive(c.bias_walk, name + ".bias_walk");
}

/// One scalar Kalman step per axis of a random-walk bias b measured by y = b + e, var(e) = R.
void bias_step(Eigen::Vector3d& b, Eigen::Vector3d& P, const Eigen::Vector3d& y,
               const Eigen::Vector3d& R, double walk, double dt) noexcept {
  P.array() += walk * walk * dt;
  const Eigen::Vector3d K = P.cwiseQuotient(P + R);
  b += K.cwiseProduct(y - b);
  P = (Eigen::Vector3d::Ones() - K).cwiseProduct(P);
}

}  // namespace

void ImuFusionParams::validate() const {
  require_pose(sensor_to_imu, "imu.sensor_to_imu");
  require_positive(rate, "imu.rate");
  require_positive(max_age, "imu.max_age");
  require_finite(g_base, "imu.g_base");
  validate_channel(gyro, "imu.gyro");
  validate_channel(accel, "imu.accel");
}

ImuFusion::ImuFusion(const Params& params)
    : params_(validated(params)),
      R_sensor_imu_(params.sensor_to_imu.q.normalized().toRotationMatrix()),
      var_gyro_(params.gyro.noise_density * params.gyro.noise_density * params.rate / 2.0),
      var_accel_(params.accel.noise_density * params.accel.noise_density * params.rate / 2.0) {
  reset();
}

void ImuFusion::reset() noexcept {
  clear();
  have_sample_ = false;
  b_gyro_.setZero();
  b_accel_.setZero();
  P_gyro_.setConstant(params_.gyro.bias_std * params_.gyro.bias_std);
  P_accel_.setConstant(params_.accel.bias_std * params_.accel.bias_std);
}

Status ImuFusion::add(const ImuSample& sample) noexcept {
  if (!sample.all_finite()) return Status::kNonFinite;
  if (have_sample_ && !(sample.t > t_last_)) return Status::kTimeNotIncreasing;
  sum_.t += sample.t;
  sum_.omega += R_sensor_imu_ * sample.gyro_imu;
  sum_.force += R_sensor_imu_ * sample.specific_force_imu;
  ++sum_.n;
  have_sample_ = true;
  t_last_ = sample.t;
  return Status::kOk;
}

bool ImuFusion::take(double t, ImuMeasurement& out) noexcept {
  const Sum s = sum_;
  clear();
  if (s.n == 0) return false;
  const double n = s.n;
  if (!(t - s.t / n <= params_.max_age)) return false;
  out.t = s.t / n;
  out.samples = s.n;
  out.omega_sensor = s.omega / n;
  out.specific_force_sensor = s.force / n;
  out.omega_variance = var_gyro_ / n;
  out.force_variance = var_accel_ / n;
  return true;
}

void ImuFusion::update_biases(const Eigen::Vector3d& y_gyro, const Eigen::Vector3d& var_gyro,
                              const Eigen::Vector3d& y_accel, const Eigen::Vector3d& var_accel,
                              double dt) noexcept {
  bias_step(b_gyro_, P_gyro_, y_gyro, var_gyro, params_.gyro.bias_walk, dt);
  bias_step(b_accel_, P_accel_, y_accel, var_accel, params_.accel.bias_walk, dt);
}

}  // namespace loadcomp::estimation
