#pragma once
/// @file The pose differentiator: velocities and accelerations of the sensor frame, with their σ,
/// from the robot's reported flange pose alone (paper Sec. III, the first block of Fig. 2), with
/// a choice of kinematic model and of orientation filter.

#include <array>
#include <string_view>
#include <variant>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loadcomp/core/motion.hpp"
#include "loadcomp/core/status.hpp"
#include "loadcomp/core/types.hpp"
#include "loadcomp/core/imu_sample.hpp"
#include "loadcomp/estimation/error_state_quaternion_filter.hpp"
#include "loadcomp/estimation/imu_fusion.hpp"
#include "loadcomp/estimation/linear_kalman_filter.hpp"
#include "loadcomp/estimation/quaternion_ekf.hpp"
#include "loadcomp/estimation/servo_model.hpp"

namespace loadcomp::estimation {

/// The kinematic model of both filters (`differentiator.model`).
enum class DifferentiatorModel {
  /// The paper's: constant acceleration, diagonal Q (Sec. V), given per second.
  kPaper,
  /// Constant acceleration, driven by white jerk (continuous, exactly discretised).
  kConstantAcceleration,
  /// Constant jerk: [p, v, a, j] and [q, ω, ω̇, ω̈], driven by white snap.
  kConstantJerk,
};

/// The orientation filter (`differentiator.angular.filter`).
enum class AngularFilter {
  kEkf,   ///< the paper's additive-quaternion EKF (QuaternionEkf, Eq. 23–27); model paper only
  kEskf,  ///< error-state EKF on SO(3) (ErrorStateQuaternionFilter, extended)
  kUkf,   ///< unscented filter on SO(3) (ErrorStateQuaternionFilter, unscented)
};

/// What the published σ (`*_std`, Eq. 31's input) describes (`differentiator.sigma`).
enum class DifferentiatorSigma {
  /// √diag(P) of the filters, as in the paper: what the filter expects from its own
  /// fictitious process noise, not what the estimate is off by.
  kFilter,
  /// What the estimate is off by (model constant_jerk): the pose noise's share of the steady
  /// state, a bound of the lag that grows with the estimated jerk, and a transient's excess.
  kError,
};

std::string_view to_string(DifferentiatorModel model) noexcept;
std::string_view to_string(AngularFilter filter) noexcept;
std::string_view to_string(DifferentiatorSigma sigma) noexcept;

/// Tuning of the position filter (`differentiator.linear`), base axes [x, y, z].
struct LinearModelParams {
  /// m², R_l: variance of the reported position per axis (every model). (10 µm)².
  Eigen::Vector3d measurement_noise = Eigen::Vector3d::Constant(1e-10);
  double initial_velocity_std = 1.0;       ///< m/s, prior σ of v at (re)start
  double initial_acceleration_std = 10.0;  ///< m/s², prior σ of a
  double initial_jerk_std = 10.0;          ///< m/s³, prior σ of j (constant_jerk)

  /// Model paper: diag(Q_l) per second, [p_x p_y p_z v_x v_y v_z a_x a_y a_z] (m²/s, m²/s³,
  /// m²/s⁵), Q = Δt·diag. Sec. V's per-step values ÷ 2 ms: at 500 Hz this is the paper's Q_l.
  struct Paper {
    Eigen::Matrix<double, 9, 1> process_noise =
        (Eigen::Matrix<double, 9, 1>() << 0, 0, 0, 5e-4, 5e-4, 5e-4, 5.0, 5.0, 5.0).finished();
  } paper;
  /// Model constant_acceleration.
  struct ConstantAcceleration {
    Eigen::Vector3d jerk_psd = Eigen::Vector3d::Constant(2.0);  ///< m²/s⁵, white jerk; > 0
  } constant_acceleration;
  /// Model constant_jerk.
  struct ConstantJerk {
    Eigen::Vector3d snap_psd = Eigen::Vector3d::Constant(200.0);  ///< m²/s⁷, white snap; > 0
    /// m²/s⁵, white jerk added on ȧ; ≥ 0. A positive value lowers the gain peak of â at the
    /// cost of accuracy (docs/estimation.md).
    Eigen::Vector3d jerk_psd = Eigen::Vector3d::Zero();
  } constant_jerk;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Tuning of the orientation filter (`differentiator.angular`), sensor axes [x, y, z].
struct AngularModelParams {
  /// io::parse_config makes it ekf when `model` is paper and `filter` is not given (eskf with an
  /// IMU).
  AngularFilter filter = AngularFilter::kEskf;
  /// ekf: diag(R_a), variance of each measured quaternion coefficient (w, x, y, z) (Eq. 27).
  Eigen::Vector4d measurement_noise = Eigen::Vector4d::Constant(1e-10);
  /// eskf, ukf: rad², variance of the reported orientation's rotation-vector error per sensor
  /// axis, (1e-5 rad)². (A coefficient variance σ_c² of the ekf corresponds to 4·σ_c² here.)
  Eigen::Vector3d rotation_noise = Eigen::Vector3d::Constant(1e-10);
  double initial_omega_std = 1.0;      ///< rad/s, prior σ of ω at (re)start
  double initial_domega_std = 10.0;    ///< rad/s², prior σ of ω̇
  double initial_ddomega_std = 10.0;   ///< rad/s³, prior σ of ω̈ (constant_jerk)

