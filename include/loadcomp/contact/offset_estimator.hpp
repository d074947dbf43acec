#pragma once
/// @file Estimation of the F/T sensor's offset from an initial rest (paper Sec. IV, the offset
/// term F_o of Eq. 30, when the sensor was not tared).

#include <array>

#include <Eigen/Core>

#include "loadcomp/core/motion.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/load/compensation.hpp"

namespace loadcomp::contact {

/// What makes a window "at rest without contact". The residual is the reading minus the
/// load's gravity at the estimated orientation: it holds the sensor's noise and whatever
/// touches or accelerates the load, but not the pose differentiator's noise, so these limits
/// hold for any load and any differentiator. Defaults: the paper's setup (pose noise 10 µm /
/// 1e-5 rad through the default PoseDifferentiator at 500 Hz, start-up included) and a still
/// 50 kg payload on a ±2500 N sensor with σ 0.2 N / 0.01 N·m are accepted
/// (tests/contact/offset_estimator_test.cpp); a move of MinimumJerkTrajectory::standard(), a
/// 1 N push that starts or ends inside the window and a push held through it are refused.
struct OffsetEstimatorParams {
  double duration = 0.5;                  ///< s, length of the rest window
  double max_speed = 0.01;                ///< m/s, ‖v̂‖ above this is motion
  double max_acceleration = 0.6;          ///< m/s², ‖â‖ above this is motion (the paper's
                                          ///< filters' noise at rest reaches 0.36 m/s² at its pose noise)
  double max_angular_speed = 0.03;        ///< rad/s, ‖ω̂‖
  double max_angular_acceleration = 1.0;  ///< rad/s², ‖ω̂̇‖
  /// N ×3, N·m ×3: standard deviation of the residual over the window above this is a sensor
  /// far noisier than expected, or vibration (an ATI Mini45's noise is σ ≈ 0.03 N, 8e-4 N·m).
  Vector6d max_residual_std = (Vector6d() << 0.25, 0.25, 0.25, 0.02, 0.02, 0.02).finished();
  /// N ×3, N·m ×3: the mean of the residual over each fifth of the window may differ from the
  /// window's mean by at most this: a push that starts, ends or varies, or a motion, moves
  /// these means; white sensor noise moves them by σ/√(samples/5) (0.2 N at 500 Hz: 0.03 N).
  Vector6d max_residual_drift = (Vector6d() << 0.1, 0.1, 0.1, 0.005, 0.005, 0.005).finished();
  /// N ×3, N·m ×3: the largest offset the sensor has; a larger estimate (a push held through
  /// the whole window) is refused. Default: 5 % of an ATI Mini45's range.
  Vector6d max_offset = (Vector6d() << 7.0, 7.0, 14.0, 0.25, 0.25, 0.25).finished();
  /// The sensor may have been zeroed with the load on, at a pose not known: an estimate that is
  /// the load's weight at some orientation (F_o = s·[m g₀; m c × g₀]) plus a zero error within
  /// max_offset is accepted too. A push of about m·|g| then passes for such a tare (on a 1 kg
  /// load any push below ~15 N does), so it is off by default.
  bool tare_under_load = false;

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
    kResidualDrift,        ///< a fifth's mean of `component` off the window's by max_residual_drift
    kOffset,               ///< |F_o| of `component` above max_offset (and not a tare under the load)
  };
  Reason reason = kNone;
  double t = 0.0;      ///< s, the sample that ended the window
  double value = 0.0;  ///< what was measured (m/s, m/s², rad/s, rad/s², N or N·m)
  double limit = 0.0;  ///< the threshold it exceeded, same unit
  int component = -1;  ///< kResidualSpread, kResidualDrift, kOffset: 0…5 for fx fy fz tx ty tz
};

/// The parameter's name of a refusal reason ("max_speed", …; "" for kNone).
const char* to_string(OffsetRefusal::Reason reason) noexcept;

/// Estimates F_o as the mean over a rest window of the residual
///   r_k = reading_k − s·F_g(R̂_k),   F_g(R) = V_s(0, 0, 0, Rᵀg_base)·Φ̂   (load::Compensation),
/// the reading minus the model's reading of the load at rest at the estimated orientation.
///
/// add() feeds one sample. The window starts at the first sample and lasts `duration`.
/// A sample whose estimated motion exceeds a limit is refused at once; at the end of the window
/// it is refused if the residual's drift or spread exceeds its limit (checked in that order),
/// or if the mean is not a plausible offset: every |F_o^i| within max_offset^i, or (with
/// tare_under_load) F_o = s·[m·g₀; h × g₀] + e with g₀ the least-squares fit (weighted with
/// 1/max_offset) on the sphere |g₀| = |g|, and every |e^i| within max_offset^i. A refusal returns Status::kNotAtRest, refusal() says why,
/// and the window restarts at the next sample. While collecting, add() returns kNotReady; the
/// sample that completes a valid window returns kOk, and from then on offset() holds the
/// estimate and add() ignores samples (returns kOk) until reset(). Non-finite input returns
/// kNonFinite, state untouched. add() is real-time safe.
class OffsetEstimator {
 public:
  using Params = OffsetEstimatorParams;
  static constexpr int kSegments = 5;  ///< parts of the window compared by max_residual_drift

  /// Validates params and the model (its load, gravity and reading sign are used; its offset
  /// is not); throws std::invalid_argument naming the field.
  OffsetEstimator(const Params& params, const load::CompensationParams& model);

  /// t (s), the reading (sensor frame, configured convention) and the sensor frame's estimated
  /// motion at the same instant.
  Status add(double t, const Vector6d& reading_sensor, const MotionEstimate& motion) noexcept;
  void reset() noexcept;

  bool done() const noexcept { return done_; }
  /// Mean residual of the accepted window (valid when done()).
  const Vector6d& offset() const noexcept { return mean_; }
  /// Standard error of offset(): residual_std()/√samples.
  Vector6d offset_std() const noexcept;
  /// m/s², mean of R̂ᵀg_base over the window: the gravity in sensor axes that the parameter
  /// error of the load model was measured at.
  Eigen::Vector3d gravity_sensor() const noexcept;
  /// Standard deviation of the residual over the current (or accepted) window.
  Vector6d residual_std() const noexcept;
  int samples() const noexcept { return count_; }
  /// The last refusal since reset() (reason kNone if none).
  const OffsetRefusal& refusal() const noexcept { return refusal_; }
  const Params& params() const noexcept { return params_; }

 private:
  bool at_rest(double t, const MotionEstimate& motion) noexcept;
  /// The window is complete: checks spread, drift and plausibility; false after a refusal.
  bool accept(double t) noexcept;
  bool plausible(const Vector6d& offset) const noexcept;
  void refuse(OffsetRefusal::Reason reason, double t, double value, double limit, int component) noexcept;

  Params params_;
  load::Compensation model_;
  bool done_ = false;
  int count_ = 0;
  double t_start_ = 0.0;
  Vector6d mean_ = Vector6d::Zero();
  Vector6d m2_ = Vector6d::Zero();  // Welford's sum of squared deviations
  std::array<Vector6d, kSegments> segment_sum_{};
  std::array<int, kSegments> segment_count_{};
  Eigen::Vector3d g_sum_ = Eigen::Vector3d::Zero();
  OffsetRefusal refusal_;
};

}  // namespace loadcomp::contact
