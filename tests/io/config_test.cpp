#include "loadcomp/io/config.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "support/temp_path.hpp"

namespace loadcomp::io {
namespace {

/// Field-by-field equality of two configurations.
void expect_same(const Config& actual, const Config& expected) {
  EXPECT_EQ(actual.rate, expected.rate);
  EXPECT_EQ(actual.gravity_base, expected.gravity_base);
  const estimation::PoseDifferentiatorParams& a = actual.differentiator;
  const estimation::PoseDifferentiatorParams& e = expected.differentiator;
  EXPECT_EQ(a.nominal_dt, e.nominal_dt);
  EXPECT_EQ(a.max_dt, e.max_dt);
  EXPECT_EQ(a.flange_to_sensor.p, e.flange_to_sensor.p);
  EXPECT_EQ(a.flange_to_sensor.q.coeffs(), e.flange_to_sensor.q.coeffs());
  EXPECT_EQ(a.model, e.model);
  EXPECT_EQ(a.sigma, e.sigma);
  EXPECT_EQ(a.motion_bandwidth, e.motion_bandwidth);
  EXPECT_EQ(a.linear.measurement_noise, e.linear.measurement_noise);
  EXPECT_EQ(a.linear.initial_velocity_std, e.linear.initial_velocity_std);
  EXPECT_EQ(a.linear.initial_acceleration_std, e.linear.initial_acceleration_std);
  EXPECT_EQ(a.linear.initial_jerk_std, e.linear.initial_jerk_std);
  EXPECT_EQ(a.linear.paper.process_noise, e.linear.paper.process_noise);
  EXPECT_EQ(a.linear.constant_acceleration.jerk_psd, e.linear.constant_acceleration.jerk_psd);
  EXPECT_EQ(a.linear.constant_jerk.snap_psd, e.linear.constant_jerk.snap_psd);
  EXPECT_EQ(a.linear.constant_jerk.jerk_psd, e.linear.constant_jerk.jerk_psd);
  EXPECT_EQ(a.angular.filter, e.angular.filter);
  EXPECT_EQ(a.angular.measurement_noise, e.angular.measurement_noise);
  EXPECT_EQ(a.angular.rotation_noise, e.angular.rotation_noise);
  EXPECT_EQ(a.angular.initial_omega_std, e.angular.initial_omega_std);
  EXPECT_EQ(a.angular.initial_domega_std, e.angular.initial_domega_std);
  EXPECT_EQ(a.angular.initial_ddomega_std, e.angular.initial_ddomega_std);
  EXPECT_EQ(a.angular.paper.process_noise, e.angular.paper.process_noise);
  EXPECT_EQ(a.angular.constant_acceleration.jerk_psd, e.angular.constant_acceleration.jerk_psd);
  EXPECT_EQ(a.angular.constant_jerk.snap_psd, e.angular.constant_jerk.snap_psd);
  EXPECT_EQ(a.angular.constant_jerk.jerk_psd, e.angular.constant_jerk.jerk_psd);
  const contact::ContactEstimatorParams& c = actual.contact;
  const contact::ContactEstimatorParams& d = expected.contact;
  EXPECT_EQ(c.compensation.load.vector(), d.compensation.load.vector());
  EXPECT_EQ(c.compensation.g_base, d.compensation.g_base);
  EXPECT_EQ(c.compensation.reading, d.compensation.reading);
  EXPECT_EQ(c.compensation.offset, d.compensation.offset);
  EXPECT_EQ(c.threshold.f_min, d.threshold.f_min);
  EXPECT_EQ(c.threshold.confidence, d.threshold.confidence);
  EXPECT_EQ(c.threshold.load_relative, d.threshold.load_relative);
  EXPECT_EQ(c.threshold.load_absolute, d.threshold.load_absolute);
  EXPECT_EQ(c.threshold.sensor_noise_std, d.threshold.sensor_noise_std);
  EXPECT_EQ(c.threshold.orientation_std, d.threshold.orientation_std);
  EXPECT_EQ(c.threshold.relative_to_offset, d.threshold.relative_to_offset);
  EXPECT_EQ(c.threshold.scale, d.threshold.scale);
  EXPECT_EQ(c.threshold.propagation, d.threshold.propagation);
  EXPECT_EQ(c.threshold.load_propagation, d.threshold.load_propagation);
  EXPECT_EQ(c.threshold_hold, d.threshold_hold);
  EXPECT_EQ(c.filter.median_window, d.filter.median_window);
  EXPECT_EQ(c.filter.rate_limit, d.filter.rate_limit);
  EXPECT_EQ(c.low_pass.type, d.low_pass.type);
  EXPECT_EQ(c.low_pass.order, d.low_pass.order);
  EXPECT_EQ(c.low_pass.cutoff, d.low_pass.cutoff);
  EXPECT_EQ(c.low_pass.sample_rate, d.low_pass.sample_rate);
  EXPECT_EQ(c.offset_estimation.duration, d.offset_estimation.duration);
  EXPECT_EQ(c.offset_estimation.max_speed, d.offset_estimation.max_speed);
  EXPECT_EQ(c.offset_estimation.max_acceleration, d.offset_estimation.max_acceleration);
  EXPECT_EQ(c.offset_estimation.max_angular_speed, d.offset_estimation.max_angular_speed);
  EXPECT_EQ(c.offset_estimation.max_angular_acceleration,
            d.offset_estimation.max_angular_acceleration);
  EXPECT_EQ(c.offset_estimation.max_residual_std, d.offset_estimation.max_residual_std);
  EXPECT_EQ(c.offset_estimation.max_residual_drift, d.offset_estimation.max_residual_drift);
  EXPECT_EQ(c.offset_estimation.max_offset, d.offset_estimation.max_offset);
  EXPECT_EQ(c.offset_estimation.tare_under_load, d.offset_estimation.tare_under_load);
  EXPECT_EQ(c.offset_mode, d.offset_mode);
  EXPECT_EQ(c.sensor_range, d.sensor_range);
  const control::AdmittanceControllerParams& aa = actual.admittance;
  const control::AdmittanceControllerParams& ae = expected.admittance;
  EXPECT_EQ(aa.inertia, ae.inertia);
  EXPECT_EQ(aa.damping, ae.damping);
  EXPECT_EQ(aa.angular_axes, ae.angular_axes);
  EXPECT_EQ(aa.max_linear_speed, ae.max_linear_speed);
  EXPECT_EQ(aa.max_angular_speed, ae.max_angular_speed);
  EXPECT_EQ(aa.max_linear_acceleration, ae.max_linear_acceleration);
  EXPECT_EQ(aa.max_angular_acceleration, ae.max_angular_acceleration);
  EXPECT_EQ(aa.axis_enabled, ae.axis_enabled);
  EXPECT_EQ(aa.workspace_min, ae.workspace_min);
  EXPECT_EQ(aa.workspace_max, ae.workspace_max);
  const control::PipelineSupervisionParams& pa = actual.pipeline;
  const control::PipelineSupervisionParams& pe = expected.pipeline;
  EXPECT_EQ(pa.max_input_age, pe.max_input_age);
  EXPECT_EQ(pa.resume_delay, pe.resume_delay);
  EXPECT_EQ(pa.resume, pe.resume);
  EXPECT_EQ(pa.max_tracking_error_position, pe.max_tracking_error_position);
  EXPECT_EQ(pa.max_tracking_error_orientation, pe.max_tracking_error_orientation);
  EXPECT_EQ(pa.enabling_input, pe.enabling_input);
  EXPECT_EQ(actual.drivers.robot, expected.drivers.robot);
  EXPECT_EQ(actual.drivers.sensor, expected.drivers.sensor);
  EXPECT_EQ(actual.log.time_scale, expected.log.time_scale);
  EXPECT_EQ(actual.log.position_scale, expected.log.position_scale);
  EXPECT_EQ(actual.log.orientation, expected.log.orientation);
  EXPECT_EQ(actual.log.columns, expected.log.columns);
}

/// The message of the std::invalid_argument that parsing yaml throws, or "" if it does not.
std::string rejection(const std::string& yaml) {
  try {
    parse_config(yaml, "cfg.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultYamlHoldsEveryCppDefault) {
  expect_same(load_config(LOADCOMP_SOURCE_DIR "/config/default.yaml"), Config{});
}

TEST(Config, EmptyDocumentsGiveTheDefaults) {
  for (const char* yaml : {"", "# nothing but a comment\n", "differentiator:\n", "{}"}) {
    SCOPED_TRACE(yaml);
    expect_same(parse_config(yaml), Config{});
  }
}

TEST(Config, ReadsEveryKey) {
  const Config config = parse_config(R"(
rate: 1000
gravity: [0.1, 0.2, -9.8]
flange_to_sensor:
  translation: [0.01, 0.02, 0.03]
  rotation: [0, 0, 0, 1]
differentiator:
  model: paper
  max_dt: 0.1
  linear:
    measurement_noise:
      - 1e-9
      - 2e-9
      - 3e-9
    initial_velocity_std: 2
    initial_acceleration_std: 20
    initial_jerk_std: 200
    paper: {process_noise: [1, 2, 3, 4, 5, 6, 7, 8, 9]}
    constant_acceleration: {jerk_psd: [4, 5, 6]}
    constant_jerk: {snap_psd: [7, 8, 9], jerk_psd: [0.1, 0.2, 0.3]}
  angular:
    filter: ekf
    measurement_noise: [1e-8, 2e-8, 3e-8, 4e-8]
    rotation_noise: [5e-8, 6e-8, 7e-8]
    initial_omega_std: 3
    initial_domega_std: 30
    initial_ddomega_std: 300
    paper:
      process_noise: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
    constant_acceleration:
      jerk_psd: [11, 12, 13]
    constant_jerk:
      snap_psd: [14, 15, 16]
      jerk_psd: [0.4, 0.5, 0.6]
)");
  const estimation::PoseDifferentiatorParams& p = config.differentiator;
  EXPECT_EQ(config.rate, 1000.0);
  EXPECT_EQ(config.gravity_base, Eigen::Vector3d(0.1, 0.2, -9.8));
  EXPECT_EQ(p.flange_to_sensor.p, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(p.flange_to_sensor.q.coeffs(), Eigen::Vector4d(0, 0, 1, 0));  // (x, y, z, w)
  EXPECT_EQ(p.model, estimation::DifferentiatorModel::kPaper);
  EXPECT_EQ(p.max_dt, 0.1);
  EXPECT_EQ(p.linear.measurement_noise, Eigen::Vector3d(1e-9, 2e-9, 3e-9));
  EXPECT_EQ(p.linear.initial_velocity_std, 2.0);
  EXPECT_EQ(p.linear.initial_acceleration_std, 20.0);
  EXPECT_EQ(p.linear.initial_jerk_std, 200.0);
  EXPECT_EQ(p.linear.paper.process_noise(8), 9.0);
  EXPECT_EQ(p.linear.constant_acceleration.jerk_psd, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(p.linear.constant_jerk.snap_psd, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(p.linear.constant_jerk.jerk_psd, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(p.angular.filter, estimation::AngularFilter::kEkf);
  EXPECT_EQ(p.angular.measurement_noise, Eigen::Vector4d(1e-8, 2e-8, 3e-8, 4e-8));
  EXPECT_EQ(p.angular.rotation_noise, Eigen::Vector3d(5e-8, 6e-8, 7e-8));
  EXPECT_EQ(p.angular.initial_omega_std, 3.0);
  EXPECT_EQ(p.angular.initial_domega_std, 30.0);
  EXPECT_EQ(p.angular.initial_ddomega_std, 300.0);
  EXPECT_EQ(p.angular.paper.process_noise(9), 10.0);
  EXPECT_EQ(p.angular.constant_acceleration.jerk_psd, Eigen::Vector3d(11, 12, 13));
  EXPECT_EQ(p.angular.constant_jerk.snap_psd, Eigen::Vector3d(14, 15, 16));
  EXPECT_EQ(p.angular.constant_jerk.jerk_psd, Eigen::Vector3d(0.4, 0.5, 0.6));
}

TEST(Config, ReadsEveryModelAndFilter) {
  using estimation::AngularFilter;
  using estimation::DifferentiatorModel;
  EXPECT_EQ(parse_config("differentiator: {model: constant_acceleration}").differentiator.model,
            DifferentiatorModel::kConstantAcceleration);
  EXPECT_EQ(parse_config("differentiator: {model: constant_jerk}").differentiator.model,
            DifferentiatorModel::kConstantJerk);
  // Without `angular.filter` a model other than the paper's takes the error-state filter.
  EXPECT_EQ(parse_config("differentiator: {model: constant_jerk}").differentiator.angular.filter,
            AngularFilter::kEskf);
  EXPECT_EQ(parse_config("differentiator: {model: paper}").differentiator.angular.filter,
            AngularFilter::kEkf);
  EXPECT_EQ(parse_config("differentiator: {angular: {filter: ukf}}").differentiator.angular.filter,
            AngularFilter::kUkf);
  EXPECT_EQ(parse_config("differentiator: {model: paper, angular: {filter: eskf}}")
                .differentiator.angular.filter, AngularFilter::kEskf);
  const estimation::ServoModelParams servo =
      parse_config("differentiator: {servo: {enabled: true, natural_frequency: 8.5, "
                   "damping_ratio: 0.7, delay: 0.012}}").differentiator.servo;
  EXPECT_TRUE(servo.enabled);
  EXPECT_EQ(servo.natural_frequency, 8.5);
  EXPECT_EQ(servo.damping_ratio, 0.7);
  EXPECT_EQ(servo.delay, 0.012);
  EXPECT_FALSE(parse_config("").differentiator.servo.enabled);
  const estimation::PoseDifferentiatorParams error =
      parse_config("differentiator: {model: constant_jerk, sigma: error, motion_bandwidth: 3.5}")
          .differentiator;
  EXPECT_EQ(error.sigma, estimation::DifferentiatorSigma::kError);
  EXPECT_EQ(error.motion_bandwidth, 3.5);
  // The default is the jerk model's error σ; the other models, given without `sigma`, publish
  // their filters' σ.
  EXPECT_EQ(parse_config("").differentiator.sigma, estimation::DifferentiatorSigma::kError);
  EXPECT_EQ(parse_config("differentiator: {model: paper}").differentiator.sigma,
            estimation::DifferentiatorSigma::kFilter);
  EXPECT_EQ(parse_config("differentiator: {model: constant_acceleration}").differentiator.sigma,
            estimation::DifferentiatorSigma::kFilter);
  EXPECT_EQ(parse_config("differentiator: {model: constant_jerk, sigma: filter}").differentiator.sigma,
            estimation::DifferentiatorSigma::kFilter);
}

TEST(Config, ReadsTheImuAndMakesItsFilterTheErrorStateOne) {
  const Config c = parse_config(
      "gravity: [0, 0, -9.8]\n"
      "differentiator:\n  imu:\n    enabled: true\n    rate: 400\n    max_age: 0.02\n"
      "    sensor_to_imu: {translation: [0.01, 0.02, 0.03], rotation: [0.7071, 0, 0, 0.7071]}\n"
      "    gyro: {noise_density: 1.0e-4, bias_std: 0.01, bias_walk: 2.0e-5}\n"
      "    accel: {noise_density: 2.0e-3, bias_std: 0.1, bias_walk: 3.0e-4}\n");
  const estimation::ImuFusionParams& imu = c.differentiator.imu;
  EXPECT_TRUE(imu.enabled);
  EXPECT_EQ(imu.rate, 400.0);
  EXPECT_EQ(imu.max_age, 0.02);
  EXPECT_EQ(imu.sensor_to_imu.p, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_NEAR(imu.sensor_to_imu.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(imu.sensor_to_imu.q.z(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(imu.gyro.noise_density, 1.0e-4);
  EXPECT_EQ(imu.gyro.bias_std, 0.01);
  EXPECT_EQ(imu.gyro.bias_walk, 2.0e-5);
  EXPECT_EQ(imu.accel.noise_density, 2.0e-3);
  EXPECT_EQ(imu.accel.bias_std, 0.1);
  EXPECT_EQ(imu.accel.bias_walk, 3.0e-4);
  EXPECT_EQ(imu.g_base, Eigen::Vector3d(0.0, 0.0, -9.8));
  EXPECT_EQ(c.differentiator.angular.filter, estimation::AngularFilter::kEskf);
  EXPECT_EQ(parse_config("differentiator: {imu: {enabled: true}, angular: {filter: ukf}}")
                .differentiator.angular.filter,
            estimation::AngularFilter::kUkf);
  EXPECT_FALSE(parse_config("").differentiator.imu.enabled);
  EXPECT_TRUE(c.imu_enabled_given);
  EXPECT_FALSE(parse_config("").imu_enabled_given);
}

TEST(Config, DefaultsAreThePapersSetup) {
  const Config config;
  const load::InertialParameters& load = config.contact.compensation.load;
  EXPECT_EQ(load.mass(), 1.042);
  EXPECT_NEAR(load.com().z(), 0.038, 1e-15);
  EXPECT_TRUE(load.inertia_com().isApprox(
      load::InertialParameters::solid_cylinder_inertia(1.042, 0.0575, 0.036), 1e-6));
  EXPECT_EQ(config.contact.compensation.g_base, config.gravity_base);
  EXPECT_EQ(config.contact.low_pass.sample_rate, config.rate);
  EXPECT_EQ(config.contact.offset_estimation.duration, 0.5);
  EXPECT_EQ(config.contact.offset_mode, contact::OffsetMode::kEstimate);
  EXPECT_NO_THROW(config.contact.validate());
}

TEST(Config, ReadsTheContactKeys) {
  const Config config = parse_config(R"(
rate: 1000
gravity: [0, 0, -9.8]
load:
  mass: 2.0
  com: [0.01, 0.0, 0.05]
  inertia_sensor: {xx: 0.01, xy: -0.0001, yy: 0.012, zz: 0.004}
  uncertainty: {relative: 0.05, absolute: [0.01, 0, 0, 0, 0, 0, 0, 0, 0, 0], propagation: quadrature}
sensor:
  reading: load_on_sensor
  range: [100, 100, 200, 4, 4, 4]
  noise_std: [0.1, 0.1, 0.2, 0.01, 0.01, 0.02]
contact:
  offset: {mode: fixed, window: 1.0, max_speed: 0.02, max_acceleration: 0.5,
           max_angular_speed: 0.05, max_angular_acceleration: 2.0,
           max_residual_std: [1, 1, 1, 0.1, 0.1, 0.1], max_residual_drift: [2, 2, 2, 0.2, 0.2, 0.3],
           max_offset: [50, 50, 60, 2, 2, 3], tare_under_load: true, value: [1, 2, 3, 0.1, 0.2, 0.3]}
  filter: {median_window: 0.03, rate_limit: [100, 200, .inf, 10, 20, 30]}
  low_pass: {type: butterworth, order: 2, cutoff: 5}
  f_min: [1, 1, 1, 0.2, 0.2, 0.2]
  confidence: 3
  orientation_std: 2.0e-4
  relative_to_offset: false
  propagation: linear
  scale: [0.5, 0.6, 0.7, 1.5, 1.6, 1.7]
  threshold_hold: false
)");
  const contact::ContactEstimatorParams& c = config.contact;
  const Vector10d phi = c.compensation.load.vector();
  EXPECT_EQ(phi(load::InertialParameters::kMass), 2.0);
  EXPECT_DOUBLE_EQ(phi(1), 0.02);   // m·c_x
  EXPECT_DOUBLE_EQ(phi(3), 0.1);    // m·c_z
  EXPECT_EQ(phi(load::InertialParameters::kIxx), 0.01);  // about the sensor origin, as given
  EXPECT_EQ(phi(load::InertialParameters::kIxy), -0.0001);
  EXPECT_EQ(phi(load::InertialParameters::kIxz), 0.0);
  EXPECT_EQ(phi(load::InertialParameters::kIzz), 0.004);
  EXPECT_EQ(c.threshold.load_relative, 0.05);
  EXPECT_EQ(c.threshold.load_absolute(0), 0.01);
  EXPECT_EQ(c.threshold.load_propagation, contact::UncertaintyThresholdParams::Propagation::kQuadrature);
  EXPECT_EQ(c.compensation.reading, load::ReadingConvention::kLoadOnSensor);
  EXPECT_EQ(c.compensation.g_base, Eigen::Vector3d(0, 0, -9.8));
  EXPECT_EQ(c.sensor_range(2), 200.0);
  EXPECT_EQ(c.threshold.sensor_noise_std, (Vector6d() << 0.1, 0.1, 0.2, 0.01, 0.01, 0.02).finished());
  EXPECT_EQ(c.offset_mode, contact::OffsetMode::kFixed);
  EXPECT_EQ(c.compensation.offset(5), 0.3);
  EXPECT_EQ(c.offset_estimation.duration, 1.0);
  EXPECT_EQ(c.offset_estimation.max_speed, 0.02);
  EXPECT_EQ(c.offset_estimation.max_acceleration, 0.5);
  EXPECT_EQ(c.offset_estimation.max_angular_speed, 0.05);
  EXPECT_EQ(c.offset_estimation.max_angular_acceleration, 2.0);
  EXPECT_EQ(c.offset_estimation.max_residual_std(3), 0.1);
  EXPECT_EQ(c.offset_estimation.max_residual_drift(5), 0.3);
  EXPECT_EQ(c.offset_estimation.max_offset(2), 60.0);
  EXPECT_TRUE(c.offset_estimation.tare_under_load);
  EXPECT_EQ(c.filter.median_window, 0.03);
  EXPECT_EQ(c.filter.rate_limit, (Vector6d() << 100, 200, INFINITY, 10, 20, 30).finished());
  EXPECT_EQ(c.low_pass.type, contact::LowPassParams::Type::kButterworth);
  EXPECT_EQ(c.low_pass.order, 2);
  EXPECT_EQ(c.low_pass.cutoff, 5.0);
  EXPECT_EQ(c.low_pass.sample_rate, 1000.0);
  EXPECT_EQ(c.threshold.f_min(0), 1.0);
  EXPECT_EQ(c.threshold.confidence, 3.0);
  EXPECT_EQ(c.threshold.orientation_std, 2e-4);
  EXPECT_FALSE(c.threshold.relative_to_offset);
  EXPECT_EQ(c.threshold.scale(5), 1.7);
  EXPECT_EQ(c.threshold.propagation, contact::UncertaintyThresholdParams::Propagation::kLinear);
  EXPECT_FALSE(c.threshold_hold);
  EXPECT_EQ(parse_config("contact: {offset: {mode: tare}}").contact.offset_mode,
            contact::OffsetMode::kTare);
  // The mode reaches the pipeline: a tared sensor is tared there too.
  EXPECT_EQ(parse_config("contact: {offset: {mode: tare}}").pipeline_params().contact.offset_mode,
            contact::OffsetMode::kTare);
  EXPECT_EQ(parse_config("contact: {low_pass: {type: critically_damped}}").contact.low_pass.type,
            contact::LowPassParams::Type::kCriticallyDamped);
}

TEST(Config, PaperYamlIsThePapersChainAndThreshold) {
  // config/paper.yaml: everything default except the differentiator's model, filter and σ,
  // which are PoseDifferentiatorParams::paper()'s, and the contact chain and threshold, which
  // are ContactEstimatorParams::with_paper_chain().
  const Config paper = load_config(LOADCOMP_SOURCE_DIR "/config/paper.yaml");
  Config expected;
  expected.differentiator =
      expected.differentiator.with_model(estimation::DifferentiatorModel::kPaper);
  expected.contact = expected.contact.with_paper_chain();
  expect_same(paper, expected);
  EXPECT_EQ(paper.contact.threshold.f_min, contact::UncertaintyThresholdParams::paper().f_min);
  EXPECT_EQ(paper.contact.low_pass.type, contact::LowPassParams::Type::kButterworth);
  EXPECT_EQ(paper.contact.low_pass.order, 4);
  EXPECT_EQ(paper.contact.low_pass.cutoff, 2.5);
  EXPECT_EQ(paper.contact.filter.median_window, 0.0);
  EXPECT_TRUE((paper.contact.filter.rate_limit.array() == INFINITY).all());
  EXPECT_EQ(paper.contact.threshold.sensor_noise_std.norm(), 0.0);
  EXPECT_FALSE(paper.contact.threshold.relative_to_offset);
  EXPECT_EQ(paper.contact.threshold.load_propagation,
            contact::UncertaintyThresholdParams::Propagation::kQuadrature);
}

TEST(Config, ReadsTheAdmittanceAndPipelineKeys) {
  const Config config = parse_config(R"(
admittance:
  inertia: [5, 6, 7, 0.1, 0.2, 0.3]
  damping:
    - [20, 1, 0, 0, 0, 0]
    - [1, 20, 0, 0, 0, 0]
    - [0, 0, 20, 0, 0, 0]
    - [0, 0, 0, 1, 0, 0]
    - [0, 0, 0, 0, 1, 0]
    - [0, 0, 0, 0, 0, 1]
  angular_axes: sensor
  max_linear_speed: 0.1
  max_angular_speed: .inf
  max_linear_acceleration: 0.5
  max_angular_acceleration: 1.5
  axis_enabled: [true, true, false, false, false, true]
  workspace: {min: [0.2, -0.5, -.inf], max: [0.8, 0.5, 1.0]}
pipeline:
  max_input_age: 0.01
  resume_delay: 0
  resume: acknowledge
  max_tracking_error_position: 0.04
  max_tracking_error_orientation: .inf
  enabling_input: true
)");
  const control::AdmittanceControllerParams& a = config.admittance;
  EXPECT_EQ(a.inertia, (Vector6d() << 5, 6, 7, 0.1, 0.2, 0.3).finished().asDiagonal().toDenseMatrix());
  EXPECT_EQ(a.damping(0, 1), 1.0);
  EXPECT_EQ(a.damping(1, 0), 1.0);
  EXPECT_EQ(a.damping(5, 5), 1.0);
  EXPECT_EQ(a.angular_axes, control::AngularAxes::kSensor);
  EXPECT_EQ(a.max_linear_speed, 0.1);
  EXPECT_EQ(a.max_angular_speed, control::kNoLimit);
  EXPECT_EQ(a.max_linear_acceleration, 0.5);
  EXPECT_EQ(a.max_angular_acceleration, 1.5);
  EXPECT_EQ(a.axis_enabled, (std::array<bool, 6>{true, true, false, false, false, true}));
  EXPECT_EQ(a.workspace_min, Eigen::Vector3d(0.2, -0.5, -control::kNoLimit));
  EXPECT_EQ(a.workspace_max, Eigen::Vector3d(0.8, 0.5, 1.0));
  EXPECT_EQ(config.pipeline.max_input_age, 0.01);
  EXPECT_EQ(config.pipeline.resume_delay, 0.0);
  EXPECT_EQ(config.pipeline.resume, control::ResumeMode::kAcknowledge);
  EXPECT_EQ(config.pipeline.max_tracking_error_position, 0.04);
  EXPECT_EQ(config.pipeline.max_tracking_error_orientation, control::kNoLimit);
  EXPECT_TRUE(config.pipeline.enabling_input);
  // The pipeline is assembled from the sections, each value from its one source.
  const control::PipelineParams p = config.pipeline_params();
  EXPECT_EQ(p.max_input_age, 0.01);
  EXPECT_EQ(p.resume, control::ResumeMode::kAcknowledge);
  EXPECT_EQ(p.max_tracking_error_position, 0.04);
  EXPECT_EQ(p.max_tracking_error_orientation, control::kNoLimit);
  EXPECT_TRUE(p.enabling_input);
  EXPECT_EQ(p.admittance.damping, a.damping);
  EXPECT_EQ(p.differentiator.nominal_dt, config.differentiator.nominal_dt);
  EXPECT_EQ(p.contact.low_pass.sample_rate, config.rate);
  EXPECT_NO_THROW(control::Pipeline{p});
}

TEST(Config, DefaultPipelineIsTheCoresDefault) {
  const control::PipelineParams p = Config{}.pipeline_params();
  const control::PipelineParams core;
  EXPECT_EQ(p.max_input_age, core.max_input_age);
  EXPECT_EQ(p.resume_delay, core.resume_delay);
  EXPECT_EQ(p.resume, core.resume);
  EXPECT_EQ(p.max_tracking_error_position, core.max_tracking_error_position);
  EXPECT_EQ(p.max_tracking_error_orientation, core.max_tracking_error_orientation);
  EXPECT_EQ(p.enabling_input, core.enabling_input);
  EXPECT_EQ(p.contact.offset_mode, core.contact.offset_mode);
  EXPECT_EQ(p.admittance.inertia, core.admittance.inertia);
  EXPECT_EQ(p.admittance.damping, core.admittance.damping);
  EXPECT_NO_THROW(p.validate());
}

TEST(Config, InertiaAboutTheCentreOfMassIsMovedToTheSensorOrigin) {
  const Config config = parse_config(
      "load:\n  mass: 2\n  com: [0, 0, 0.1]\n  inertia_com: {xx: 0.01, yy: 0.01, zz: 0.005}\n");
  const Eigen::Matrix3d I_s = config.contact.compensation.load.inertia_sensor();
  EXPECT_DOUBLE_EQ(I_s(0, 0), 0.01 + 2 * 0.01);  // + m(‖c‖² − c_x²)
  EXPECT_DOUBLE_EQ(I_s(2, 2), 0.005);
}

TEST(Config, ReadsTheLogFormatFromItsPresetAndKeys) {
  EXPECT_EQ(parse_config("").log.pose_columns(), LogFormat{}.pose_columns());
  const Config kuka = parse_config(
      "log:\n  format: kuka\n  time_unit: ms\n  columns: {t: time, c: Rx}\n", "cfg.yaml");
  EXPECT_EQ(kuka.log.time_scale, 1e-3);
  EXPECT_EQ(kuka.log.position_scale, 1e-3);  // the preset's
  EXPECT_EQ(kuka.log.orientation, LogOrientation::kZyxDegrees);
  EXPECT_EQ(kuka.log.pose_columns(),
            (std::vector<std::string>{"time", "X", "Y", "Z", "A", "B", "Rx"}));
  const Config abb = parse_config("log: {format: abb, position_unit: m}\n", "cfg.yaml");
  EXPECT_EQ(abb.log.position_scale, 1.0);
  EXPECT_EQ(abb.log.pose_columns(),
            (std::vector<std::string>{"t", "x", "y", "z", "q1", "q2", "q3", "q4"}));
  // A quaternion log in ROS's order: the names map, whatever the order in the file.
  const Config ros = parse_config(
      "log:\n  columns: {t: stamp, qx: x, qy: y, qz: z, qw: w, px: pos_x, py: pos_y, pz: pos_z}\n");
  EXPECT_EQ(ros.log.pose_columns(),
            (std::vector<std::string>{"stamp", "pos_x", "pos_y", "pos_z", "w", "x", "y", "z"}));
}

TEST(Config, RateSetsTheNominalStep) {
  EXPECT_DOUBLE_EQ(parse_config("rate: 1000").differentiator.nominal_dt, 1e-3);
  EXPECT_DOUBLE_EQ(parse_config("rate: 125").differentiator.nominal_dt, 8e-3);
}

TEST(Config, NearlyUnitRotationIsNormalised) {
  const Config config = parse_config("flange_to_sensor: {rotation: [0.7071068, 0, 0.7071068, 0]}");
  const Eigen::Quaterniond& q = config.differentiator.flange_to_sensor.q;
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(q.w(), q.y(), 1e-15);
  EXPECT_EQ(q.x(), 0.0);
}

struct Rejection {
  const char* yaml;
  const char* message;  ///< must appear in the exception's message
};

/// Names each case by the message it expects (in test output and ctest names).
void PrintTo(const Rejection& rejection, std::ostream* os) { *os << rejection.message; }

class ConfigRejects : public testing::TestWithParam<Rejection> {};

TEST_P(ConfigRejects, NamingSourceLineAndKey) {
  const std::string message = rejection(GetParam().yaml);
  EXPECT_NE(message.find(GetParam().message), std::string::npos)
      << "message: '" << message << "'\nexpected to contain: '" << GetParam().message << "'";
}

INSTANTIATE_TEST_SUITE_P(
    Config, ConfigRejects,
    testing::Values(
        // Unknown keys, at every depth.
        Rejection{"rat: 500", "cfg.yaml:1: rat: unknown key (expected one of: rate, gravity,"},
        Rejection{"differentiator:\n  linear:\n    proces_noise: [0]\n",
                  "cfg.yaml:3: differentiator.linear.proces_noise: unknown key"},
        Rejection{"differentiator:\n  linear:\n    process_noise: [0, 0, 0, 0, 1e-6, 0, 0, 0, 1e-2]\n",
                  "cfg.yaml:3: differentiator.linear.process_noise: unknown key (expected one of: "
                  "measurement_noise, initial_velocity_std, initial_acceleration_std, "
                  "initial_jerk_std, paper, constant_acceleration, constant_jerk)"},
        Rejection{"differentiator:\n  angular:\n    constant_jerk:\n      crackle_psd: [1, 1, 1]\n",
                  "cfg.yaml:4: differentiator.angular.constant_jerk.crackle_psd: unknown key "
                  "(expected one of: snap_psd, jerk_psd)"},
        Rejection{"differentiator:\n  servo:\n    natural_frequency: 0\n",
                  "cfg.yaml:3: differentiator.servo.natural_frequency: must be positive"},
        Rejection{"differentiator:\n  imu:\n    accel:\n      bias_walk: 0\n",
                  "cfg.yaml:4: differentiator.imu.accel.bias_walk: must be positive"},
        Rejection{"differentiator:\n  model: paper\n  angular:\n    filter: ekf\n  imu:\n    enabled: true\n",
                  "cfg.yaml:6: differentiator.imu.enabled: an IMU needs"},
        Rejection{"differentiator:\n  angular:\n    filter: ekf\n",
                  "cfg.yaml:3: differentiator.angular.filter: ekf (the paper's additive-quaternion EKF) needs model: paper"},
        Rejection{"differentiator:\n  servo: {delay: 0.5}\n",
                  "differentiator.servo.delay: must be within [0, 0.1] s"},
        Rejection{"differentiator:\n  model: constant_snap\n",
                  "cfg.yaml:2: differentiator.model: expected one of paper, constant_acceleration, "
                  "constant_jerk, got 'constant_snap'"},
        Rejection{"differentiator:\n  angular:\n    filter: pf\n",
                  "cfg.yaml:3: differentiator.angular.filter: expected one of ekf, eskf, ukf, got 'pf'"},
        Rejection{"differentiator:\n  model: constant_jerk\n  angular:\n    filter: ekf\n",
                  "cfg.yaml:4: differentiator.angular.filter: ekf (the paper's additive-quaternion "
                  "EKF) needs model: paper"},
        Rejection{"flange_to_sensor:\n  translation: [0, 0, 0]\n  quaternion: [1, 0, 0, 0]\n",
                  "cfg.yaml:3: flange_to_sensor.quaternion: unknown key"},
        Rejection{"rate: 500\nrate: 250\n", "cfg.yaml:2: rate: duplicate key (first at line 1)"},
        // Wrong sizes.
        Rejection{"# a comment\n\nrate: 500\n"
                  "differentiator:\n"
                  "  max_dt: 0.5\n"
                  "  linear:\n"
                  "    measurement_noise: [1e-10, 1e-10, 1e-10]\n"
                  "    initial_velocity_std: 1.0\n"
                  "    initial_acceleration_std: 10.0\n"
                  "    paper:\n"
                  "\n"
                  "      process_noise: [0, 0, 0]\n",
                  "cfg.yaml:12: differentiator.linear.paper.process_noise: expected 9 values, got 3"},
        Rejection{"differentiator:\n  angular:\n    measurement_noise: [1, 1, 1, 1, 1]\n",
                  "cfg.yaml:3: differentiator.angular.measurement_noise: expected 4 values, got 5"},
        Rejection{"gravity: []", "cfg.yaml:1: gravity: expected 3 values, got 0"},
        // Wrong types.
        Rejection{"rate: {hz: 500}", "cfg.yaml:1: rate: expected a number, got a map"},
        Rejection{"rate: [500]", "cfg.yaml:1: rate: expected a number, got a sequence"},
        Rejection{"rate:\n", "cfg.yaml:1: rate: expected a number, got nothing"},
        Rejection{"differentiator:\n  max_dt: fast\n",
                  "cfg.yaml:2: differentiator.max_dt: expected a number, got 'fast'"},
        Rejection{"gravity: [0, 0, g]", "cfg.yaml:1: gravity[2]: expected a number, got 'g'"},
        // A quoted number is a YAML string.
        Rejection{"load:\n  mass: \"1.5\"\n",
                  "cfg.yaml:2: load.mass: expected a number, got the string \"1.5\""},
        Rejection{"gravity: [0, 0, '-9.81']",
                  "cfg.yaml:1: gravity[2]: expected a number, got the string \"-9.81\""},
        Rejection{"gravity: -9.81",
                  "cfg.yaml:1: gravity: expected a sequence of 3 numbers, got '-9.81'"},
        Rejection{"differentiator: 3", "cfg.yaml:1: differentiator: expected a map, got '3'"},
        Rejection{"flange_to_sensor: [0, 0, 0]",
                  "cfg.yaml:1: flange_to_sensor: expected a map, got a sequence"},
        Rejection{"- rate\n- 500\n", "cfg.yaml:1: expected a map of keys at the top level"},
        // Non-finite numbers.
        Rejection{"rate: .inf", "cfg.yaml:1: rate: must be finite, got .inf"},
        Rejection{"gravity: [0, 0, .nan]", "cfg.yaml:1: gravity[2]: must be finite, got .nan"},
        Rejection{"flange_to_sensor:\n  translation: [0, -.inf, 0]\n",
                  "cfg.yaml:2: flange_to_sensor.translation[1]: must be finite"},
        // Negative variances: the line is the element's in a block sequence.
        Rejection{"differentiator:\n  linear:\n    paper:\n      process_noise:\n"
                  "        - 0\n        - 0\n        - 0\n        - 5e-4\n        - -5e-4\n"
                  "        - 5e-4\n        - 5\n        - 5\n        - 5\n",
                  "cfg.yaml:9: differentiator.linear.paper.process_noise[4]: must be non-negative, "
                  "got -5e-4"},
        Rejection{"differentiator:\n  angular:\n    paper:\n"
                  "      process_noise: [0, 0, 0, 0, 0, 0, 0, 0, 0, -1]\n",
                  "cfg.yaml:4: differentiator.angular.paper.process_noise[9]: must be non-negative"},
        Rejection{"differentiator:\n  linear:\n    constant_jerk: {snap_psd: [200, 0, 200]}\n",
                  "cfg.yaml:3: differentiator.linear.constant_jerk.snap_psd[1]: must be positive"},
        Rejection{"differentiator:\n  angular:\n    constant_jerk: {jerk_psd: [0, -1, 0]}\n",
                  "cfg.yaml:3: differentiator.angular.constant_jerk.jerk_psd[1]: must be non-negative"},
        Rejection{"differentiator:\n  angular:\n    constant_acceleration: {jerk_psd: [0, 1, 1]}\n",
                  "cfg.yaml:3: differentiator.angular.constant_acceleration.jerk_psd[0]: must be "
                  "positive"},
        Rejection{"differentiator:\n  angular:\n    rotation_noise: [1e-10, 0, 1e-10]\n",
                  "cfg.yaml:3: differentiator.angular.rotation_noise[1]: must be positive"},

        Rejection{"differentiator:\n  linear:\n    measurement_noise: [1e-10, -1e-10, 1e-10]\n",
                  "cfg.yaml:3: differentiator.linear.measurement_noise[1]: must be positive"},
        Rejection{"differentiator:\n  angular:\n    measurement_noise: [0, 1, 1, 1]\n",
                  "cfg.yaml:3: differentiator.angular.measurement_noise[0]: must be positive"},
        // Non-positive standard deviations, rate and steps.
        Rejection{"differentiator:\n  linear:\n    initial_velocity_std: 0\n",
                  "cfg.yaml:3: differentiator.linear.initial_velocity_std: must be positive, "
                  "got 0"},
        Rejection{"differentiator:\n  linear:\n    initial_acceleration_std: -10\n",
                  "cfg.yaml:3: differentiator.linear.initial_acceleration_std: must be positive"},
        Rejection{"differentiator:\n  angular:\n    initial_omega_std: -1\n",
                  "cfg.yaml:3: differentiator.angular.initial_omega_std: must be positive"},
        Rejection{"differentiator:\n  angular:\n    initial_domega_std: 0.0\n",
                  "cfg.yaml:3: differentiator.angular.initial_domega_std: must be positive"},
        Rejection{"differentiator:\n  angular:\n    initial_ddomega_std: -1\n",
                  "cfg.yaml:3: differentiator.angular.initial_ddomega_std: must be positive"},
        Rejection{"differentiator:\n  linear:\n    initial_jerk_std: 0\n",
                  "cfg.yaml:3: differentiator.linear.initial_jerk_std: must be positive"},
        Rejection{"rate: 0", "cfg.yaml:1: rate: must be positive, got 0"},
        Rejection{"rate: -500", "cfg.yaml:1: rate: must be positive, got -500"},
        Rejection{"differentiator:\n  max_dt: 0\n",
                  "cfg.yaml:2: differentiator.max_dt: must be positive"},
        Rejection{"differentiator:\n  quaternion_norm_tolerance: 1e-2\n",
                  "cfg.yaml:2: differentiator.quaternion_norm_tolerance: unknown key"},
        // Non-unit rotation.
        Rejection{"flange_to_sensor:\n  rotation: [1, 0, 0, 0.1]\n",
                  "cfg.yaml:2: flange_to_sensor.rotation: must be a unit quaternion (w, x, y, z) "
                  "within |norm - 1| <= 0.001, its norm is 1.00499"},
        Rejection{"flange_to_sensor:\n  rotation: [0, 0, 0, 0]\n",
                  "cfg.yaml:2: flange_to_sensor.rotation: must be a unit quaternion"},
        // YAML syntax errors.
        Rejection{"rate: 500\ngravity: [0, 0, -9.81\n", "cfg.yaml:3: YAML syntax error"},
        Rejection{"rate: 500\n  gravity: [0, 0, -9.81]\n", "cfg.yaml:2: YAML syntax error"},
        // The load.
        Rejection{"load:\n  mass: 0\n", "cfg.yaml:2: load.mass: must be positive, got 0"},
        Rejection{"load:\n  mass: -1.0\n", "cfg.yaml:2: load.mass: must be positive"},
        Rejection{"load:\n  inertia_com: {xx: 1e-3, yy: 1e-3, zz: 1e-3}\n"
                  "  inertia_sensor: {xx: 1e-3, yy: 1e-3, zz: 1e-3}\n",
                  "cfg.yaml:3: load.inertia_sensor: give either inertia_com or inertia_sensor, "
                  "not both"},
        Rejection{"load:\n  com: [0, 0, 0.04]\n  inertia_com: {xx: 1e-3, yy: 1e-3, zz: 3e-3}\n",
                  "cfg.yaml:3: load.inertia_com: physically impossible load: violates the "
                  "triangle inequality"},
        Rejection{"load:\n  inertia_com: {xx: 1e-3, yy: -1e-3, zz: 1e-3}\n",
                  "cfg.yaml:2: load.inertia_com: physically impossible load: must be positive "
                  "definite"},
        Rejection{"load:\n  mass: 1\n  com: [0, 0, 0.1]\n"
                  "  inertia_sensor: {xx: 1e-3, yy: 1e-3, zz: 1e-3}\n",
                  "cfg.yaml:4: load.inertia_sensor: physically impossible load"},
        Rejection{"load:\n  inertia_com: {xx: 1e-3, zz: 1e-3}\n",
                  "cfg.yaml:2: load.inertia_com: needs xx, yy and zz"},
        Rejection{"load:\n  inertia_com: {xx: 1e-3, yy: 1e-3, zz: 1e-3, yx: 0}\n",
                  "cfg.yaml:2: load.inertia_com.yx: unknown key (expected one of: xx, xy, xz"},
        Rejection{"load:\n  com: [0, 0]\n", "cfg.yaml:2: load.com: expected 3 values, got 2"},
        Rejection{"differentiator:\n  model: paper\n  sigma: error\n",
                  "cfg.yaml:3: differentiator.sigma: error needs model: constant_jerk"},
        Rejection{"differentiator:\n  model: constant_jerk\n  sigma: honest\n",
                  "cfg.yaml:3: differentiator.sigma:"},
        Rejection{"differentiator:\n  motion_bandwidth: 0\n",
                  "cfg.yaml:2: differentiator.motion_bandwidth:"},
        Rejection{"load:\n  uncertainty:\n    relative: -0.02\n",
                  "cfg.yaml:3: load.uncertainty.relative: must be non-negative"},
        Rejection{"load:\n  uncertainty:\n    absolute: [0, 0, 0]\n",
                  "cfg.yaml:3: load.uncertainty.absolute: expected 10 values, got 3"},
        // The sensor.
        Rejection{"sensor:\n  reading: sensor\n",
                  "cfg.yaml:2: sensor.reading: expected one of sensor_on_load, load_on_sensor, "
                  "got 'sensor'"},
        Rejection{"sensor:\n  range: [145, 145, 290, 5, 5, 0]\n",
                  "cfg.yaml:2: sensor.range[5]: must be positive"},
        Rejection{"sensor:\n  noise_std: [0.03, 0.03, 0.03, 8e-4, 8e-4, -8e-4]\n",
                  "cfg.yaml:2: sensor.noise_std[5]: must be non-negative"},
        // Contact estimation.
        Rejection{"contact:\n  offset:\n    mode: zero\n",
                  "cfg.yaml:3: contact.offset.mode: expected one of estimate, tare, fixed, got "
                  "'zero'"},
        Rejection{"contact:\n  offset:\n    window: 0\n",
                  "cfg.yaml:3: contact.offset.window: must be positive"},
        Rejection{"contact:\n  offset:\n    max_acceleration: -1\n",
                  "cfg.yaml:3: contact.offset.max_acceleration: must be positive"},
        Rejection{"contact:\n  offset:\n    max_residual_std: [1, 1, 1, 1, 1, 0]\n",
                  "cfg.yaml:3: contact.offset.max_residual_std[5]: must be positive"},
        Rejection{"contact:\n  offset:\n    max_residual_drift: [1, 1, 1, 1, 1, -1]\n",
                  "cfg.yaml:3: contact.offset.max_residual_drift[5]: must be positive"},
        Rejection{"contact:\n  offset:\n    max_offset: [1, 1, 1, 1, .inf, 1]\n",
                  "cfg.yaml:3: contact.offset.max_offset[4]: must be finite"},
        Rejection{"contact:\n  filter:\n    median_window: -0.05\n",
                  "cfg.yaml:3: contact.filter.median_window: must be non-negative"},
        Rejection{"contact:\n  filter:\n    median_window: 0.5\n",
                  "cfg.yaml: contact.filter.median_window: is 251 samples at 500"},
        Rejection{"contact:\n  filter:\n    rate_limit: [150, 150, 150, 30, 30, 0]\n",
                  "cfg.yaml:3: contact.filter.rate_limit[5]: must be positive (or .inf"},
        Rejection{"contact:\n  filter:\n    median: 0.05\n",
                  "cfg.yaml:3: contact.filter.median: unknown key (expected one of: median_window, "
                  "rate_limit)"},
        Rejection{"contact:\n  low_pass:\n    type: bessel\n",
                  "cfg.yaml:3: contact.low_pass.type: expected one of butterworth, "
                  "critically_damped, got 'bessel'"},
        Rejection{"contact:\n  scale: [1, 1, 1, 1, 1, 0]\n",
                  "cfg.yaml:2: contact.scale[5]: must be positive"},
        Rejection{"contact:\n  orientation_std: -1e-4\n",
                  "cfg.yaml:2: contact.orientation_std: must be non-negative"},
        Rejection{"contact:\n  offset:\n    tare_under_load: maybe\n",
                  "cfg.yaml:3: contact.offset.tare_under_load: expected true or false, got 'maybe'"},
        Rejection{"contact:\n  propagation: worst_case\n",
                  "cfg.yaml:2: contact.propagation: expected one of quadrature, linear, got "
                  "'worst_case'"},
        Rejection{"contact:\n  threshold_hold: [true]\n",
                  "cfg.yaml:2: contact.threshold_hold: expected true or false, got a sequence"},
        Rejection{"contact:\n  relative_to_offset: 2\n",
                  "cfg.yaml:2: contact.relative_to_offset: expected true or false, got '2'"},
        Rejection{"contact:\n  offset:\n    value: [0, 0, 0, 0, 0, .nan]\n",
                  "cfg.yaml:3: contact.offset.value[5]: must be finite"},
        Rejection{"contact:\n  offset:\n    duration: 0.5\n",
                  "cfg.yaml:3: contact.offset.duration: unknown key"},
        Rejection{"contact:\n  low_pass:\n    order: 2.5\n",
                  "cfg.yaml:3: contact.low_pass.order: expected an integer, got 2.5"},
        Rejection{"contact:\n  low_pass:\n    order: 0\n",
                  "cfg.yaml:3: contact.low_pass.order: must be positive"},
        Rejection{"contact:\n  low_pass:\n    order: 17\n",
                  "cfg.yaml:3: contact.low_pass.order: must be at most 16, got 17"},
        Rejection{"contact:\n  low_pass:\n    cutoff: -2.5\n",
                  "cfg.yaml:3: contact.low_pass.cutoff: must be positive"},
        Rejection{"contact:\n  f_min: [0.4, 0.4, 0.4, 0.1, 0.1, -0.1]\n",
                  "cfg.yaml:2: contact.f_min[5]: must be non-negative"},
        Rejection{"contact:\n  confidence: 0\n", "cfg.yaml:2: contact.confidence: must be positive"},
        Rejection{"contact:\n  threshold: 1\n", "cfg.yaml:2: contact.threshold: unknown key"},
        // The admittance controller.
        Rejection{"admittance:\n  inertia: [10, 10, 10, 0.5, 0.5]\n",
                  "cfg.yaml:2: admittance.inertia: expected 6 diagonal values or 6 rows of 6, "
                  "got 5 values"},
        Rejection{"admittance:\n  inertia: [10, 10, 10, 0.5, 0.5, -0.5]\n",
                  "cfg.yaml:2: admittance.inertia[5]: must be positive"},
        Rejection{"admittance:\n  damping: 40\n",
                  "cfg.yaml:2: admittance.damping: expected 6 diagonal values or 6 rows of 6, "
                  "got '40'"},
        Rejection{"admittance:\n  damping:\n    - [40, 0, 0, 0, 0, 0]\n"
                  "    - [0, 40, 0, 0, 0]\n    - [0, 0, 40, 0, 0, 0]\n"
                  "    - [0, 0, 0, 2, 0, 0]\n    - [0, 0, 0, 0, 2, 0]\n    - [0, 0, 0, 0, 0, 2]\n",
                  "cfg.yaml:4: admittance.damping[1]: expected a row of 6 numbers"},
        Rejection{"admittance:\n  damping:\n    - [40, 1, 0, 0, 0, 0]\n"
                  "    - [0, 40, 0, 0, 0, 0]\n    - [0, 0, 40, 0, 0, 0]\n"
                  "    - [0, 0, 0, 2, 0, 0]\n    - [0, 0, 0, 0, 2, 0]\n    - [0, 0, 0, 0, 0, 2]\n",
                  "cfg.yaml:2: admittance.damping: must be symmetric"},
        Rejection{"\nadmittance:\n  inertia:\n    - [10, 20, 0, 0, 0, 0]\n"
                  "    - [20, 10, 0, 0, 0, 0]\n    - [0, 0, 10, 0, 0, 0]\n"
                  "    - [0, 0, 0, 1, 0, 0]\n    - [0, 0, 0, 0, 1, 0]\n    - [0, 0, 0, 0, 0, 1]\n",
                  "cfg.yaml:3: admittance.inertia: must be positive definite"},
        Rejection{"admittance:\n  damping: [[1, 0, 0, 0, 0, x], [], [], [], [], []]\n",
                  "cfg.yaml:2: admittance.damping[0][5]: expected a number, got 'x'"},
        Rejection{"admittance:\n  angular_axes: tool\n",
                  "cfg.yaml:2: admittance.angular_axes: expected one of base, sensor, got 'tool'"},
        Rejection{"admittance:\n  max_linear_speed: -0.25\n",
                  "cfg.yaml:2: admittance.max_linear_speed: must be positive (or .inf for no "
                  "limit), got -0.25"},
        Rejection{"admittance:\n  max_angular_speed: 0\n",
                  "cfg.yaml:2: admittance.max_angular_speed: must be positive"},
        Rejection{"admittance:\n  max_linear_acceleration: -.inf\n",
                  "cfg.yaml:2: admittance.max_linear_acceleration: must be finite"},
        Rejection{"admittance:\n  max_angular_acceleration: .nan\n",
                  "cfg.yaml:2: admittance.max_angular_acceleration: must be finite"},
        Rejection{"admittance:\n  axis_enabled: [true, true, true, true, true]\n",
                  "cfg.yaml:2: admittance.axis_enabled: expected a sequence of 6 booleans"},
        Rejection{"admittance:\n  axis_enabled: [true, true, true, true, true, 2]\n",
                  "cfg.yaml:2: admittance.axis_enabled[5]: expected true or false, got '2'"},
        Rejection{"admittance:\n  workspace:\n    min: [0, 0, 0]\n    max: [1, -1, 1]\n",
                  "cfg.yaml:4: admittance.workspace.max: must have min <= max on every axis"},
        Rejection{"admittance:\n  workspace:\n    min: [0, .inf, 0]\n",
                  "cfg.yaml:3: admittance.workspace.min: must be below .inf on every axis"},
        Rejection{"admittance:\n  workspace:\n    max: [0, 0, .nan]\n",
                  "cfg.yaml:3: admittance.workspace.max[2]: must be finite"},
        Rejection{"admittance:\n  workspace:\n    low: [0, 0, 0]\n",
                  "cfg.yaml:3: admittance.workspace.low: unknown key (expected one of: min, max)"},
        Rejection{"admittance:\n  stiffness: [1, 1, 1, 1, 1, 1]\n",
                  "cfg.yaml:2: admittance.stiffness: unknown key"},
        // The pipeline.
        Rejection{"pipeline:\n  max_input_age: 0\n",
                  "cfg.yaml:2: pipeline.max_input_age: must be positive"},
        Rejection{"pipeline:\n  resume_delay: -0.1\n",
                  "cfg.yaml:2: pipeline.resume_delay: must be non-negative"},
        Rejection{"pipeline:\n  rate: 500\n",
                  "cfg.yaml:2: pipeline.rate: unknown key (expected one of: max_input_age, "
                  "resume_delay, resume, max_tracking_error_position, "
                  "max_tracking_error_orientation, enabling_input)"},
        Rejection{"pipeline:\n  resume: manual\n",
                  "cfg.yaml:2: pipeline.resume: expected one of automatic, acknowledge, got "
                  "'manual'"},
        Rejection{"pipeline:\n  max_tracking_error_position: 0\n",
                  "cfg.yaml:2: pipeline.max_tracking_error_position: must be positive (or .inf "
                  "for no limit), got 0"},
        Rejection{"pipeline:\n  max_tracking_error_orientation: -.inf\n",
                  "cfg.yaml:2: pipeline.max_tracking_error_orientation: must be finite"},
        Rejection{"pipeline:\n  enabling_input: 1.5\n",
                  "cfg.yaml:2: pipeline.enabling_input: expected true or false, got '1.5'"},
        Rejection{"rate: 40\n",
                  "cfg.yaml: pipeline.max_input_age: must exceed the loop period "
                  "differentiator.nominal_dt"},
        // What the blocks' validate() rejects, wrapped with the source.
        Rejection{"rate: 4\ndifferentiator:\n  max_dt: 1\n  motion_bandwidth: 1\n",
                  "cfg.yaml: contact.low_pass.cutoff: must be below half the sample rate"},
        Rejection{"rate: 8\n", "cfg.yaml: differentiator.motion_bandwidth: must be below half the rate"},
        Rejection{"rate: 1\n", "cfg.yaml: differentiator.max_dt: must be at least nominal_dt"},
        // drivers.
        Rejection{"rate: 250\ndrivers:\n  robot:\n    port: 59152\n",
                  "cfg.yaml:3: drivers.robot: missing key `type` (one of: kuka_rsi, abb_egm)"},
        Rejection{"rate: 250\ndrivers:\n  robot:\n    type: fanuc\n",
                  "cfg.yaml:4: drivers.robot.type: expected one of kuka_rsi, abb_egm, got 'fanuc'"},
        Rejection{"rate: 250\ndrivers:\n  robot:\n    type: abb_egm\n",
                  "cfg.yaml:3: drivers.robot: missing key `port` (the Remote port number of the "
                  "controller's UdpUc device)"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: abb_egm, port: 6510, sample_rate: 6}\n",
                  "cfg.yaml:3: drivers.robot.sample_rate: must be EGM's \\SampleRate in ms: 4, 8, "
                  "... 100, got 6"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: abb_egm, port: 6510, sample_rate: 8}\n",
                  "cfg.yaml:1: rate: the robot's cycle of 8 ms (drivers.robot.sample_rate) needs "
                  "rate: 125"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: abb_egm, port: 6510, max_rotation: -1}\n",
                  "cfg.yaml:3: drivers.robot.max_rotation: must be positive"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: abb_egm, port: 6510, max_translation: [1, 1]}\n",
                  "cfg.yaml:3: drivers.robot.max_translation: expected"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: abb_egm, port: 6510, stop_tag: Stop}\n",
                  "cfg.yaml:3: drivers.robot.stop_tag: unknown key (expected one of: type, address, "
                  "port, sample_rate, max_translation, max_rotation, speed_reference, timeout, "
                  "connect_timeout)"},
        Rejection{"rate: 250\ndrivers:\n  robot:\n    type: kuka_rsi\n",
                  "cfg.yaml:3: drivers.robot: missing key `port` (the PORT of the robot's "
                  "ETHERNET configuration)"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 70000}\n",
                  "cfg.yaml:3: drivers.robot.port: must be a UDP port, 1 to 65535, got 70000"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1.5}\n",
                  "cfg.yaml:3: drivers.robot.port: expected an integer, got 1.5"},
        Rejection{"rate: 250\ndrivers:\n  robot:\n    type: kuka_rsi\n    port: 1\n"
                  "    address: 127.0.0\n",
                  "cfg.yaml:6: drivers.robot.address: expected an IPv4 address such as "},
        Rejection{"rate: 250\ndrivers:\n  robot:\n    type: kuka_rsi\n    port: 1\n"
                  "    address: 127.0.0\n",
                  ", got '127.0.0'"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, correction: incremental}\n",
                  "cfg.yaml:3: drivers.robot.correction: expected one of absolute, relative, got "
                  "'incremental'"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, sen_type: \"Im Free\"}\n",
                  "cfg.yaml:3: drivers.robot.sen_type: expected a name of letters, digits and '_', "
                  "got 'Im Free'"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, correction_tag: 1Korr}\n",
                  "cfg.yaml:3: drivers.robot.correction_tag: expected a name"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, stop_tag: Stop.S.T}\n",
                  "cfg.yaml:3: drivers.robot.stop_tag: expected a name of letters, digits and '_' "
                  "(or Element.Attribute), got 'Stop.S.T'"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, precision: 10}\n",
                  "cfg.yaml:3: drivers.robot.precision: must be 1 to 9 decimals, got 10"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, "
                  "max_correction: [0.1, 0.1, 0.1, 0.1, 0.1, 0]}\n",
                  "cfg.yaml:3: drivers.robot.max_correction[5]: must be positive, got 0"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, host: robot}\n",
                  "cfg.yaml:3: drivers.robot.host: unknown key (expected one of: type, address, "
                  "port, correction, cycle,"},
        Rejection{"drivers:\n  robot: {type: kuka_rsi, port: 1}\n",
                  "cfg.yaml:2: drivers.robot: the robot's cycle of 4 ms (drivers.robot.cycle) "
                  "needs rate: 250 (rate is 500)"},
        Rejection{"rate: 250\ndrivers:\n  robot: {type: kuka_rsi, port: 1, cycle: ipo}\n",
                  "cfg.yaml:1: rate: the robot's cycle of 12 ms (drivers.robot.cycle) needs rate: 83.3333333"},
        Rejection{"rate: 250\ndrivers:\n  sensor:\n    type: ati_netft\n",
                  "cfg.yaml:3: drivers.sensor: missing key `address` (the sensor's IPv4 address)"},
        Rejection{"rate: 250\ndrivers:\n  sensor: {type: ati_netft, address: 127.0.0.2}\n",
                  "cfg.yaml:3: drivers.sensor: missing key `counts_per_force` (counts per N of the "
                  "active calibration, cfgcpf)"},
        Rejection{"rate: 250\ndrivers:\n  sensor: {type: ati_netft, address: 127.0.0.2, "
                  "counts_per_force: 1e6}\n",
                  "cfg.yaml:3: drivers.sensor: missing key `counts_per_torque`"},
        Rejection{"rate: 250\ndrivers:\n  sensor: {type: ati_netft, address: 127.0.0.2, "
                  "counts_per_force: 1e6, counts_per_torque: -1}\n",
                  "cfg.yaml:3: drivers.sensor.counts_per_torque: must be positive, got -1"},
        Rejection{"rate: 250\ndrivers:\n  sensor: {type: ati_netft, address: 127.0.0.2, "
                  "counts_per_force: 1, counts_per_torque: 1, bias_at_start: maybe}\n",
                  "cfg.yaml:3: drivers.sensor.bias_at_start: expected true or false, got 'maybe'"},
        Rejection{"rate: 250\ndrivers:\n  sensor: {type: ati_netft, address: 127.0.0.2, "
                  "counts_per_force: 1, counts_per_torque: 1, streaming: fast}\n",
                  "cfg.yaml:3: drivers.sensor.streaming: expected one of realtime, buffered"},
        Rejection{"drivers:\n  priority: 100\n",
                  "cfg.yaml:2: drivers.priority: must be a SCHED_FIFO priority, 1 to 99, got 100"},
        Rejection{"drivers:\n  max_tracking_error: 0\n",
                  "cfg.yaml:2: drivers.max_tracking_error: must be positive, got 0"},
        Rejection{"drivers:\n  robots: {}\n", "cfg.yaml:2: drivers.robots: unknown key"},
        // The log section.
        Rejection{"log:\n  format: fanuc\n",
                  "cfg.yaml:2: log.format: expected one of loadcomp, kuka, abb, got fanuc"},
        Rejection{"log:\n  time_unit: min\n",
                  "cfg.yaml:2: log.time_unit: expected one of s, ms, us, ns, got 'min'"},
        Rejection{"log:\n  orientation: euler\n",
                  "cfg.yaml:2: log.orientation: expected one of quaternion, zyx_deg, zyx_rad"},
        Rejection{"log:\n  columns:\n    time: t_ms\n",
                  "cfg.yaml:3: log.columns.time: unknown key (expected one of: t, px, py, pz, qw"},
        Rejection{"log:\n  columns:\n    px: \"\"\n",
                  "cfg.yaml:3: log.columns.px: must name a column of the log"},
        Rejection{"log:\n  columns:\n    px: t\n",
                  "cfg.yaml:2: log.columns: two of loadcomp's columns would be read from the "
                  "log's column 't'"}));

