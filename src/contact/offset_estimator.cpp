#include "loadcomp/contact/offset_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::contact {

namespace {
/// argmin ‖W(b' − A x)‖ over ‖x‖ = r, from M = (WA)ᵀWA (positive definite) and b = (WA)ᵀW b':
/// x(λ) = (M + λ·1)⁻¹ b with λ > −μ_min the root of ‖x(λ)‖ = r (a decreasing function),
/// in M's eigenbasis, by bisection.
Eigen::Vector3d on_sphere_least_squares(const Eigen::Matrix3d& M, const Eigen::Vector3d& b,
                                        double r) noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  const Eigen::Vector3d mu = eig.eigenvalues();  // increasing
  const Eigen::Vector3d c = eig.eigenvectors().transpose() * b;
  const auto norm_at = [&](double lambda) { return (c.array() / (mu.array() + lambda)).matrix().norm(); };
  // ‖x(λ)‖ ≤ ‖b‖/(μ_min + λ): at λ = ‖b‖/r − μ_min it is at most r; near −μ_min it grows
  // without bound unless b ⟂ the first eigenvector (then any λ there is as good).
  double lo = -mu(0), hi = b.norm() / r - mu(0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (norm_at(mid) > r ? lo : hi) = mid;
  }
  const Eigen::Vector3d x = eig.eigenvectors() * (c.array() / (mu.array() + hi)).matrix();
  return x.norm() > 0.0 ? Eigen::Vector3d(r * x.normalized()) : Eigen::Vector3d(0.0, 0.0, -r);
}
}  // namespace

void OffsetEstimatorParams::validate() const {
  require_positive(duration, "offset_estimation.duration");
  require_positive(max_speed, "offset_estimation.max_speed");
  require_positive(max_acceleration, "offset_estimation.max_acceleration");
  require_positive(max_angular_speed, "offset_estimation.max_angular_speed");
  require_positive(max_angular_acceleration, "offset_estimation.max_angular_acceleration");
  require_positive(max_residual_std, "offset_estimation.max_residual_std");
  require_positive(max_residual_drift, "offset_estimation.max_residual_drift");
  require_positive(max_offset, "offset_estimation.max_offset");
}

const char* to_string(OffsetRefusal::Reason reason) noexcept {
  switch (reason) {
    case OffsetRefusal::kNone: return "";
    case OffsetRefusal::kSpeed: return "max_speed";
    case OffsetRefusal::kAcceleration: return "max_acceleration";
    case OffsetRefusal::kAngularSpeed: return "max_angular_speed";
    case OffsetRefusal::kAngularAcceleration: return "max_angular_acceleration";
    case OffsetRefusal::kResidualSpread: return "max_residual_std";
    case OffsetRefusal::kResidualDrift: return "max_residual_drift";
    case OffsetRefusal::kOffset: return "max_offset";
  }
  return "";
}

OffsetEstimator::OffsetEstimator(const Params& params, const load::CompensationParams& model)
    : params_(validated(params)), model_(model) {}

void OffsetEstimator::reset() noexcept {
  done_ = false;
  count_ = 0;
  mean_.setZero();
  m2_.setZero();
  refusal_ = OffsetRefusal{};
}

Vector6d OffsetEstimator::residual_std() const noexcept {
  if (count_ < 2) return Vector6d::Zero();
  return (m2_ / (count_ - 1)).cwiseSqrt();
}

Vector6d OffsetEstimator::offset_std() const noexcept {
  if (count_ < 2) return Vector6d::Zero();
  return residual_std() / std::sqrt(static_cast<double>(count_));
}

Eigen::Vector3d OffsetEstimator::gravity_sensor() const noexcept {
  if (count_ == 0) return Eigen::Vector3d::Zero();
  return g_sum_ / count_;
}

void OffsetEstimator::refuse(OffsetRefusal::Reason reason, double t, double value, double limit,
                             int component) noexcept {
  refusal_ = {reason, t, value, limit, component};
  count_ = 0;
}

bool OffsetEstimator::at_rest(double t, const MotionEstimate& m) noexcept {
  const double measured[4] = {m.v_base_sensor.norm(), m.a_base_sensor.norm(),
                              m.omega_sensor.norm(), m.domega_sensor.norm()};
  const double limits[4] = {params_.max_speed, params_.max_acceleration,
                            params_.max_angular_speed, params_.max_angular_acceleration};
  const OffsetRefusal::Reason reasons[4] = {OffsetRefusal::kSpeed, OffsetRefusal::kAcceleration,
                                            OffsetRefusal::kAngularSpeed,
                                            OffsetRefusal::kAngularAcceleration};
  for (int i = 0; i < 4; ++i) {
    if (measured[i] > limits[i]) {
      refuse(reasons[i], t, measured[i], limits[i], -1);
      return false;
    }
  }
  return true;
}

