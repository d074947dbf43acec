#include "loadcomp/estimation/pose_differentiator.hpp"

#include <cmath>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::estimation {

void PoseDifferentiatorParams::validate() const {
  linear.validate();
  angular.validate();
  require_positive(nominal_dt, "nominal_dt");
  require_positive(max_dt, "max_dt");
  require(max_dt >= nominal_dt, "max_dt", "must be at least nominal_dt");
  require_pose(flange_to_sensor, "flange_to_sensor");
}

PoseDifferentiator::PoseDifferentiator(const Params& params)
    : params_(validated(params)),
      linear_(params.linear, params.nominal_dt),
      angular_(params.angular, params.nominal_dt) {
  params_.flange_to_sensor.q.normalize();
}

Status PoseDifferentiator::update(const FlangePoseSample& sample) noexcept {
  if (!std::isfinite(sample.t) || !sample.p_base_flange.allFinite() ||
      !sample.q_base_flange.coeffs().allFinite())
    return Status::kNonFinite;
  if (std::abs(sample.q_base_flange.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  if (initialized_ && !(sample.t > t_last_)) return Status::kTimeNotIncreasing;

  const Eigen::Quaterniond q_base_flange = sample.q_base_flange.normalized();
  const Eigen::Vector3d p_base_sensor =
      sample.p_base_flange + q_base_flange * params_.flange_to_sensor.p;
  const Eigen::Quaterniond q_base_sensor = q_base_flange * params_.flange_to_sensor.q;

  Status status = Status::kOk;
  const double dt = sample.t - t_last_;
  if (!initialized_ || dt > params_.max_dt) {
    linear_.initialize(p_base_sensor);
    angular_.initialize(q_base_sensor);
    initialized_ = true;
    status = Status::kInitialized;
  } else {
    linear_.update(p_base_sensor, dt);
    angular_.update(q_base_sensor, dt);
  }
  t_last_ = sample.t;
  publish(sample.t);
  return status;
}

void PoseDifferentiator::publish(double t) noexcept {
  PoseDerivatives& e = estimate_;
  e.t = t;
  e.p_base_sensor = linear_.position();
  e.q_base_sensor = angular_.orientation();
  e.v_base_sensor = linear_.velocity();
  e.a_base_sensor = linear_.acceleration();
  e.omega_sensor = angular_.omega();
  e.domega_sensor = angular_.domega();
  e.v_base_sensor_std = linear_.velocity_variance().cwiseSqrt();
  e.a_base_sensor_std = linear_.acceleration_variance().cwiseSqrt();
  const auto& P = angular_.covariance();
  e.omega_sensor_std = P.diagonal().segment<3>(QuaternionEkf::kOmega).cwiseSqrt();
  e.domega_sensor_std = P.diagonal().segment<3>(QuaternionEkf::kDomega).cwiseSqrt();
}

}  // namespace loadcomp::estimation
