#include "loadcomp/trajectory/trajectory.hpp"

#include <cmath>
#include <stdexcept>

#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::trajectory {

void compose_rotations(const Eigen::Quaterniond& q0, const std::vector<AxisRotation>& rotations,
                       TrajectoryPoint& out) {
  Eigen::Quaterniond S = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  Eigen::Vector3d domega = Eigen::Vector3d::Zero();
  for (auto it = rotations.rbegin(); it != rotations.rend(); ++it) {
    const Eigen::Vector3d u_in_S = S.conjugate() * it->axis;
    domega += -omega.cross(u_in_S) * it->angle.d1 + u_in_S * it->angle.d2;
    omega += u_in_S * it->angle.d1;
    S = math::exp_pure(0.5 * it->angle.value * it->axis) * S;
  }
  out.q_base = q0 * S;
  out.omega_body = omega;
  out.domega_body = domega;
}

Scalar3 sum_of_sines(const std::vector<SineTerm>& terms, double t) {
  Scalar3 s;
  for (const auto& term : terms) {
    const double w = 2.0 * M_PI * term.frequency;
    const double arg = w * t + term.phase;
    s.value += term.amplitude * std::sin(arg);
    s.d1 += term.amplitude * w * std::cos(arg);
    s.d2 -= term.amplitude * w * w * std::sin(arg);
  }
  return s;
}

SinusoidTrajectory SinusoidTrajectory::standard(double duration) {
  Params p;
  p.position[0] = {{0.10, 0.50, 0.0}, {0.03, 1.30, 0.4}};
  p.position[1] = {{0.08, 0.35, 1.0}, {0.02, 1.10, 2.0}};
  p.position[2] = {{0.06, 0.45, 2.5}, {0.02, 0.90, 0.7}};
  p.angle[0] = {{0.40, 0.30, 0.0}, {0.10, 1.20, 1.5}};
  p.angle[1] = {{0.30, 0.45, 0.8}, {0.08, 1.00, 0.3}};
  p.angle[2] = {{0.50, 0.25, 1.9}, {0.12, 0.80, 2.2}};
  p.q_center = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  p.duration = duration;
  return SinusoidTrajectory(std::move(p));
}

TrajectoryPoint SinusoidTrajectory::at(double t) const {
  TrajectoryPoint out;
  out.t = t;
  for (int i = 0; i < 3; ++i) {
    const Scalar3 s = sum_of_sines(params_.position[i], t);
    out.p_base(i) = params_.p_center(i) + s.value;
    out.v_base(i) = s.d1;
    out.a_base(i) = s.d2;
  }
  std::vector<AxisRotation> rotations;
  rotations.reserve(3);
  for (int i = 0; i < 3; ++i)
    rotations.push_back({params_.rotation_axes[i].normalized(), sum_of_sines(params_.angle[i], t)});
  compose_rotations(params_.q_center, rotations, out);
  return out;
}

Scalar3 MinimumJerkTrajectory::profile(double t, double T) {
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (t >= T) return {1.0, 0.0, 0.0};
  const double s = t / T;
  const double s2 = s * s, s3 = s2 * s;
  return {10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2,
          (30.0 * s2 - 60.0 * s3 + 30.0 * s2 * s2) / T,
          (60.0 * s - 180.0 * s2 + 120.0 * s3) / (T * T)};
}

MinimumJerkTrajectory::MinimumJerkTrajectory(Params params) : params_(std::move(params)) {
  double t = params_.rest;
  Eigen::Vector3d p = params_.p_start;
  Eigen::Quaterniond q = params_.q_start;
  for (const Move& m : params_.moves) {
    if (!(m.duration > 0.0)) throw std::invalid_argument("MinimumJerkTrajectory: move duration");
    start_times_.push_back(t);
    p_starts_.push_back(p);
    q_starts_.push_back(q);
    p += m.dp;
    q = q * math::exp_pure(0.5 * m.angle_a * m.axis_a.normalized()) *
        math::exp_pure(0.5 * m.angle_b * m.axis_b.normalized());
    t += m.duration + params_.rest;
  }
  start_times_.push_back(t);  // end of the last rest
  p_starts_.push_back(p);
  q_starts_.push_back(q);
  duration_ = t;
}

MinimumJerkTrajectory MinimumJerkTrajectory::standard() {
  Params p;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  p.moves = {
      {Eigen::Vector3d(0.55, 0.0, 0.0), x, M_PI / 2, z, 0.8, 1.03},
      {Eigen::Vector3d(-0.30, 0.40, 0.15), y, -0.9, Eigen::Vector3d(1, 1, 0), 0.6, 0.95},
      {Eigen::Vector3d(-0.25, -0.40, -0.15), z, 1.2, x, -M_PI / 2, 1.00},
  };
  return MinimumJerkTrajectory(std::move(p));
}

TrajectoryPoint MinimumJerkTrajectory::at(double t) const {
  TrajectoryPoint out;
  out.t = t;
  std::size_t i = 0;
  while (i < params_.moves.size() && t >= start_times_[i + 1]) ++i;
  if (i == params_.moves.size()) {  // final rest
    out.p_base = p_starts_.back();
    out.q_base = q_starts_.back();
    return out;
  }
  const Move& m = params_.moves[i];
  const Scalar3 s = profile(t - start_times_[i], m.duration);
  out.p_base = p_starts_[i] + m.dp * s.value;
  out.v_base = m.dp * s.d1;
  out.a_base = m.dp * s.d2;
  compose_rotations(q_starts_[i],
                    {{m.axis_a.normalized(), {m.angle_a * s.value, m.angle_a * s.d1, m.angle_a * s.d2}},
                     {m.axis_b.normalized(), {m.angle_b * s.value, m.angle_b * s.d1, m.angle_b * s.d2}}},
                    out);
  return out;
}

}  // namespace loadcomp::trajectory