bool OffsetEstimator::plausible(const Vector6d& offset) const noexcept {
  if ((offset.cwiseAbs().array() <= params_.max_offset.array()).all()) return true;
  if (!params_.tare_under_load) return false;
  // A tare under the load at gravity g₀ (sensor axes) leaves F_o = −s·V_s(0, 0, 0, g₀)·Φ =
  // s·A·g₀ with A = [m·1; [h]×], h = m·c. g₀ = argmin ‖W(s·F_o − A·g₀)‖ over |g₀| = |g|, with
  // W = diag(1/max_offset); what is left must be a zero error within max_offset.
  const double s = model_.sign();
  const Vector10d& phi = model_.params().load.vector();
  const Eigen::Vector3d h = phi.segment<3>(load::InertialParameters::kFirstMoment);
  Eigen::Matrix<double, 6, 3> A;
  A.topRows<3>() = phi(load::InertialParameters::kMass) * Eigen::Matrix3d::Identity();
  A.bottomRows<3>() << 0.0, -h.z(), h.y(), h.z(), 0.0, -h.x(), -h.y(), h.x(), 0.0;
  const Vector6d w = params_.max_offset.cwiseInverse();
  const Eigen::Matrix<double, 6, 3> WA = w.asDiagonal() * A;
  const Eigen::Vector3d g0 = on_sphere_least_squares(WA.transpose() * WA,
                                                     WA.transpose() * w.cwiseProduct(s * offset),
                                                     model_.params().g_base.norm());
  return ((offset - s * A * g0).cwiseAbs().array() <= params_.max_offset.array()).all();
}

bool OffsetEstimator::accept(double t) noexcept {
  Vector6d drift = Vector6d::Zero();
  for (int j = 0; j < kSegments; ++j)
    if (segment_count_[j] > 0)
      drift = drift.cwiseMax((segment_sum_[j] / segment_count_[j] - mean_).cwiseAbs());
  for (int i = 0; i < 6; ++i) {
    if (drift(i) > params_.max_residual_drift(i)) {
      refuse(OffsetRefusal::kResidualDrift, t, drift(i), params_.max_residual_drift(i), i);
      return false;
    }
  }
  const Vector6d spread = residual_std();
  for (int i = 0; i < 6; ++i) {
    if (spread(i) > params_.max_residual_std(i)) {
      refuse(OffsetRefusal::kResidualSpread, t, spread(i), params_.max_residual_std(i), i);
      return false;
    }
  }
  if (!plausible(mean_)) {
    int i = 0;
    (mean_.cwiseAbs().array() / params_.max_offset.array()).maxCoeff(&i);
    refuse(OffsetRefusal::kOffset, t, std::abs(mean_(i)), params_.max_offset(i), i);
    return false;
  }
  return true;
}

Status OffsetEstimator::add(double t, const Vector6d& reading_sensor,
                            const MotionEstimate& motion) noexcept {
  if (!std::isfinite(t) || !reading_sensor.allFinite() || !motion.all_finite())
    return Status::kNonFinite;
  if (done_) return Status::kOk;
  if (!at_rest(t, motion)) return Status::kNotAtRest;
  const Eigen::Matrix3d R_base_sensor = motion.q_base_sensor.normalized().toRotationMatrix();
  const Vector6d residual = reading_sensor - model_.sign() * model_.pseudo_gravity(R_base_sensor);
  if (count_ == 0) {
    t_start_ = t;
    mean_.setZero();
    m2_.setZero();
    g_sum_.setZero();
    for (int j = 0; j < kSegments; ++j) segment_sum_[j].setZero(), segment_count_[j] = 0;
  }
  ++count_;
  const Vector6d delta = residual - mean_;
  mean_ += delta / count_;
  m2_ += delta.cwiseProduct(residual - mean_);
  g_sum_ += R_base_sensor.transpose() * model_.params().g_base;
  const int segment = std::clamp(
      static_cast<int>((t - t_start_) / params_.duration * kSegments), 0, kSegments - 1);
  segment_sum_[segment] += residual;
  ++segment_count_[segment];
  if (t - t_start_ < params_.duration) return Status::kNotReady;
  if (!accept(t)) return Status::kNotAtRest;
  done_ = true;
  return Status::kOk;
}

}  // namespace loadcomp::contact
