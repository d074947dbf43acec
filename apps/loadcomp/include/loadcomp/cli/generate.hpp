#pragma once
/// @file Example logs with known truth, from the project's own test trajectories.
///
/// The trajectory (sim::SinusoidTrajectory::standard or sim::MinimumJerkTrajectory::standard)
/// is the motion of the sensor frame. The log holds what a robot would report — the flange
/// pose, p_base_flange = p_base_sensor − R_base_flange·p_flange_sensor and
/// q_base_flange = q_base_sensor ⊗ q_flange_sensor⁻¹, with sim::PoseNoise added and the
/// quaternion's sign toggled every `flip_sign_every` rows — in the replay input columns
/// `t px py pz qw qx qy qz`, followed by the exact derivatives of the sensor frame in the
/// replay output's frames: `true_vx true_vy true_vz true_ax … true_wx … true_dwx … true_dwz`.
///
/// Rows are at t = i / rate, i = 0 … round(seconds·rate) − 1. The minimum-jerk moves take
/// about 5 s; a longer log repeats them, each repetition starting from the pose where the
/// previous one ended (every repetition starts and ends at rest, so the motion stays smooth).

#include <cstdint>
#include <string>
#include <string_view>

#include "loadcomp/math/types.hpp"

namespace loadcomp::cli {

enum class TrajectoryKind { kSinusoid, kMinimumJerk };

/// "sinusoid" / "minjerk"; throws std::invalid_argument for anything else.
TrajectoryKind parse_trajectory_kind(std::string_view name);
std::string_view to_string(TrajectoryKind kind) noexcept;

struct GenerateOptions {
  TrajectoryKind trajectory = TrajectoryKind::kMinimumJerk;
  double seconds = 12.0;          ///< s, length of the log
  double rate = 500.0;            ///< Hz, the paper's control rate
  double noise_position = 1e-5;   ///< m, σ of the position noise (paper: 10 µm)
  double noise_rotation = 1e-5;   ///< rad, σ of the rotation noise, body axes
  std::uint64_t flip_sign_every = 0;  ///< rows between quaternion sign toggles; 0 = never
  std::uint64_t seed = 1;         ///< of the noise
  Pose flange_to_sensor;          ///< sensor frame in the flange frame (as in the config)

  /// Throws std::invalid_argument naming the offending option.
  void validate() const;
};

/// Writes the log; returns the number of data rows. Throws std::invalid_argument for invalid
/// options, std::runtime_error if the file cannot be written.
std::uint64_t generate_log(const GenerateOptions& options, const std::string& out_path);

}  // namespace loadcomp::cli
