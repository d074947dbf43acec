#include "loadcomp/sim/human.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "loadcomp/core/validate.hpp"

namespace loadcomp::sim {

void HumanParams::validate() const {
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Push& p = pushes[i];
    const std::string f = "pushes[" + std::to_string(i) + "].";
    require_finite(p.start, f + "start");
    require_positive(p.ramp, f + "ramp");
    require(std::isfinite(p.duration) && p.duration >= 2.0 * p.ramp, f + "duration",
                  "must be at least 2·ramp");
    require_finite(p.force_base, f + "force");
    require_finite(p.point_load, f + "point");
  }
  for (std::size_t i = 0; i < impacts.size(); ++i) {
    const Impact& p = impacts[i];
    const std::string f = "impacts[" + std::to_string(i) + "].";
    require_finite(p.time, f + "time");
    require_positive(p.duration, f + "duration");
    require_finite(p.force_base, f + "force");
    require_finite(p.point_load, f + "point");
  }
}

Human::Human(HumanParams params) : params_(std::move(params)) { params_.validate(); }

double Human::window(const Push& p, double t) noexcept {
  const double end = p.start + p.duration;
  if (t <= p.start || t >= end) return 0.0;
  const double u = std::min({1.0, (t - p.start) / p.ramp, (end - t) / p.ramp});
  return 0.5 - 0.5 * std::cos(M_PI * u);
}

namespace {
double pulse(const Impact& p, double t) noexcept {
  if (t <= p.time || t >= p.time + p.duration) return 0.0;
  return std::sin(M_PI * (t - p.time) / p.duration);
}
}  // namespace

Eigen::Vector3d Human::force_base(double t) const noexcept {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const Push& p : params_.pushes) f += window(p, t) * p.force_base;
  for (const Impact& p : params_.impacts) f += pulse(p, t) * p.force_base;
  return f;
}

Vector6d Human::wrench_load(double t, const Eigen::Quaterniond& q_base_load) const noexcept {
  Vector6d w = Vector6d::Zero();
  const Eigen::Quaterniond q_load_base = q_base_load.conjugate();
  auto add = [&](double scale, const Eigen::Vector3d& force_base, const Eigen::Vector3d& point) {
    if (scale == 0.0) return;
    const Eigen::Vector3d f = q_load_base * (scale * force_base);
    w.head<3>() += f;
    w.tail<3>() += point.cross(f);
  };
  for (const Push& p : params_.pushes) add(window(p, t), p.force_base, p.point_load);
  for (const Impact& p : params_.impacts) add(pulse(p, t), p.force_base, p.point_load);
  return w;
}

}  // namespace loadcomp::sim
