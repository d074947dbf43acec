#pragma once
/// @file Calibration of the contact threshold's scale from a log without contact: the
/// threshold as low as the log allows, with a stated margin above every error in it.

#include <span>

#include <Eigen/Core>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

struct ThresholdCalibrationParams {
  /// The fitted threshold is at least `margin` times every filtered residual of the log
  /// (> 1; 1.5: half as much again as the worst error seen).
  double margin = 1.5;
  /// Lower bound of the fitted scale (> 0): a log whose residual is covered by F_min alone
  /// still keeps this much of ΔF_nc.
  double min_scale = 0.05;
  /// s skipped after the offset becomes known (the filter starts from zero then).
  double settle = 0.0;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Fits UncertaintyThresholdParams::scale per component i to samples of a run without contact
/// (ContactEstimate: the filtered residual F̂_c_f and ΔF̂_nc of the same chain):
///   s_i = max(min_scale, max_k (margin·|F̂_c_f,k^i| − F_min^i) / ΔF̂_nc,k^i),
/// (a sample with ΔF̂_nc = 0 and margin·|F̂_c_f| > F_min cannot be covered: the scale becomes +∞
/// and validation of the threshold rejects it — raise F_min),
/// the smallest scale with margin·|F̂_c_f,k^i| ≤ s_i·ΔF̂_nc,k^i + F_min^i at every sample: with it
/// the dead-zone (Eq. 33) keeps that log's output at zero with the margin to spare. The
/// log should hold the motions of the task (speeds, accelerations, rotations) and no contact;
/// F̂_c_f depends on the chain (ContactFilter), so fit and use it with the same chain.
/// Samples before the offset is known (and `settle` s after) are skipped. add() is real-time
/// safe.
class ThresholdCalibration {
 public:
  using Params = ThresholdCalibrationParams;

  /// f_min: the F_min the scale will be used with. Validates; throws std::invalid_argument.
  ThresholdCalibration(const Params& params, const Vector6d& f_min);

  void add(const ContactEstimate& estimate) noexcept;

  /// The fitted scale (min_scale everywhere before any sample).
  Vector6d scale() const noexcept { return scale_.cwiseMax(params_.min_scale); }
  int samples() const noexcept { return samples_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  Vector6d f_min_;
  Vector6d scale_ = Vector6d::Zero();
  bool have_ready_ = false;
  double t_ready_ = 0.0;
  int samples_ = 0;
};

/// The fitted scale over a whole log: ThresholdCalibration fed with every estimate.
Vector6d fit_threshold_scale(std::span<const ContactEstimate> log, const Vector6d& f_min,
                             const ThresholdCalibrationParams& params = {});

}  // namespace loadcomp::contact
