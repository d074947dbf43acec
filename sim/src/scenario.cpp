#include "loadcomp/sim/scenario.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "builtin_scenarios.hpp"

namespace loadcomp::sim {
namespace {

enum class Bound { kAny, kNonNegative, kPositive };

/// One YAML map, read key by key as in loadcomp::io: every error is "source:line: key: what",
/// and finish() rejects the keys nothing read.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& source, const YAML::Mark& at)
      : node_(node), path_(std::move(path)), source_(source), mark_(at) {
    if (!node.IsMap() && !node.IsNull()) fail(at, path_, "expected a map");
    if (node.IsMap())
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) fail(kv.first.Mark(), path_, "keys must be names, got a map or a sequence");
        keys_.push_back({kv.first.as<std::string>(), kv.first, kv.second, false});
      }
  }

  bool read(std::string_view key, double& v, Bound b = Bound::kAny) {
    const Entry* e = take(key);
    if (!e) return false;
    v = number(e->value, e->key, dotted(key), b);
    return true;
  }
  bool read(std::string_view key, int& v) {
    double x = 0.0;
    if (!read(key, x, Bound::kPositive)) return false;
    if (x != std::floor(x) || x > 1e6) fail(take_mark(key), dotted(key), "expected an integer");
    v = static_cast<int>(x);
    return true;
  }
  bool read(std::string_view key, std::uint64_t& v) {
    double x = 0.0;
    if (!read(key, x, Bound::kNonNegative)) return false;
    if (x != std::floor(x) || x > 1e15) fail(take_mark(key), dotted(key), "expected an integer");
    v = static_cast<std::uint64_t>(x);
    return true;
  }
  bool read(std::string_view key, bool& v) {
    const Entry* e = take(key);
    if (!e) return false;
    if (!e->value.IsScalar() || !YAML::convert<bool>::decode(e->value, v))
      fail(e->key.Mark(), dotted(key), "expected true or false");
    return true;
  }
  bool read(std::string_view key, std::string& v) {
    const Entry* e = take(key);
    if (!e) return false;
    if (!e->value.IsScalar()) fail(e->key.Mark(), dotted(key), "expected a string");
    v = e->value.Scalar();
    return true;
  }
  template <int N>
  bool read(std::string_view key, Eigen::Matrix<double, N, 1>& v, Bound b = Bound::kAny) {
    const Entry* e = take(key);
    if (!e) return false;
    if (!e->value.IsSequence() || e->value.size() != static_cast<std::size_t>(N))
      fail(e->key.Mark(), dotted(key), "expected a sequence of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i)
      v(i) = number(e->value[static_cast<std::size_t>(i)], e->key,
                    dotted(key) + "[" + std::to_string(i) + "]", b);
    return true;
  }
  /// A unit quaternion given as [w, x, y, z].
  bool read(std::string_view key, Eigen::Quaterniond& q) {
    Eigen::Vector4d c;
    if (!read(key, c)) return false;
    if (std::abs(c.norm() - 1.0) > kQuaternionNormTolerance)
      fail(take_mark(key), dotted(key), "must be a unit quaternion [w, x, y, z] (|norm - 1| <= 1e-3)");
    q = Eigen::Quaterniond(c(0), c(1), c(2), c(3)).normalized();
    return true;
  }
  template <typename T, std::size_t N>
  bool read(std::string_view key, T& v, const std::array<std::pair<std::string_view, T>, N>& choices) {
    const Entry* e = take(key);
    if (!e) return false;
    std::string names;
    for (const auto& [name, value] : choices) {
      if (e->value.IsScalar() && e->value.Scalar() == name) return v = value, true;
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    fail(e->key.Mark(), dotted(key), "expected one of " + names);
  }
  template <typename Fn>
  bool section(std::string_view key, Fn&& body) {
    const Entry* e = take(key);
    if (!e) return false;
    Section s(e->value, dotted(key), source_, e->key.Mark());
    body(s);
    s.finish();
    return true;
  }
  /// A sequence of maps; body(Section&) per element.
  template <typename Fn>
  bool list(std::string_view key, Fn&& body) {
    const Entry* e = take(key);
    if (!e) return false;
    if (!e->value.IsSequence()) fail(e->key.Mark(), dotted(key), "expected a sequence");
    for (std::size_t i = 0; i < e->value.size(); ++i) {
      const YAML::Node el = e->value[i];
      Section s(el, dotted(key) + "[" + std::to_string(i) + "]", source_,
                el.Mark().is_null() ? e->key.Mark() : el.Mark());
      body(s);
      s.finish();
    }
    return true;
  }
  void finish() const {
    for (const Entry& e : keys_) {
      if (e.used) continue;
      std::string known;
      for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
      fail(e.key.Mark(), dotted(e.name), "unknown key (expected one of: " + known + ")");
    }
  }
  /// Runs build(), which derives values from what this section read; the std::invalid_argument it
  /// throws becomes an error at this section's line.
  template <typename Fn>
  void derive(Fn&& build) const {
    try {
      build();
    } catch (const std::invalid_argument& e) {
      fail(mark_, "", e.what());
    }
  }
  [[noreturn]] void fail(const YAML::Mark& at, const std::string& name, const std::string& what) const {
    const std::string where = at.is_null() ? source_ : source_ + ":" + std::to_string(at.line + 1);
    throw std::invalid_argument(where + ": " + (name.empty() ? "" : name + ": ") + what);
  }

 private:
  struct Entry {
    std::string name;
    YAML::Node key, value;
    bool used;
  };
  const Entry* take(std::string_view key) {
    known_.emplace_back(key);
    for (Entry& e : keys_)
      if (e.name == key) return e.used = true, &e;
    return nullptr;
  }
  YAML::Mark take_mark(std::string_view key) const {
    for (const Entry& e : keys_)
      if (e.name == key) return e.key.Mark();
    return YAML::Mark::null_mark();
  }
  std::string dotted(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  double number(const YAML::Node& n, const YAML::Node& at, const std::string& name, Bound b) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(at.Mark(), name, "expected a number");
    if (!std::isfinite(v)) fail(at.Mark(), name, "must be finite");
    if (b == Bound::kNonNegative && v < 0.0) fail(at.Mark(), name, "must be non-negative");
    if (b == Bound::kPositive && v <= 0.0) fail(at.Mark(), name, "must be positive");
    return v;
  }

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  YAML::Mark mark_;
  std::vector<Entry> keys_;
  std::vector<std::string> known_;
};

constexpr std::array<std::pair<std::string_view, LoopMode>, 2> kModes = {{
    {"closed_loop", LoopMode::kClosed}, {"open_loop", LoopMode::kOpen}}};
constexpr std::array<std::pair<std::string_view, QuaternionSign>, 4> kSigns = {{
    {"positive", QuaternionSign::kPositive}, {"negative", QuaternionSign::kNegative},
    {"alternating", QuaternionSign::kAlternating}, {"random", QuaternionSign::kRandom}}};
constexpr std::array<std::pair<std::string_view, load::ReadingConvention>, 2> kReadings = {{
    {"sensor_on_load", load::ReadingConvention::kSensorOnLoad},
    {"load_on_sensor", load::ReadingConvention::kLoadOnSensor}}};
constexpr std::array<std::pair<std::string_view, FaultInjection::Kind>, 11> kFaults = {{
    {"pose_missing", FaultInjection::kPoseMissing}, {"pose_stale", FaultInjection::kPoseStale},
    {"reading_missing", FaultInjection::kReadingMissing},
    {"reading_stale", FaultInjection::kReadingStale}, {"reading_nan", FaultInjection::kReadingNan},
    {"saturation", FaultInjection::kSaturation}, {"robot_held", FaultInjection::kRobotHeld},
    {"clock_stuck", FaultInjection::kClockStuck}, {"imu_missing", FaultInjection::kImuMissing},
    {"imu_stale", FaultInjection::kImuStale}, {"imu_nan", FaultInjection::kImuNan}}};
enum class TrajectoryKind { kStandardMinimumJerk, kStandardSinusoid, kMinimumJerk };
constexpr std::array<std::pair<std::string_view, TrajectoryKind>, 3> kTrajectories = {{
    {"standard_minimum_jerk", TrajectoryKind::kStandardMinimumJerk},
    {"standard_sinusoid", TrajectoryKind::kStandardSinusoid},
    {"minimum_jerk", TrajectoryKind::kMinimumJerk}}};

void read_pose(Section& s, Pose& pose) {
  s.read("position", pose.p);
  s.read("rotation", pose.q);
}

std::shared_ptr<const trajectory::Trajectory> read_trajectory(Section& s) {
  TrajectoryKind kind = TrajectoryKind::kStandardMinimumJerk;
  s.read("type", kind, kTrajectories);
  double duration = 10.0;
  s.read("duration", duration, Bound::kPositive);
  std::shared_ptr<const trajectory::Trajectory> made;
  if (kind == TrajectoryKind::kStandardSinusoid) {
    s.derive([&] {
      made = std::make_shared<trajectory::SinusoidTrajectory>(
          trajectory::SinusoidTrajectory::standard(duration));
    });
    return made;
  }
  if (kind == TrajectoryKind::kStandardMinimumJerk)
    return std::make_shared<trajectory::MinimumJerkTrajectory>(trajectory::MinimumJerkTrajectory::standard());
  trajectory::MinimumJerkTrajectory::Params p;
  Pose start{p.p_start, p.q_start};
  s.section("start", [&](Section& x) { read_pose(x, start); });
  p.p_start = start.p;
  p.q_start = start.q;
  s.read("rest", p.rest, Bound::kNonNegative);
  s.list("moves", [&](Section& m) {
    trajectory::MinimumJerkTrajectory::Move move{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 0.0,
                                     Eigen::Vector3d::UnitZ(), 0.0, 1.0};
    m.read("translation", move.dp);
    m.read("axis_a", move.axis_a);
    m.read("angle_a", move.angle_a);
    m.read("axis_b", move.axis_b);
    m.read("angle_b", move.angle_b);
    m.read("duration", move.duration, Bound::kPositive);
    p.moves.push_back(move);
  });
  s.derive([&] { made = std::make_shared<trajectory::MinimumJerkTrajectory>(std::move(p)); });
  return made;
}

Scenario parse(const YAML::Node& root, const std::string& source) {
  Scenario sc;
  ClosedLoopParams& p = sc.loop;
  Section top(root, "", source, root.Mark());
  top.read("name", sc.name);
  top.read("description", sc.description);
  top.read("mode", p.mode, kModes);
  top.read("duration", p.duration, Bound::kPositive);
  top.read("rate", p.rate, Bound::kPositive);
  top.read("substeps", p.substeps);
  top.read("script_delay", p.script_delay, Bound::kNonNegative);
  std::uint64_t seed = 1;
  if (top.read("seed", seed)) {
    p.robot.seed = seed;
    p.sensor.seed = seed + 1;
    p.parameter_seed = seed + 2;
  }
  top.section("start", [&](Section& s) { read_pose(s, p.start); });
  top.section("load", [&](Section& s) {
    double mass = 1.042, radius = 0.0575, height = 0.036;
    Eigen::Vector3d com(0.0, 0.0, 0.038);
    s.read("mass", mass, Bound::kPositive);
    s.read("com", com);
    s.read("radius", radius, Bound::kPositive);
    s.read("height", height, Bound::kPositive);
    s.derive([&] {
      p.load = load::InertialParameters::from_com_inertia(
          mass, com, load::InertialParameters::solid_cylinder_inertia(mass, radius, height));
    });
  });
  top.read("parameter_error", p.parameter_error, Bound::kNonNegative);
  top.section("robot", [&](Section& s) {
    s.read("bandwidth", p.robot.bandwidth, Bound::kPositive);
    s.read("position_noise", p.robot.position_noise, Bound::kNonNegative);
    s.read("rotation_noise", p.robot.rotation_noise, Bound::kNonNegative);
    s.read("position_resolution", p.robot.position_resolution, Bound::kNonNegative);
    s.read("quaternion_resolution", p.robot.quaternion_resolution, Bound::kNonNegative);
    s.read("quaternion_sign", p.robot.quaternion_sign, kSigns);
    s.section("flange_to_sensor", [&](Section& f) {
      f.read("translation", p.robot.flange_to_sensor.p);
      f.read("rotation", p.robot.flange_to_sensor.q);
    });
  });
  top.section("sensor", [&](Section& s) {
    s.read("reading", p.sensor.reading, kReadings);
    s.read("noise_std", p.sensor.noise_std, Bound::kNonNegative);
    s.read("resolution", p.sensor.resolution, Bound::kNonNegative);
    s.read("offset", p.sensor.offset);
    s.read("offset_drift", p.sensor.offset_drift);
    s.read("range", p.sensor.range, Bound::kPositive);
  });
  top.section("mount", [&](Section& s) {
    s.read("enabled", p.mount.enabled);
    s.read("frequency", p.mount.frequency, Bound::kPositive);
    s.read("rotational_frequency", p.mount.rotational_frequency, Bound::kPositive);
    s.read("damping_ratio", p.mount.damping_ratio, Bound::kNonNegative);
  });
  top.section("imu", [&](Section& s) {
    s.read("enabled", p.imu.enabled);
    bool fuse = false;
    if (s.read("fuse", fuse)) p.pipeline.differentiator.imu.enabled = fuse;
    s.read("rate", p.imu.rate, Bound::kPositive);
    s.read("translation", p.imu.p_sensor_imu);
    s.read("rotation", p.imu.q_sensor_imu);
    s.read("gyro_noise_density", p.imu.gyro_noise_density, Bound::kNonNegative);
    s.read("accel_noise_density", p.imu.accel_noise_density, Bound::kNonNegative);
    s.read("gyro_bias", p.imu.gyro_bias);
    s.read("accel_bias", p.imu.accel_bias);
    s.read("gyro_bias_walk", p.imu.gyro_bias_walk, Bound::kNonNegative);
    s.read("accel_bias_walk", p.imu.accel_bias_walk, Bound::kNonNegative);
    s.read("seed", p.imu.seed);
  });
  top.section("trajectory", [&](Section& s) { sc.trajectory = read_trajectory(s); });
  top.section("human", [&](Section& s) {
    s.list("pushes", [&](Section& x) {
      Push push;
      x.read("start", push.start);
      x.read("duration", push.duration, Bound::kPositive);
      x.read("ramp", push.ramp, Bound::kPositive);
      x.read("force", push.force_base);
      x.read("point", push.point_load);
      p.human.pushes.push_back(push);
    });
    s.list("impacts", [&](Section& x) {
      Impact impact;
      x.read("time", impact.time);
      x.read("duration", impact.duration, Bound::kPositive);
      x.read("force", impact.force_base);
      x.read("point", impact.point_load);
      p.human.impacts.push_back(impact);
    });
  });
  top.list("faults", [&](Section& x) {
    FaultInjection f;
    x.read("kind", f.kind, kFaults);
    x.read("start", f.start);
    x.read("end", f.end);
    x.read("force", f.force_base);
    p.faults.push_back(f);
  });
  top.section("controller", [&](Section& s) {
    control::AdmittanceControllerParams& a = p.pipeline.admittance;
    Vector6d diag = a.inertia.diagonal();
    if (s.read("inertia", diag, Bound::kPositive)) a.inertia = diag.asDiagonal();
    diag = a.damping.diagonal();
    if (s.read("damping", diag, Bound::kPositive)) a.damping = diag.asDiagonal();
    s.read("max_linear_speed", a.max_linear_speed, Bound::kPositive);
    s.read("max_angular_speed", a.max_angular_speed, Bound::kPositive);
    s.read("max_linear_acceleration", a.max_linear_acceleration, Bound::kPositive);
    s.read("max_angular_acceleration", a.max_angular_acceleration, Bound::kPositive);
    s.read("max_input_age", p.pipeline.max_input_age, Bound::kPositive);
  });
  top.finish();
  if (p.mode == LoopMode::kOpen && !sc.trajectory)
    top.fail(root.Mark(), "trajectory", "open_loop needs a trajectory");
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return sc;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse(root, source_name);
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

std::vector<std::string> builtin_scenario_names() {
  std::vector<std::string> names;
  for (int i = 0; i < detail::kBuiltinScenarioCount; ++i)
    names.emplace_back(detail::kBuiltinScenarios[i].name);
  return names;
}

std::string builtin_scenario_text(const std::string& name) {
  for (int i = 0; i < detail::kBuiltinScenarioCount; ++i)
    if (name == detail::kBuiltinScenarios[i].name) return detail::kBuiltinScenarios[i].text;
  std::string known;
  for (const std::string& n : builtin_scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown built-in scenario '" + name + "' (expected one of: " + known + ")");
}

Scenario builtin_scenario(const std::string& name) {
  return parse_scenario(builtin_scenario_text(name), name + ".yaml");
}

ClosedLoop make_closed_loop(const Scenario& scenario) {
  return ClosedLoop(scenario.loop, scenario.trajectory);
}

}  // namespace loadcomp::sim
