#include "loadcomp/io/config.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <arpa/inet.h>

#include <Eigen/Cholesky>
#include <yaml-cpp/yaml.h>

namespace loadcomp::io {
namespace {

/// What a number read from the file must satisfy: finite, unless the bound says otherwise.
enum class Bound {
  kAny,
  kNonNegative,
  kPositive,
  kPositiveOrInfinite,  ///< > 0, `.inf` allowed (a limit that `.inf` disables)
  kNotNaN,              ///< any number, `.inf` and `-.inf` included (an unbounded side)
};

/// "source:line" with the 1-based line of mark, or "source" alone when the mark is unknown.
std::string location(const std::string& source, const YAML::Mark& mark) {
  return mark.is_null() ? source : source + ":" + std::to_string(mark.line + 1);
}

/// How a node reads in an error message: "'abc'", "a map", …
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

/// One YAML map being read. Each typed read consumes a key (absent keys leave the value alone);
/// finish() rejects every key that nothing read. Each error throws std::invalid_argument
/// "source:line: dotted.key: what", at the line of the key (of the element, inside a sequence).
///
/// A block's section reads in a few lines:
///   root.section("linear", [&](Section& s) { s.read("velocity_std", v, Bound::kPositive); });
class Section {
 public:
  /// node is a map, or null (an empty document, or `key:` with nothing after) for an empty one;
  /// opened_at is the key that holds it (null at the top level), for errors about the map itself.
  Section(const YAML::Node& node, std::string path, std::string source,
          YAML::Node opened_at = YAML::Node())
      : path_(std::move(path)), source_(std::move(source)), opened_at_(std::move(opened_at)) {
    for (const auto& key_value : node) {
      const YAML::Node key = key_value.first;
      if (!key.IsScalar()) fail_at(key, path_, "keys must be names, got " + describe(key));
      if (const Entry* first = lookup(key.Scalar()))
        fail_at(key, dotted(key.Scalar()),
                "duplicate key (first at line " + std::to_string(first->key.Mark().line + 1) + ")");
      entries_.push_back({key.Scalar(), key, key_value.second, false});
    }
  }

  /// Reads a number if the key is present; returns whether it was.
  bool read(std::string_view key, double& value, Bound bound) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    value = number(entry->value, entry->key, dotted(key), bound);
    return true;
  }

  /// Reads an integer if the key is present; returns whether it was.
  bool read(std::string_view key, int& value, Bound bound) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    const double x = number(entry->value, entry->key, dotted(key), bound);
    if (x != std::floor(x) || std::abs(x) > 1e9)
      fail_at(entry->key, dotted(key), "expected an integer, got " + entry->value.Scalar());
    value = static_cast<int>(x);
    return true;
  }