TEST(Config, ReadsTheDriversSection) {
  const Config config = parse_config(R"(
rate: 83.33333333333333
drivers:
  robot:
    type: kuka_rsi
    address: 127.0.0.2
    port: 59152
    correction: relative
    cycle: ipo
    sen_type: Loadcomp_1
    correction_tag: Corr
    stop_tag: Stop.S
    precision: 5
    max_correction: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    timeout: 0.5
    connect_timeout: 10
  sensor:
    type: ati_netft
    address: 127.0.0.1
    port: 49153
    counts_per_force: 1000000
    counts_per_torque: 1000
    streaming: buffered
    start_attempts: 3
    start_wait: 0.2
    bias_at_start: true
  max_tracking_error: 0.02
  max_tracking_angle: 0.1
  stop_timeout: 5
  priority: 90
)");
  const DriversConfig& d = config.drivers;
  ASSERT_EQ(d.robot, RobotDriver::kKukaRsi);
  ASSERT_EQ(d.sensor, SensorDriver::kAtiNetFt);
  EXPECT_TRUE(d.present());
  const KukaRsiConfig& k = d.kuka_rsi;
  EXPECT_EQ(k.address, "127.0.0.2");
  EXPECT_EQ(k.port, 59152);
  EXPECT_EQ(k.correction, RsiCorrection::kRelative);
  EXPECT_EQ(k.cycle, 0.012);
  EXPECT_EQ(k.sen_type, "Loadcomp_1");
  EXPECT_EQ(k.correction_tag, "Corr");
  EXPECT_EQ(k.stop_tag, "Stop.S");
  EXPECT_EQ(k.precision, 5);
  EXPECT_EQ(k.max_correction, (Vector6d() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6).finished());
  EXPECT_EQ(k.timeout, 0.5);
  EXPECT_EQ(k.connect_timeout, 10.0);
  const NetFtConfig& n = d.ati_netft;
  EXPECT_EQ(n.address, "127.0.0.1");
  EXPECT_EQ(n.port, 49153);
  EXPECT_EQ(n.counts_per_force, 1e6);
  EXPECT_EQ(n.counts_per_torque, 1e3);
  EXPECT_EQ(n.streaming, NetFtStreaming::kBuffered);
  EXPECT_EQ(n.start_attempts, 3);
  EXPECT_EQ(n.start_wait, 0.2);
  EXPECT_TRUE(n.bias_at_start);
  EXPECT_EQ(d.max_tracking_error, 0.02);
  EXPECT_EQ(d.max_tracking_angle, 0.1);
  EXPECT_EQ(d.stop_timeout, 5.0);
  EXPECT_EQ(d.priority, 90);
}