  /// Model paper: diag(Q_a) per second, [q_w q_x q_y q_z ω_x ω_y ω_z ω̇_x ω̇_y ω̇_z] (1/s,
  /// rad²/s³, rad²/s⁵): Sec. V's per-step values ÷ 2 ms. eskf and ukf take 4·q_x, 4·q_y, 4·q_z
  /// as the density of the rotation error (q_w has no counterpart; the paper's are all 0).
  struct Paper {
    Vector10d process_noise =
        (Vector10d() << 0, 0, 0, 0, 5e-4, 5e-4, 5e-4, 5.0, 5.0, 5.0).finished();
  } paper;
  /// Model constant_acceleration.
  struct ConstantAcceleration {
    Eigen::Vector3d jerk_psd = Eigen::Vector3d::Constant(10.0);  ///< rad²/s⁵, white angular jerk; > 0
  } constant_acceleration;
  /// Model constant_jerk.
  struct ConstantJerk {
    /// rad²/s⁷, white angular snap (d³ω/dt³, the rate of the angular jerk ω̈); > 0.
    Eigen::Vector3d snap_psd = Eigen::Vector3d::Constant(1000.0);
    Eigen::Vector3d jerk_psd = Eigen::Vector3d::Zero();  ///< rad²/s⁵, white jerk on ω̇'s rate; ≥ 0
  } constant_jerk;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct PoseDifferentiatorParams {
  /// The most accurate by default (docs/estimation.md); paper() gives the paper's filters.
  DifferentiatorModel model = DifferentiatorModel::kConstantJerk;
  LinearModelParams linear;    ///< position filter
  AngularModelParams angular;  ///< orientation filter
  /// s, the loop's nominal step (1/rate). Every process noise is per second and ignores it.
  double nominal_dt = 0.002;
  double max_dt = 0.5;  ///< s, a longer gap between samples restarts the filters
  Pose flange_to_sensor;  ///< sensor frame in the flange frame (p_flange_sensor, q_flange_sensor)
  /// The robot's position loop: with `enabled`, the references sent are a known input.
  ServoModelParams servo;
  /// An IMU on the sensor or the load: with `enabled`, its samples give a, ω, ω̇.
  ImuFusionParams imu;
  /// What the published σ describes; kError needs model constant_jerk (with another model set
  /// kFilter, or start from paper()).
  DifferentiatorSigma sigma = DifferentiatorSigma::kError;
  /// Hz (sigma error): the highest frequency of the motion whose lag the σ bounds; > 0, below
  /// half the nominal rate.
  double motion_bandwidth = 5.0;

  /// These parameters with `model` and the orientation filter and σ that go with it: for model
  /// paper the paper's EKF and σ = √diag P; for the others eskf, with the error σ for
  /// constant_jerk and √diag P for constant_acceleration.
  PoseDifferentiatorParams with_model(DifferentiatorModel model) const;
  /// The paper's filters (Sec. III, V): the defaults with_model(paper).
  static PoseDifferentiatorParams paper();

  /// This servo model, enabled, with the residual filters tuned for what a fitted model leaves:
  /// constant_acceleration/eskf, white jerk 0.02 m²/s⁵ and 0.3 rad²/s⁵ (docs/estimation.md).
  static PoseDifferentiatorParams with_servo(const ServoModelParams& servo);

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One pose reported by the robot: the flange frame in the robot base frame at time t.
struct FlangePoseSample {
  double t = 0.0;                                                    ///< s
  Eigen::Vector3d p_base_flange = Eigen::Vector3d::Zero();           ///< m
  Eigen::Quaterniond q_base_flange = Eigen::Quaterniond::Identity(); ///< either sign
};

/// The estimate after a sample: the MotionEstimate (its frames and σ) with the time, the
/// filtered position and the σ of the velocity. The `*_std` members are the published σ
/// (PoseDifferentiatorParams::sigma).
struct PoseDerivatives : MotionEstimate {
  double t = 0.0;                                           ///< s
  Eigen::Vector3d p_base_sensor = Eigen::Vector3d::Zero();  ///< m, filtered
  Eigen::Vector3d v_base_sensor_std = Eigen::Vector3d::Zero();  ///< m/s
  /// The update used IMU samples (PoseDifferentiator: imu.enabled).
  bool imu = false;
};

/// The steady state of one filter's three axes (chain_steady_state at nominal_dt) that
/// PoseDifferentiatorParams::sigma error needs, per derivative d = 1, 2 (index d − 1).
struct ErrorSigmaModel {
  std::array<Eigen::Vector3d, 2> steady_variance{};  ///< P∞_dd
  std::array<Eigen::Vector3d, 2> noise_variance{};   ///< P_n,dd: what the pose noise causes
  std::array<Eigen::Vector3d, 2> lag{};              ///< τ_d = lag_coefficient(d, 3, bandwidth), s^(3−d)

  /// σ_d² = max(P_dd − P∞_dd, 0) + P_n,dd + (τ_d·x⁽³⁾)², per axis.
  Eigen::Vector3d variance(int d, const Eigen::Vector3d& filter_variance,
                           const Eigen::Vector3d& third) const noexcept {
    const std::size_t i = static_cast<std::size_t>(d - 1);
    return (filter_variance - steady_variance[i]).cwiseMax(0.0) + noise_variance[i] +
           lag[i].cwiseProduct(third).cwiseAbs2();
  }
};

/// The position filter of each model, and the orientation filter of each (model, filter).
using LinearFilterVariant = std::variant<LinearKalmanFilter<3>, LinearKalmanFilter<4>>;
using AngularFilterVariant =
    std::variant<QuaternionEkf, ErrorStateQuaternionFilter<3>, ErrorStateQuaternionFilter<4>>;

/// Composes the flange pose with the flange→sensor transform,
///   p_base_sensor = p_base_flange + R_base_flange·p_flange_sensor,
///   q_base_sensor = q_base_flange ⊗ q_flange_sensor,
/// then runs the position filter on p_base_sensor and the orientation filter on q_base_sensor:
///
///   model                  position filter              orientation filter
///   paper                  LinearKalmanFilter<3>,       ekf: QuaternionEkf (Eq. 23–27);
///                          Q = Δt·diag (Eq. 14–22)      eskf, ukf: ErrorStateQuaternionFilter<3>
///   constant_acceleration  LinearKalmanFilter<3>        ErrorStateQuaternionFilter<3>
///   constant_jerk          LinearKalmanFilter<4>        ErrorStateQuaternionFilter<4>
/// (eskf: extended propagation, ukf: unscented; the ekf needs model paper).
///
/// Every noise is per second (kinematic_chain.hpp): the sample rate does not re-tune the
/// filters. QuaternionEkf gets Q_a per second by its nominal step of 1 s (P⁻ += Δt/1 s·Q_a).
///
/// Δt comes from the timestamps. The first sample, and the first after a gap longer than
/// max_dt, (re)starts both filters (Status::kInitialized). A sample with non-finite values, a
/// quaternion whose norm is off by more than the tolerance, or a time not after the previous
/// sample's is rejected with a status and leaves the state untouched.
///
/// The published σ (`*_std`, the input of Eq. 31). sigma filter: √diag(P) of the filters, as in
/// the paper; for the ekf, the ω and ω̇ blocks of its covariance. It counts the filter's
/// fictitious process noise, which is no error of the estimate, and not the lag, which is.
/// sigma error (constant_jerk): per axis and derivative d = 1, 2 (v, a; ω, ω̇), from the steady
/// state of the axis' chain at nominal_dt (steady_state.hpp),
///   σ_d² = max(P_dd − P∞_dd, 0) + P_n,dd + (τ_d·x̂⁽³⁾)²,   τ_d = lag_coefficient(d, 3, f_b),
/// a transient's excess of P over its steady state, the share P_n of P∞ that the pose's noise
/// causes (the whole error at rest), and a bound of the lag: for a motion up to f_b =
/// motion_bandwidth the error of derivative d is at most τ_d times the jerk (ω̈), here the
/// estimated one x̂⁽³⁾. With the servo model these are the residual motion's. With an IMU they
/// are the σ of the pose-only reference (its biases' measurement); the fused estimate keeps
/// its filters' σ with the biases' floor.
///
/// The references sent to the robot (servo.enabled). command() hands each flange reference to
/// a ServoModel of the robot's position loop, which predicts the motion they cause: p_m, v_m,
/// a_m, q_m, ω_m, ω̇_m. The filters then estimate only what the model does not predict, the
/// residual motion r = p − p_m (base axes) and q_r = q_m⁻¹ ⊗ q (the sensor frame in the
/// model's), and the estimate is the composition
///   p̂ = p_m + r̂,  v̂ = v_m + v̂_r,  â = a_m + â_r,  q̂ = q_m ⊗ q̂_r,
///   ω̂ = R_rᵀ·ω_m + ω̂_r,  ω̂̇ = R_rᵀ·ω̇_m − ω̂_r × (R_rᵀ·ω_m) + ω̂̇_r,   R_r = R(q̂_r).
/// The filters' lag then applies to the model's error, not to the motion: a model 30 % off
/// leaves about a third of the lag error. The published σ are the residual filters'. A (re)start
/// puts the model at rest at the measured pose with that pose as its reference.
///
/// An IMU on the sensor or the load (imu.enabled; needs angular.filter eskf or ukf). imu()
/// collects its samples (ImuFusion). Each pose update after the pose's correction takes their
/// mean (if at most imu.max_age old, carried to the pose's time by ω̂̇·δ for ω) and, with the
/// biases b̂ removed, corrects both filters with two more measurements (ImuFusion's frames):
///   position filter:    a = R_bs(R_si·f̄ − ω̂̇×r − ω̂×(ω̂×r) − b̂_a) + g   (correct_derivative),
///   orientation filter: ω = R_si·ω̄ − b̂_g                                   (correct_rate),
/// of variance σ²/n plus the bias's (rotated into base axes for a). With servo.enabled the
/// model's a_m and R_rᵀω_m are subtracted first (the filters hold the residual motion). The
/// biases are updated before, from the same means minus the estimate of a second pair of the
/// same filters on the pose alone: the fused filters cannot be the reference, since a
/// constant accelerometer bias moves the position by only ½·b·Δt² per step (0.2 µm for
/// 0.1 m/s² at 500 Hz), far below the pose's noise, so they would follow it. PoseDerivatives::imu says whether the update used the IMU. Call imu() before
/// the update of the same loop period: a sample that arrives after it waits for the next.
///
/// `update`, `command` and `imu` are real-time safe: no allocation, no exceptions, no I/O.
class PoseDifferentiator {
 public:
  using Params = PoseDifferentiatorParams;

  /// Validates params; throws std::invalid_argument naming the field.
  explicit PoseDifferentiator(const Params& params);

  Status update(const FlangePoseSample& sample) noexcept;
  /// The flange reference sent to the robot at flange_ref.t, for the updates after it
  /// (servo.enabled; otherwise, and before the first pose, ignored). A reference with
  /// non-finite values, a quaternion off by more than the tolerance or a time before the last
  /// reference's is rejected with a status, state untouched.
  Status command(const FlangePoseSample& flange_ref) noexcept;
  /// An IMU sample (imu.enabled; otherwise ignored), for the next update. Before the first
  /// pose it returns Status::kNotReady and changes nothing; see ImuFusion::add for the
  /// rejections.
  Status imu(const ImuSample& sample) noexcept;
  /// Restarts the servo model at rest at the estimated pose, with that pose as its reference
  /// (the robot was held away from its references; the residual filters restart too).
  void restart_servo() noexcept;
  /// Forgets every sample: the next one initialises.
  void reset() noexcept {
    initialized_ = false;
    imu_.reset();
  }

  bool initialized() const noexcept { return initialized_; }
  const PoseDerivatives& estimate() const noexcept { return estimate_; }
  const ImuFusion& imu_fusion() const noexcept { return imu_; }
  const LinearFilterVariant& linear_filter() const noexcept { return linear_; }
  const AngularFilterVariant& angular_filter() const noexcept { return angular_; }
  const Params& params() const noexcept { return params_; }
  /// The servo model (at rest at the first pose when servo is disabled).
  const ServoModel& servo() const noexcept { return servo_; }

 private:
  void publish(double t) noexcept;
  void correct_with_imu(double t, double dt) noexcept;
  /// The estimate at t of one pair of filters (composed with the servo model's motion), with
  /// sigma error's σ when error_sigma.
  void estimate_of(const LinearFilterVariant& linear, const AngularFilterVariant& angular,
                   double t, bool error_sigma, PoseDerivatives& e) const noexcept;
  /// fn(linear, angular) on the filters, and on the pose-only reference pair with an IMU.
  template <typename Fn>
  void for_each_filter_pair(Fn&& fn) {
    fn(linear_, angular_);
    if (params_.imu.enabled) fn(linear_reference_, angular_reference_);
  }
  void compose_servo(PoseDerivatives& e) const noexcept;

  Params params_;
  LinearFilterVariant linear_;
  AngularFilterVariant angular_;
  /// With an IMU: the same filters on the pose alone, the reference of its biases.
  LinearFilterVariant linear_reference_;
  AngularFilterVariant angular_reference_;
  ServoModel servo_;
  ImuFusion imu_;
  ErrorSigmaModel linear_sigma_, angular_sigma_;  ///< sigma error
  bool initialized_ = false;
  double t_last_ = 0.0;
  PoseDerivatives estimate_;
};

}  // namespace loadcomp::estimation