  /// Reads a string if the key is present (a scalar; YAML's quotes are optional); returns whether
  /// it was.
  bool read(std::string_view key, std::string& value) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    if (!entry->value.IsScalar())
      fail_at(entry->key, dotted(key), "expected a string, got " + describe(entry->value));
    value = entry->value.Scalar();
    return true;
  }

  /// Reads true or false if the key is present; returns whether it was.
  bool read(std::string_view key, bool& value) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    if (!entry->value.IsScalar() || !YAML::convert<bool>::decode(entry->value, value))
      fail_at(entry->key, dotted(key), "expected true or false, got " + describe(entry->value));
    return true;
  }

  bool has(std::string_view key) const { return lookup(key) != nullptr; }

  /// Throws "source:line: path: missing key `key` (what)" at the line of the key that opened
  /// this map.
  [[noreturn]] void fail_missing(std::string_view key, const std::string& what) const {
    fail_at(opened_at_, path_, "missing key `" + std::string(key) + "` (" + what + ")");
  }

  /// Reads one of the names in choices (pairs of name and value) if the key is present.
  template <typename T, std::size_t N>
  bool read(std::string_view key, T& value,
            const std::array<std::pair<std::string_view, T>, N>& choices) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    std::string names;
    for (const auto& [name, choice] : choices) {
      if (entry->value.IsScalar() && entry->value.Scalar() == name) {
        value = choice;
        return true;
      }
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    fail_at(entry->key, dotted(key), "expected one of " + names + ", got " + describe(entry->value));
  }

  /// Reads a sequence of exactly N numbers if the key is present; returns whether it was.
  template <int N>
  bool read(std::string_view key, Eigen::Matrix<double, N, 1>& value, Bound bound) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    const std::string name = dotted(key);
    if (!entry->value.IsSequence())
      fail_at(entry->key, name, "expected a sequence of " + std::to_string(N) + " numbers, got " +
                                    describe(entry->value));
    if (entry->value.size() != static_cast<std::size_t>(N))
      fail_at(entry->key, name, "expected " + std::to_string(N) + " values, got " +
                                    std::to_string(entry->value.size()));
    for (int i = 0; i < N; ++i) {
      const YAML::Node element = entry->value[static_cast<std::size_t>(i)];
      value(i) = number(element, element.IsNull() ? entry->key : element,
                        name + "[" + std::to_string(i) + "]", bound);
    }
    return true;
  }

  /// Reads a sequence of exactly N booleans (true/false) if the key is present.
  template <std::size_t N>
  bool read(std::string_view key, std::array<bool, N>& value) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    const std::string name = dotted(key);
    if (!entry->value.IsSequence() || entry->value.size() != N)
      fail_at(entry->key, name, "expected a sequence of " + std::to_string(N) +
                                    " booleans, got " + describe(entry->value));
    for (std::size_t i = 0; i < N; ++i) {
      const YAML::Node element = entry->value[i];
      bool b = false;
      if (!element.IsScalar() || !YAML::convert<bool>::decode(element, b))
        fail_at(element.IsNull() ? entry->key : element, name + "[" + std::to_string(i) + "]",
                "expected true or false, got " + describe(element));
      value[i] = b;
    }
    return true;
  }

  /// Reads a symmetric positive definite 6×6 matrix if the key is present: either its
  /// diagonal (6 positive numbers) or its 6 rows of 6 numbers. Returns whether it was present.
  bool read_spd(std::string_view key, Matrix6d& value) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    const std::string name = dotted(key);
    const YAML::Node& rows = entry->value;
    if (!rows.IsSequence() || rows.size() != 6)
      fail_at(entry->key, name, "expected 6 diagonal values or 6 rows of 6, got " +
                                    (rows.IsSequence() ? std::to_string(rows.size()) + " values"
                                                       : describe(rows)));
    if (!rows[0].IsSequence()) {
      Vector6d diagonal;
      for (int i = 0; i < 6; ++i) {
        const YAML::Node element = rows[static_cast<std::size_t>(i)];
        diagonal(i) = number(element, element.IsNull() ? entry->key : element,
                             name + "[" + std::to_string(i) + "]", Bound::kPositive);
      }
      value = diagonal.asDiagonal();
      return true;
    }
    Matrix6d m;
    for (int i = 0; i < 6; ++i) {
      const YAML::Node row = rows[static_cast<std::size_t>(i)];
      const std::string row_name = name + "[" + std::to_string(i) + "]";
      if (!row.IsSequence() || row.size() != 6)
        fail_at(row.IsNull() ? entry->key : row, row_name,
                "expected a row of 6 numbers, got " + describe(row));
      for (int j = 0; j < 6; ++j) {
        const YAML::Node element = row[static_cast<std::size_t>(j)];
        m(i, j) = number(element, element.IsNull() ? row : element,
                         row_name + "[" + std::to_string(j) + "]", Bound::kAny);
      }
    }
    // The tests of AdmittanceControllerParams::validate(), here with the line.
    const double scale = m.cwiseAbs().maxCoeff();
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
      fail_at(entry->key, name, "must be symmetric");
    if (Eigen::LLT<Matrix6d>(0.5 * (m + m.transpose())).info() != Eigen::Success)
      fail_at(entry->key, name, "must be positive definite");
    value = m;
    return true;
  }

  /// Reads the nested map under key, if present, with read_body(Section&), then rejects the
  /// nested keys read_body did not read. Returns whether the key was present.
  template <typename ReadBody>
  bool section(std::string_view key, ReadBody&& read_body) {
    const Entry* entry = consume(key);
    if (entry == nullptr) return false;
    if (!entry->value.IsMap() && !entry->value.IsNull())
      fail_at(entry->key, dotted(key), "expected a map, got " + describe(entry->value));
    Section nested(entry->value, dotted(key), source_, entry->key);
    read_body(nested);
    nested.finish();
    return true;
  }

  /// Throws for the first key that nothing read, listing the keys this section knows.
  void finish() const {
    for (const Entry& entry : entries_) {
      if (entry.consumed) continue;
      std::string known;
      for (const std::string& name : known_) known += (known.empty() ? "" : ", ") + name;
      fail_at(entry.key, dotted(entry.name), "unknown key (expected one of: " + known + ")");
    }
  }

  /// Throws "source:line: dotted.key: what" at the line of key, which a read found present.
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    fail_at(lookup(key)->key, dotted(key), what);
  }

 private:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
    bool consumed;
  };

  const Entry* lookup(std::string_view key) const {
    for (const Entry& entry : entries_)
      if (entry.name == key) return &entry;
    return nullptr;
  }

  /// Records key as known to this section and marks it read; nullptr when absent.
  const Entry* consume(std::string_view key) {
    known_.emplace_back(key);
    for (Entry& entry : entries_) {
      if (entry.name != key) continue;
      entry.consumed = true;
      return &entry;
    }
    return nullptr;
  }

  std::string dotted(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  /// Decodes a finite number within bound; errors are reported at the line of at.
  double number(const YAML::Node& node, const YAML::Node& at, const std::string& name,
                Bound bound) const {
    double value = 0.0;
    // A quoted scalar ("1.5") is a YAML string, whatever it spells: yaml-cpp tags it "!".
    if (node.IsScalar() && node.Tag() == "!")
      fail_at(at, name, "expected a number, got the string \"" + node.Scalar() +
                            "\" (numbers are written without quotes)");
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value))
      fail_at(at, name, "expected a number, got " + describe(node));
    if (std::isnan(value)) fail_at(at, name, "must be finite, got " + node.Scalar());
    if (std::isinf(value) && bound != Bound::kNotNaN &&
        !(bound == Bound::kPositiveOrInfinite && value > 0.0))
      fail_at(at, name, "must be finite, got " + node.Scalar());
    if (bound == Bound::kNonNegative && value < 0.0)
      fail_at(at, name, "must be non-negative, got " + node.Scalar());
    if (bound == Bound::kPositive && value <= 0.0)
      fail_at(at, name, "must be positive, got " + node.Scalar());
    if (bound == Bound::kPositiveOrInfinite && value <= 0.0)
      fail_at(at, name, "must be positive (or .inf for no limit), got " + node.Scalar());
    return value;
  }

  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& name,
                            const std::string& what) const {
    throw std::invalid_argument(location(source_, at.Mark()) + ": " +
                                (name.empty() ? "" : name + ": ") + what);
  }

  std::string path_;    ///< dotted path of this map, empty at the top level
  std::string source_;  ///< file name for the messages
  YAML::Node opened_at_;  ///< the key holding this map (null at the top level)
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

