#pragma once
/// @file The paper's baseline (Sec. V): velocities and accelerations of the sensor frame by
/// numerical differentiation of the pose with KDL's diff(), differentiated again for ω̇.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/frames.hpp>

#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"

namespace loadcomp::baseline {

struct KdlDifferentiatorParams {
  double max_dt = 0.5;                      ///< s, a longer gap between samples restarts
  Pose flange_to_sensor;  ///< sensor frame in the flange frame (p_flange_sensor, q_flange_sensor)

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// The baseline's output. Linear quantities are those of the sensor origin in base axes; angular
/// ones are those of the sensor frame relative to the base, in sensor axes (as PoseDerivatives).
struct KdlDerivatives {
  double t = 0.0;                                           ///< s, time of the latest sample
  Eigen::Vector3d v_base_sensor = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a_base_sensor = Eigen::Vector3d::Zero();  ///< m/s²
  Eigen::Vector3d omega_sensor = Eigen::Vector3d::Zero();   ///< rad/s
  Eigen::Vector3d domega_sensor = Eigen::Vector3d::Zero();  ///< rad/s²
};

/// Backward differences of the sensor pose F_k = (R_k, p_k) (base frame), with Δt_k = t_k − t_{k−1}:
///   (v_k, ω_base,k) = KDL::diff(F_{k−1}, F_k, Δt_k)
///                   = ((p_k − p_{k−1})/Δt_k,  R_{k−1}·rotvec(R_{k−1}ᵀR_k)/Δt_k),
///   ω_k = R_{k−1}ᵀ·ω_base,k          (KDL returns the rotation axis in base axes, frames.hpp;
///                                     the axis of R_{k−1}ᵀR_k is the same in R_{k−1} and R_k axes),
///   (a_k, ω̇_k) = KDL::diff(Twist(v_{k−1}, ω_{k−1}), Twist(v_k, ω_k), Δt_k)
///              = ((v_k − v_{k−1})/Δt_k, (ω_k − ω_{k−1})/Δt_k).
/// v, a are base-frame quantities; ω, ω̇ are in sensor axes (ω̇ in sensor axes is the sensor-axis
/// difference of ω, because d/dt(Rᵀω_base) = Rᵀω̇_base − ω×ω = Rᵀω̇_base).
/// v_k and ω_k are the rates at t_k − Δt/2, a_k and ω̇_k those at t_k − Δt: the baseline lags by
/// half a step and one step, and amplifies pose noise by 1/Δt and 1/Δt². The paper follows it with a
/// Parks–McClellan 20 Hz low-pass FIR, which this class does not include.
///
/// Same input and status conventions as estimation::PoseDifferentiator: the flange pose is
/// composed with flange_to_sensor; the first sample, and the first after a gap longer than
/// max_dt, (re)starts (Status::kInitialized, all outputs zero); the second sample gives v and ω
/// (a and ω̇ stay zero, has_acceleration() false); from the third on all four are differences.
/// A sample with non-finite values, a quaternion whose norm is off by more than the tolerance, or
/// a time not after the previous sample's is rejected with a status and leaves the state untouched.
/// `update` is real-time safe: no allocation, no exceptions, no I/O.
class KdlDifferentiator {
 public:
  using Params = KdlDifferentiatorParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit KdlDifferentiator(const Params& params);

  Status update(const estimation::FlangePoseSample& sample) noexcept;
  /// Forgets every sample: the next one initialises.
  void reset() noexcept { samples_ = 0; }

  bool initialized() const noexcept { return samples_ > 0; }
  /// True once v and ω are differences (two samples since the (re)start).
  bool has_velocity() const noexcept { return samples_ >= 2; }
  /// True once a and ω̇ are differences (three samples since the (re)start).
  bool has_acceleration() const noexcept { return samples_ >= 3; }
  const KdlDerivatives& estimate() const noexcept { return estimate_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  KDL::Frame F_flange_sensor_;
  int samples_ = 0;  ///< since the (re)start, saturates at 3
  double t_last_ = 0.0;
  KDL::Frame F_base_sensor_last_;
  KDL::Twist rates_last_;  ///< (v_base_sensor, ω_sensor) of the previous sample
  KdlDerivatives estimate_;
};

}  // namespace loadcomp::baseline
