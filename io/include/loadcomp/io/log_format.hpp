#pragma once
/// @file The columns of loadcomp's CSV logs (csv.hpp), found by name in the header row.
///
/// A log of the robot (replay's and identification's input): `t` (s) and the flange pose in the
/// robot base frame, `px py pz` (m) and `qw qx qy qz` (either sign), optionally the F/T reading
/// `fx fy fz` (N) `tx ty tz` (N·m) in the sensor frame, and the flange reference sent to the
/// robot at that row's time, `ref_px ref_py ref_pz` (m) `ref_qw ref_qx ref_qy ref_qz` (read with
/// differentiator.servo.enabled), and an IMU's sample at that row's time, `imu_gx imu_gy imu_gz`
/// (rad/s) `imu_ax imu_ay imu_az` (specific force, m/s²) in the IMU's axes. Other columns are
/// ignored.
/// The replay's output: `t`, the twelve estimates, then each with `_std`, then with the reading
/// the contact outputs `<output>_<axis>`, `saturated` and `offset_ready` (replay.hpp).

#include <array>
#include <string_view>

namespace loadcomp::io {

/// The flange pose columns, in the order of estimation::FlangePoseSample.
inline constexpr std::array<std::string_view, 8> kPoseColumns = {"t",  "px", "py", "pz",
                                                                 "qw", "qx", "qy", "qz"};
/// The F/T reading columns (N ×3, N·m ×3, sensor frame).
inline constexpr std::array<std::string_view, 6> kWrenchColumns = {"fx", "fy", "fz",
                                                                   "tx", "ty", "tz"};
/// The flange reference sent at the row's time (m, unit quaternion w x y z; robot base frame).
inline constexpr std::array<std::string_view, 7> kReferenceColumns = {
    "ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz"};
/// The IMU sample columns, in the order of ImuSample: gyro (rad/s), then specific force
/// (m/s², f = a − g), IMU axes.
inline constexpr std::array<std::string_view, 6> kImuColumns = {"imu_gx", "imu_gy", "imu_gz",
                                                                "imu_ax", "imu_ay", "imu_az"};
/// The twelve rate columns: v and a of the origin (base axes), ω and ω̇ (body axes).
inline constexpr std::array<std::string_view, 12> kEstimateColumns = {
    "vx", "vy", "vz", "ax", "ay", "az", "wx", "wy", "wz", "dwx", "dwy", "dwz"};
/// The contact outputs of the replay; each is written as `<name>_fx` … `<name>_tz`.
inline constexpr std::array<std::string_view, 5> kContactOutputs = {"nc", "contact", "filtered",
                                                                    "threshold", "human"};

}  // namespace loadcomp::io