void read_flange_to_sensor(Section& section, Pose& flange_to_sensor) {
  section.read("translation", flange_to_sensor.p, Bound::kAny);
  const Eigen::Quaterniond& q = flange_to_sensor.q;
  Eigen::Vector4d wxyz(q.w(), q.x(), q.y(), q.z());
  if (section.read("rotation", wxyz, Bound::kAny)) {
    const double norm = wxyz.norm();
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
      std::ostringstream what;
      what << "must be a unit quaternion (w, x, y, z) within |norm - 1| <= "
           << kQuaternionNormTolerance << ", its norm is " << norm;
      section.fail("rotation", what.str());
    }
    flange_to_sensor.q = Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized();
  }
}

constexpr std::array<std::pair<std::string_view, estimation::DifferentiatorModel>, 3> kModels = {{
    {"paper", estimation::DifferentiatorModel::kPaper},
    {"constant_acceleration", estimation::DifferentiatorModel::kConstantAcceleration},
    {"constant_jerk", estimation::DifferentiatorModel::kConstantJerk},
}};
constexpr std::array<std::pair<std::string_view, estimation::DifferentiatorSigma>, 2> kSigmas = {{
    {"filter", estimation::DifferentiatorSigma::kFilter},
    {"error", estimation::DifferentiatorSigma::kError},
}};
constexpr std::array<std::pair<std::string_view, estimation::AngularFilter>, 3> kAngularFilters = {{
    {"ekf", estimation::AngularFilter::kEkf},
    {"eskf", estimation::AngularFilter::kEskf},
    {"ukf", estimation::AngularFilter::kUkf},
}};

/// The per-model noise sections `paper`, `constant_acceleration`, `constant_jerk` of
/// differentiator.linear and differentiator.angular (their fields have the same names).
template <typename ModelParams>
void read_model_noise(Section& section, ModelParams& p) {
  section.section("paper", [&](Section& paper) {
    paper.read("process_noise", p.paper.process_noise, Bound::kNonNegative);
  });
  section.section("constant_acceleration", [&](Section& ca) {
    ca.read("jerk_psd", p.constant_acceleration.jerk_psd, Bound::kPositive);
  });
  section.section("constant_jerk", [&](Section& cj) {
    cj.read("snap_psd", p.constant_jerk.snap_psd, Bound::kPositive);
    cj.read("jerk_psd", p.constant_jerk.jerk_psd, Bound::kNonNegative);
  });
}

