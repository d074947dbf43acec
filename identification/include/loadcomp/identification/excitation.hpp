#pragma once
/// @file An exciting trajectory for payload identification: smooth, bounded, and
/// chosen so that the stacked regressor of Eq. 29 is well conditioned.

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/trajectory/trajectory.hpp"

namespace loadcomp::identification {

/// Configuration of ExcitationTrajectory. Defaults: 24 s at robot-friendly limits (the paper's
/// free-motion test goes up to 1 m/s and 3 m/s²).
struct ExcitationParams {
  double duration = 24.0;  ///< s, total length
  double fade = 2.0;       ///< s, length of the smooth fade-in and fade-out windows
  Eigen::Vector3d p_center = Eigen::Vector3d(0.5, 0.0, 0.4);  ///< m, base axes; start and end
  /// Orientation at start and end (and the centre of the rotations). Default: sensor z down.
  Eigen::Quaterniond q_center = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
  /// m, |p − p_center| per base axis stays below this.
  Eigen::Vector3d workspace_half_extent = Eigen::Vector3d(0.20, 0.20, 0.15);
  double max_angle = 1.2;                  ///< rad, |θ_i| about each axis; 0 gives no rotation
  double max_speed = 1.0;                  ///< m/s, ‖v‖
  double max_acceleration = 3.0;           ///< m/s², ‖a‖
  double max_angular_speed = 2.5;          ///< rad/s, ‖ω‖
  double max_angular_acceleration = 10.0;  ///< rad/s², ‖ω̇‖
  /// The frequencies are distinct multiples of frequency_step in [min_frequency, max_frequency].
  double min_frequency = 0.1;   ///< Hz
  double max_frequency = 1.0;   ///< Hz
  double frequency_step = 0.05; ///< Hz
  int harmonics = 3;            ///< sinusoids per coordinate (3 positions, 3 angles)
  int candidates = 12;          ///< random parameter sets tried; the best conditioned is kept
  std::uint64_t seed = 1;
  Eigen::Vector3d g_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², for the regressor
  double check_rate = 250.0;  ///< Hz, samples on which limits and conditioning are evaluated

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// What the configuration achieved, evaluated at check_rate.
struct ExcitationReport {
  /// cond([V_s | I₆]) stacked over the motion, columns scaled to unit norm (16 unknowns: Φ and
  /// the offset), the exact motion's regressor.
  double condition_number = 0.0;
  int candidate = -1;  ///< index of the chosen candidate
  double peak_speed = 0.0, peak_acceleration = 0.0;                  ///< m/s, m/s²
  double peak_angular_speed = 0.0, peak_angular_acceleration = 0.0;  ///< rad/s, rad/s²
  double peak_angle = 0.0;                                           ///< rad
  Eigen::Vector3d peak_excursion = Eigen::Vector3d::Zero();          ///< m per base axis
};

/// A windowed sum of harmonics on the three position coordinates and on three angles about the
/// base-fixed axes x, y, z (composed as in compose_rotations, so the rotation axis changes):
///   x_j(t) = c_j + w(t)·g_j(t),  θ_i(t) = w(t)·g_{3+i}(t),  g(t) = Σ_k A_k·sin(2π f_k t + φ_k),
///   w(t) = s(t/T_f) rising, 1, s((T − t)/T_f) falling, with the minimum-jerk s(τ),
/// so that position, velocity and acceleration are exactly c, 0, 0 at t = 0 and t = T
/// (x' = w'g + wg', x'' = w''g + 2w'g' + wg'', exact).
///
/// Configuration: `candidates` sets of frequencies (distinct across the six coordinates),
/// amplitudes ∝ 1/f and phases are drawn from the seed; each is scaled (translation linearly,
/// rotation iteratively) until every limit holds with a 1 % margin at check_rate, and the one
/// with the smallest condition number of the column-scaled stacked regressor is kept.
/// Throws std::invalid_argument from the constructor; at() is then cheap and const.
class ExcitationTrajectory final : public trajectory::Trajectory {
 public:
  using Params = ExcitationParams;
  using Term = trajectory::SineTerm;
  static constexpr int kCoordinates = 6;  ///< x, y, z, θ_x, θ_y, θ_z
  using Terms = std::array<std::vector<Term>, kCoordinates>;

  explicit ExcitationTrajectory(const Params& params);

  trajectory::TrajectoryPoint at(double t) const override;
  double duration() const override { return params_.duration; }

  const ExcitationReport& report() const noexcept { return report_; }
  const Terms& terms() const noexcept { return terms_; }
  const Params& params() const noexcept { return params_; }

 private:
  static trajectory::TrajectoryPoint evaluate(const Params& params, const Terms& terms, double t);
  Params params_;
  Terms terms_;
  ExcitationReport report_;
};

}  // namespace loadcomp::identification
