#include "loadcomp/estimation/smoother.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Cholesky>

#include "loadcomp/estimation/error_state_quaternion_filter.hpp"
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

/// One accepted forward step.
struct Step {
  std::size_t index;  // into poses
  double t;
  bool restart;
};

// What the backward pass needs of each filter after a step: its state and covariance.
template <int N>
struct LinearSnapshot {
  std::array<ChainVector<N>, 3> x;
  std::array<ChainMatrix<N>, 3> P;
};
template <int N>
LinearSnapshot<N> snapshot(const LinearKalmanFilter<N>& f) {
  LinearSnapshot<N> s;
  for (int axis = 0; axis < 3; ++axis) {
    s.x[axis] = f.axis_state(axis);
    s.P[axis] = f.axis_covariance(axis);
  }
  return s;
}
struct EkfSnapshot {
  Vector10d x;
  Matrix10d P;
};
EkfSnapshot snapshot(const QuaternionEkf& f) { return {f.state(), f.covariance()}; }
template <int N>
struct ErrorStateSnapshot {
  typename ErrorStateQuaternionFilter<N>::State x;
  typename ErrorStateQuaternionFilter<N>::Covariance P;
};
template <int N>
ErrorStateSnapshot<N> snapshot(const ErrorStateQuaternionFilter<N>& f) {
  return {f.state(), f.covariance()};
}

/// G = P·Fᵀ·(P⁻)⁻¹ of one RTS step.
template <typename Matrix>
Matrix smoother_gain(const Matrix& P, const Matrix& F, const Matrix& P_pred) {
  return Matrix(P_pred.ldlt().solve(F * P)).transpose();
}

template <typename Matrix>
void symmetrize(Matrix& P) {
  P = 0.5 * (P + P.transpose()).eval();
}

// One backward step k ← k+1 of each filter: `s` is filtered at k, `next` smoothed at k+1.
template <int N>
void smooth_step(const LinearKalmanFilter<N>& f, double dt, const LinearSnapshot<N>& next,
                 LinearSnapshot<N>& s) {
  const ChainMatrix<N> F = LinearKalmanFilter<N>::transition(dt);
  for (int axis = 0; axis < 3; ++axis) {
    const ChainMatrix<N> P_pred = F * s.P[axis] * F.transpose() + f.axis_process_noise(axis, dt);
    const ChainMatrix<N> G = smoother_gain(s.P[axis], F, P_pred);
    s.x[axis] += G * (next.x[axis] - F * s.x[axis]);
    s.P[axis] += G * (next.P[axis] - P_pred) * G.transpose();
    symmetrize(s.P[axis]);
  }
}

void smooth_step(const QuaternionEkf& f, double dt, const EkfSnapshot& next, EkfSnapshot& s) {
  // Extended RTS: x̃_{k+1}'s quaternion brought to f(x_k)'s hemisphere, renormalised. The
  // PoseDifferentiator runs the EKF with a nominal step of 1 s: Q = Δt·Q_a.
  const Vector10d x_pred = QuaternionEkf::predict_state(s.x, dt);
  const Matrix10d F = QuaternionEkf::transition_jacobian(s.x, dt);
  Matrix10d P_pred = F * s.P * F.transpose();
  P_pred.diagonal() += dt * f.params().process_noise;
  const Matrix10d G = smoother_gain(s.P, F, P_pred);
  Vector10d x_next = next.x;
  if (x_next.head<4>().dot(x_pred.head<4>()) < 0.0) x_next.head<4>() *= -1.0;
  s.x += G * (x_next - x_pred);
  s.x.head<4>().normalize();
  s.P += G * (next.P - P_pred) * G.transpose();
  symmetrize(s.P);
}

template <int N>
void smooth_step(const ErrorStateQuaternionFilter<N>& f, double dt,
                 const ErrorStateSnapshot<N>& next, ErrorStateSnapshot<N>& s) {
  // Error-state RTS: the smoothed correction G·(x̃_{k+1} ⊟ f(x_k)) is retracted onto x_k.
  using Filter = ErrorStateQuaternionFilter<N>;
  using Covariance = typename Filter::Covariance;
  const typename Filter::State x_pred = Filter::predict_state(s.x, dt);
  const Covariance F = Filter::transition_jacobian(s.x, dt);
  const Covariance P_pred = F * s.P * F.transpose() + f.process_noise(dt);
  const Covariance G = smoother_gain(s.P, F, P_pred);
  s.x = Filter::retract(s.x, G * Filter::local(x_pred, next.x));
  s.x.q.normalize();
  s.P += G * (next.P - P_pred) * G.transpose();
  symmetrize(s.P);
}