void read_differentiator(Section& section, estimation::PoseDifferentiatorParams& params,
                         bool& imu_enabled_given) {
  const bool model_given = section.read("model", params.model, kModels);
  section.read("max_dt", params.max_dt, Bound::kPositive);
  if (section.read("sigma", params.sigma, kSigmas)) {
    if (params.sigma == estimation::DifferentiatorSigma::kError &&
        params.model != estimation::DifferentiatorModel::kConstantJerk)
      section.fail("sigma", "error needs model: constant_jerk (its lag bound uses the estimated jerk)");
  } else if (model_given) {
    params.sigma = params.with_model(params.model).sigma;  // the model's σ
  }
  section.read("motion_bandwidth", params.motion_bandwidth, Bound::kPositive);
  section.section("linear", [&p = params.linear](Section& linear) {
    linear.read("measurement_noise", p.measurement_noise, Bound::kPositive);
    linear.read("initial_velocity_std", p.initial_velocity_std, Bound::kPositive);
    linear.read("initial_acceleration_std", p.initial_acceleration_std, Bound::kPositive);
    linear.read("initial_jerk_std", p.initial_jerk_std, Bound::kPositive);
    read_model_noise(linear, p);
  });
  bool filter_given = false;
  section.section("angular", [&p = params.angular, &params, &filter_given](Section& angular) {
    filter_given = angular.read("filter", p.filter, kAngularFilters);
    if (filter_given && p.filter == estimation::AngularFilter::kEkf &&
        params.model != estimation::DifferentiatorModel::kPaper)
      angular.fail("filter", "ekf (the paper's additive-quaternion EKF) needs model: paper");
    angular.read("measurement_noise", p.measurement_noise, Bound::kPositive);
    angular.read("rotation_noise", p.rotation_noise, Bound::kPositive);
    angular.read("initial_omega_std", p.initial_omega_std, Bound::kPositive);
    angular.read("initial_domega_std", p.initial_domega_std, Bound::kPositive);
    angular.read("initial_ddomega_std", p.initial_ddomega_std, Bound::kPositive);
    read_model_noise(angular, p);
  });
  section.section("servo", [&p = params.servo](Section& servo) {
    servo.read("enabled", p.enabled);
    servo.read("natural_frequency", p.natural_frequency, Bound::kPositive);
    servo.read("damping_ratio", p.damping_ratio, Bound::kPositive);
    servo.read("delay", p.delay, Bound::kNonNegative);
  });
  section.section("imu", [&p = params.imu, &params, filter_given, &imu_enabled_given](Section& imu) {
    imu_enabled_given = imu.read("enabled", p.enabled);
    if (p.enabled && filter_given && params.angular.filter == estimation::AngularFilter::kEkf)
      imu.fail("enabled", "an IMU needs differentiator.angular.filter eskf or ukf (the ekf takes no rate measurement)");
    imu.section("sensor_to_imu", [&p](Section& mount) { read_flange_to_sensor(mount, p.sensor_to_imu); });
    imu.read("rate", p.rate, Bound::kPositive);
    imu.read("max_age", p.max_age, Bound::kPositive);
    const auto channel = [](Section& c, estimation::ImuChannelParams& q) {
      c.read("noise_density", q.noise_density, Bound::kPositive);
      c.read("bias_std", q.bias_std, Bound::kPositive);
      c.read("bias_walk", q.bias_walk, Bound::kPositive);
    };
    imu.section("gyro", [&](Section& c) { channel(c, p.gyro); });
    imu.section("accel", [&](Section& c) { channel(c, p.accel); });
  });
  // The model's filter, but the ekf takes no IMU.
  if (!filter_given)
    params.angular.filter = params.imu.enabled ? estimation::AngularFilter::kEskf
                                               : params.with_model(params.model).angular.filter;
}

constexpr std::array<std::pair<std::string_view, load::ReadingConvention>, 2> kReadings = {{
    {"sensor_on_load", load::ReadingConvention::kSensorOnLoad},
    {"load_on_sensor", load::ReadingConvention::kLoadOnSensor},
}};
constexpr std::array<std::pair<std::string_view, contact::OffsetMode>, 3> kOffsetModes = {{
    {"estimate", contact::OffsetMode::kEstimate},
    {"tare", contact::OffsetMode::kTare},
    {"fixed", contact::OffsetMode::kFixed},
}};

