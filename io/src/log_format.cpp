#include "loadcomp/io/log_format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "loadcomp/core/validate.hpp"
#include "loadcomp/io/csv.hpp"
#include "loadcomp/math/quaternion.hpp"

namespace loadcomp::io {

namespace {

constexpr double kDegree = M_PI / 180.0;

bool zyx(LogOrientation o) { return o != LogOrientation::kQuaternion; }

/// The loadcomp names of the pose's values after `t`.
std::vector<std::string_view> pose_names(LogOrientation o) {
  std::vector<std::string_view> names(kPoseColumns.begin() + 1, kPoseColumns.begin() + 4);
  if (zyx(o))
    names.insert(names.end(), kZyxColumns.begin(), kZyxColumns.end());
  else
    names.insert(names.end(), kPoseColumns.begin() + 4, kPoseColumns.end());
  return names;
}

}  // namespace

LogFormat LogFormat::preset(std::string_view name) {
  LogFormat f;
  if (name == "loadcomp") return f;
  if (name == "kuka") {
    f.position_scale = 1e-3;
    f.orientation = LogOrientation::kZyxDegrees;
    f.columns = {{"px", "X"}, {"py", "Y"}, {"pz", "Z"}, {"a", "A"}, {"b", "B"}, {"c", "C"}};
    return f;
  }
  if (name == "abb") {
    f.position_scale = 1e-3;
    f.columns = {{"px", "x"}, {"py", "y"}, {"pz", "z"}, {"qw", "q1"},
                 {"qx", "q2"}, {"qy", "q3"}, {"qz", "q4"}};
    return f;
  }
  std::string names;
  for (const std::string_view preset : kLogFormats) names += (names.empty() ? "" : ", ") + std::string(preset);
  throw std::invalid_argument("log format '" + std::string(name) + "': expected one of " + names);
}

std::string LogFormat::column(std::string_view name) const {
  for (const auto& [from, to] : columns)
    if (from == name) return to;
  return std::string(name);
}

std::size_t LogFormat::pose_values() const noexcept { return zyx(orientation) ? 6 : 7; }

std::vector<std::string> LogFormat::pose_columns() const {
  std::vector<std::string> out{column(kPoseColumns[0])};
  for (const std::string_view name : pose_names(orientation)) out.push_back(column(name));
  return out;
}

std::vector<std::string> LogFormat::reference_columns() const {
  std::vector<std::string> out;
  for (const std::string_view name : pose_names(orientation)) out.push_back(column("ref_" + std::string(name)));
  return out;
}

std::vector<std::string> known_columns() {
  std::vector<std::string> out(kPoseColumns.begin(), kPoseColumns.end());
  out.insert(out.end(), kZyxColumns.begin(), kZyxColumns.end());
  const std::size_t pose = out.size();
  for (std::size_t i = 1; i < pose; ++i) out.push_back("ref_" + out[i]);
  out.insert(out.end(), kWrenchColumns.begin(), kWrenchColumns.end());
  out.insert(out.end(), kImuColumns.begin(), kImuColumns.end());
  return out;
}

Pose LogFormat::pose(const double* v) const noexcept {
  Pose pose;
  pose.p = position_scale * Eigen::Vector3d(v[0], v[1], v[2]);
  if (orientation == LogOrientation::kQuaternion)
    pose.q = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
  else
    pose.q = math::from_zyx_angles(
        (orientation == LogOrientation::kZyxDegrees ? kDegree : 1.0) * Eigen::Vector3d(v[3], v[4], v[5]));
  return pose;
}

void LogFormat::validate() const {
  require_positive(time_scale, "time_scale");
  require_positive(position_scale, "position_scale");
  const std::vector<std::string> known = known_columns();
  for (const auto& [from, to] : columns) {
    if (std::find(known.begin(), known.end(), from) == known.end()) {
      std::string names;
      for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
      throw std::invalid_argument("columns." + from + ": not a column loadcomp reads (expected one of: " +
                                  names + ")");
    }
    require(!to.empty(), "columns." + from, "must name a column of the log");
  }
  // The columns read with this orientation must have distinct header names.
  std::vector<std::string> read = pose_columns(), group = reference_columns();
  read.insert(read.end(), group.begin(), group.end());
  group = columns_of(kWrenchColumns);
  read.insert(read.end(), group.begin(), group.end());
  group = columns_of(kImuColumns);
  read.insert(read.end(), group.begin(), group.end());
  for (std::size_t i = 0; i < read.size(); ++i)
    for (std::size_t j = i + 1; j < read.size(); ++j)
      if (read[i] == read[j])
        throw std::invalid_argument("columns: two of loadcomp's columns would be read from the "
                                    "log's column '" + read[i] + "'");
}

CsvReader open_log(const std::string& path, const LogFormat& format,
                   std::vector<std::string> columns) {
  try {
    return CsvReader(path, std::move(columns));
  } catch (const CsvError& e) {
    const std::vector<std::string> pose = format.pose_columns();
    if (e.line() != 1 || std::find(pose.begin(), pose.end(), e.column()) == pose.end()) throw;
    const std::vector<std::string> header = CsvReader(path, {}).header();
    if (header.size() < 2) throw;  // one field: the delimiter's hint says it all
    const auto in_header = [&](const std::string& name) {
      return std::find(header.begin(), header.end(), name) != header.end();
    };
    std::string hint = "; for other names, units or angles see the configuration's log section";
    for (const std::string_view preset : kLogFormats) {
      const std::vector<std::string> theirs = LogFormat::preset(preset).pose_columns();
      if (std::all_of(theirs.begin(), theirs.end(), in_header)) {
        const std::string name(preset);
        hint = "; the header has the " + name + " format's pose columns (log.format: " + name +
               ", --log-format " + name + ")";
        break;
      }
    }
    throw CsvError(path, 1, e.column(), e.problem() + hint);
  }
}

}  // namespace loadcomp::io