TEST(Config, ReadsTheAbbEgmRobot) {
  const Config config = parse_config(R"(
rate: 125
drivers:
  robot:
    type: abb_egm
    address: 127.0.0.10
    port: 6511
    sample_rate: 8
    max_translation: [0.3, 0.4, 0.2]
    max_rotation: 0.5
    speed_reference: true
    timeout: 0.2
    connect_timeout: 30
)");
  ASSERT_EQ(config.drivers.robot, RobotDriver::kAbbEgm);
  const AbbEgmConfig& e = config.drivers.abb_egm;
  EXPECT_EQ(e.address, "127.0.0.10");
  EXPECT_EQ(e.port, 6511);
  EXPECT_EQ(e.sample_rate, 8);
  EXPECT_EQ(e.cycle(), 0.008);
  EXPECT_EQ(config.drivers.robot_cycle(), 0.008);
  EXPECT_EQ(e.max_translation, Eigen::Vector3d(0.3, 0.4, 0.2));
  EXPECT_EQ(e.max_rotation, 0.5);
  EXPECT_TRUE(e.speed_reference);
  EXPECT_EQ(e.timeout, 0.2);
  EXPECT_EQ(e.connect_timeout, 30.0);
  EXPECT_EQ(config.differentiator.nominal_dt, 0.008);
  const AbbEgmConfig defaults;
  EXPECT_EQ(defaults.sample_rate, 4);
  EXPECT_EQ(defaults.address, "0.0.0.0");
  EXPECT_FALSE(defaults.speed_reference);
}

