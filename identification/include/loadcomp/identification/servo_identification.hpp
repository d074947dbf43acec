#pragma once
/// @file The robot's position loop fitted to a log of the references sent and the poses reported
/// (what `loadcomp identify-servo` does): the `differentiator.servo` section.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "loadcomp/core/types.hpp"
#include "loadcomp/io/log_format.hpp"
#include "loadcomp/estimation/servo_model.hpp"

namespace loadcomp::identification {

/// One cycle: the sensor pose the robot reported at t and the sensor-frame reference sent at t.
struct ServoSample {
  double t = 0.0;  ///< s
  Pose measured;   ///< sensor frame in the base frame
  Pose reference;  ///< sensor frame in the base frame
};

struct ServoFitOptions {
  Pose flange_to_sensor;  ///< applied to both the reported pose and the reference (log files)
  /// Errors are counted from this long after the first sample (the model starts there at rest).
  double settle = 0.25;   ///< s; ≥ 0
  /// A log whose reference travels less than both of these has nothing to fit.
  double min_reference_travel = 0.005;   ///< m, summed ‖Δp‖ of the references
  double min_reference_rotation = 0.05;  ///< rad, summed angle between successive references
  /// s: a longer log is fitted on its window of this length where the reference travels most
  /// (each model run is one pass over the samples).
  double max_duration = 60.0;
  /// Called while the log is read (bytes read so far, file size); may be empty.
  std::function<void(std::uint64_t bytes_done, std::uint64_t bytes_total)> progress;
  io::LogFormat log;  ///< the log's column names, units and orientation convention

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

struct ServoFitReport {
  std::string in_path;
  std::uint64_t rows_read = 0, rows_used = 0;
  double t_first = 0.0, t_last = 0.0;  ///< s, the span fitted (the whole log up to max_duration)
  /// Travel of the reference: summed ‖Δp‖ (m) and summed rotation angle (rad).
  double reference_travel = 0.0, reference_rotation = 0.0;
  estimation::ServoModelParams fitted;  ///< enabled; meaningful when ok
  /// RMS over the counted samples of ‖p_model − p‖ (m) and of the angle between q_model and q
  /// (rad): with the fitted model and with the default one.
  double position_rms = 0.0, rotation_rms = 0.0;
  double default_position_rms = 0.0, default_rotation_rms = 0.0;
  int evaluations = 0;  ///< model runs of the fit
  bool ok = false;
  std::string why;  ///< when !ok: what the log lacks
};

/// The errors of one model along the samples (counted after options.settle).
struct ServoModelErrors {
  double position_rms = 0.0, rotation_rms = 0.0;
  std::uint64_t counted = 0;
};
ServoModelErrors servo_model_errors(const std::vector<ServoSample>& samples,
                                    const estimation::ServoModelParams& model, double settle);

/// Fits natural frequency, damping ratio and delay: a coarse grid over (f_n, τ), then
/// Levenberg–Marquardt (Eigen's, numerical Jacobian) on the position and rotation errors of the
/// model run along the samples (ServoModel from the first reported pose, at rest, fed the
/// references in order). Bounds: f_n, ζ > 0 (fitted as logarithms), τ within [0, kMaxDelay].
ServoFitReport fit_servo(const std::vector<ServoSample>& samples, const ServoFitOptions& options);

/// Reads a log (t, px … qz, ref_px … ref_qz, by name) and fits it. Throws io::CsvError for a
/// missing column or a malformed row, std::invalid_argument for invalid options.
ServoFitReport fit_servo_log(const std::string& in_path, const ServoFitOptions& options);

/// The `differentiator.servo` section as YAML for io::parse_config, with a comment header
/// (source, errors) and the residual tuning of docs/configuration.md. Throws std::logic_error
/// unless ok.
std::string servo_yaml(const ServoFitReport& report);

/// Writes servo_yaml() to path; throws std::runtime_error if it cannot.
void write_servo_yaml(const ServoFitReport& report, const std::string& path);

/// Rows, reference travel, fitted parameters, errors against the default model.
void print_servo_summary(const ServoFitReport& report, std::ostream& out);

}  // namespace loadcomp::identification
