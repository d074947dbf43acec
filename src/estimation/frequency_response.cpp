#include "loadcomp/estimation/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "loadcomp/estimation/so3.hpp"

namespace loadcomp::estimation {

namespace {

using Complex = std::complex<double>;

const Eigen::Vector3d kAxis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
const Eigen::Vector3d kStart(0.5, 0.0, 0.4);

/// One sample of the drive: position, orientation and the true a_x, u·ω̇.
struct Drive {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  double a, domega;
};

Drive sinusoid(double f, double t) {
  const double w = 2.0 * M_PI * f;
  const double A = 1.0 / (w * w), B = std::min(A, 0.5);
  Drive d;
  d.p = kStart + Eigen::Vector3d::UnitX() * A * std::sin(w * t);
  d.q = so3::exp(kAxis * B * std::sin(w * t));
  d.a = -A * w * w * std::sin(w * t);
  d.domega = -B * w * w * std::sin(w * t);
  return d;
}

Drive parabola(double t) {
  Drive d;
  d.p = kStart + Eigen::Vector3d::UnitX() * 0.5 * t * t;
  d.q = so3::exp(kAxis * 0.5 * t * t);
  d.a = 1.0;
  d.domega = 1.0;
  return d;
}

/// Least-squares fit x ≈ c·cos ωt + s·sin ωt + d over the samples; the phasor X = c − j·s of
/// x = Re(X·e^{jωt}). Exact for a sinusoid plus a constant, whatever the window.
class PhasorFit {
 public:
  explicit PhasorFit(double w) : w_(w) {}
  void add(double t, double x) {
    const Eigen::Vector3d r(std::cos(w_ * t), std::sin(w_ * t), 1.0);
    normal_ += r * r.transpose();
    rhs_ += r * x;
  }
  Complex phasor() const {
    const Eigen::Vector3d c = normal_.ldlt().solve(rhs_);
    return {c(0), -c(1)};
  }

 private:
  double w_;
  Eigen::Matrix3d normal_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs_ = Eigen::Vector3d::Zero();
};

FrequencyPoint measure(const PoseDifferentiatorParams& params, double f) {
  PoseDifferentiator diff(params);
  const double dt = params.nominal_dt;
  constexpr double kSettle = 2.0, kMinFit = 2.0;
  FrequencyPoint point;
  point.frequency = f;
  if (f == 0.0) {
    const int begin = static_cast<int>(std::lround(4.0 / dt)), end = static_cast<int>(std::lround(5.0 / dt));
    double a = 0.0, domega = 0.0;
    for (int k = 0; k <= end; ++k) {
      const Drive d = parabola(k * dt);
      diff.update({k * dt, d.p, d.q});
      if (k < begin) continue;
      a += diff.estimate().a_base_sensor.x();
      domega += kAxis.dot(diff.estimate().domega_sensor);
    }
    point.linear = a / (end - begin + 1);
    point.angular = domega / (end - begin + 1);
    return point;
  }
  const int settle = static_cast<int>(std::ceil(kSettle / dt));
  const int fit = static_cast<int>(std::ceil(std::ceil(kMinFit * f) / (f * dt)));  // whole periods
  const double w = 2.0 * M_PI * f;
  PhasorFit a(w), a_true(w), domega(w), domega_true(w);
  for (int k = 0; k < settle + fit; ++k) {
    const double t = k * dt;
    const Drive d = sinusoid(f, t);
    diff.update({t, d.p, d.q});
    if (k < settle) continue;
    a.add(t, diff.estimate().a_base_sensor.x());
    a_true.add(t, d.a);
    domega.add(t, kAxis.dot(diff.estimate().domega_sensor));
    domega_true.add(t, d.domega);
  }
  point.linear = a.phasor() / a_true.phasor();
  point.angular = domega.phasor() / domega_true.phasor();
  return point;
}

GainPeak peak_of(const std::vector<FrequencyPoint>& response, bool linear) {
  GainPeak peak;
  for (const FrequencyPoint& p : response) {
    const double g = FrequencyPoint::gain_db(linear ? p.linear : p.angular);
    if (g > peak.gain_db) peak = {g, p.frequency};
  }
  return peak;
}

}  // namespace

std::vector<FrequencyPoint> frequency_response(const PoseDifferentiatorParams& params,
                                               const std::vector<double>& frequencies) {
  params.validate();
  const double nyquist = 0.5 / params.nominal_dt;
  std::vector<FrequencyPoint> out;
  out.reserve(frequencies.size());
  for (const double f : frequencies) {
    if (!(f >= 0.0 && f < nyquist))
      throw std::invalid_argument("frequency " + std::to_string(f) +
                                  " Hz: must be in [0, 1/(2·nominal_dt))");
    out.push_back(measure(params, f));
  }
  return out;
}

GainPeak linear_peak(const std::vector<FrequencyPoint>& response) { return peak_of(response, true); }
GainPeak angular_peak(const std::vector<FrequencyPoint>& response) { return peak_of(response, false); }

}  // namespace loadcomp::estimation
