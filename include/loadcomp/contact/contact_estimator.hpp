#pragma once
/// @file The contact estimator: from an F/T reading and the pose derivatives to the human input
/// (paper Sec. IV, Eq. 28–33; the "load compensation" and "human-input detection" blocks of Fig. 2).

#include <Eigen/Core>

#include "loadcomp/contact/contact_filter.hpp"
#include "loadcomp/contact/low_pass.hpp"
#include "loadcomp/contact/offset_estimator.hpp"
#include "loadcomp/contact/sliding_max.hpp"
#include "loadcomp/contact/uncertainty_threshold.hpp"
#include "loadcomp/core/motion.hpp"
#include "loadcomp/load/compensation.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::contact {

/// Where the F/T sensor's offset F_o (Eq. 30) comes from.
enum class OffsetMode {
  kEstimate,  ///< estimated over the first rest window (offset_estimation); outputs zero until then
  kTare,      ///< the sensor was zeroed at rest, without contact, at the pose of the first sample
              ///< (the paper's F_g_init): F_o = −s·F_g_init at that sample's orientation
  kFixed,     ///< compensation.offset, as given
};

struct ContactEstimatorParams {
  load::CompensationParams compensation;  ///< load Φ (must be set), gravity, reading sign, F_o
  UncertaintyThresholdParams threshold;   ///< Eq. 31–32
  /// The stages before the low-pass (running median, rate limit); see ContactFilter.
  ContactFilterParams filter;
  /// The low-pass; its sample_rate is that of the whole chain (the loop rate).
  LowPassParams low_pass;
  /// true: the dead-zone's threshold is the largest F_th over the filter's memory
  /// (ContactFilter::memory_samples()), so that it covers every error the filtered estimate
  /// still holds; false: F_th of the sample (the paper's).
  bool threshold_hold = true;
  OffsetEstimatorParams offset_estimation;
  OffsetMode offset_mode = OffsetMode::kEstimate;
  /// N ×3, N·m ×3: |reading_i| ≥ range_i is saturation. Default: ATI Mini45 (±145 N x, y,
  /// ±290 N z, ±5 N·m).
  Vector6d sensor_range = (Vector6d() << 145.0, 145.0, 290.0, 5.0, 5.0, 5.0).finished();

