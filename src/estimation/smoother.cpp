#include "loadcomp/estimation/smoother.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Cholesky>

#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/quaternion_ekf.hpp"

namespace loadcomp::estimation {

PoseDerivativeTrack filter_pose_derivatives(const std::vector<FlangePoseSample>& poses,
                                            const PoseDifferentiatorParams& params) {
  PoseDifferentiator diff(params);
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

PoseDerivativeTrack smooth_pose_derivatives(const std::vector<FlangePoseSample>& poses,
                                            const PoseDifferentiatorParams& params) {
  PoseDifferentiator diff(params);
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
    PoseDerivatives& e = track.estimates[f.index];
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

}  // namespace loadcomp::estimation