TEST(Config, WithoutDriversTheCellHasNoHardware) {
  const DriversConfig d = parse_config("rate: 500\n").drivers;
  EXPECT_FALSE(d.present());
  EXPECT_EQ(d.robot, RobotDriver::kNone);
  EXPECT_EQ(d.sensor, SensorDriver::kNone);
}

TEST(Config, TheExampleAbbCellLoads) {
  const Config config = load_config(LOADCOMP_SOURCE_DIR "/config/cell_abb_ati.yaml");
  EXPECT_EQ(config.rate, 250.0);
  EXPECT_EQ(config.drivers.robot, RobotDriver::kAbbEgm);
  EXPECT_EQ(config.drivers.abb_egm.port, 6510);
  EXPECT_EQ(config.drivers.abb_egm.sample_rate, 4);
  EXPECT_EQ(config.drivers.sensor, SensorDriver::kAtiNetFt);
  EXPECT_EQ(config.drivers.ati_netft.address, "127.0.0.1");
}

TEST(Config, TheExampleCellLoads) {
  const Config config = load_config(LOADCOMP_SOURCE_DIR "/config/cell_kuka_ati.yaml");
  EXPECT_EQ(config.rate, 250.0);
  EXPECT_EQ(config.drivers.robot, RobotDriver::kKukaRsi);
  EXPECT_EQ(config.drivers.kuka_rsi.port, 59152);
  EXPECT_EQ(config.drivers.kuka_rsi.stop_tag, "Stop");
  EXPECT_EQ(config.drivers.sensor, SensorDriver::kAtiNetFt);
  EXPECT_EQ(config.drivers.ati_netft.address, "127.0.0.1");
  EXPECT_EQ(config.differentiator.nominal_dt, 0.004);
}

TEST(Config, RotationFromADrawingIsNormalised) {
  // Four decimals: the norm is off by 1.4e-5, inside the one quaternion tolerance (1e-3).
  const io::Config c = io::parse_config("flange_to_sensor:\n  rotation: [0.7071, 0, 0, 0.7071]\n");
  const Eigen::Quaterniond& q = c.differentiator.flange_to_sensor.q;
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q.z(), std::sqrt(0.5), 1e-15);
}

TEST(Config, MissingFileIsRejectedWithItsPath) {
  const std::string path = testing::TempDir() + "/loadcomp_no_such_config.yaml";
  try {
    load_config(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read the configuration file");
  }
  EXPECT_THROW(load_config(testing::TempDir()), std::invalid_argument);  // a directory
}

TEST(Config, FileErrorsNameTheFile) {
  const std::string path = test::temp_path("config_test", "config.yaml");
  std::ofstream(path) << "rate: 500\ndifferentiator:\n  max_dt: 0.5\n  linear:\n    bad: 1\n";
  try {
    load_config(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string expected = path + ":5: differentiator.linear.bad: unknown key";
    EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace loadcomp::io