  /// These params with the paper's chain and threshold (Sec. IV–V, config/paper.yaml): the
  /// 4th-order 2.5 Hz Butterworth alone (sample rate kept), Eq. 31–32 as printed (no sensor
  /// noise, tilt or offset terms, quadrature, scale 1; F_min, confidence and the load's
  /// uncertainty kept), no hold.
  ContactEstimatorParams with_paper_chain() const;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One step's outputs. Wrenches are [f; τ] (N, N·m) at the sensor origin in sensor axes.
struct ContactEstimate {
  double t = 0.0;                           ///< s
  Vector6d nc = Vector6d::Zero();           ///< Eq. 28: F̂_nc, the sensor's wrench on the load
  Vector6d contact = Vector6d::Zero();      ///< Eq. 30: the environment's wrench on the load, raw
  Vector6d filtered = Vector6d::Zero();     ///< F̂_c_f: contact after the filter
  Vector6d uncertainty = Vector6d::Zero();  ///< Eq. 31: ΔF̂_nc (UncertaintyThreshold's terms)
  Vector6d threshold = Vector6d::Zero();    ///< Eq. 32: F_th = scale ⊙ ΔF̂_nc + F_min (held)
  Vector6d human = Vector6d::Zero();        ///< Eq. 33: F̂_c_h, the input to the admittance control
  bool saturated = false;                   ///< a component of the reading reached its range
  bool offset_ready = false;                ///< F_o known; before that contact..human are zero
};

/// Chains, per sample:
///   F̂_nc = V_s(â_s, ω̂_s, ω̂̇_s, g_s)·Φ̂                 (Eq. 28–29; â_s = R̂ᵀ·â_base, g_s = R̂ᵀ·g_base)
///   F̂_c  = F̂_nc − s·(F_s − F_o)                       (Eq. 30 with explicit signs, see
///                                                       load::Compensation)
///   F̂_c_f = ContactFilter(F̂_c)                        (median, rate limit, low-pass)
///   F_th = scale ⊙ ΔF̂_nc + F_min                       (Eq. 31–32, UncertaintyThreshold),
///          with threshold_hold its largest value over the filter's memory (SlidingMax)
///   F̂_c_h = dead_zone(F̂_c_f, F_th)                    (Eq. 33)
/// The output wrench is the one the human applies to the load, positive along the push.
///
/// Input: the reading F_s (sensor frame, in the configured convention) at time t and the
/// estimated motion of the same instant (MotionEstimate: R̂ = q_base_sensor, â_base with σ in
/// base axes, ω̂, ω̂̇ with σ in sensor axes; an estimation::PoseDerivatives is one). The filter
/// assumes samples at low_pass.sample_rate.
///
/// Offset, by offset_mode: kEstimate — the first samples go to an OffsetEstimator: the status is
/// kNotReady while it collects and kNotAtRest when it refuses a window (it then starts again);
/// the sample that completes it returns kInitialized and the outputs start (filter at zero).
/// kTare — the first sample sets F_o = −s·F_g_init at its orientation and returns kInitialized.
/// kFixed — compensation.offset from the first sample. restart_offset_estimation() runs the
/// estimation again in any mode (the outputs are zero until it completes, the previous F_o is
/// kept until then); set_offset() and set_tared_at() end any estimation.
/// The threshold's parameter error is measured from the window's gravity direction (also
/// from the tare's with set_tared_at(); set_offset() gives it no reference).
///
/// Statuses: kOk; kInitialized (offset just estimated); kNotReady / kNotAtRest (offset still
/// unknown; nc and threshold are computed, the other outputs zero); kSaturated: some |F_s^i| ≥
/// sensor_range^i — the sample is used as is (state advances, `saturated` is set) but the true
/// wrench is unknown, so `human` is forced to zero for that sample; treat it as a fault (note
/// loadcomp::accepted() is false for it). kNonFinite, kBadQuaternion (|‖q̂‖ − 1| above
/// loadcomp::kQuaternionNormTolerance) and kTimeNotIncreasing leave the state and the last estimate
/// untouched.
/// update() is real-time safe: no allocation, no exceptions.
class ContactEstimator {
 public:
  using Params = ContactEstimatorParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit ContactEstimator(const Params& params);

  Status update(double t, const Vector6d& reading_sensor,
                const MotionEstimate& motion) noexcept;

  /// Forgets the filter state and time; with kEstimate, also the offset (estimated again). With
  /// kTare and kFixed the offset is kept: it belongs to the sensor, not to this run (an
  /// estimation under way restarts its window).
  void reset() noexcept;
  /// Sets F_o (reading sign) and stops any offset estimation.
  void set_offset(const Vector6d& offset) noexcept;
  /// The sensor was tared at rest with this orientation (paper's F_g_init); stops estimation.
  void set_tared_at(const Eigen::Quaterniond& q_base_sensor_init) noexcept;
  /// Estimates F_o again from the next rest window (offset_estimation), whatever offset_mode:
  /// the outputs are zero until it completes (kInitialized). Real-time safe.
  void restart_offset_estimation() noexcept;
  /// F_o is being estimated (at start with kEstimate, or after restart_offset_estimation()).
  bool estimating_offset() const noexcept { return !offset_ready_ && !tare_pending_; }

  const ContactEstimate& estimate() const noexcept { return estimate_; }
  const load::Compensation& compensation() const noexcept { return compensation_; }
  const OffsetEstimator& offset_estimator() const noexcept { return offset_estimator_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  load::Compensation compensation_;
  UncertaintyThreshold threshold_;
  ContactFilter filter_;
  SlidingMax<6> threshold_hold_;
  OffsetEstimator offset_estimator_;
  bool offset_ready_ = false;
  bool tare_pending_ = false;  ///< kTare: the next sample's orientation sets F_o
  bool started_ = false;
  double t_last_ = 0.0;
  ContactEstimate estimate_;
};

}  // namespace loadcomp::contact
