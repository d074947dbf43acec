#pragma once
/// @file Analytic test trajectories of a frame (the sensor frame) with exact derivatives.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace loadcomp::trajectory {

/// The exact motion of a frame at time t: pose in the base frame, linear velocity and
/// acceleration of its origin in base axes, angular velocity and acceleration in its own axes.
struct TrajectoryPoint {
  double t = 0.0;                                                    ///< s
  Eigen::Vector3d p_base = Eigen::Vector3d::Zero();                  ///< m
  Eigen::Quaterniond q_base = Eigen::Quaterniond::Identity();        ///< unit, w ≥ 0 not enforced
  Eigen::Vector3d v_base = Eigen::Vector3d::Zero();                  ///< m/s
  Eigen::Vector3d a_base = Eigen::Vector3d::Zero();                  ///< m/s²
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();              ///< rad/s
  Eigen::Vector3d domega_body = Eigen::Vector3d::Zero();             ///< rad/s²
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual TrajectoryPoint at(double t) const = 0;
  virtual double duration() const = 0;  ///< s
};

/// A scalar function with its first two derivatives.
struct Scalar3 {
  double value = 0.0, d1 = 0.0, d2 = 0.0;
};

/// One sinusoid A·sin(2π f t + φ).
struct SineTerm {
  double amplitude, frequency, phase;  ///< m or rad, Hz, rad
};
/// Σ_k A_k·sin(2π f_k t + φ_k) with its first two time derivatives.
Scalar3 sum_of_sines(const std::vector<SineTerm>& terms, double t);

/// An orientation made of successive rotations about fixed axes, R(t) = R₀·Π_i Rot(u_i, θ_i(t)):
/// its instantaneous axis changes whenever two or more θ_i move. Body-frame rates follow from
///   ω = Sᵀu_i·θ̇_i + ω_S,   ω̇ = −ω_S × (Sᵀu_i)·θ̇_i + Sᵀu_i·θ̈_i + ω̇_S,
/// applied from the innermost factor S outwards.
struct AxisRotation {
  Eigen::Vector3d axis;  ///< unit
  Scalar3 angle;         ///< rad, rad/s, rad/s²
};
void compose_rotations(const Eigen::Quaterniond& q0, const std::vector<AxisRotation>& rotations,
                       TrajectoryPoint& out);

/// Sums of sinusoids on every position coordinate and on angles about three fixed axes:
///   x_j(t) = c_j + Σ_k A_jk·sin(2π f_jk t + φ_jk).
class SinusoidTrajectory final : public Trajectory {
 public:
  using Term = SineTerm;
  struct Params {
    Eigen::Vector3d p_center = Eigen::Vector3d(0.5, 0.0, 0.4);  ///< m
    std::vector<Term> position[3];                             ///< per base axis
    Eigen::Quaterniond q_center = Eigen::Quaterniond::Identity();
    Eigen::Vector3d rotation_axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                        Eigen::Vector3d::UnitZ()};
    std::vector<Term> angle[3];  ///< per rotation axis
    double duration = 10.0;      ///< s
  };
  explicit SinusoidTrajectory(Params params) : params_(std::move(params)) {}
  /// A motion of a few tenths of a metre and radian, at 0.2–1.3 Hz on all six coordinates.
  static SinusoidTrajectory standard(double duration = 10.0);
  TrajectoryPoint at(double t) const override;
  double duration() const override { return params_.duration; }

 private:
  Params params_;
};

/// Minimum-jerk point-to-point moves, s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, each translating by Δp and
/// rotating by angles about two different body axes (so the rotation axis changes during the
/// move), with a rest between moves.
class MinimumJerkTrajectory final : public Trajectory {
 public:
  struct Move {
    Eigen::Vector3d dp;            ///< m, base axes
    Eigen::Vector3d axis_a;        ///< unit, body
    double angle_a;                ///< rad
    Eigen::Vector3d axis_b;        ///< unit, body
    double angle_b;                ///< rad
    double duration;               ///< s
  };
  struct Params {
    Eigen::Vector3d p_start = Eigen::Vector3d(0.5, 0.0, 0.4);
    Eigen::Quaterniond q_start = Eigen::Quaterniond::Identity();
    std::vector<Move> moves;
    double rest = 0.5;  ///< s before, between and after the moves
  };
  explicit MinimumJerkTrajectory(Params params);
  /// Moves that reach 1 m/s and about 3 m/s² with rotations of up to 90°, as in the paper's
  /// free-motion test.
  static MinimumJerkTrajectory standard();
  TrajectoryPoint at(double t) const override;
  double duration() const override { return duration_; }

  /// The profile s(τ) and its derivatives with respect to t for a move of length T.
  static Scalar3 profile(double t, double T);

 private:
  Params params_;
  std::vector<double> start_times_;
  std::vector<Eigen::Vector3d> p_starts_;
  std::vector<Eigen::Quaterniond> q_starts_;
  double duration_ = 0.0;
};

}  // namespace loadcomp::trajectory