/// What a block's std::invalid_argument says after its "field: " prefix.
std::string without_field(const std::invalid_argument& e) {
  const std::string what = e.what();
  const std::size_t colon = what.find(": ");
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

/// A symmetric tensor from the map {xx, xy, xz, yy, yz, zz} (kg·m², tensor entries); the
/// diagonal is required, products of inertia default to 0. Returns whether key was present.
bool read_inertia(Section& parent, std::string_view key, Eigen::Matrix3d& inertia) {
  inertia.setZero();
  int diagonal = 0;
  const bool present = parent.section(key, [&](Section& s) {
    if (s.read("xx", inertia(0, 0), Bound::kAny)) ++diagonal;
    s.read("xy", inertia(0, 1), Bound::kAny);
    s.read("xz", inertia(0, 2), Bound::kAny);
    if (s.read("yy", inertia(1, 1), Bound::kAny)) ++diagonal;
    s.read("yz", inertia(1, 2), Bound::kAny);
    if (s.read("zz", inertia(2, 2), Bound::kAny)) ++diagonal;
  });
  if (present && diagonal < 3)
    parent.fail(key, "needs xx, yy and zz (kg*m^2); xy, xz and yz default to 0");
  inertia(1, 0) = inertia(0, 1);
  inertia(2, 0) = inertia(0, 2);
  inertia(2, 1) = inertia(1, 2);
  return present;
}

constexpr std::array<std::pair<std::string_view, contact::UncertaintyThresholdParams::Propagation>, 2>
    kPropagations = {{
        {"quadrature", contact::UncertaintyThresholdParams::Propagation::kQuadrature},
        {"linear", contact::UncertaintyThresholdParams::Propagation::kLinear},
    }};

void read_load(Section& section, contact::ContactEstimatorParams& params) {
  const load::InertialParameters previous = params.compensation.load;
  double mass = previous.mass();
  Eigen::Vector3d com = previous.com();
  const bool has_mass = section.read("mass", mass, Bound::kPositive);
  const bool has_com = section.read("com", com, Bound::kAny);
  Eigen::Matrix3d inertia_com, inertia_sensor;
  const bool about_com = read_inertia(section, "inertia_com", inertia_com);
  const bool about_sensor = read_inertia(section, "inertia_sensor", inertia_sensor);
  if (about_com && about_sensor)
    section.fail("inertia_sensor", "give either inertia_com or inertia_sensor, not both");
  section.section("uncertainty", [&p = params.threshold](Section& s) {
    s.read("relative", p.load_relative, Bound::kNonNegative);
    s.read("absolute", p.load_absolute, Bound::kNonNegative);
    s.read("propagation", p.load_propagation, kPropagations);
  });
  if (!has_mass && !has_com && !about_com && !about_sensor) return;
  const char* blamed = about_sensor ? "inertia_sensor"
                       : about_com  ? "inertia_com"
                       : has_mass   ? "mass"
                                    : "com";
  try {
    params.compensation.load =
        about_sensor ? load::InertialParameters::from_sensor_inertia(mass, com, inertia_sensor)
                     : load::InertialParameters::from_com_inertia(
                           mass, com, about_com ? inertia_com : previous.inertia_com());
  } catch (const std::invalid_argument& e) {
    section.fail(blamed, "physically impossible load: " + without_field(e));
  }
}

void read_sensor(Section& section, contact::ContactEstimatorParams& params) {
  section.read("reading", params.compensation.reading, kReadings);
  section.read("range", params.sensor_range, Bound::kPositive);
  section.read("noise_std", params.threshold.sensor_noise_std, Bound::kNonNegative);
}

constexpr std::array<std::pair<std::string_view, contact::LowPassParams::Type>, 2> kLowPassTypes = {{
    {"butterworth", contact::LowPassParams::Type::kButterworth},
    {"critically_damped", contact::LowPassParams::Type::kCriticallyDamped},
}};

void read_contact(Section& section, contact::ContactEstimatorParams& p) {
  section.section("offset", [&p](Section& offset) {
    offset.read("mode", p.offset_mode, kOffsetModes);
    offset.read("window", p.offset_estimation.duration, Bound::kPositive);
    offset.read("max_speed", p.offset_estimation.max_speed, Bound::kPositive);
    offset.read("max_acceleration", p.offset_estimation.max_acceleration, Bound::kPositive);
    offset.read("max_angular_speed", p.offset_estimation.max_angular_speed, Bound::kPositive);
    offset.read("max_angular_acceleration", p.offset_estimation.max_angular_acceleration,
                Bound::kPositive);
    offset.read("max_residual_std", p.offset_estimation.max_residual_std, Bound::kPositive);
    offset.read("max_residual_drift", p.offset_estimation.max_residual_drift, Bound::kPositive);
    offset.read("max_offset", p.offset_estimation.max_offset, Bound::kPositive);
    offset.read("tare_under_load", p.offset_estimation.tare_under_load);
    offset.read("value", p.compensation.offset, Bound::kAny);
  });
  section.section("filter", [&p](Section& filter) {
    filter.read("median_window", p.filter.median_window, Bound::kNonNegative);
    filter.read("rate_limit", p.filter.rate_limit, Bound::kPositiveOrInfinite);
  });
  section.section("low_pass", [&p](Section& low_pass) {
    low_pass.read("type", p.low_pass.type, kLowPassTypes);
    if (low_pass.read("order", p.low_pass.order, Bound::kPositive) &&
        p.low_pass.order > contact::ButterworthDesign::kMaxOrder)
      low_pass.fail("order", "must be at most " +
                                 std::to_string(contact::ButterworthDesign::kMaxOrder) + ", got " +
                                 std::to_string(p.low_pass.order));
    low_pass.read("cutoff", p.low_pass.cutoff, Bound::kPositive);
  });
  section.read("f_min", p.threshold.f_min, Bound::kNonNegative);
  section.read("confidence", p.threshold.confidence, Bound::kPositive);
  section.read("scale", p.threshold.scale, Bound::kPositive);
  section.read("orientation_std", p.threshold.orientation_std, Bound::kNonNegative);
  section.read("relative_to_offset", p.threshold.relative_to_offset);
  section.read("propagation", p.threshold.propagation, kPropagations);
  section.read("threshold_hold", p.threshold_hold);
}

constexpr std::array<std::pair<std::string_view, control::AngularAxes>, 2> kAngularAxes = {{
    {"base", control::AngularAxes::kBase},
    {"sensor", control::AngularAxes::kSensor},
}};

void read_admittance(Section& section, control::AdmittanceControllerParams& p) {
  section.read_spd("inertia", p.inertia);
  section.read_spd("damping", p.damping);
  section.read("angular_axes", p.angular_axes, kAngularAxes);
  section.read("max_linear_speed", p.max_linear_speed, Bound::kPositiveOrInfinite);
  section.read("max_angular_speed", p.max_angular_speed, Bound::kPositiveOrInfinite);
  section.read("max_linear_acceleration", p.max_linear_acceleration, Bound::kPositiveOrInfinite);
  section.read("max_angular_acceleration", p.max_angular_acceleration,
               Bound::kPositiveOrInfinite);
  section.read("axis_enabled", p.axis_enabled);
  section.section("workspace", [&p](Section& workspace) {
    const bool has_min = workspace.read("min", p.workspace_min, Bound::kNotNaN);
    const bool has_max = workspace.read("max", p.workspace_max, Bound::kNotNaN);
    if (has_min && (p.workspace_min.array() == control::kNoLimit).any())
      workspace.fail("min", "must be below .inf on every axis");
    if (has_max && (p.workspace_max.array() == -control::kNoLimit).any())
      workspace.fail("max", "must be above -.inf on every axis");
    if ((has_min || has_max) && !(p.workspace_min.array() <= p.workspace_max.array()).all())
      workspace.fail(has_max ? "max" : "min", "must have min <= max on every axis");
  });
}

constexpr std::array<std::pair<std::string_view, control::ResumeMode>, 2> kResumeModes = {{
    {"automatic", control::ResumeMode::kAutomatic},
    {"acknowledge", control::ResumeMode::kAcknowledge},
}};

void read_pipeline(Section& section, control::PipelineSupervisionParams& p) {
  section.read("max_input_age", p.max_input_age, Bound::kPositive);
  section.read("resume_delay", p.resume_delay, Bound::kNonNegative);
  section.read("resume", p.resume, kResumeModes);
  section.read("max_tracking_error_position", p.max_tracking_error_position,
               Bound::kPositiveOrInfinite);
  section.read("max_tracking_error_orientation", p.max_tracking_error_orientation,
               Bound::kPositiveOrInfinite);
  section.read("enabling_input", p.enabling_input);
}

constexpr std::array<std::pair<std::string_view, RobotDriver>, 2> kRobotDrivers = {{
    {"kuka_rsi", RobotDriver::kKukaRsi},
    {"abb_egm", RobotDriver::kAbbEgm},
}};
constexpr std::array<std::pair<std::string_view, SensorDriver>, 1> kSensorDrivers = {{
    {"ati_netft", SensorDriver::kAtiNetFt},
}};
constexpr std::array<std::pair<std::string_view, RsiCorrection>, 2> kRsiCorrections = {{
    {"absolute", RsiCorrection::kAbsolute},
    {"relative", RsiCorrection::kRelative},
}};
constexpr std::array<std::pair<std::string_view, double>, 2> kRsiCycles = {{
    {"ipo_fast", 0.004},
    {"ipo", 0.012},
}};
constexpr std::array<std::pair<std::string_view, NetFtStreaming>, 2> kNetFtStreaming = {{
    {"realtime", NetFtStreaming::kRealtime},
    {"buffered", NetFtStreaming::kBuffered},
}};

/// A dotted IPv4 address ("192.168.1.1"; "0.0.0.0" listens on every interface).
void read_address(Section& section, std::string_view key, std::string& address) {
  if (!section.read(key, address)) return;
  in_addr parsed{};
  if (::inet_pton(AF_INET, address.c_str(), &parsed) != 1)
    section.fail(key, "expected an IPv4 address such as 192.168.1.10, got '" + address + "'");
}

void read_port(Section& section, std::string_view key, int& port) {
  if (section.read(key, port, Bound::kPositive) && port > 65535)
    section.fail(key, "must be a UDP port, 1 to 65535, got " + std::to_string(port));
}

/// An XML name for an element or attribute loadcomp writes: letters, digits, '_', not starting
/// with a digit; with `dotted`, one '.' may split element and attribute ("Stop.S") and the name
/// may be empty (none).
void read_xml_name(Section& section, std::string_view key, std::string& name, bool dotted) {
  if (!section.read(key, name) || (dotted && name.empty())) return;
  bool ok = true;
  int dots = 0;
  bool part_start = true;
  for (const char c : name) {
    const bool letter = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '.' && dotted && !part_start && ++dots == 1) {
      part_start = true;
      continue;
    }
    if (!(letter || (digit && !part_start))) ok = false;
    part_start = false;
  }
  if (!ok || part_start)
    section.fail(key, std::string("expected a name of letters, digits and '_'") +
                          (dotted ? " (or Element.Attribute)" : "") + ", got '" + name + "'");
}

