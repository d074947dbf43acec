#include "loadcomp/baseline/kdl_differentiator.hpp"

#include <cmath>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::baseline {
namespace {

KDL::Frame to_kdl(const Eigen::Quaterniond& q, const Eigen::Vector3d& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(q.x(), q.y(), q.z(), q.w()),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Eigen::Vector3d to_eigen(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

}  // namespace

void KdlDifferentiatorParams::validate() const {
  require_positive(max_dt, "max_dt");
  require_pose(flange_to_sensor, "flange_to_sensor");
}

KdlDifferentiator::KdlDifferentiator(const Params& params)
    : params_(validated(params)) {
  params_.flange_to_sensor.q.normalize();
  F_flange_sensor_ = to_kdl(params_.flange_to_sensor.q, params_.flange_to_sensor.p);
}

Status KdlDifferentiator::update(const estimation::FlangePoseSample& sample) noexcept {
  if (!std::isfinite(sample.t) || !sample.p_base_flange.allFinite() ||
      !sample.q_base_flange.coeffs().allFinite())
    return Status::kNonFinite;
  if (std::abs(sample.q_base_flange.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  if (initialized() && !(sample.t > t_last_)) return Status::kTimeNotIncreasing;

  const KDL::Frame F_base_sensor =
      to_kdl(sample.q_base_flange.normalized(), sample.p_base_flange) * F_flange_sensor_;
  const double dt = sample.t - t_last_;
  t_last_ = sample.t;
  estimate_.t = sample.t;

  if (!initialized() || dt > params_.max_dt) {
    F_base_sensor_last_ = F_base_sensor;
    rates_last_ = KDL::Twist::Zero();
    estimate_ = KdlDerivatives{};
    estimate_.t = sample.t;
    samples_ = 1;
    return Status::kInitialized;
  }

  // KDL::diff(Frame, Frame): translation and rotation axis·angle per Δt, both in base axes.
  const KDL::Twist twist_base = KDL::diff(F_base_sensor_last_, F_base_sensor, dt);
  const KDL::Twist rates(twist_base.vel, F_base_sensor_last_.M.Inverse(twist_base.rot));
  estimate_.v_base_sensor = to_eigen(rates.vel);
  estimate_.omega_sensor = to_eigen(rates.rot);
  if (samples_ >= 2) {
    const KDL::Twist drates = KDL::diff(rates_last_, rates, dt);
    estimate_.a_base_sensor = to_eigen(drates.vel);
    estimate_.domega_sensor = to_eigen(drates.rot);
  }
  F_base_sensor_last_ = F_base_sensor;
  rates_last_ = rates;
  if (samples_ < 3) ++samples_;
  return Status::kOk;
}

}  // namespace loadcomp::baseline
