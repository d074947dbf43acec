#pragma once
/// @file The YAML configuration of loadcomp (reference: docs/configuration.md; every default:
/// config/default.yaml).

#include <string>

#include <Eigen/Core>

#include "loadcomp/estimation/pose_differentiator.hpp"

namespace loadcomp::io {

/// Everything a configuration file sets. Later blocks add their sections here.
struct Config {
  double rate = 500.0;  ///< Hz, nominal rate of the control loop; sets differentiator.nominal_dt
  estimation::PoseDifferentiatorParams differentiator;
  Eigen::Vector3d gravity_base = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s², base frame
};

/// Parses YAML text. Keys left out keep their defaults. Throws std::invalid_argument whose
/// message names the source, the line and the key ("cfg.yaml:12: differentiator.linear.
/// process_noise: expected 9 values, got 3") for unknown keys, wrong sizes or types, non-finite
/// numbers, negative variances and anything the blocks' Params::validate() rejects.
Config parse_config(const std::string& yaml_text, const std::string& source_name = "<string>");

/// Reads and parses a file; a missing file also throws std::invalid_argument.
Config load_config(const std::string& path);

}  // namespace loadcomp::io
