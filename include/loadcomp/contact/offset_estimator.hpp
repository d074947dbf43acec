#pragma once
/// @file Estimation of the F/T sensor's offset from an initial rest (paper Sec. IV, the offset
/// term F_o of Eq. 30, when the sensor was not tared).

#include <Eigen/Core>

#include "loadcomp/core/motion.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

/// Thresholds that define "at rest". The defaults accept the first window of the paper's setup
/// (pose noise 10 µm / 1e-5 rad through the default PoseDifferentiator at 500 Hz, its start-up
/// transient included; tests/contact/free_motion_test.cpp) with an ATI Mini45-class sensor, and
/// refuse a window inside a move of MinimumJerkTrajectory::standard().
struct OffsetEstimatorParams {
  double duration = 0.5;                  ///< s, length of the rest window
  double max_speed = 0.01;                ///< m/s, ‖v̂‖ above this is motion
  double max_acceleration = 0.6;          ///< m/s², ‖â‖ above this is motion (the filter's
                                          ///< noise at rest reaches 0.36 m/s² with the paper's pose noise)
  double max_angular_speed = 0.03;        ///< rad/s, ‖ω̂‖
  double max_angular_acceleration = 1.0;  ///< rad/s², ‖ω̂̇‖
  /// N ×3, N·m ×3: standard deviation over the window of (reading − model) above this means
  /// something moved or touched the load (an ATI Mini45's noise is σ ≈ 0.03 N, 8e-4 N·m).
  Vector6d max_residual_std = (Vector6d() << 0.25, 0.25, 0.25, 0.01, 0.01, 0.01).finished();

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Why the last window was refused (OffsetEstimator::refusal()).
struct OffsetRefusal {
  enum Reason {
    kNone,                 ///< no window refused since the last reset()
    kSpeed,                ///< ‖v̂‖ above max_speed
    kAcceleration,         ///< ‖â‖ above max_acceleration
    kAngularSpeed,         ///< ‖ω̂‖ above max_angular_speed
    kAngularAcceleration,  ///< ‖ω̂̇‖ above max_angular_acceleration
    kResidualSpread,       ///< σ of the residual's `component` above max_residual_std
  };
  Reason reason = kNone;
  double t = 0.0;      ///< s, the sample that ended the window
  double value = 0.0;  ///< what was measured (m/s, m/s², rad/s, rad/s², N or N·m)
  double limit = 0.0;  ///< the threshold it exceeded, same unit
  int component = -1;  ///< kResidualSpread: 0…5 for fx fy fz tx ty tz
};

/// The parameter's name of a refusal reason ("max_speed", …; "" for kNone).
const char* to_string(OffsetRefusal::Reason reason) noexcept;

/// Estimates F_o as the mean over a rest window of the residual
///   r_k − s·F_nc,k   (the reading minus the model's non-contact reading, load::Compensation),
/// where at rest F_nc,k is the gravity term at the estimated orientation.
///
/// add() feeds one sample. The window starts at the first sample and lasts `duration`.
/// A sample whose estimated motion exceeds a threshold, or a window whose residual spread
/// exceeds max_residual_std, is refused with Status::kNotAtRest, refusal() says why, and the
/// window restarts at the next sample. While collecting, add() returns kNotReady; the sample that completes a valid
/// window returns kOk, and from then on offset() holds the estimate and add() ignores samples
/// (returns kOk) until reset(). Non-finite input returns kNonFinite, state untouched.
/// add() is real-time safe.
class OffsetEstimator {
 public:
  using Params = OffsetEstimatorParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit OffsetEstimator(const Params& params);

  /// t (s), residual = reading − s·F_nc (N, N·m, sensor axes), motion = the sensor frame's
  /// estimated motion at the same instant.
  Status add(double t, const Vector6d& residual,
             const MotionEstimate& motion) noexcept;
  void reset() noexcept;

  bool done() const noexcept { return done_; }
  /// Mean residual of the accepted window (valid when done()).
  const Vector6d& offset() const noexcept { return mean_; }
  /// Standard deviation of the residual over the current (or accepted) window.
  Vector6d residual_std() const noexcept;
  int samples() const noexcept { return count_; }
  /// The last refusal since reset() (reason kNone if none).
  const OffsetRefusal& refusal() const noexcept { return refusal_; }
  const Params& params() const noexcept { return params_; }

 private:
  bool at_rest(double t, const MotionEstimate& motion) noexcept;

  Params params_;
  bool done_ = false;
  int count_ = 0;
  double t_start_ = 0.0;
  Vector6d mean_ = Vector6d::Zero();
  Vector6d m2_ = Vector6d::Zero();  // Welford's sum of squared deviations
  OffsetRefusal refusal_;
};

}  // namespace loadcomp::contact