void read_kuka_rsi(Section& s, KukaRsiConfig& c) {
  read_address(s, "address", c.address);
  read_port(s, "port", c.port);
  if (c.port == 0) s.fail_missing("port", "the PORT of the robot's ETHERNET configuration");
  s.read("correction", c.correction, kRsiCorrections);
  s.read("cycle", c.cycle, kRsiCycles);
  read_xml_name(s, "sen_type", c.sen_type, false);
  read_xml_name(s, "correction_tag", c.correction_tag, false);
  read_xml_name(s, "stop_tag", c.stop_tag, true);
  if (s.read("precision", c.precision, Bound::kPositive) && c.precision > 9)
    s.fail("precision", "must be 1 to 9 decimals, got " + std::to_string(c.precision));
  s.read("max_correction", c.max_correction, Bound::kPositive);
  s.read("timeout", c.timeout, Bound::kPositive);
  s.read("connect_timeout", c.connect_timeout, Bound::kPositive);
}

void read_abb_egm(Section& s, AbbEgmConfig& c) {
  read_address(s, "address", c.address);
  read_port(s, "port", c.port);
  if (c.port == 0) s.fail_missing("port", "the Remote port number of the controller's UdpUc device");
  if (s.read("sample_rate", c.sample_rate, Bound::kPositive) &&
      (c.sample_rate % 4 != 0 || c.sample_rate > 100))
    s.fail("sample_rate", "must be EGM's \\SampleRate in ms: 4, 8, ... 100, got " +
                              std::to_string(c.sample_rate));
  s.read("max_translation", c.max_translation, Bound::kPositive);
  s.read("max_rotation", c.max_rotation, Bound::kPositive);
  s.read("speed_reference", c.speed_reference);
  s.read("timeout", c.timeout, Bound::kPositive);
  s.read("connect_timeout", c.connect_timeout, Bound::kPositive);
}

