#include "loadcomp/control/admittance_controller.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "loadcomp/math/quaternion.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::control {
namespace {

void require_spd(const Matrix6d& A, const std::string& field) {
  require_finite(A, field);
  const double scale = A.cwiseAbs().maxCoeff();
  require((A - A.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale, field,
                "must be symmetric");
  const Eigen::LLT<Matrix6d> llt(0.5 * (A + A.transpose()));
  require(llt.info() == Eigen::Success, field, "must be positive definite");
}

/// > 0, +inf allowed (no limit).
void require_limit(double value, const std::string& field) {
  require(value > 0.0, field, "must be positive (or +inf for no limit)");
}

/// Below this λ·Δt, φ and ψ come from their Taylor series (ψ's closed form cancels).
constexpr double kSeriesBelow = 0.05;

/// φ = (1 − e^{−λΔt})/λ and ψ = ∫₀^Δt φ(λ,s) ds = (Δt − φ)/λ, accurate for every λΔt ≥ 0.
void modal_integrals(double lambda, double dt, double& phi, double& psi) noexcept {
  const double x = lambda * dt;
  if (x < kSeriesBelow) {
    // φ/Δt = Σ (−x)ⁿ/(n+1)!, ψ/Δt² = Σ (−x)ⁿ/(n+2)!, n = 0…8 (remainder < 1e-18).
    double f1 = 0.0, f2 = 0.0, fact1 = 3628800.0, fact2 = 39916800.0;  // 10!, 11!
    for (int n = 8; n >= 0; --n) {
      fact1 /= (n + 2);  // (n+1)!
      fact2 /= (n + 3);  // (n+2)!
      f1 = 1.0 / fact1 - x * f1;
      f2 = 1.0 / fact2 - x * f2;
    }
    phi = dt * f1;
    psi = dt * dt * f2;
  } else {
    phi = -std::expm1(-x) / lambda;
    psi = (dt - phi) / lambda;
  }
}

/// Scales v (3 entries of V at Offset) down to norm `max` if above; true if it did.
template <int Offset>
bool limit_norm(Vector6d& V, double max) noexcept {
  const double n = V.segment<3>(Offset).norm();
  if (!(n > max)) return false;
  V.segment<3>(Offset) *= max / n;
  return true;
}

/// Moves V1 back toward V0 so that ‖V1 − V0‖ ≤ max_change on the 3 entries at Offset.
template <int Offset>
bool limit_change(Vector6d& V1, const Vector6d& V0, double max_change) noexcept {
  const Eigen::Vector3d d = V1.segment<3>(Offset) - V0.segment<3>(Offset);
  const double n = d.norm();
  if (!(n > max_change)) return false;
  V1.segment<3>(Offset) = V0.segment<3>(Offset) + d * (max_change / n);
  return true;
}

/// Decelerates the 3 entries at Offset straight to zero by at most max_change.
template <int Offset>
bool decelerate(Vector6d& V, double max_change) noexcept {
  const double n = V.segment<3>(Offset).norm();
  if (n <= max_change) {
    V.segment<3>(Offset).setZero();
    return false;
  }
  V.segment<3>(Offset) *= 1.0 - max_change / n;
  return true;
}

}  // namespace

void AdmittanceControllerParams::validate() const {
  require_spd(inertia, "inertia");
  require_spd(damping, "damping");
  require_limit(max_linear_speed, "max_linear_speed");
  require_limit(max_angular_speed, "max_angular_speed");
  require_limit(max_linear_acceleration, "max_linear_acceleration");
  require_limit(max_angular_acceleration, "max_angular_acceleration");
  require(angular_axes == AngularAxes::kBase || angular_axes == AngularAxes::kSensor,
                "angular_axes", "must be kBase or kSensor");
  require(!workspace_min.hasNaN(), "workspace_min", "must not be NaN");
  require(!workspace_max.hasNaN(), "workspace_max", "must not be NaN");
  require((workspace_min.array() < kNoLimit).all(), "workspace_min",
                "must be below +inf");
  require((workspace_max.array() > -kNoLimit).all(), "workspace_max",
                "must be above -inf");
  require((workspace_min.array() <= workspace_max.array()).all(), "workspace_max",
                "must be >= workspace_min on every axis");
}

AdmittanceController::AdmittanceController(const Params& params)
    : params_(validated(params)) {
  // Locked axes: their rows and columns become identity, so the free axes keep exactly the
  // constrained model (Λ_ff, D_ff) and the locked ones decouple; V and F are masked there.
  Matrix6d L = 0.5 * (params_.inertia + params_.inertia.transpose());
  Matrix6d D = 0.5 * (params_.damping + params_.damping.transpose());
  for (int i = 0; i < 6; ++i) {
    mask_(i) = params_.axis_enabled[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
    if (mask_(i) == 0.0) {
      L.row(i).setZero(); L.col(i).setZero(); L(i, i) = 1.0;
      D.row(i).setZero(); D.col(i).setZero(); D(i, i) = 1.0;
    }
  }
  const Vector6d l = L.diagonal(), d = D.diagonal();
  const bool diagonal = (L - Matrix6d(l.asDiagonal())).cwiseAbs().maxCoeff() == 0.0 &&
                        (D - Matrix6d(d.asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) {
    rates_ = d.cwiseQuotient(l);
    modes_.setIdentity();
    to_modal_.setIdentity();
    input_ = l.cwiseInverse().asDiagonal();
  } else {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6d> es(
        D, L, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    require(es.info() == Eigen::Success, "damping",
                  "generalized eigen-decomposition with inertia failed");
    rates_ = es.eigenvalues();
    modes_ = es.eigenvectors();  // MᵀΛM = 1
    to_modal_ = modes_.transpose() * L;
    input_ = modes_.transpose();
  }
  require(rates_.allFinite() && (rates_.array() > 0.0).all(), "damping",
                "inertia^-1 * damping must have positive finite eigenvalues");
}

Status AdmittanceController::reset(const Pose& base_sensor) noexcept {
  if (!base_sensor.p.allFinite() || !base_sensor.q.coeffs().allFinite())
    return Status::kNonFinite;
  if (std::abs(base_sensor.q.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  reference_ = AdmittanceReference{};
  reference_.p_base_ref = base_sensor.p;
  reference_.q_base_ref = base_sensor.q.normalized();
  ready_ = true;
  return Status::kInitialized;
}

Status AdmittanceController::update(const Vector6d& wrench_sensor, double dt) noexcept {
  return step(wrench_sensor, reference_.q_base_ref, dt);
}

Status AdmittanceController::update(const Vector6d& wrench_sensor,
                                    const Eigen::Quaterniond& q_base_sensor,
                                    double dt) noexcept {
  if (!ready_) return Status::kNotReady;
  if (reference_.stopping) return step(wrench_sensor, reference_.q_base_ref, dt);
  if (!q_base_sensor.coeffs().allFinite()) return Status::kNonFinite;
  if (std::abs(q_base_sensor.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  return step(wrench_sensor, q_base_sensor.normalized(), dt);
}

Status AdmittanceController::step(const Vector6d& wrench_sensor,
                                  const Eigen::Quaterniond& q_base_sensor, double dt) noexcept {
  if (!ready_) return Status::kNotReady;
  if (!std::isfinite(dt)) return Status::kNonFinite;
  if (!(dt > 0.0)) return Status::kTimeNotIncreasing;
  AdmittanceReference& r = reference_;
  if (!r.stopping && !wrench_sensor.allFinite()) return Status::kNonFinite;

  const Params& P = params_;
  const Vector6d V0 = r.twist;
  const Eigen::Vector3d p0 = r.p_base_ref;
  Vector6d V1, integral;
  bool limited = false;
  r.speed_limited = r.acceleration_limited = r.at_workspace_limit = false;

  if (r.stopping) {
    V1 = V0;
  } else {
    // F_c in the compliance frame, held over the step; then the exact modal step.
    const Eigen::Matrix3d R = q_base_sensor.toRotationMatrix();
    Vector6d F;
    F.segment<3>(kLinear) = R * wrench_sensor.segment<3>(kLinear);
    F.segment<3>(kAngular) = P.angular_axes == AngularAxes::kBase
                                 ? Eigen::Vector3d(R * wrench_sensor.segment<3>(kAngular))
                                 : Eigen::Vector3d(wrench_sensor.segment<3>(kAngular));
    F = F.cwiseProduct(mask_);
    const Vector6d z0 = to_modal_ * V0;
    const Vector6d g = input_ * F;
    Vector6d decay, phi, psi;
    for (int i = 0; i < 6; ++i) {
      decay(i) = std::exp(-rates_(i) * dt);
      modal_integrals(rates_(i), dt, phi(i), psi(i));
    }
    V1 = (modes_ * (decay.cwiseProduct(z0) + phi.cwiseProduct(g))).cwiseProduct(mask_);
    integral = (modes_ * (phi.cwiseProduct(z0) + psi.cwiseProduct(g))).cwiseProduct(mask_);
  }

  // Braking envelope toward the walls: after this step's trapezoid ½(v0 + v1)·Δt, braking at
  // a from v1 (v1²/2a, exact for the trapezoid of a linear ramp) must still fit in d:
  //   v1 ≤ ½(−aΔt + √((aΔt)² + 8ad − 4a·v0·Δt)),  v0, v1 toward the wall, d from the start,
  // with a = a_max/√3 per axis, so that braking toward three walls at once stays within a_max.
  const double a = P.max_linear_acceleration / std::sqrt(3.0);
  // Caps V's linear components at the envelope; returns which axes it cut.
  const auto brake_at_walls = [&](Vector6d& V) noexcept {
    std::array<bool, 3> cut = {false, false, false};
    for (int i = 0; i < 3; ++i) {
      double& v = V(kLinear + i);
      const bool up = v > 0.0;
      const double d = up ? P.workspace_max(i) - p0(i) : p0(i) - P.workspace_min(i);
      const double v0 = up ? V0(kLinear + i) : -V0(kLinear + i);
      double cap = 0.0;
      if (d > 0.0 && std::isinf(a)) {
        cap = kNoLimit;
      } else if (d > 0.0) {
        const double disc = a * dt * a * dt + 8.0 * a * d - 4.0 * a * v0 * dt;
        cap = disc > 0.0 ? std::max(0.0, 0.5 * (std::sqrt(disc) - a * dt)) : 0.0;
      }
      if (std::abs(v) > cap) {
        v = std::copysign(cap, v);
        r.at_workspace_limit = true;
        cut[i] = true;
      }
    }
    return cut;
  };

  if (r.stopping) {
    r.acceleration_limited = decelerate<kLinear>(V1, P.max_linear_acceleration * dt);
    r.acceleration_limited |= decelerate<kAngular>(V1, P.max_angular_acceleration * dt);
    brake_at_walls(V1);
    limited = true;
  } else {
    brake_at_walls(V1);
    r.speed_limited = limit_norm<kLinear>(V1, P.max_linear_speed);
    r.speed_limited |= limit_norm<kAngular>(V1, P.max_angular_speed);
    r.acceleration_limited = limit_change<kLinear>(V1, V0, P.max_linear_acceleration * dt);
    r.acceleration_limited |= limit_change<kAngular>(V1, V0, P.max_angular_acceleration * dt);
    // The walls win: the norm limit above may have shared the braking with other axes. The
    // braked axes keep their change; the others share what is left of a_max·Δt.
    const std::array<bool, 3> cut = brake_at_walls(V1);
    if (cut[0] || cut[1] || cut[2]) {
      Eigen::Vector3d braked = Eigen::Vector3d::Zero(), free = Eigen::Vector3d::Zero();
      const Eigen::Vector3d change = (V1 - V0).segment<3>(kLinear);
      for (int i = 0; i < 3; ++i) (cut[i] ? braked : free)(i) = change(i);
      const double budget2 = std::pow(P.max_linear_acceleration * dt, 2) - braked.squaredNorm();
      const double free_norm = free.norm();
      if (free_norm > 0.0 && free_norm * free_norm > budget2) {
        free *= budget2 > 0.0 ? std::sqrt(budget2) / free_norm : 0.0;
        V1.segment<3>(kLinear) = V0.segment<3>(kLinear) + braked + free;
        r.acceleration_limited = true;
      }
    }
    limited = r.speed_limited || r.acceleration_limited || r.at_workspace_limit;
  }
  if (limited) integral = 0.5 * (V0 + V1) * dt;

  // Position, clamped to the box (or to no further out than it was).
  Eigen::Vector3d p = p0 + integral.segment<3>(kLinear);
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min(P.workspace_min(i), p0(i));
    const double hi = std::max(P.workspace_max(i), p0(i));
    if (p(i) < lo) { p(i) = lo; r.at_workspace_limit = true; }
    if (p(i) > hi) { p(i) = hi; r.at_workspace_limit = true; }
    double& v = V1(kLinear + i);
    if ((p(i) <= P.workspace_min(i) && v < 0.0) || (p(i) >= P.workspace_max(i) && v > 0.0)) {
      v = 0.0;
      r.at_workspace_limit = true;
    }
  }
  r.p_base_ref = p;

  const Eigen::Vector3d theta = integral.segment<3>(kAngular);
  if ((theta.array() != 0.0).any()) {
    const Eigen::Quaterniond dq = math::exp_pure(0.5 * theta);
    r.q_base_ref = P.angular_axes == AngularAxes::kBase ? dq * r.q_base_ref : r.q_base_ref * dq;
    r.q_base_ref.normalize();
  }
  r.acceleration = (V1 - V0) / dt;
  r.twist = V1;
  return Status::kOk;
}

}  // namespace loadcomp::control
