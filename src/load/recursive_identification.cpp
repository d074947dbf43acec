#include "loadcomp/load/recursive_identification.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::load {

void RecursiveIdentificationParams::validate() const {
  require(reading == ReadingConvention::kSensorOnLoad ||
                    reading == ReadingConvention::kLoadOnSensor,
                "recursive_identification.reading", "must be sensor_on_load or load_on_sensor");
  require_finite(forgetting, "recursive_identification.forgetting");
  require(forgetting > 0.0 && forgetting <= 1.0, "recursive_identification.forgetting",
                "must be in (0, 1]");
  require_positive(reading_std, "recursive_identification.reading_std");
  require_finite(initial_estimate, "recursive_identification.initial_estimate");
  require_positive(initial_std, "recursive_identification.initial_std");
  require_positive(max_std, "recursive_identification.max_std");
  require((max_std.array() >= initial_std.array()).all(), "recursive_identification.max_std",
                "must be at least initial_std");
}

RecursiveIdentification::RecursiveIdentification(const Params& params)
    : params_(validated(params)),
      R_(params.reading_std.cwiseAbs2()),
      max_var_(params.max_std.cwiseAbs2()) {
  reset();
}

void RecursiveIdentification::reset() noexcept {
  x_ = params_.initial_estimate;
  P_ = params_.initial_std.cwiseAbs2().asDiagonal();
  updates_ = 0;
}

Status RecursiveIdentification::update(const SensorMotion& motion, const Vector6d& reading) noexcept {
  if (!motion.a_sensor.allFinite() || !motion.omega_sensor.allFinite() ||
      !motion.domega_sensor.allFinite() || !motion.g_sensor.allFinite() || !reading.allFinite())
    return Status::kNonFinite;
  const double lambda = params_.forgetting;
  const IdentRegressor A = identification_regressor(motion, params_.reading);
  const Eigen::Matrix<double, kIdentSize, 6> PAt = P_.lazyProduct(A.transpose());
  Matrix6d S = A.lazyProduct(PAt);
  S.diagonal() += lambda * R_;
  const Eigen::LLT<Matrix6d> llt(S);
  if (llt.info() != Eigen::Success) return Status::kNonFinite;
  const Eigen::Matrix<double, kIdentSize, 6> K = llt.solve(PAt.transpose()).transpose();
  const IdentVector x = x_ + K * (reading - A * x_);

  IdentMatrix T = IdentMatrix::Identity();
  T.noalias() -= K.lazyProduct(A);
  const IdentMatrix TP = T.lazyProduct(P_);
  IdentMatrix P = TP.lazyProduct(T.transpose());
  P.noalias() += K.lazyProduct((lambda * R_).asDiagonal() * K.transpose());
  P /= lambda;
  // Anti-windup clamp P ← D P D, then exact symmetry.
  IdentVector d;
  for (int i = 0; i < kIdentSize; ++i)
    d(i) = P(i, i) > max_var_(i) ? std::sqrt(max_var_(i) / P(i, i)) : 1.0;
  P = d.asDiagonal() * P * d.asDiagonal();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x.allFinite() || !P.allFinite()) return Status::kNonFinite;
  x_ = x;
  P_ = P;
  ++updates_;
  return Status::kOk;
}

}  // namespace loadcomp::load