Eigen::Vector3d std_of(const Eigen::Vector3d& variance) { return variance.cwiseMax(0.0).cwiseSqrt(); }

template <int N>
void write(const LinearSnapshot<N>& s, PoseDerivatives& e) {
  for (int axis = 0; axis < 3; ++axis) {
    e.p_base_sensor(axis) = s.x[axis](0);
    e.v_base_sensor(axis) = s.x[axis](1);
    e.a_base_sensor(axis) = s.x[axis](2);
    e.v_base_sensor_std(axis) = std::sqrt(std::max(0.0, s.P[axis](1, 1)));
    e.a_base_sensor_std(axis) = std::sqrt(std::max(0.0, s.P[axis](2, 2)));
  }
}

void write(const EkfSnapshot& s, PoseDerivatives& e) {
  const Eigen::Vector4d q = s.x.head<4>();
  e.q_base_sensor = Eigen::Quaterniond(q(0), q(1), q(2), q(3));
  e.omega_sensor = s.x.segment<3>(QuaternionEkf::kOmega);
  e.domega_sensor = s.x.segment<3>(QuaternionEkf::kDomega);
  e.omega_sensor_std = std_of(s.P.diagonal().segment<3>(QuaternionEkf::kOmega));
  e.domega_sensor_std = std_of(s.P.diagonal().segment<3>(QuaternionEkf::kDomega));
}

template <int N>
void write(const ErrorStateSnapshot<N>& s, PoseDerivatives& e) {
  using Filter = ErrorStateQuaternionFilter<N>;
  e.q_base_sensor = s.x.q;
  e.omega_sensor = s.x.rates.template head<3>();
  e.domega_sensor = s.x.rates.template segment<3>(3);
  e.omega_sensor_std = std_of(s.P.diagonal().template segment<3>(Filter::kOmega));
  e.domega_sensor_std = std_of(s.P.diagonal().template segment<3>(Filter::kDomega));
}

/// The backward pass of one filter over the forward steps, in place, then written out.
template <typename Filter, typename Snapshot>
void smooth_backward(const Filter& filter, const std::vector<Step>& steps,
                     std::vector<Snapshot>& snapshots, PoseDerivativeTrack& track) {
  for (std::size_t i = steps.size() - 1; i-- > 0;) {
    if (steps[i + 1].restart) continue;  // segment boundary: the last step stays filtered
    smooth_step(filter, steps[i + 1].t - steps[i].t, snapshots[i + 1], snapshots[i]);
  }
  for (std::size_t i = 0; i < steps.size(); ++i) write(snapshots[i], track.estimates[steps[i].index]);
}

template <typename Linear, typename Angular>
PoseDerivativeTrack smooth(const std::vector<FlangePoseSample>& poses, PoseDifferentiator& diff) {
  PoseDerivativeTrack track;
  track.estimates.resize(poses.size());
  track.status.resize(poses.size());
  std::vector<Step> steps;
  using LinearSnap = decltype(snapshot(std::declval<const Linear&>()));
  using AngularSnap = decltype(snapshot(std::declval<const Angular&>()));
  std::vector<LinearSnap> linear;
  std::vector<AngularSnap> angular;
  steps.reserve(poses.size());
  linear.reserve(poses.size());
  angular.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Status s = diff.update(poses[k]);
    track.status[k] = s;
    track.estimates[k] = diff.estimate();  // stale for rejected samples
    if (!accepted(s)) continue;
    steps.push_back({k, poses[k].t, s == Status::kInitialized});
    linear.push_back(snapshot(std::get<Linear>(diff.linear_filter())));
    angular.push_back(snapshot(std::get<Angular>(diff.angular_filter())));
  }
  if (steps.empty()) return track;
  smooth_backward(std::get<Linear>(diff.linear_filter()), steps, linear, track);
  smooth_backward(std::get<Angular>(diff.angular_filter()), steps, angular, track);
  for (const Step& step : steps) track.estimates[step.index].t = step.t;
  // Rejected samples repeat the previous accepted (smoothed) estimate.
  for (std::size_t k = 1; k < poses.size(); ++k)
    if (!accepted(track.status[k])) track.estimates[k] = track.estimates[k - 1];
  return track;
}

}  // namespace

PoseDerivativeTrack smooth_pose_derivatives(const std::vector<FlangePoseSample>& poses,
                                            const PoseDifferentiatorParams& params) {
  PoseDifferentiator diff(params);
  return std::visit(
      [&]([[maybe_unused]] const auto& linear, [[maybe_unused]] const auto& angular) {
        return smooth<std::decay_t<decltype(linear)>, std::decay_t<decltype(angular)>>(poses, diff);
      },
      diff.linear_filter(), diff.angular_filter());
}

}  // namespace loadcomp::estimation
