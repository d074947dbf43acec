#pragma once
/// @file Frequency response of a pose differentiator configuration: gain and phase of its
/// acceleration estimates (â against the true a, ω̂̇ against the true ω̇), measured by driving
/// a PoseDifferentiator with noise-free sinusoids. Offline (allocates).

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::estimation {

/// The estimate relative to the truth at one frequency: H = Z_estimate / Z_truth, with Z the
/// phasor at that frequency (1 for a perfect differentiator; arg H < 0 is a lag).
struct FrequencyPoint {
  double frequency = 0.0;               ///< Hz
  std::complex<double> linear = 1.0;    ///< â_x / a_x
  std::complex<double> angular = 1.0;   ///< ω̂̇ / ω̇ along the rotation axis

  static double gain_db(std::complex<double> h) { return 20.0 * std::log10(std::abs(h)); }
  static double phase_deg(std::complex<double> h) { return std::arg(h) * 180.0 / M_PI; }
};

/// Per frequency f (Hz, 0 ≤ f < 1/(2·nominal_dt)), one run of a fresh PoseDifferentiator at the
/// step params.nominal_dt on a noise-free pose:
/// - f > 0: p_x(t) = A·sin(2πft) with A = 1/(2πf)² m (a of amplitude 1 m/s²), and a rotation by
///   θ(t) = B·sin(2πft) about the fixed unit axis u = (1, 2, 3)/√14 (body and base alike),
///   B = min(1/(2πf)², 0.5) rad; after 2 s of settling, Z is the phasor of a least-squares fit
///   of c·cos + s·sin + constant over the whole periods of the next ≥ 2 s, for â_x and a_x, for
///   u·ω̂̇ and u·ω̇.
/// - f = 0: constant a = 1 m/s² along x and ω̇ = 1 rad/s² about u from rest; H is the estimate
///   over the truth averaged over the second second after 4 s.
/// Throws std::invalid_argument for invalid params or a frequency outside the range.
std::vector<FrequencyPoint> frequency_response(const PoseDifferentiatorParams& params,
                                               const std::vector<double>& frequencies);

/// The frequency response's highest gain (dB) over the points, and where (Hz).
struct GainPeak {
  double gain_db = -1e300;
  double frequency = 0.0;
};
GainPeak linear_peak(const std::vector<FrequencyPoint>& response);
GainPeak angular_peak(const std::vector<FrequencyPoint>& response);

}  // namespace loadcomp::estimation
