#include "loadcomp/load/identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/quaternion_ekf.hpp"
#include "loadcomp/math/validate.hpp"

namespace loadcomp::load {

IdentRegressor identification_regressor(const SensorMotion& motion,
                                        ReadingConvention reading) noexcept {
  IdentRegressor A;
  A.leftCols<10>() = reading_sign(reading) * regressor(motion);
  A.rightCols<6>().setIdentity();
  return A;
}

void IdentificationParams::validate() const {
  math::require(reading == ReadingConvention::kSensorOnLoad ||
                    reading == ReadingConvention::kLoadOnSensor,
                "identification.reading", "must be sensor_on_load or load_on_sensor");
  math::require_finite(offset, "identification.offset");
  math::require_positive(reading_std, "identification.reading_std");
  math::require_positive(max_condition_number, "identification.max_condition_number");
  math::require_finite(min_angular_acceleration_rms, "identification.min_angular_acceleration_rms");
  math::require(min_angular_acceleration_rms >= 0.0, "identification.min_angular_acceleration_rms",
                "must be non-negative");
  math::require_positive(min_mass, "identification.min_mass");
  math::require_finite(consistency_margin, "identification.consistency_margin");
  math::require(consistency_margin > 0.0 && consistency_margin < 1.0 / 3.0,
                "identification.consistency_margin", "must be in (0, 1/3)");
}

std::string to_string(IdentificationStatus s) {
  switch (s) {
    case IdentificationStatus::kOk: return "ok";
    case IdentificationStatus::kTooFewSamples: return "too few samples";
    case IdentificationStatus::kIllConditioned: return "ill-conditioned";
    case IdentificationStatus::kNotExcited: return "rotation does not excite the inertia";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// Physical consistency

ConsistentParameters make_consistent(const Vector10d& phi, double min_mass, double margin) {
  ConsistentParameters out;
  std::ostringstream why;
  const double m_fit = phi(InertialParameters::kMass);
  double m = m_fit;
  if (!(m >= min_mass)) {
    why << "mass " << m << " kg below " << min_mass << " kg; ";
    m = min_mass;
  }
  // The centre of mass from the fitted mass when it is positive (clamping m must not scale c
  // up), at the sensor origin otherwise.
  const Eigen::Vector3d c = m_fit > 0.0
                                ? Eigen::Vector3d(phi.segment<3>(InertialParameters::kFirstMoment) / m_fit)
                                : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d I_c =
      InertialParameters::inertia_matrix(phi) - InertialParameters::parallel_axis(m, c);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_c);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  // Second moments along the principal axes: s_i = ½tr − λ_i, and λ_i = Σs − s_i.
  Eigen::Vector3d s = Eigen::Vector3d::Constant(0.5 * lambda.sum()) - lambda;
  double sum_pos = s.cwiseMax(0.0).sum();
  if (!(sum_pos > 0.0)) sum_pos = 1e-6 * m;  // nothing left: a 1 mm radius of gyration
  const double floor = margin * std::max(s.sum(), 0.0);
  if ((s.array() < floor).any() || !(s.sum() > 0.0)) {
    why << "principal moments about the centre of mass [" << lambda.transpose()
        << "] kg*m^2 (second moments [" << s.transpose()
        << "]) violate positive definiteness or the triangle inequality; ";
    // Clamp at ε·Σs of the clamped s (a fixed point, ε < 1/3), with a hair to spare.
    s = s.cwiseMax(std::max(margin, 1e-12) * sum_pos);
    for (int it = 0; it < 50; ++it) s = s.cwiseMax((1.0 + 1e-9) * margin * s.sum());
  }
  out.reason = why.str();
  out.was_consistent = out.reason.empty();
  if (out.was_consistent) {
    out.load = InertialParameters::from_vector(phi);
    return out;
  }
  const Eigen::Vector3d lambda_new = Eigen::Vector3d::Constant(s.sum()) - s;
  const Eigen::Matrix3d I_c_new =
      eig.eigenvectors() * lambda_new.asDiagonal() * eig.eigenvectors().transpose();
  out.load = InertialParameters::from_com_inertia(m, c, 0.5 * (I_c_new + I_c_new.transpose()));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Batch least squares

BatchIdentification::BatchIdentification(const Params& params)
    : params_((params.validate(), params)), sign_(reading_sign(params.reading)) {
  reset();
}

void BatchIdentification::reset() noexcept {
  for (auto& N : normal_) N.setZero();
  for (auto& b : rhs_) b.setZero();
  sum_r2_.setZero();
  sum_domega2_ = 0.0;
  n_ = 0;
}

Status BatchIdentification::add(const SensorMotion& motion, const Vector6d& reading) noexcept {
  if (!motion.a_sensor.allFinite() || !motion.omega_sensor.allFinite() ||
      !motion.domega_sensor.allFinite() || !motion.g_sensor.allFinite() || !reading.allFinite())
    return Status::kNonFinite;
  const IdentRegressor A = identification_regressor(motion, params_.reading);
  const Vector6d r = params_.estimate_offset ? reading : Vector6d(reading - params_.offset);
  for (int j = 0; j < 6; ++j) {
    const IdentVector a = A.row(j).transpose();
    normal_[j].selfadjointView<Eigen::Lower>().rankUpdate(a);
    rhs_[j] += a * r(j);
    sum_r2_(j) += r(j) * r(j);
  }
  sum_domega2_ += motion.domega_sensor.squaredNorm();
  ++n_;
  return Status::kOk;
}

namespace {

/// cond = √(λ_max/λ_min) of D·N·D with D = diag(N)^-½; +∞ if a column is zero or N singular.
/// Also returns the weakest unit direction (scaled coordinates).
double scaled_condition(const Eigen::MatrixXd& N, Eigen::VectorXd* weakest = nullptr) {
  const Eigen::VectorXd d = N.diagonal();
  if ((d.array() <= 0.0).any()) {
    if (weakest) {
      *weakest = Eigen::VectorXd::Zero(N.rows());
      for (Eigen::Index i = 0; i < d.size(); ++i)
        if (d(i) <= 0.0) (*weakest)(i) = 1.0;
      weakest->normalize();
    }
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::VectorXd D = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ns = D.asDiagonal() * N * D.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Ns);
  const Eigen::VectorXd l = eig.eigenvalues();
  if (weakest) *weakest = eig.eigenvectors().col(0);
  if (!(l(0) > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(l(l.size() - 1) / l(0));
}

}  // namespace

IdentificationResult BatchIdentification::solve() const {
  IdentificationResult res;
  res.samples = n_;
  const int p = params_.estimate_offset ? kIdentSize : 10;
  const int rows = 6 * n_;
  if (rows < 2 * p) return res;  // kTooFewSamples

  const Vector6d w = params_.reading_std.cwiseAbs2().cwiseInverse();
  IdentMatrix N_full = IdentMatrix::Zero();
  IdentVector b_full = IdentVector::Zero();
  std::array<IdentMatrix, 6> Nj;
  for (int j = 0; j < 6; ++j) {
    Nj[j] = normal_[j].selfadjointView<Eigen::Lower>();
    N_full += w(j) * Nj[j];
    b_full += w(j) * rhs_[j];
  }
  const Eigen::MatrixXd N = N_full.topLeftCorner(p, p);
  const Eigen::VectorXd b = b_full.head(p);

  res.angular_acceleration_rms = std::sqrt(sum_domega2_ / n_);
  Eigen::VectorXd weakest;
  res.condition_number = scaled_condition(N, &weakest);
  if (!(res.condition_number <= params_.max_condition_number)) {
    res.status = IdentificationStatus::kIllConditioned;
    res.weakest_direction.head(p) = weakest;
    return res;
  }
  if (res.angular_acceleration_rms < params_.min_angular_acceleration_rms) {
    res.status = IdentificationStatus::kNotExcited;
    return res;
  }

  // Solve on the scaled normal equations (their condition is cond² of the scaled regressor).
  const Eigen::VectorXd D = N.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ns = D.asDiagonal() * N * D.asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> llt(Ns);
  const Eigen::VectorXd x = D.asDiagonal() * llt.solve(D.asDiagonal() * b);
  const Eigen::MatrixXd N_inv =
      D.asDiagonal() * llt.solve(Eigen::MatrixXd::Identity(p, p)) * D.asDiagonal();

  IdentVector x_full = IdentVector::Zero();
  x_full.head(p) = x;
  const auto residual_sq = [&](const IdentVector& xx) {  // Σ (r_j − a_jᵀx)² per component
    Vector6d e;
    for (int j = 0; j < 6; ++j)
      e(j) = std::max(0.0, sum_r2_(j) - 2.0 * xx.dot(rhs_[j]) + xx.dot(Nj[j] * xx));
    return e;
  };
  const Vector6d e_ls = residual_sq(x_full);
  res.variance_factor = e_ls.dot(w) / (rows - p);
  res.covariance.topLeftCorner(p, p) = res.variance_factor * N_inv;
  res.phi_unconstrained = x.head<10>();
  res.phi_std = res.covariance.diagonal().head<10>().cwiseSqrt();
  if (params_.estimate_offset) {
    res.offset_std = res.covariance.diagonal().tail<6>().cwiseSqrt();
  }

  const ConsistentParameters cons =
      make_consistent(res.phi_unconstrained, params_.min_mass, params_.consistency_margin);
  res.load = cons.load;
  res.data_consistent = cons.was_consistent;
  res.consistency = cons.reason;
  x_full.head<10>() = res.load.vector();
  if (params_.estimate_offset) {
    if (cons.was_consistent) {
      x_full.tail<6>() = x.tail<6>();
    } else {
      // The best offset for the projected Φ: F_o,j = mean(r_j − s·v_jᵀΦ); a_j's offset entry is 1.
      for (int j = 0; j < 6; ++j)
        x_full(kIdentOffset + j) =
            (rhs_[j](kIdentOffset + j) - Nj[j].row(kIdentOffset + j).head<10>().dot(x_full.head<10>())) /
            n_;
    }
    res.offset = x_full.tail<6>();
  } else {
    res.offset = params_.offset;
  }
  res.residual_rms = (residual_sq(x_full) / n_).cwiseSqrt();
  res.status = IdentificationStatus::kOk;
  return res;
}

double stacked_condition_number(const std::vector<SensorMotion>& motions, bool with_offset) {
  IdentMatrix N = IdentMatrix::Zero();
  for (const SensorMotion& m : motions) {
    const IdentRegressor A = identification_regressor(m, ReadingConvention::kSensorOnLoad);
    N.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
  }
  const int p = with_offset ? kIdentSize : 10;
  const IdentMatrix full = N.selfadjointView<Eigen::Lower>();
  return scaled_condition(full.topLeftCorner(p, p));
}

// ---------------------------------------------------------------------------------------------
// Pose derivatives: causal and zero-lag

SensorMotion to_sensor_motion(const estimation::PoseDerivatives& e,
                              const Eigen::Vector3d& g_base) noexcept {
  return to_sensor_motion(e.q_base_sensor.toRotationMatrix(), e.a_base_sensor, e.omega_sensor,
                          e.domega_sensor, g_base);
}

PoseDerivativeTrack filter_pose_derivatives(const std::vector<estimation::FlangePoseSample>& poses,
                                            const estimation::PoseDifferentiatorParams& params) {
  estimation::PoseDifferentiator diff(params);
  PoseDerivativeTrack track;
  track.estimates.reserve(poses.size());
  track.status.reserve(poses.size());
  for (const auto& pose : poses) {
    track.status.push_back(diff.update(pose));
    track.estimates.push_back(diff.estimate());
  }
  return track;
}

namespace {

using estimation::LinearKalmanFilter;
using estimation::QuaternionEkf;

/// One accepted forward step: the filtered states and covariances.
struct ForwardStep {
  std::size_t index;  // into poses
  double t;
  bool restart;
  std::array<Eigen::Vector3d, 3> xl;  // per axis [p v a]
  std::array<Eigen::Matrix3d, 3> Pl;
  Vector10d xa;
  Matrix10d Pa;
};

}  // namespace

PoseDerivativeTrack smooth_pose_derivatives(const std::vector<estimation::FlangePoseSample>& poses,
                                            const estimation::PoseDifferentiatorParams& params) {
  estimation::PoseDifferentiator diff(params);
  PoseDerivativeTrack track;
  track.estimates.resize(poses.size());
  track.status.resize(poses.size());
  std::vector<ForwardStep> fwd;
  fwd.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Status s = diff.update(poses[k]);
    track.status[k] = s;
    track.estimates[k] = diff.estimate();  // stale for rejected samples
    if (!accepted(s)) continue;
    ForwardStep f;
    f.index = k;
    f.t = poses[k].t;
    f.restart = s == Status::kInitialized;
    const LinearKalmanFilter& lin = diff.linear_filter();
    for (int axis = 0; axis < 3; ++axis) {
      f.xl[axis] = lin.axis_state(axis);
      f.Pl[axis] = lin.axis_covariance(axis);
    }
    f.xa = diff.angular_filter().state();
    f.Pa = diff.angular_filter().covariance();
    fwd.push_back(f);
  }
  if (fwd.empty()) return track;

  const double dt_nom = params.nominal_dt;
  const LinearKalmanFilter& lin = diff.linear_filter();
  const Vector10d& qa = params.angular.process_noise;
  // Backward pass, in place: fwd[i] becomes the smoothed step.
  for (std::size_t i = fwd.size() - 1; i-- > 0;) {
    ForwardStep& f = fwd[i];
    const ForwardStep& s_next = fwd[i + 1];
    if (s_next.restart) continue;  // segment boundary: the last step of a segment stays filtered
    const double dt = s_next.t - f.t;
    const double q_scale = dt / dt_nom;
    const Eigen::Matrix3d A = LinearKalmanFilter::transition(dt);
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Matrix3d P_pred = A * f.Pl[axis] * A.transpose();
      P_pred.diagonal() += q_scale * lin.axis_process_noise(axis);
      const Eigen::Matrix3d G = P_pred.ldlt().solve(A * f.Pl[axis]).transpose();
      f.xl[axis] += G * (s_next.xl[axis] - A * f.xl[axis]);
      f.Pl[axis] += G * (s_next.Pl[axis] - P_pred) * G.transpose();
      f.Pl[axis] = 0.5 * (f.Pl[axis] + f.Pl[axis].transpose()).eval();
    }
    const Vector10d x_pred = QuaternionEkf::predict_state(f.xa, dt);
    const Matrix10d F = QuaternionEkf::transition_jacobian(f.xa, dt);
    Matrix10d P_pred = F * f.Pa * F.transpose();
    P_pred.diagonal() += q_scale * qa;
    const Matrix10d G = P_pred.ldlt().solve(F * f.Pa).transpose();
    Vector10d x_next = s_next.xa;
    if (x_next.segment<4>(QuaternionEkf::kQ).dot(x_pred.segment<4>(QuaternionEkf::kQ)) < 0.0)
      x_next.segment<4>(QuaternionEkf::kQ) *= -1.0;
    f.xa += G * (x_next - x_pred);
    f.xa.segment<4>(QuaternionEkf::kQ).normalize();
    f.Pa += G * (s_next.Pa - P_pred) * G.transpose();
    f.Pa = 0.5 * (f.Pa + f.Pa.transpose()).eval();
  }

  for (const ForwardStep& f : fwd) {
    estimation::PoseDerivatives& e = track.estimates[f.index];
    e.t = f.t;
    for (int axis = 0; axis < 3; ++axis) {
      e.p_base_sensor(axis) = f.xl[axis](0);
      e.v_base_sensor(axis) = f.xl[axis](1);
      e.a_base_sensor(axis) = f.xl[axis](2);
      e.v_base_sensor_std(axis) = std::sqrt(std::max(0.0, f.Pl[axis](1, 1)));
      e.a_base_sensor_std(axis) = std::sqrt(std::max(0.0, f.Pl[axis](2, 2)));
    }
    const Eigen::Vector4d q = f.xa.segment<4>(QuaternionEkf::kQ);
    e.q_base_sensor = Eigen::Quaterniond(q(0), q(1), q(2), q(3));
    e.omega_sensor = f.xa.segment<3>(QuaternionEkf::kOmega);
    e.domega_sensor = f.xa.segment<3>(QuaternionEkf::kDomega);
    e.omega_sensor_std = f.Pa.diagonal().segment<3>(QuaternionEkf::kOmega).cwiseMax(0.0).cwiseSqrt();
    e.domega_sensor_std =
        f.Pa.diagonal().segment<3>(QuaternionEkf::kDomega).cwiseMax(0.0).cwiseSqrt();
  }
  // Rejected samples repeat the previous accepted (smoothed) estimate.
  for (std::size_t k = 1; k < poses.size(); ++k)
    if (!accepted(track.status[k])) track.estimates[k] = track.estimates[k - 1];
  return track;
}

}  // namespace loadcomp::load