void read_netft(Section& s, NetFtConfig& c) {
  read_address(s, "address", c.address);
  if (c.address.empty()) s.fail_missing("address", "the sensor's IPv4 address");
  read_port(s, "port", c.port);
  s.read("counts_per_force", c.counts_per_force, Bound::kPositive);
  s.read("counts_per_torque", c.counts_per_torque, Bound::kPositive);
  if (c.counts_per_force == 0.0)
    s.fail_missing("counts_per_force", "counts per N of the active calibration, cfgcpf");
  if (c.counts_per_torque == 0.0)
    s.fail_missing("counts_per_torque", "counts per N*m of the active calibration, cfgcpt");
  s.read("streaming", c.streaming, kNetFtStreaming);
  s.read("start_attempts", c.start_attempts, Bound::kPositive);
  s.read("start_wait", c.start_wait, Bound::kPositive);
  s.read("bias_at_start", c.bias_at_start);
}

void read_drivers(Section& section, Config& config) {
  DriversConfig& d = config.drivers;
  section.section("robot", [&d](Section& robot) {
    if (!robot.read("type", d.robot, kRobotDrivers))
      robot.fail_missing("type", "one of: kuka_rsi, abb_egm");
    if (d.robot == RobotDriver::kAbbEgm) read_abb_egm(robot, d.abb_egm);
    else read_kuka_rsi(robot, d.kuka_rsi);
  });
  section.section("sensor", [&d](Section& sensor) {
    if (!sensor.read("type", d.sensor, kSensorDrivers))
      sensor.fail_missing("type", "one of: ati_netft");
    read_netft(sensor, d.ati_netft);
  });
  section.read("max_tracking_error", d.max_tracking_error, Bound::kPositive);
  section.read("max_tracking_angle", d.max_tracking_angle, Bound::kPositive);
  section.read("stop_timeout", d.stop_timeout, Bound::kPositive);
  if (section.read("priority", d.priority, Bound::kPositive) && d.priority > 99)
    section.fail("priority", "must be a SCHED_FIFO priority, 1 to 99, got " +
                                 std::to_string(d.priority));
}

constexpr std::array<std::pair<std::string_view, LogOrientation>, 3> kOrientations = {{
    {"quaternion", LogOrientation::kQuaternion},
    {"zyx_deg", LogOrientation::kZyxDegrees},
    {"zyx_rad", LogOrientation::kZyxRadians},
}};

