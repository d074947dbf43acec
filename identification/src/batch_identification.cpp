#include "loadcomp/identification/batch_identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::identification {

void IdentificationParams::validate() const {
  require(reading == ReadingConvention::kSensorOnLoad ||
                    reading == ReadingConvention::kLoadOnSensor,
                "identification.reading", "must be sensor_on_load or load_on_sensor");
  require_finite(offset, "identification.offset");
  require_positive(reading_std, "identification.reading_std");
  require_positive(max_condition_number, "identification.max_condition_number");
  require_finite(min_angular_acceleration_rms, "identification.min_angular_acceleration_rms");
  require(min_angular_acceleration_rms >= 0.0, "identification.min_angular_acceleration_rms",
                "must be non-negative");
  require_positive(min_mass, "identification.min_mass");
  require_finite(consistency_margin, "identification.consistency_margin");
  require(consistency_margin > 0.0 && consistency_margin < 1.0 / 3.0,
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
    : params_(validated(params)), sign_(reading_sign(params.reading)) {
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
// Derived quantities

Eigen::Matrix<double, 9, 10> derived_jacobian(const Vector10d& phi) {
  const double m = phi(InertialParameters::kMass);
  const Eigen::Vector3d h = phi.segment<3>(InertialParameters::kFirstMoment);
  constexpr int kRow[6] = {0, 0, 0, 1, 1, 2}, kCol[6] = {0, 1, 2, 1, 2, 2};  // xx xy … zz
  Eigen::Matrix<double, 9, 10> J = Eigen::Matrix<double, 9, 10>::Zero();
  J.block<3, 1>(0, InertialParameters::kMass) = -h / (m * m);
  J.block<3, 3>(0, InertialParameters::kFirstMoment) = Eigen::Matrix3d::Identity() / m;
  for (int k = 0; k < 6; ++k) {
    const int a = kRow[k], b = kCol[k];
    const double delta_ab = a == b ? 1.0 : 0.0;
    J(3 + k, InertialParameters::kMass) = (h.squaredNorm() * delta_ab - h(a) * h(b)) / (m * m);
    for (int j = 0; j < 3; ++j)
      J(3 + k, InertialParameters::kFirstMoment + j) =
          -(2.0 * h(j) * delta_ab - (a == j ? h(b) : 0.0) - (b == j ? h(a) : 0.0)) / m;
    J(3 + k, InertialParameters::kInertia + k) = 1.0;
  }
  return J;
}

DerivedStd derived_std(const Vector10d& phi, const Eigen::Matrix<double, 10, 10>& covariance) {
  const Eigen::Matrix<double, 9, 10> J = derived_jacobian(phi);
  const Eigen::Matrix<double, 9, 1> variance = (J * covariance * J.transpose()).diagonal();
  DerivedStd out;
  out.com = variance.head<3>().cwiseMax(0.0).cwiseSqrt();
  out.inertia_com = variance.tail<6>().cwiseMax(0.0).cwiseSqrt();
  return out;
}

}  // namespace loadcomp::identification
