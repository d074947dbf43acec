#include "loadcomp/estimation/pose_differentiator.hpp"

#include <cmath>
#include <type_traits>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/estimation/steady_state.hpp"

namespace loadcomp::estimation {

std::string_view to_string(DifferentiatorModel model) noexcept {
  switch (model) {
    case DifferentiatorModel::kPaper: return "paper";
    case DifferentiatorModel::kConstantAcceleration: return "constant_acceleration";
    case DifferentiatorModel::kConstantJerk: return "constant_jerk";
  }
  return "unknown";
}

std::string_view to_string(AngularFilter filter) noexcept {
  switch (filter) {
    case AngularFilter::kEkf: return "ekf";
    case AngularFilter::kEskf: return "eskf";
    case AngularFilter::kUkf: return "ukf";
  }
  return "unknown";
}

std::string_view to_string(DifferentiatorSigma sigma) noexcept {
  switch (sigma) {
    case DifferentiatorSigma::kFilter: return "filter";
    case DifferentiatorSigma::kError: return "error";
  }
  return "unknown";
}

void LinearModelParams::validate() const {
  require_positive(measurement_noise, "linear.measurement_noise");
  require_positive(initial_velocity_std, "linear.initial_velocity_std");
  require_positive(initial_acceleration_std, "linear.initial_acceleration_std");
  require_positive(initial_jerk_std, "linear.initial_jerk_std");
  require_non_negative(paper.process_noise, "linear.paper.process_noise");
  require_positive(constant_acceleration.jerk_psd, "linear.constant_acceleration.jerk_psd");
  require_positive(constant_jerk.snap_psd, "linear.constant_jerk.snap_psd");
  require_non_negative(constant_jerk.jerk_psd, "linear.constant_jerk.jerk_psd");
}

void AngularModelParams::validate() const {
  require_positive(measurement_noise, "angular.measurement_noise");
  require_positive(rotation_noise, "angular.rotation_noise");
  require_positive(initial_omega_std, "angular.initial_omega_std");
  require_positive(initial_domega_std, "angular.initial_domega_std");
  require_positive(initial_ddomega_std, "angular.initial_ddomega_std");
  require_non_negative(paper.process_noise, "angular.paper.process_noise");
  require_positive(constant_acceleration.jerk_psd, "angular.constant_acceleration.jerk_psd");
  require_positive(constant_jerk.snap_psd, "angular.constant_jerk.snap_psd");
  require_non_negative(constant_jerk.jerk_psd, "angular.constant_jerk.jerk_psd");
}

PoseDifferentiatorParams PoseDifferentiatorParams::with_model(DifferentiatorModel m) const {
  PoseDifferentiatorParams p = *this;
  p.model = m;
  p.angular.filter = m == DifferentiatorModel::kPaper ? AngularFilter::kEkf : AngularFilter::kEskf;
  p.sigma = m == DifferentiatorModel::kConstantJerk ? DifferentiatorSigma::kError
                                                    : DifferentiatorSigma::kFilter;
  return p;
}

PoseDifferentiatorParams PoseDifferentiatorParams::paper() {
  return PoseDifferentiatorParams{}.with_model(DifferentiatorModel::kPaper);
}

PoseDifferentiatorParams PoseDifferentiatorParams::with_servo(const ServoModelParams& servo) {
  PoseDifferentiatorParams p =
      PoseDifferentiatorParams{}.with_model(DifferentiatorModel::kConstantAcceleration);
  p.linear.constant_acceleration.jerk_psd.setConstant(0.02);
  p.angular.constant_acceleration.jerk_psd.setConstant(0.3);
  p.servo = servo;
  p.servo.enabled = true;
  return p;
}

void PoseDifferentiatorParams::validate() const {
  linear.validate();
  angular.validate();
  require(angular.filter != AngularFilter::kEkf || model == DifferentiatorModel::kPaper,
          "angular.filter", "ekf (the paper's additive-quaternion EKF) needs model paper; use eskf or ukf");
  require_positive(nominal_dt, "nominal_dt");
  require_positive(max_dt, "max_dt");
  require(max_dt >= nominal_dt, "max_dt", "must be at least nominal_dt");
  require_pose(flange_to_sensor, "flange_to_sensor");
  servo.validate();
  imu.validate();
  require(!imu.enabled || angular.filter != AngularFilter::kEkf, "angular.filter",
          "ekf takes no rate measurement; an IMU (imu.enabled) needs eskf or ukf");
  require(sigma != DifferentiatorSigma::kError || model == DifferentiatorModel::kConstantJerk,
          "sigma", "error needs model constant_jerk (its lag bound uses the estimated jerk)");
  if (sigma == DifferentiatorSigma::kError) {
    require_positive(motion_bandwidth, "motion_bandwidth");
    require(motion_bandwidth < 0.5 / nominal_dt, "motion_bandwidth", "must be below half the rate");
  }
}

namespace {

constexpr bool is_paper(const PoseDifferentiatorParams& p) {
  return p.model == DifferentiatorModel::kPaper;
}

/// The white noise of one axis' chain in the continuous models (LinearModelParams and
/// AngularModelParams name their fields alike).
template <int N, typename ModelParams>
void continuous_noise(const ModelParams& m, int axis, ChainNoise<N>& noise) {
  if constexpr (N == 3) {
    noise.psd(2) = m.constant_acceleration.jerk_psd(axis);
  } else {
    noise.psd(2) = m.constant_jerk.jerk_psd(axis);
    noise.psd(3) = m.constant_jerk.snap_psd(axis);
  }
}

/// Per-axis continuous noise of the position filter.
template <int N>
std::array<ChainNoise<N>, 3> linear_noise(const PoseDifferentiatorParams& p) {
  std::array<ChainNoise<N>, 3> noise{};
  for (int axis = 0; axis < 3; ++axis) {
    if (is_paper(p)) {
      for (int i = 0; i < N; ++i) noise[axis].density(i) = p.linear.paper.process_noise(3 * i + axis);
    } else {
      continuous_noise<N>(p.linear, axis, noise[axis]);
    }
  }
  return noise;
}

/// Per-axis continuous noise of the orientation error [θ, ω, ω̇(, ω̈)].
template <int N>
std::array<ChainNoise<N>, 3> angular_noise(const PoseDifferentiatorParams& p) {
  std::array<ChainNoise<N>, 3> noise{};
  const Vector10d& q = p.angular.paper.process_noise;
  for (int axis = 0; axis < 3; ++axis) {
    if (is_paper(p)) {
      if constexpr (N == 3) noise[axis].density << 4.0 * q(1 + axis), q(4 + axis), q(7 + axis);
    } else {
      continuous_noise<N>(p.angular, axis, noise[axis]);
    }
  }
  return noise;
}

template <int N>
Eigen::Matrix<double, N - 1, 1> rate_std(double first, double second, double third) {
  Eigen::Matrix<double, N - 1, 1> s;
  if constexpr (N == 3) s << first, second;
  else s << first, second, third;
  return s;
}

template <int N>
LinearKalmanFilter<N> make_linear(const PoseDifferentiatorParams& p) {
  LinearKalmanFilterParams<N> lp;
  lp.noise = linear_noise<N>(p);
  lp.measurement_noise = p.linear.measurement_noise;
  lp.initial_rate_std = rate_std<N>(p.linear.initial_velocity_std,
                                    p.linear.initial_acceleration_std, p.linear.initial_jerk_std);
  return LinearKalmanFilter<N>(lp);
}

LinearFilterVariant make_linear_filter(const PoseDifferentiatorParams& p) {
  if (p.model == DifferentiatorModel::kConstantJerk) return make_linear<4>(p);
  return make_linear<3>(p);
}

template <int N>
ErrorStateQuaternionFilter<N> make_error_state(const PoseDifferentiatorParams& p) {
  ErrorStateQuaternionFilterParams<N> ap;
  ap.propagation =
      p.angular.filter == AngularFilter::kUkf ? Propagation::kUnscented : Propagation::kExtended;
  ap.noise = angular_noise<N>(p);
  ap.rotation_noise = p.angular.rotation_noise;
  ap.initial_rate_std = rate_std<N>(p.angular.initial_omega_std, p.angular.initial_domega_std,
                                    p.angular.initial_ddomega_std);
  return ErrorStateQuaternionFilter<N>(ap);
}

AngularFilterVariant make_angular_filter(const PoseDifferentiatorParams& p) {
  if (p.angular.filter == AngularFilter::kEkf) {
    QuaternionEkfParams ekf;
    ekf.process_noise = p.angular.paper.process_noise;  // per second: nominal step 1 s
    ekf.measurement_noise = p.angular.measurement_noise;
    ekf.initial_omega_std = p.angular.initial_omega_std;
    ekf.initial_domega_std = p.angular.initial_domega_std;
    return QuaternionEkf(ekf, 1.0);
  }
  if (p.model == DifferentiatorModel::kConstantJerk) return make_error_state<4>(p);
  return make_error_state<3>(p);
}

/// The d-th derivative and its variance from each orientation filter.
Eigen::Vector3d rate_of(const QuaternionEkf& f, int d) noexcept {
  return d == 1 ? f.omega() : f.domega();
}
Eigen::Vector3d variance_of(const QuaternionEkf& f, int d) noexcept {
  return f.covariance().diagonal().segment<3>(d == 1 ? QuaternionEkf::kOmega : QuaternionEkf::kDomega);
}
template <int N>
Eigen::Vector3d rate_of(const ErrorStateQuaternionFilter<N>& f, int d) noexcept {
  return f.derivative(d);
}
template <int N>
Eigen::Vector3d variance_of(const ErrorStateQuaternionFilter<N>& f, int d) noexcept {
  return f.variance(d);
}

template <int N>
ErrorSigmaModel error_sigma_model(const std::array<ChainNoise<N>, 3>& noise,
                                  const Eigen::Vector3d& measurement_variance, double dt,
                                  double bandwidth) {
  ErrorSigmaModel m;
  for (int axis = 0; axis < 3; ++axis) {
    const ChainSteadyState<N> s = chain_steady_state<N>(noise[static_cast<std::size_t>(axis)],
                                                        measurement_variance(axis), dt);
    for (int d = 1; d <= 2; ++d) {
      const std::size_t i = static_cast<std::size_t>(d - 1);
      m.steady_variance[i](axis) = s.covariance(d, d);
      m.noise_variance[i](axis) = s.noise_covariance(d, d);
      m.lag[i](axis) = s.lag_coefficient(d, 3, bandwidth);
    }
  }
  return m;
}

}  // namespace

PoseDifferentiator::PoseDifferentiator(const Params& params)
    : params_(validated(params)),
      linear_(make_linear_filter(params)),
      angular_(make_angular_filter(params)),
      linear_reference_(linear_),
      angular_reference_(angular_),
      servo_(params.servo),
      imu_(params.imu) {
  params_.flange_to_sensor.q.normalize();
  if (params_.sigma == DifferentiatorSigma::kError) {
    linear_sigma_ = error_sigma_model<4>(linear_noise<4>(params_), params_.linear.measurement_noise,
                                         params_.nominal_dt, params_.motion_bandwidth);
    angular_sigma_ = error_sigma_model<4>(angular_noise<4>(params_), params_.angular.rotation_noise,
                                          params_.nominal_dt, params_.motion_bandwidth);
  }
}

namespace {

Status check(const FlangePoseSample& sample) noexcept {
  if (!std::isfinite(sample.t) || !sample.p_base_flange.allFinite() ||
      !sample.q_base_flange.coeffs().allFinite())
    return Status::kNonFinite;
  if (std::abs(sample.q_base_flange.norm() - 1.0) > kQuaternionNormTolerance)
    return Status::kBadQuaternion;
  return Status::kOk;
}

Pose sensor_pose(const FlangePoseSample& sample, const Pose& flange_to_sensor) noexcept {
  return compose({sample.p_base_flange, sample.q_base_flange.normalized()}, flange_to_sensor);
}

}  // namespace

Status PoseDifferentiator::update(const FlangePoseSample& sample) noexcept {
  if (const Status s = check(sample); s != Status::kOk) return s;
  if (initialized_ && !(sample.t > t_last_)) return Status::kTimeNotIncreasing;

  const Pose base_sensor = sensor_pose(sample, params_.flange_to_sensor);
  const bool servo = params_.servo.enabled;
  Status status = Status::kOk;
  const double dt = sample.t - t_last_;
  if (!initialized_ || dt > params_.max_dt) {
    servo_.reset(sample.t, base_sensor);
    const Eigen::Vector3d r = servo ? Eigen::Vector3d::Zero() : base_sensor.p;
    const Eigen::Quaterniond q_r = servo ? Eigen::Quaterniond::Identity() : base_sensor.q;
    for_each_filter_pair([&](auto& linear, auto& angular) {
      std::visit([&](auto& f) { f.initialize(r); }, linear);
      std::visit([&](auto& f) { f.initialize(q_r); }, angular);
    });
    initialized_ = true;
    status = Status::kInitialized;
  } else {
    Eigen::Vector3d r = base_sensor.p;
    Eigen::Quaterniond q_r = base_sensor.q;
    if (servo) {
      servo_.advance(sample.t);
      r -= servo_.motion().p_base_sensor;
      q_r = servo_.motion().q_base_sensor.conjugate() * base_sensor.q;
    }
    for_each_filter_pair([&](auto& linear, auto& angular) {
      std::visit([&](auto& f) { f.update(r, dt); }, linear);
      std::visit([&](auto& f) { f.update(q_r, dt); }, angular);
    });
  }
  t_last_ = sample.t;
  publish(sample.t);
  if (params_.imu.enabled) {
    if (status == Status::kInitialized) imu_.clear();
    else correct_with_imu(sample.t, dt);
  }
  return status;
}

Status PoseDifferentiator::command(const FlangePoseSample& flange_ref) noexcept {
  if (const Status s = check(flange_ref); s != Status::kOk) return s;
  if (!params_.servo.enabled || !initialized_) return Status::kOk;
  if (!servo_.command(flange_ref.t, sensor_pose(flange_ref, params_.flange_to_sensor)))
    return Status::kTimeNotIncreasing;
  return Status::kOk;
}

void PoseDifferentiator::restart_servo() noexcept {
  if (!params_.servo.enabled || !initialized_) return;
  servo_.reset(t_last_, {estimate_.p_base_sensor, estimate_.q_base_sensor});
  for_each_filter_pair([&](auto& linear, auto& angular) {
    std::visit([&](auto& f) { f.initialize(Eigen::Vector3d::Zero()); }, linear);
    std::visit([&](auto& f) { f.initialize(Eigen::Quaterniond::Identity()); }, angular);
  });
  publish(t_last_);
}

Status PoseDifferentiator::imu(const ImuSample& sample) noexcept {
  if (!params_.imu.enabled) return Status::kOk;
  if (!initialized_) return Status::kNotReady;
  return imu_.add(sample);
}

namespace {

template <int N>
void correct_rate(ErrorStateQuaternionFilter<N>& f, const Eigen::Vector3d& omega,
                  const Eigen::Vector3d& variance) noexcept {
  f.correct_rate(omega, variance);
}
void correct_rate(QuaternionEkf&, const Eigen::Vector3d&, const Eigen::Vector3d&) noexcept {}

}  // namespace

void PoseDifferentiator::correct_with_imu(double t, double dt) noexcept {
  ImuMeasurement m;
  if (!imu_.take(t, m)) return;
  const Eigen::Vector3d& g = params_.imu.g_base;
  const Eigen::Vector3d& r = params_.imu.sensor_to_imu.p;
  const auto lever = [&r](const MotionEstimate& e) -> Eigen::Vector3d {
    return e.domega_sensor.cross(r) + e.omega_sensor.cross(e.omega_sensor.cross(r));
  };

  // The biases, against the pose alone.
  PoseDerivatives pose_only;
  estimate_of(linear_reference_, angular_reference_, t,
              params_.sigma == DifferentiatorSigma::kError, pose_only);
  const Eigen::Matrix3d R_bs = pose_only.q_base_sensor.toRotationMatrix();
  const Eigen::Matrix3d R2 = R_bs.cwiseAbs2();
  imu_.update_biases(
      m.omega_sensor + pose_only.domega_sensor * (t - m.t) - pose_only.omega_sensor,
      (pose_only.omega_sensor_std.cwiseAbs2().array() + m.omega_variance).matrix(),
      m.specific_force_sensor - lever(pose_only) - R_bs.transpose() * (pose_only.a_base_sensor - g),
      (R2.transpose() * pose_only.a_base_sensor_std.cwiseAbs2()).array() + m.force_variance, dt);

  // The measurements, biases removed, carried to t with the fused estimate's rates.
  const PoseDerivatives& fused = estimate_;
  Eigen::Vector3d z_omega =
      m.omega_sensor + fused.domega_sensor * (t - m.t) - imu_.gyro_bias_sensor();
  Eigen::Vector3d z_a =
      R_bs * (m.specific_force_sensor - lever(fused) - imu_.accel_bias_sensor()) + g;
  const Eigen::Vector3d var_omega = imu_.gyro_bias_variance().array() + m.omega_variance;
  const Eigen::Vector3d var_a = (R2 * imu_.accel_bias_variance()).array() + m.force_variance;
  if (params_.servo.enabled) {  // the filters hold the motion the model does not predict
    const ServoMotion& sm = servo_.motion();
    const Eigen::Quaterniond q_model_sensor =
        std::visit([](const auto& filter) { return filter.orientation(); }, angular_);
    z_a -= sm.a_base_sensor;
    z_omega -= q_model_sensor.conjugate() * sm.omega_sensor;
  }
  std::visit(
      [&](auto& filter) {
        filter.correct_derivative(std::decay_t<decltype(filter)>::kAcceleration, z_a, var_a);
      },
      linear_);
  std::visit([&](auto& filter) { correct_rate(filter, z_omega, var_omega); }, angular_);
  publish(t);
  estimate_.imu = true;
  // The filters take the biases' errors for white noise and average them away; they are not:
  // a and ω are off by at least the biases' σ.
  estimate_.a_base_sensor_std =
      estimate_.a_base_sensor_std.cwiseMax((R2 * imu_.accel_bias_variance()).cwiseSqrt());
  estimate_.omega_sensor_std =
      estimate_.omega_sensor_std.cwiseMax(imu_.gyro_bias_variance().cwiseSqrt());
}

void PoseDifferentiator::publish(double t) noexcept {
  estimate_of(linear_, angular_, t,
              params_.sigma == DifferentiatorSigma::kError && !params_.imu.enabled, estimate_);
}

namespace {

/// The jerk (ω̈) of a constant-jerk filter; sigma error has no other.
template <typename Filter>
Eigen::Vector3d third_derivative(const Filter& f) noexcept {
  if constexpr (requires { Filter::kOrder; }) {
    if constexpr (Filter::kOrder == 4) return f.derivative(3);
  }
  return Eigen::Vector3d::Zero();
}

/// The published σ of derivatives 1 and 2: the filter's, or sigma error's (model not null).
void publish_std(const ErrorSigmaModel* model, const Eigen::Vector3d& variance_1,
                 const Eigen::Vector3d& variance_2, const Eigen::Vector3d& third,
                 Eigen::Vector3d& std_1, Eigen::Vector3d& std_2) noexcept {
  std_1 = (model != nullptr ? model->variance(1, variance_1, third) : variance_1).cwiseSqrt();
  std_2 = (model != nullptr ? model->variance(2, variance_2, third) : variance_2).cwiseSqrt();
}

}  // namespace

void PoseDifferentiator::estimate_of(const LinearFilterVariant& linear,
                                     const AngularFilterVariant& angular, double t,
                                     bool error_sigma, PoseDerivatives& e) const noexcept {
  e.imu = false;
  e.t = t;
  std::visit(
      [&](const auto& f) {
        e.p_base_sensor = f.position();
        e.v_base_sensor = f.velocity();
        e.a_base_sensor = f.acceleration();
        publish_std(error_sigma ? &linear_sigma_ : nullptr, f.variance(1), f.variance(2),
                    third_derivative(f), e.v_base_sensor_std, e.a_base_sensor_std);
      },
      linear);
  std::visit(
      [&](const auto& f) {
        e.q_base_sensor = f.orientation();
        e.omega_sensor = rate_of(f, 1);
        e.domega_sensor = rate_of(f, 2);
        publish_std(error_sigma ? &angular_sigma_ : nullptr, variance_of(f, 1), variance_of(f, 2),
                    third_derivative(f), e.omega_sensor_std, e.domega_sensor_std);
      },
      angular);
  if (params_.servo.enabled) compose_servo(e);
}

void PoseDifferentiator::compose_servo(PoseDerivatives& e) const noexcept {
  // The residual filters' estimates on top of the model's motion.
  const ServoMotion& m = servo_.motion();
  e.p_base_sensor += m.p_base_sensor;
  e.v_base_sensor += m.v_base_sensor;
  e.a_base_sensor += m.a_base_sensor;
  const Eigen::Matrix3d R_model_sensor = e.q_base_sensor.toRotationMatrix();
  const Eigen::Vector3d omega_model_in_sensor = R_model_sensor.transpose() * m.omega_sensor;
  e.domega_sensor += R_model_sensor.transpose() * m.domega_sensor -
                     e.omega_sensor.cross(omega_model_in_sensor);
  e.omega_sensor += omega_model_in_sensor;
  e.q_base_sensor = m.q_base_sensor * e.q_base_sensor;
}

}  // namespace loadcomp::estimation