/// `format` picks the preset; the other keys change it.
void read_log(Section& section, LogFormat& log) {
  std::string format;
  if (section.read("format", format)) {
    try {
      log = LogFormat::preset(format);
    } catch (const std::invalid_argument& e) {
      section.fail("format", without_field(e) + ", got " + format);
    }
  }
  section.read("time_unit", log.time_scale, kTimeUnits);
  section.read("position_unit", log.position_scale, kPositionUnits);
  section.read("orientation", log.orientation, kOrientations);
  section.section("columns", [&log](Section& columns) {
    for (const std::string& name : known_columns()) {
      std::string header;
      if (!columns.read(name, header)) continue;
      if (header.empty()) columns.fail(name, "must name a column of the log");
      std::erase_if(log.columns, [&](const auto& entry) { return entry.first == name; });
      log.columns.emplace_back(name, header);
    }
  });
  // A preset with its units always validates: only a column map can fail.
  if (section.has("columns")) {
    try {
      log.validate();
    } catch (const std::invalid_argument& e) {
      section.fail("columns", without_field(e));
    }
  }
}

void read_config(Section& root, Config& config) {
  root.read("rate", config.rate, Bound::kPositive);
  root.read("gravity", config.gravity_base, Bound::kAny);
  root.section("flange_to_sensor", [&config](Section& section) {
    read_flange_to_sensor(section, config.differentiator.flange_to_sensor);
  });
  root.section("differentiator", [&config](Section& section) {
    read_differentiator(section, config.differentiator, config.imu_enabled_given);
  });
  root.section("load", [&config](Section& section) { read_load(section, config.contact); });
  root.section("sensor", [&config](Section& section) { read_sensor(section, config.contact); });
  root.section("contact", [&config](Section& section) { read_contact(section, config.contact); });
  root.section("admittance",
               [&config](Section& section) { read_admittance(section, config.admittance); });
  root.section("pipeline",
               [&config](Section& section) { read_pipeline(section, config.pipeline); });
  root.section("log", [&config](Section& section) { read_log(section, config.log); });
  root.section("drivers", [&config, &root](Section& section) {
    read_drivers(section, config);
    // The robot paces the loop: the filters' nominal step is its cycle.
    const double cycle = config.drivers.robot_cycle();
    if (cycle > 0.0 && std::abs(config.rate * cycle - 1.0) > 1e-9) {
      std::ostringstream what;
      what << "the robot's cycle of " << cycle * 1e3 << " ms (drivers.robot."
           << (config.drivers.robot == RobotDriver::kAbbEgm ? "sample_rate" : "cycle") << ") needs rate: "
           << std::setprecision(9) << 1.0 / cycle;
      if (root.has("rate")) root.fail("rate", what.str());
      what << " (rate is " << config.rate << ")";
      section.fail("robot", what.str());
    }
  });
  config.differentiator.nominal_dt = 1.0 / config.rate;
  config.contact.compensation.g_base = config.gravity_base;
  config.differentiator.imu.g_base = config.gravity_base;
  config.contact.low_pass.sample_rate = config.rate;
}

}  // namespace

load::InertialParameters default_load() {
  // m(3r² + h²)/12 and m·r²/2 for r = 5.75 cm, h = 3.6 cm, rounded to 7 digits.
  const Eigen::Vector3d principal(9.738141e-4, 9.738141e-4, 1.722556e-3);
  return load::InertialParameters::from_com_inertia(1.042, Eigen::Vector3d(0.0, 0.0, 0.038),
                                                    principal.asDiagonal().toDenseMatrix());
}

contact::ContactEstimatorParams default_contact_params() {
  contact::ContactEstimatorParams params;
  params.compensation.load = default_load();
  return params;
}

control::PipelineParams Config::pipeline_params() const {
  control::PipelineParams params;
  static_cast<control::PipelineSupervisionParams&>(params) = pipeline;
  params.differentiator = differentiator;
  params.contact = contact;
  params.admittance = admittance;
  return params;
}

Config parse_config(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(location(source_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!document.IsMap() && !document.IsNull())
    throw std::invalid_argument(location(source_name, document.Mark()) +
                                ": expected a map of keys at the top level, got " +
                                describe(document));
  Config config;
  Section root(document, "", source_name);
  read_config(root, config);
  root.finish();
  try {
    config.differentiator.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": differentiator." + e.what());
  }
  try {
    config.contact.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": contact." + e.what());
  }
  try {
    config.admittance.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": admittance." + e.what());
  }
  try {
    config.pipeline_params().validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_name + ": pipeline." + e.what());
  }
  return config;
}

Config load_config(const std::string& path) {
  std::error_code error;
  std::ifstream file(path);
  if (!std::filesystem::is_regular_file(path, error) || !file)
    throw std::invalid_argument(path + ": cannot read the configuration file");
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  return parse_config(text, path);
}

}  // namespace loadcomp::io
