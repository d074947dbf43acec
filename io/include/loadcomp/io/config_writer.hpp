#pragma once
/// @file Writing sections of a configuration (the schema parse_config reads, config.hpp).

#include <string>

#include "loadcomp/core/types.hpp"
#include "loadcomp/load/inertial_parameters.hpp"

namespace loadcomp::io {

/// The `load` section: the payload and the uncertainty of its parameters.
struct LoadSection {
  load::InertialParameters load;      ///< `mass`, `com`, `inertia_com` (sensor frame)
  double uncertainty_relative = 0.0;  ///< `uncertainty.relative`
  /// `uncertainty.absolute`: kg, kg·m ×3, kg·m² ×6 (Φ's entries)
  Vector10d uncertainty_absolute = Vector10d::Zero();
  std::string comment;              ///< lines written as `# …` above `load:`
  std::string uncertainty_comment;  ///< lines written as `  # …` above `uncertainty:`
};

/// The section as YAML, numbers as the shortest text that reads back to the same double, so
/// that parse_config returns exactly `section.load` and its uncertainty:
///   load:
///     mass: 1.042  # kg
///     com: [0, 0, 0.038]  # m, sensor frame
///     inertia_com: {xx: …, xy: …, xz: …, yy: …, yz: …, zz: …}  # kg m^2
///     uncertainty:
///       relative: 0
///       absolute: [… 10 values …]
std::string format_load_section(const LoadSection& section);

/// Writes `text` to `path` (created or truncated); throws std::runtime_error "<path>: cannot
/// write" when the file cannot be written.
void write_text(const std::string& path, const std::string& text);

}  // namespace loadcomp::io
