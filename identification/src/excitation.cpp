#include "loadcomp/identification/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "loadcomp/identification/batch_identification.hpp"
#include "loadcomp/core/validate.hpp"

namespace loadcomp::identification {
namespace {

constexpr double kMargin = 0.99;  // limits are met with 1 % to spare

/// w(t): minimum-jerk fade-in over [0, T_f], 1, fade-out over [T − T_f, T].
trajectory::Scalar3 window(double t, double T, double fade) {
  if (t < fade) return trajectory::MinimumJerkTrajectory::profile(t, fade);
  if (t > T - fade) {
    const trajectory::Scalar3 s = trajectory::MinimumJerkTrajectory::profile(T - t, fade);
    return {s.value, -s.d1, s.d2};
  }
  return {1.0, 0.0, 0.0};
}

trajectory::Scalar3 product(const trajectory::Scalar3& w, const trajectory::Scalar3& g) {
  return {w.value * g.value, w.d1 * g.value + w.value * g.d1,
          w.d2 * g.value + 2.0 * w.d1 * g.d1 + w.value * g.d2};
}

struct Peaks {
  Eigen::Vector3d excursion = Eigen::Vector3d::Zero();
  double speed = 0, acceleration = 0, angle = 0, angular_speed = 0, angular_acceleration = 0;
};

void scale(ExcitationTrajectory::Terms& terms, int first, int last, double factor) {
  for (int j = first; j < last; ++j)
    for (auto& term : terms[j]) term.amplitude *= factor;
}

}  // namespace

void ExcitationParams::validate() const {
  require_positive(duration, "excitation.duration");
  require_positive(fade, "excitation.fade");
  require(2.0 * fade < duration, "excitation.fade", "must be shorter than half the duration");
  require_finite(p_center, "excitation.p_center");
  require_unit(q_center, "excitation.q_center");
  require_positive(workspace_half_extent, "excitation.workspace_half_extent");
  require_finite(max_angle, "excitation.max_angle");
  require(max_angle >= 0.0 && max_angle <= M_PI, "excitation.max_angle",
                "must be in [0, pi]");
  require_positive(max_speed, "excitation.max_speed");
  require_positive(max_acceleration, "excitation.max_acceleration");
  require_positive(max_angular_speed, "excitation.max_angular_speed");
  require_positive(max_angular_acceleration, "excitation.max_angular_acceleration");
  require_positive(min_frequency, "excitation.min_frequency");
  require_positive(frequency_step, "excitation.frequency_step");
  require(max_frequency > min_frequency, "excitation.max_frequency",
                "must exceed min_frequency");
  require(harmonics >= 1, "excitation.harmonics", "must be at least 1");
  const int grid = static_cast<int>(std::floor((max_frequency - min_frequency) / frequency_step)) + 1;
  require(grid >= ExcitationTrajectory::kCoordinates * harmonics, "excitation.frequency_step",
                "the frequency grid must hold 6 * harmonics distinct frequencies");
  require(candidates >= 1, "excitation.candidates", "must be at least 1");
  require_finite(g_base, "excitation.g_base");
  require_positive(check_rate, "excitation.check_rate");
  require(check_rate >= 20.0 * max_frequency, "excitation.check_rate",
                "must be at least 20 * max_frequency");
}

trajectory::TrajectoryPoint ExcitationTrajectory::evaluate(const Params& p, const Terms& terms, double t) {
  trajectory::TrajectoryPoint out;
  out.t = t;
  const trajectory::Scalar3 w = window(t, p.duration, p.fade);
  for (int i = 0; i < 3; ++i) {
    const trajectory::Scalar3 x = product(w, trajectory::sum_of_sines(terms[i], t));
    out.p_base(i) = p.p_center(i) + x.value;
    out.v_base(i) = x.d1;
    out.a_base(i) = x.d2;
  }
  const std::vector<trajectory::AxisRotation> rotations = {
      {Eigen::Vector3d::UnitX(), product(w, trajectory::sum_of_sines(terms[3], t))},
      {Eigen::Vector3d::UnitY(), product(w, trajectory::sum_of_sines(terms[4], t))},
      {Eigen::Vector3d::UnitZ(), product(w, trajectory::sum_of_sines(terms[5], t))}};
  trajectory::compose_rotations(p.q_center, rotations, out);
  return out;
}

ExcitationTrajectory::ExcitationTrajectory(const Params& params)
    : params_(validated(params)) {
  params_.q_center.normalize();
  const Params& p = params_;
  const int n_check = static_cast<int>(std::ceil(p.duration * p.check_rate));
  const auto times = [&](int k) { return p.duration * k / n_check; };
  const auto peaks_of = [&](const Terms& terms) {
    Peaks pk;
    for (int k = 0; k <= n_check; ++k) {
      const trajectory::TrajectoryPoint x = evaluate(p, terms, times(k));
      pk.excursion = pk.excursion.cwiseMax((x.p_base - p.p_center).cwiseAbs());
      pk.speed = std::max(pk.speed, x.v_base.norm());
      pk.acceleration = std::max(pk.acceleration, x.a_base.norm());
      pk.angular_speed = std::max(pk.angular_speed, x.omega_body.norm());
      pk.angular_acceleration = std::max(pk.angular_acceleration, x.domega_body.norm());
      const trajectory::Scalar3 w = window(times(k), p.duration, p.fade);
      for (int j = 3; j < 6; ++j)
        pk.angle = std::max(pk.angle, std::abs(w.value * trajectory::sum_of_sines(terms[j], times(k)).value));
    }
    return pk;
  };

  // The engine's output is fixed by the standard, std's distributions and std::shuffle are not:
  // the uniform variates (top 53 bits) and the Fisher–Yates shuffle are written out so that every
  // standard library builds the same trajectory from a seed.
  std::mt19937_64 rng(p.seed);
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<double> grid;
  for (double f = p.min_frequency; f <= p.max_frequency + 1e-9; f += p.frequency_step)
    grid.push_back(f);

  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < p.candidates; ++c) {
    for (std::size_t i = grid.size(); i > 1; --i) std::swap(grid[i - 1], grid[rng() % i]);
    Terms terms;
    for (int j = 0; j < kCoordinates; ++j)
      for (int k = 0; k < p.harmonics; ++k) {
        const double f = grid[j * p.harmonics + k];
        terms[j].push_back({(0.5 + 0.5 * unit()) / f, f, 2.0 * M_PI * unit()});
      }
    // Translation: every translational quantity is linear in the amplitudes.
    Peaks pk = peaks_of(terms);
    double s = std::min({p.max_speed / pk.speed, p.max_acceleration / pk.acceleration,
                         (p.workspace_half_extent.array() / pk.excursion.array()).minCoeff()});
    scale(terms, 0, 3, kMargin * s);
    // Rotation: ω and ω̇ are not linear in the amplitudes (the axis composition); iterate.
    if (p.max_angle == 0.0) {
      scale(terms, 3, 6, 0.0);
    } else {
      for (int it = 0; it < 30; ++it) {
        pk = peaks_of(terms);
        s = std::min({p.max_angle / pk.angle, p.max_angular_speed / pk.angular_speed,
                      p.max_angular_acceleration / pk.angular_acceleration});
        if (s >= kMargin && s <= 1.0) break;
        scale(terms, 3, 6, 0.5 * (1.0 + kMargin) * s);
      }
    }
    pk = peaks_of(terms);
    const bool within = pk.speed <= p.max_speed && pk.acceleration <= p.max_acceleration &&
                        (pk.excursion.array() <= p.workspace_half_extent.array()).all() &&
                        pk.angle <= p.max_angle && pk.angular_speed <= p.max_angular_speed &&
                        pk.angular_acceleration <= p.max_angular_acceleration;
    if (!within) continue;

    std::vector<load::SensorMotion> motions;
    motions.reserve(n_check + 1);
    for (int k = 0; k <= n_check; ++k) {
      const trajectory::TrajectoryPoint x = evaluate(p, terms, times(k));
      motions.push_back(load::to_sensor_motion(x.q_base.toRotationMatrix(), x.a_base,
                                               x.omega_body, x.domega_body, p.g_base));
    }
    const double cond = stacked_condition_number(motions, true);
    if (report_.candidate < 0 || cond < best) {
      best = cond;
      terms_ = terms;
      report_ = {cond,          c,        pk.speed, pk.acceleration, pk.angular_speed,
                 pk.angular_acceleration, pk.angle, pk.excursion};
    }
  }
  require(report_.candidate >= 0, "excitation", "no candidate met the limits");
}

trajectory::TrajectoryPoint ExcitationTrajectory::at(double t) const {
  return evaluate(params_, terms_, std::clamp(t, 0.0, params_.duration));
}

}  // namespace loadcomp::identification
