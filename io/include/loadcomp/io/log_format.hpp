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
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "loadcomp/core/types.hpp"

namespace loadcomp::io {

/// The flange pose columns, in the order of estimation::FlangePoseSample.
inline constexpr std::array<std::string_view, 8> kPoseColumns = {"t",  "px", "py", "pz",
                                                                 "qw", "qx", "qy", "qz"};
/// The F/T reading columns (N ×3, N·m ×3, sensor frame).
inline constexpr std::array<std::string_view, 6> kWrenchColumns = {"fx", "fy", "fz",
                                                                   "tx", "ty", "tz"};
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

/// The orientation columns of the flange pose and of the reference, after their positions.
enum class LogOrientation {
  kQuaternion,  ///< qw qx qy qz (ref_qw …), either sign
  kZyxDegrees,  ///< a b c (ref_a …) in degrees, R = Rz(a)·Ry(b)·Rx(c) (KUKA's A B C)
  kZyxRadians,  ///< a b c in radians, the same rotation
};

/// The orientation columns after `px py pz` (without the `ref_` prefix): "a", "b", "c" of
/// Rz(a)·Ry(b)·Rx(c) in the zyx conventions.
inline constexpr std::array<std::string_view, 3> kZyxColumns = {"a", "b", "c"};

/// Units of `t` and of positions, by name: seconds (metres) per unit.
inline constexpr std::array<std::pair<std::string_view, double>, 4> kTimeUnits = {
    {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}}};
inline constexpr std::array<std::pair<std::string_view, double>, 2> kPositionUnits = {
    {{"m", 1.0}, {"mm", 1e-3}}};

/// The names of LogFormat's presets.
inline constexpr std::array<std::string_view, 3> kLogFormats = {"loadcomp", "kuka", "abb"};

/// How a log spells loadcomp's columns: the header name of each, the units of `t` and of the
/// positions (pose and reference), and the orientation convention. Conversions to SI and to a
/// quaternion happen as each row is read (pose()); every other column keeps its unit (N, N·m,
/// rad/s, m/s²).
///
/// Presets (named in `log.format` and `--log-format`):
///   loadcomp  t px py pz qw qx qy qz                 s, m,  quaternion (w first)
///   kuka      t X Y Z A B C                          s, mm, zyx in degrees
///   abb       t x y z q1 q2 q3 q4                    s, mm, quaternion (q1 = w)
/// The reference and the other columns keep loadcomp's names unless mapped (with the zyx
/// conventions the reference is `ref_px ref_py ref_pz ref_a ref_b ref_c`).
struct LogFormat {
  double time_scale = 1.0;      ///< s per unit of `t`
  double position_scale = 1.0;  ///< m per unit of px py pz and ref_px ref_py ref_pz
  LogOrientation orientation = LogOrientation::kQuaternion;
  /// loadcomp name → the log's header name; a name not listed is the log's own.
  std::vector<std::pair<std::string, std::string>> columns;

  /// The preset of that name (loadcomp, kuka, abb); throws std::invalid_argument listing them.
  static LogFormat preset(std::string_view name);

  /// The header name of loadcomp's column `name`.
  std::string column(std::string_view name) const;
  /// The header names of loadcomp's columns `names`, in their order.
  template <std::size_t N>
  std::vector<std::string> columns_of(const std::array<std::string_view, N>& names) const {
    std::vector<std::string> out;
    for (const std::string_view name : names) out.push_back(column(name));
    return out;
  }
  /// Values of a pose after its time: 7 (position, quaternion) or 6 (position, angles).
  std::size_t pose_values() const noexcept;
  /// Header names of `t` and the flange pose, in the order pose() reads them.
  std::vector<std::string> pose_columns() const;
  /// Header names of the reference's pose_values() columns, in the same order.
  std::vector<std::string> reference_columns() const;

  /// s, of the `t` value read.
  double time(double t) const noexcept { return t * time_scale; }
  /// The pose of pose_values() values as read: p scaled to m; q as read (not normalised: a
  /// quaternion that is not unit stays so, for the reader to refuse) or of the angles. No
  /// allocation.
  Pose pose(const double* values) const noexcept;

  /// Throws std::invalid_argument naming the field: non-positive scales, a key of `columns` that
  /// is not in known_columns(), an empty name, or two columns read from one header name.
  void validate() const;
};

class CsvReader;

/// Opens a log in `format` for the header names `columns` (CsvReader). When a pose column is
/// missing, the CsvError also names the preset whose pose columns the header has, if one does
/// ("the header has the kuka format's pose columns: log.format: kuka, --log-format kuka").
CsvReader open_log(const std::string& path, const LogFormat& format,
                   std::vector<std::string> columns);

/// loadcomp's column names a LogFormat may map: t, the pose and the reference in both
/// orientation conventions, the wrench and the IMU.
std::vector<std::string> known_columns();

}  // namespace loadcomp::io
