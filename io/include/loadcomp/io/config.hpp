#pragma once
/// @file The YAML configuration of loadcomp (reference: docs/configuration.md; every default:
/// config/default.yaml).

#include <string>

#include <Eigen/Core>

#include "loadcomp/contact/contact_estimator.hpp"
#include "loadcomp/control/admittance_controller.hpp"
#include "loadcomp/control/pipeline.hpp"
#include "loadcomp/estimation/pose_differentiator.hpp"
#include "loadcomp/io/drivers_config.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/load/inertial_parameters.hpp"

namespace loadcomp::io {

/// The default load: the paper's aluminium cylinder (1.042 kg, 11.5 cm diameter, 3.6 cm high)
/// with its centre of mass 3.8 cm along the sensor's z (a 2 cm adapter plus half the height,
/// as in tests/contact/free_motion_test.cpp), about the sensor origin in sensor axes.
load::InertialParameters default_load();

/// The contact estimator's defaults as a configuration gives them: default_load() and
/// ContactEstimatorParams' defaults (config/default.yaml's contact section).
contact::ContactEstimatorParams default_contact_params();

/// Everything a configuration file sets. Later blocks add their sections here.
struct Config {
  double rate = 500.0;  ///< Hz, nominal rate of the control loop; sets differentiator.nominal_dt
                        ///< and contact.low_pass.sample_rate
  estimation::PoseDifferentiatorParams differentiator;
  /// m/s², base frame; also contact.compensation.g_base (one source for gravity).
  Eigen::Vector3d gravity_base = Eigen::Vector3d(0.0, 0.0, -9.81);
  /// Keys `load`, `sensor` and `contact` (`contact.offset.mode` is contact.offset_mode).
  contact::ContactEstimatorParams contact = default_contact_params();
  /// Key `admittance`: Λ_d, D_d, compliance axes, limits, axis locks, workspace box.
  control::AdmittanceControllerParams admittance;
  /// Key `pipeline`: input age, resume rule and delay, tracking limits, enabling input.
  control::PipelineSupervisionParams pipeline;
  /// Key `drivers`: the robot and F/T sensor of a cell (no default: absent, no hardware).
  DriversConfig drivers;
  /// Key `log`: the column names, units and orientation convention of the logs that replay,
  /// identify and identify-servo read.
  LogFormat log;
  /// The file set differentiator.imu.enabled (replay fuses a log's IMU columns unless it did).
  bool imu_enabled_given = false;

  /// The pipeline of these sections (differentiator, contact, admittance, pipeline); each
  /// value has its one source above.
  control::PipelineParams pipeline_params() const;
};

/// Parses YAML text. Keys left out keep their defaults. Throws std::invalid_argument whose
/// message names the source, the line and the key ("cfg.yaml:12: differentiator.linear.paper.
/// process_noise: expected 9 values, got 3") for unknown keys, wrong sizes or types, non-finite
/// numbers, negative variances or limits, a physically impossible load, a non-SPD admittance
/// matrix and anything the blocks'
/// Params::validate() rejects.
Config parse_config(const std::string& yaml_text, const std::string& source_name = "<string>");

/// Reads and parses a file; a missing file also throws std::invalid_argument.
Config load_config(const std::string& path);

}  // namespace loadcomp::io
